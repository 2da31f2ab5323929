//! Flattens any `serde::Serialize` value into `(column, text)` pairs for CSV export:
//! nested fields become dotted names (`lead.gap_m`, `header.stamp.sec`), sequence and array
//! elements get their index (`tracks.0.position.x`). Floats are written in Rust's shortest
//! round-trip form, with `inf`, `-inf` and `NaN` kept (JSON would turn them into null).

use serde::ser::{self, Serialize};

/// A value that cannot be flattened (maps with non-string keys).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct FlattenError(String);

impl ser::Error for FlattenError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        FlattenError(msg.to_string())
    }
}

/// The columns of `value`, in field order.
pub fn flatten<T: Serialize + ?Sized>(value: &T) -> Result<Vec<(String, String)>, FlattenError> {
    let mut out = Vec::new();
    value.serialize(Flat {
        out: &mut out,
        prefix: String::new(),
    })?;
    Ok(out)
}

struct Flat<'a> {
    out: &'a mut Vec<(String, String)>,
    prefix: String,
}

fn child(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_owned()
    } else {
        format!("{prefix}.{name}")
    }
}

impl Flat<'_> {
    fn push(self, text: String) -> Result<(), FlattenError> {
        let name = if self.prefix.is_empty() {
            "value".to_owned()
        } else {
            self.prefix
        };
        self.out.push((name, text));
        Ok(())
    }
}

/// Compound state: the output, the prefix and the next element index.
struct Compound<'a> {
    out: &'a mut Vec<(String, String)>,
    prefix: String,
    index: usize,
    key: Option<String>,
}

impl<'a> Compound<'a> {
    fn element<T: Serialize + ?Sized>(&mut self, name: &str, v: &T) -> Result<(), FlattenError> {
        v.serialize(Flat {
            out: self.out,
            prefix: child(&self.prefix, name),
        })
    }

    fn next_index<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FlattenError> {
        let i = self.index.to_string();
        self.index += 1;
        self.element(&i, v)
    }
}

fn float_text(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{x}")
    }
}

macro_rules! display_prims {
    ($($m:ident: $t:ty),*) => {$(
        fn $m(self, v: $t) -> Result<(), FlattenError> {
            self.push(v.to_string())
        }
    )*};
}

impl<'a> ser::Serializer for Flat<'a> {
    type Ok = ();
    type Error = FlattenError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    display_prims!(
        serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str
    );

    fn serialize_f32(self, v: f32) -> Result<(), FlattenError> {
        // Shortest form of the f32 itself, not of its f64 widening.
        if v.is_finite() {
            self.push(format!("{v}"))
        } else {
            self.push(float_text(f64::from(v)))
        }
    }
    fn serialize_f64(self, v: f64) -> Result<(), FlattenError> {
        self.push(float_text(v))
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), FlattenError> {
        self.push(v.iter().map(|b| format!("{b:02x}")).collect())
    }
    fn serialize_none(self) -> Result<(), FlattenError> {
        self.push(String::new())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), FlattenError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), FlattenError> {
        self.push(String::new())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), FlattenError> {
        self.push(String::new())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<(), FlattenError> {
        self.push(variant.to_owned())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), FlattenError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), FlattenError> {
        let prefix = child(&self.prefix, variant);
        v.serialize(Flat {
            out: self.out,
            prefix,
        })
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(None))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(Some(variant)))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(None))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(None))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, FlattenError> {
        Ok(self.compound(Some(variant)))
    }
}

impl<'a> Flat<'a> {
    fn compound(self, variant: Option<&str>) -> Compound<'a> {
        let prefix = match variant {
            Some(v) => child(&self.prefix, v),
            None => self.prefix,
        };
        Compound {
            out: self.out,
            prefix,
            index: 0,
            key: None,
        }
    }
}

macro_rules! indexed {
    ($($tr:ident :: $m:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = FlattenError;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FlattenError> {
                self.next_index(v)
            }
            fn end(self) -> Result<(), FlattenError> {
                Ok(())
            }
        }
    )*};
}
indexed!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! named {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = FlattenError;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                name: &'static str,
                v: &T,
            ) -> Result<(), FlattenError> {
                self.element(name, v)
            }
            fn end(self) -> Result<(), FlattenError> {
                Ok(())
            }
        }
    )*};
}
named!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = FlattenError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), FlattenError> {
        let cols = flatten(k)?;
        match cols.as_slice() {
            [(_, text)] => {
                self.key = Some(text.clone());
                Ok(())
            }
            _ => Err(FlattenError("map key is not a scalar".to_owned())),
        }
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FlattenError> {
        let key = self
            .key
            .take()
            .ok_or_else(|| FlattenError("map value without key".to_owned()))?;
        self.element(&key, v)
    }
    fn end(self) -> Result<(), FlattenError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Inner {
        x: f64,
        tag: String,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        a: u32,
        inner: Inner,
        list: Vec<Inner>,
        fixed: [f32; 2],
        flag: bool,
    }

    #[test]
    fn nested_fields_get_dotted_names_and_non_finite_floats_survive() {
        let v = Outer {
            a: 7,
            inner: Inner {
                x: f64::INFINITY,
                tag: "t,1".into(),
            },
            list: vec![
                Inner {
                    x: 0.1,
                    tag: "p".into(),
                },
                Inner {
                    x: f64::NAN,
                    tag: String::new(),
                },
            ],
            fixed: [0.1, -2.5],
            flag: true,
        };
        let cols = flatten(&v).unwrap();
        let expect = [
            ("a", "7"),
            ("inner.x", "inf"),
            ("inner.tag", "t,1"),
            ("list.0.x", "0.1"),
            ("list.0.tag", "p"),
            ("list.1.x", "NaN"),
            ("list.1.tag", ""),
            ("fixed.0", "0.1"),
            ("fixed.1", "-2.5"),
            ("flag", "true"),
        ];
        let got: Vec<(&str, &str)> = cols.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
        assert_eq!(got, expect);
    }
}
