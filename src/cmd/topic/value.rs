//! A decoded message as a tree of field values, in `.msg` order, the shape
//! `rosidl_runtime_py.message_to_ordereddict` gives a message in Python.
//!
//! The payload is decoded with the generated `riskmerge_msgs` types (`from_cdr`, which never
//! panics and bounds every length by the payload), then turned into a [`Value`] through a
//! serde serializer. serde cannot tell `byte` (Python `bytes`) and `char` (Python `str`)
//! from `uint8`, nor a fixed array from a sequence, so the type's `.msg` definitions (its
//! schema text, parsed with `riskmerge_msggen`) are walked alongside the value to tag those.

use std::collections::HashMap;
use std::path::Path;

use riskmerge_msggen::{ArrayKind, BaseType, MessageSpec, Primitive};
use riskmerge_msgs::{RosMessage, TypeVisitor, from_cdr};
use serde::ser::{self, Serialize};

/// One field value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Bool(bool),
    Int(i128),
    /// float32 values are widened to f64, as Python does.
    Float(f64),
    Str(String),
    /// A `byte` field (Python `bytes` of length 1).
    Byte(u8),
    /// An array; `fixed` for `T[N]` (numpy array in Python), else a sequence.
    Seq(Vec<Value>, SeqKind),
    /// A nested message: field names and values in `.msg` order.
    Msg(Vec<(String, Value)>),
}

/// What kind of array a [`Value::Seq`] was, with its element's `.msg` type (for `--field`).
#[derive(Debug, Clone, PartialEq)]
pub struct SeqKind {
    /// `T[N]`.
    pub fixed: bool,
    /// The element's primitive, if it is one.
    pub element: Option<Primitive>,
}

impl SeqKind {
    const UNKNOWN: SeqKind = SeqKind {
        fixed: false,
        element: None,
    };
}

/// A message type known to this build: decoder and default value.
#[derive(Clone, Copy)]
pub struct Codec {
    /// `pkg/msg/Type`.
    pub type_name: &'static str,
    /// Schema text (`.msg` and its dependencies, rosbag2's concatenation).
    pub schema_text: &'static str,
    decode: fn(&[u8]) -> Result<Value, String>,
    default: fn() -> Result<Value, String>,
}

impl Codec {
    /// Decodes a CDR payload (with its encapsulation header).
    pub fn decode(&self, bytes: &[u8]) -> Result<Value, String> {
        (self.decode)(bytes)
    }

    /// The type's default value (its shape: every field, arrays empty or of their size).
    pub fn default_value(&self) -> Result<Value, String> {
        (self.default)()
    }
}

fn decode_as<T: RosMessage>(bytes: &[u8]) -> Result<Value, String> {
    let v: T = from_cdr(bytes).map_err(|e| e.to_string())?;
    to_value(&v)
}

fn default_of<T: RosMessage>() -> Result<Value, String> {
    to_value(&T::default())
}

struct Collect(Vec<Codec>);

impl TypeVisitor for Collect {
    fn visit<T: RosMessage + riskmerge_msgs::samples::Sample>(&mut self) {
        self.0.push(Codec {
            type_name: T::TYPE_NAME,
            schema_text: T::SCHEMA_TEXT,
            decode: decode_as::<T>,
            default: default_of::<T>,
        });
    }
}

/// The codec of `pkg/msg/Type` (or `pkg/Type`); `None` for a type this build does not know.
pub fn codec(type_name: &str) -> Option<Codec> {
    let info = riskmerge_msgs::find_type(type_name)?;
    let mut all = Collect(Vec::new());
    riskmerge_msgs::visit_all_types(&mut all);
    all.0.into_iter().find(|c| c.type_name == info.type_name)
}

/// The `.msg` definitions of a type and its dependencies, keyed by `pkg/msg/Type`.
pub struct Specs {
    root: String,
    specs: HashMap<String, MessageSpec>,
}

