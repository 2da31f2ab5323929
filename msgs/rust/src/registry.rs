//! The list of generated types, for recorders (schemas, hashes) and tests.

use crate::samples::Sample;
use crate::{CdrError, RosMessage, from_cdr};

/// Names, schema and hash of one generated type, and a decoder to JSON (for bag tools that
/// handle any topic by type name).
#[derive(Debug, Clone, Copy)]
pub struct TypeInfo {
    /// `pkg/msg/Type`.
    pub type_name: &'static str,
    /// `pkg::msg::dds_::Type_`.
    pub dds_type_name: &'static str,
    /// `ros2msg` schema text with dependency blocks.
    pub schema_text: &'static str,
    /// `RIHS01_<hex>`.
    pub type_hash: &'static str,
    cdr_to_json: fn(&[u8]) -> Result<String, CdrError>,
}

impl PartialEq for TypeInfo {
    fn eq(&self, other: &Self) -> bool {
        self.type_name == other.type_name
    }
}

impl Eq for TypeInfo {}

fn decode_to_json<T: RosMessage>(bytes: &[u8]) -> Result<String, CdrError> {
    let value: T = from_cdr(bytes)?;
    serde_json::to_string(&value).map_err(|e| CdrError::Json {
        type_name: T::TYPE_NAME,
        message: e.to_string(),
    })
}

impl TypeInfo {
    /// The entry of `T`.
    pub const fn of<T: RosMessage>() -> TypeInfo {
        TypeInfo {
            type_name: T::TYPE_NAME,
            dds_type_name: T::DDS_TYPE_NAME,
            schema_text: T::SCHEMA_TEXT,
            type_hash: T::TYPE_HASH,
            cdr_to_json: decode_to_json::<T>,
        }
    }

    /// Decodes a CDR payload (with encapsulation header) of this type to JSON text, fields in
    /// `.msg` order, nested messages as objects, arrays as lists. Non-finite floats (a TTC of
    /// +inf) become `null`, as JSON has no infinity.
    pub fn cdr_to_json(&self, bytes: &[u8]) -> Result<String, CdrError> {
        (self.cdr_to_json)(bytes)
    }

    /// Package name (`std_msgs`).
    pub fn package(&self) -> &'static str {
        self.type_name.split('/').next().unwrap_or(self.type_name)
    }

    /// Type name without package (`Header`).
    pub fn name(&self) -> &'static str {
        self.type_name.rsplit('/').next().unwrap_or(self.type_name)
    }
}

/// Every generated type (custom and standard), sorted by package then name.
pub fn all_types() -> &'static [TypeInfo] {
    crate::ALL_TYPES
}

/// Looks a type up by `pkg/msg/Type` or `pkg/Type`.
pub fn find_type(name: &str) -> Option<&'static TypeInfo> {
    all_types()
        .iter()
        .find(|t| t.type_name == name || format!("{}/{}", t.package(), t.name()) == name)
}

/// Generic code run for each generated type by `visit_all_types` (e.g. to build decoders
/// keyed by type name, or to test every type).
pub trait TypeVisitor {
    /// Called once per type.
    fn visit<T: RosMessage + Sample>(&mut self);
}
