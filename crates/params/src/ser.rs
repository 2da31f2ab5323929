//! Write a typed config as a ROS 2 parameter file (the calibration tool writes these).
//! Doubles are written in shortest round-trip form and always as doubles (`2.0`), strings
//! double-quoted, `None` fields omitted; the text reads back to the same config.

use std::fmt::{self, Write as _};

use serde::ser::{self, Serialize};

use crate::error::ParamError;
use crate::value::{ParamValue, yaml_string};

/// What a serialized value became.
enum W {
    Leaf(ParamValue),
    Group(Vec<(String, W)>),
    Skip,
}

#[derive(Debug)]
struct SerError {
    key: String,
    msg: String,
}

impl fmt::Display for SerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.msg)
    }
}
impl std::error::Error for SerError {}
impl ser::Error for SerError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        SerError {
            key: String::new(),
            msg: msg.to_string(),
        }
    }
}

fn fail<T>(msg: &str) -> Result<T, SerError> {
    Err(ser::Error::custom(msg))
}

fn within(key: &str, e: SerError) -> SerError {
    let full = if e.key.is_empty() {
        key.to_owned()
    } else {
        format!("{key}.{}", e.key)
    };
    SerError {
        key: full,
        msg: e.msg,
    }
}

struct Ser;

struct SeqW(Vec<W>);
struct MapW(Vec<(String, W)>, Option<String>);
struct VariantW(&'static str, MapW);

fn array(items: Vec<W>) -> Result<W, SerError> {
    let mut values = Vec::with_capacity(items.len());
    for it in items {
        match it {
            W::Leaf(v) => values.push(v),
            _ => return fail("list elements must be scalars"),
        }
    }
    let Some(first) = values.first() else {
        return fail("an empty list has no ROS 2 type");
    };
    let out = match first {
        ParamValue::Bool(_) => ParamValue::BoolArray(
            values
                .iter()
                .filter_map(|v| {
                    if let ParamValue::Bool(b) = v {
                        Some(*b)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        ParamValue::Integer(_) => ParamValue::IntegerArray(
            values
                .iter()
                .filter_map(|v| {
                    if let ParamValue::Integer(i) = v {
                        Some(*i)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        ParamValue::Double(_) => ParamValue::DoubleArray(
            values
                .iter()
                .filter_map(|v| {
                    if let ParamValue::Double(x) = v {
                        Some(*x)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        ParamValue::String(_) => ParamValue::StringArray(
            values
                .iter()
                .filter_map(|v| {
                    if let ParamValue::String(s) = v {
                        Some(s.clone())
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        _ => return fail("nested lists are not ROS 2 parameters"),
    };
    let n = values.len();
    let same = match &out {
        ParamValue::BoolArray(v) => v.len(),
        ParamValue::IntegerArray(v) => v.len(),
        ParamValue::DoubleArray(v) => v.len(),
        ParamValue::StringArray(v) => v.len(),
        _ => 0,
    };
    if same != n {
        return fail("mixed types in a list");
    }
    Ok(W::Leaf(out))
}

impl ser::SerializeSeq for SeqW {
    type Ok = W;
    type Error = SerError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), SerError> {
        self.0.push(value.serialize(Ser)?);
        Ok(())
    }
    fn end(self) -> Result<W, SerError> {
        array(self.0)
    }
}
impl ser::SerializeTuple for SeqW {
    type Ok = W;
    type Error = SerError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), SerError> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<W, SerError> {
        array(self.0)
    }
}
impl ser::SerializeTupleStruct for SeqW {
    type Ok = W;
    type Error = SerError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), SerError> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<W, SerError> {
        array(self.0)
    }
}
impl ser::SerializeTupleVariant for SeqW {
    type Ok = W;
    type Error = SerError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, _value: &T) -> Result<(), SerError> {
        fail("tuple variants are not supported")
    }
    fn end(self) -> Result<W, SerError> {
        fail("tuple variants are not supported")
    }
}

impl MapW {
    fn field<T: ?Sized + Serialize>(&mut self, key: &str, value: &T) -> Result<(), SerError> {
        let w = value.serialize(Ser).map_err(|e| within(key, e))?;
        self.0.push((key.to_owned(), w));
        Ok(())
    }
}

impl ser::SerializeMap for MapW {
    type Ok = W;
    type Error = SerError;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, key: &T) -> Result<(), SerError> {
        self.1 = Some(match key.serialize(Ser)? {
            W::Leaf(ParamValue::String(s)) => s,
            W::Leaf(ParamValue::Integer(i)) => i.to_string(),
            W::Leaf(ParamValue::Bool(b)) => b.to_string(),
            _ => return fail("map keys must be strings or integers"),
        });
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), SerError> {
        match self.1.take() {
            Some(k) => self.field(&k, value),
            None => fail("map value without a key"),
        }
    }
    fn end(self) -> Result<W, SerError> {
        Ok(W::Group(self.0))
    }
}
impl ser::SerializeStruct for MapW {
    type Ok = W;
    type Error = SerError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), SerError> {
        self.field(key, value)
    }
    fn end(self) -> Result<W, SerError> {
        Ok(W::Group(self.0))
    }
}
impl ser::SerializeStructVariant for VariantW {
    type Ok = W;
    type Error = SerError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), SerError> {
        self.1.field(key, value)
    }
    fn end(self) -> Result<W, SerError> {
        Ok(W::Group(vec![(self.0.to_owned(), W::Group(self.1.0))]))
    }
}

impl ser::Serializer for Ser {
    type Ok = W;
    type Error = SerError;
    type SerializeSeq = SeqW;
    type SerializeTuple = SeqW;
    type SerializeTupleStruct = SeqW;
    type SerializeTupleVariant = SeqW;
    type SerializeMap = MapW;
    type SerializeStruct = MapW;
    type SerializeStructVariant = VariantW;

    fn serialize_bool(self, v: bool) -> Result<W, SerError> {
        Ok(W::Leaf(ParamValue::Bool(v)))
    }
    fn serialize_i8(self, v: i8) -> Result<W, SerError> {
        self.serialize_i64(v.into())
    }
    fn serialize_i16(self, v: i16) -> Result<W, SerError> {
        self.serialize_i64(v.into())
    }
    fn serialize_i32(self, v: i32) -> Result<W, SerError> {
        self.serialize_i64(v.into())
    }
    fn serialize_i64(self, v: i64) -> Result<W, SerError> {
        Ok(W::Leaf(ParamValue::Integer(v)))
    }
    fn serialize_u8(self, v: u8) -> Result<W, SerError> {
        self.serialize_i64(v.into())
    }
    fn serialize_u16(self, v: u16) -> Result<W, SerError> {
        self.serialize_i64(v.into())
    }
    fn serialize_u32(self, v: u32) -> Result<W, SerError> {
        self.serialize_i64(v.into())
    }
    fn serialize_u64(self, v: u64) -> Result<W, SerError> {
        match i64::try_from(v) {
            Ok(i) => self.serialize_i64(i),
            Err(_) => fail("integer too large for a ROS 2 parameter (int64)"),
        }
    }
    fn serialize_f32(self, v: f32) -> Result<W, SerError> {
        self.serialize_f64(v.into())
    }
    fn serialize_f64(self, v: f64) -> Result<W, SerError> {
        Ok(W::Leaf(ParamValue::Double(v)))
    }
    fn serialize_char(self, v: char) -> Result<W, SerError> {
        self.serialize_str(&v.to_string())
    }
    fn serialize_str(self, v: &str) -> Result<W, SerError> {
        Ok(W::Leaf(ParamValue::String(v.to_owned())))
    }
    fn serialize_bytes(self, _v: &[u8]) -> Result<W, SerError> {
        fail("byte arrays are not supported")
    }
    fn serialize_none(self) -> Result<W, SerError> {
        Ok(W::Skip)
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<W, SerError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<W, SerError> {
        Ok(W::Skip)
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<W, SerError> {
        Ok(W::Skip)
    }
    fn serialize_unit_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
    ) -> Result<W, SerError> {
        self.serialize_str(variant)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _n: &'static str,
        value: &T,
    ) -> Result<W, SerError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<W, SerError> {
        let mut m = MapW(Vec::new(), None);
        m.field(variant, value)?;
        Ok(W::Group(m.0))
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<SeqW, SerError> {
        Ok(SeqW(Vec::with_capacity(len.unwrap_or(0))))
    }
    fn serialize_tuple(self, len: usize) -> Result<SeqW, SerError> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _n: &'static str, len: usize) -> Result<SeqW, SerError> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _n: &'static str,
        _i: u32,
        _v: &'static str,
        _len: usize,
    ) -> Result<SeqW, SerError> {
        fail("tuple variants are not supported")
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<MapW, SerError> {
        Ok(MapW(Vec::new(), None))
    }
    fn serialize_struct(self, _n: &'static str, _len: usize) -> Result<MapW, SerError> {
        Ok(MapW(Vec::new(), None))
    }
    fn serialize_struct_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<VariantW, SerError> {
        Ok(VariantW(variant, MapW(Vec::new(), None)))
    }
}

pub(crate) fn yaml_key(k: &str) -> String {
    let plain = !k.is_empty()
        && k.bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'/' | b'*'))
        && !k.starts_with(['-', '*']);
    if plain { k.to_owned() } else { yaml_string(k) }
}

fn emit(out: &mut String, items: &[(String, W)], indent: usize) {
    for (k, w) in items {
        let pad = " ".repeat(indent);
        match w {
            W::Skip => {}
            W::Leaf(v) => {
                let _ = writeln!(out, "{pad}{}: {v}", yaml_key(k));
            }
            W::Group(inner) => {
                if inner.iter().any(|(_, w)| !matches!(w, W::Skip)) {
                    let _ = writeln!(out, "{pad}{}:", yaml_key(k));
                    emit(out, inner, indent + 2);
                }
            }
        }
    }
}

/// The parameter-file text (`<node>: ros__parameters: ...`) of a config. Struct fields
/// keep their declaration order; `None` fields are omitted.
pub fn to_param_yaml<C: Serialize + ?Sized>(node: &str, config: &C) -> Result<String, ParamError> {
    let tree = config.serialize(Ser).map_err(|e| ParamError::Write {
        key: e.key,
        msg: e.msg,
    })?;
    let W::Group(items) = tree else {
        return Err(ParamError::Write {
            key: String::new(),
            msg: "a config must be a struct or map".into(),
        });
    };
    let mut out = format!("{}:\n  ros__parameters:\n", yaml_key(node));
    emit(&mut out, &items, 4);
    Ok(out)
}

fn collect(out: &mut Vec<(String, ParamValue)>, prefix: &str, items: Vec<(String, W)>) {
    for (k, w) in items {
        let key = if prefix.is_empty() {
            k
        } else {
            format!("{prefix}.{k}")
        };
        match w {
            W::Skip => {}
            W::Leaf(v) => out.push((key, v)),
            W::Group(inner) => collect(out, &key, inner),
        }
    }
}

/// The parameters of a config as full dotted names and values, in declaration order
/// (what [`to_param_yaml`] writes, flattened; `None` fields are omitted).
pub(crate) fn leaves<C: Serialize + ?Sized>(
    config: &C,
) -> Result<Vec<(String, ParamValue)>, ParamError> {
    let tree = config.serialize(Ser).map_err(|e| ParamError::Write {
        key: e.key,
        msg: e.msg,
    })?;
    let W::Group(items) = tree else {
        return Err(ParamError::Write {
            key: String::new(),
            msg: "a config must be a struct or map".into(),
        });
    };
    let mut out = Vec::new();
    collect(&mut out, "", items);
    Ok(out)
}