impl Specs {
    /// Parses a schema text: the root `.msg`, then blocks `====…` / `MSG: pkg/Type`.
    pub fn parse(type_name: &str, schema_text: &str) -> Result<Specs, String> {
        let mut specs = HashMap::new();
        let mut blocks: Vec<(String, String)> = Vec::new();
        let mut name = type_name.to_owned();
        let mut text = String::new();
        for line in schema_text.lines() {
            if line.len() == 80 && line.bytes().all(|b| b == b'=') {
                blocks.push((std::mem::take(&mut name), std::mem::take(&mut text)));
                continue;
            }
            if let Some(dep) = line.strip_prefix("MSG: ")
                && text.is_empty()
            {
                name = dep.trim().to_owned();
                continue;
            }
            text.push_str(line);
            text.push('\n');
        }
        blocks.push((name, text));
        for (name, text) in blocks {
            let parts: Vec<&str> = name.split('/').collect();
            let (pkg, ty) = match parts.as_slice() {
                [p, "msg", t] | [p, t] => (*p, *t),
                _ => return Err(format!("schema of {type_name}: bad block name `{name}`")),
            };
            let spec = riskmerge_msggen::parse_message(pkg, ty, &text, Path::new(&name))
                .map_err(|e| format!("schema of {type_name}: {e}"))?;
            specs.insert(format!("{pkg}/msg/{ty}"), spec);
        }
        let root = match type_name.split('/').collect::<Vec<_>>().as_slice() {
            [p, "msg", t] | [p, t] => format!("{p}/msg/{t}"),
            _ => type_name.to_owned(),
        };
        Ok(Specs { root, specs })
    }

    /// Tags `byte`/`char` fields and array kinds of a value of the root type.
    pub fn annotate(&self, v: Value) -> Value {
        self.annotate_msg(&self.root, v, 0)
    }

    fn annotate_msg(&self, type_name: &str, v: Value, depth: usize) -> Value {
        let (Some(spec), Value::Msg(fields), true) = (self.specs.get(type_name), &v, depth < 64)
        else {
            return v;
        };
        if spec.fields.len() != fields.len() {
            return v;
        }
        let Value::Msg(fields) = v else { return v };
        let out = fields
            .into_iter()
            .zip(&spec.fields)
            .map(|((name, value), field)| {
                let element = |x: Value| match (&field.ty.base, x) {
                    (BaseType::Primitive(Primitive::Byte), Value::Int(b)) => {
                        Value::Byte(u8::try_from(b).unwrap_or(0))
                    }
                    (BaseType::Primitive(Primitive::Char), Value::Int(b)) => {
                        Value::Str(char::from(u8::try_from(b).unwrap_or(0)).to_string())
                    }
                    (BaseType::Nested { target, .. }, x) => {
                        self.annotate_msg(&target.full_name(), x, depth + 1)
                    }
                    (_, x) => x,
                };
                let value = match (field.ty.array, value) {
                    (ArrayKind::Scalar, x) => element(x),
                    (kind, Value::Seq(items, _)) => Value::Seq(
                        items.into_iter().map(element).collect(),
                        SeqKind {
                            fixed: matches!(kind, ArrayKind::Fixed(_)),
                            element: match field.ty.base {
                                BaseType::Primitive(p) => Some(p),
                                BaseType::Nested { .. } => None,
                            },
                        },
                    ),
                    (_, x) => x,
                };
                (name, value)
            })
            .collect();
        Value::Msg(out)
    }
}

// ---------------------------------------------------------------------------------------
// serde -> Value
// ---------------------------------------------------------------------------------------

#[derive(Debug)]
struct SerError(String);

impl std::fmt::Display for SerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SerError {}

impl ser::Error for SerError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        SerError(msg.to_string())
    }
}

fn to_value<T: Serialize>(v: &T) -> Result<Value, String> {
    v.serialize(Inner).map_err(|e| e.0)
}

struct Inner;

fn unsupported(what: &str) -> SerError {
    SerError(format!("unsupported value in a message: {what}"))
}

struct SeqBuilder(Vec<Value>);
struct MsgBuilder(Vec<(String, Value)>);

impl ser::Serializer for Inner {
    type Ok = Value;
    type Error = SerError;
    type SerializeSeq = SeqBuilder;
    type SerializeTuple = SeqBuilder;
    type SerializeTupleStruct = SeqBuilder;
    type SerializeTupleVariant = ser::Impossible<Value, SerError>;
    type SerializeMap = ser::Impossible<Value, SerError>;
    type SerializeStruct = MsgBuilder;
    type SerializeStructVariant = ser::Impossible<Value, SerError>;

