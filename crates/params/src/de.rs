//! A serde deserializer over a [`ParamSet`]: dotted names become nested maps again, and
//! every error carries the full dotted key it concerns.

use std::collections::BTreeMap;
use std::fmt;

use serde::de::value::{SeqDeserializer, StrDeserializer};
use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use serde::forward_to_deserialize_any;

use crate::set::{Param, ParamSet};
use crate::value::ParamValue;

/// What went wrong, and where (full dotted key) once known.
#[derive(Debug)]
pub(crate) struct DeError {
    pub msg: String,
    pub key: Option<String>,
    pub kind: DeKind,
}

/// The kinds of error that are reported differently.
#[derive(Debug)]
pub(crate) enum DeKind {
    Custom,
    /// A field the config needs is absent.
    Missing(String),
    /// A field the config does not have (`deny_unknown_fields`), with serde's hint.
    Unknown(String),
    /// A dotted name is both a value and a group (`a.b: 1` and `a.b.c: 2`).
    Conflict,
}

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.msg)
    }
}

impl std::error::Error for DeError {}

impl de::Error for DeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        DeError {
            msg: msg.to_string(),
            key: None,
            kind: DeKind::Custom,
        }
    }
    fn missing_field(field: &'static str) -> Self {
        DeError {
            msg: format!("missing field `{field}`"),
            key: None,
            kind: DeKind::Missing(field.into()),
        }
    }
    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        let hint = if expected.is_empty() {
            String::new()
        } else {
            format!(
                ": expected one of {}",
                expected
                    .iter()
                    .map(|e| format!("`{e}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        DeError {
            msg: hint,
            key: None,
            kind: DeKind::Unknown(field.into()),
        }
    }
}

impl DeError {
    /// Attach the key of the node that produced the error, if none is attached yet.
    fn at(mut self, path: &str) -> Self {
        if self.key.is_none() {
            let join = |f: &str| {
                if path.is_empty() {
                    f.to_owned()
                } else {
                    format!("{path}.{f}")
                }
            };
            self.key = Some(match &self.kind {
                DeKind::Missing(f) | DeKind::Unknown(f) => join(f),
                DeKind::Custom | DeKind::Conflict => path.to_owned(),
            });
        }
        self
    }
}

/// The parameters as a tree of groups.
pub(crate) enum Tree<'a> {
    Leaf(&'a Param),
    Group(BTreeMap<&'a str, Tree<'a>>),
}

impl<'a> Tree<'a> {
    pub(crate) fn build(set: &'a ParamSet) -> Result<Tree<'a>, DeError> {
        let mut root = BTreeMap::new();
        for (name, param) in set.iter() {
            let parts: Vec<&str> = name.split('.').collect();
            let conflict = |value: String| DeError {
                msg: format!(
                    "`{value}` is set as a value and also as a group (by `{name}` or another key)"
                ),
                key: Some(value),
                kind: DeKind::Conflict,
            };
            let mut node = &mut root;
            for (i, part) in parts.iter().enumerate() {
                if i + 1 == parts.len() {
                    if node.insert(*part, Tree::Leaf(param)).is_some() {
                        return Err(conflict(name.to_owned()));
                    }
                } else {
                    let entry = node
                        .entry(*part)
                        .or_insert_with(|| Tree::Group(BTreeMap::new()));
                    match entry {
                        Tree::Group(g) => node = g,
                        Tree::Leaf(_) => return Err(conflict(parts[..=i].join("."))),
                    }
                }
            }
        }
        Ok(Tree::Group(root))
    }
}

/// Deserializer for one node of the tree at `path`.
pub(crate) struct NodeDe<'t, 'a> {
    pub path: String,
    pub node: &'t Tree<'a>,
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

struct Groups<'t, 'a> {
    path: &'t str,
    iter: std::collections::btree_map::Iter<'t, &'a str, Tree<'a>>,
    value: Option<(&'t str, &'t Tree<'a>)>,
}

impl<'de, 't, 'a> MapAccess<'de> for Groups<'t, 'a> {
    type Error = DeError;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, DeError> {
        match self.iter.next() {
            None => Ok(None),
            Some((k, v)) => {
                self.value = Some((k, v));
                let key: StrDeserializer<'_, DeError> = k.into_deserializer();
                seed.deserialize(key).map(Some).map_err(|e| e.at(self.path))
            }
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        match self.value.take() {
            Some((k, node)) => {
                // Also locates errors raised after the child's deserializer returned
                // (internally tagged enums deserialize their variant from a buffer).
                let path = join(self.path, k);
                seed.deserialize(NodeDe {
                    path: path.clone(),
                    node,
                })
                .map_err(|e| e.at(&path))
            }
            None => Err(de::Error::custom("value requested before key")),
        }
    }
}

impl<'de> de::Deserializer<'de> for NodeDe<'_, '_> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let path = self.path.as_str();
        let result = match self.node {
            Tree::Group(children) => visitor.visit_map(Groups {
                path,
                iter: children.iter(),
                value: None,
            }),
            Tree::Leaf(p) => match &p.value {
                ParamValue::Bool(b) => visitor.visit_bool(*b),
                ParamValue::Integer(i) => visitor.visit_i64(*i),
                ParamValue::Double(x) => visitor.visit_f64(*x),
                ParamValue::String(s) => visitor.visit_str(s),
                ParamValue::BoolArray(v) => {
                    visitor.visit_seq(SeqDeserializer::new(v.iter().copied()))
                }
                ParamValue::IntegerArray(v) => {
                    visitor.visit_seq(SeqDeserializer::new(v.iter().copied()))
                }
                ParamValue::DoubleArray(v) => {
                    visitor.visit_seq(SeqDeserializer::new(v.iter().copied()))
                }
                ParamValue::StringArray(v) => {
                    visitor.visit_seq(SeqDeserializer::new(v.iter().map(String::as_str)))
                }
            },
        };
        result.map_err(|e| e.at(path))
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let path = self.path.clone();
        visitor.visit_some(self).map_err(|e| e.at(&path))
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let path = self.path.clone();
        visitor.visit_newtype_struct(self).map_err(|e| e.at(&path))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self.node {
            Tree::Leaf(Param {
                value: ParamValue::String(s),
                ..
            }) => {
                let d: StrDeserializer<'_, DeError> = s.as_str().into_deserializer();
                visitor.visit_enum(d).map_err(|e| e.at(&self.path))
            }
            _ => self.deserialize_any(visitor),
        }
    }

    forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf unit unit_struct seq tuple tuple_struct map struct identifier
        ignored_any
    }
}