    fn serialize_bool(self, v: bool) -> Result<Value, SerError> {
        Ok(Value::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u8(self, v: u8) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Value, SerError> {
        Ok(Value::Int(v.into()))
    }
    fn serialize_f32(self, v: f32) -> Result<Value, SerError> {
        Ok(Value::Float(f64::from(v)))
    }
    fn serialize_f64(self, v: f64) -> Result<Value, SerError> {
        Ok(Value::Float(v))
    }
    fn serialize_char(self, v: char) -> Result<Value, SerError> {
        Ok(Value::Str(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Value, SerError> {
        Ok(Value::Str(v.to_owned()))
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<Value, SerError> {
        Ok(Value::Seq(
            v.iter().map(|b| Value::Int((*b).into())).collect(),
            SeqKind::UNKNOWN,
        ))
    }
    fn serialize_none(self) -> Result<Value, SerError> {
        Err(unsupported("None"))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Value, SerError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<Value, SerError> {
        Ok(Value::Msg(Vec::new()))
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<Value, SerError> {
        Ok(Value::Msg(Vec::new()))
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
    ) -> Result<Value, SerError> {
        Err(unsupported(variant))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<Value, SerError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _value: &T,
    ) -> Result<Value, SerError> {
        Err(unsupported(variant))
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<SeqBuilder, SerError> {
        // `len` comes from a decoded value already in memory: bounded by the payload.
        Ok(SeqBuilder(Vec::with_capacity(
            len.unwrap_or(0).min(1 << 16),
        )))
    }
    fn serialize_tuple(self, len: usize) -> Result<SeqBuilder, SerError> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(
        self,
        _name: &'static str,
        len: usize,
    ) -> Result<SeqBuilder, SerError> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeTupleVariant, SerError> {
        Err(unsupported(variant))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Self::SerializeMap, SerError> {
        Err(unsupported("map"))
    }
    fn serialize_struct(self, _name: &'static str, len: usize) -> Result<MsgBuilder, SerError> {
        Ok(MsgBuilder(Vec::with_capacity(len)))
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Self::SerializeStructVariant, SerError> {
        Err(unsupported(variant))
    }
}

impl ser::SerializeSeq for SeqBuilder {
    type Ok = Value;
    type Error = SerError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), SerError> {
        self.0.push(value.serialize(Inner)?);
        Ok(())
    }
    fn end(self) -> Result<Value, SerError> {
        Ok(Value::Seq(self.0, SeqKind::UNKNOWN))
    }
}

impl ser::SerializeTuple for SeqBuilder {
    type Ok = Value;
    type Error = SerError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), SerError> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<Value, SerError> {
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeTupleStruct for SeqBuilder {
    type Ok = Value;
    type Error = SerError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), SerError> {
        ser::SerializeSeq::serialize_element(self, value)
    }
    fn end(self) -> Result<Value, SerError> {
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeStruct for MsgBuilder {
    type Ok = Value;
    type Error = SerError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), SerError> {
        self.0.push((key.to_owned(), value.serialize(Inner)?));
        Ok(())
    }
    fn end(self) -> Result<Value, SerError> {
        Ok(Value::Msg(self.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_fields_and_array_kinds_are_tagged_from_the_schema() {
        let c = codec("diagnostic_msgs/msg/DiagnosticStatus").unwrap();
        let specs = Specs::parse(c.type_name, c.schema_text).unwrap();
        let v = specs.annotate(c.default_value().unwrap());
        let Value::Msg(fields) = v else { panic!() };
        assert_eq!(fields[0], ("level".to_owned(), Value::Byte(0)));
        let c = codec("geometry_msgs/msg/PoseWithCovariance").unwrap();
        let specs = Specs::parse(c.type_name, c.schema_text).unwrap();
        let Value::Msg(fields) = specs.annotate(c.default_value().unwrap()) else {
            panic!()
        };
        let Value::Seq(items, kind) = &fields[1].1 else {
            panic!()
        };
        assert_eq!(items.len(), 36);
        assert!(kind.fixed);
        assert_eq!(kind.element, Some(Primitive::Float64));
        assert!(codec("nope_msgs/msg/X").is_none());
        // A truncated payload is an error, not a panic.
        assert!(c.decode(&[0, 1, 0, 0, 1]).is_err());
    }
}
