//! The RIHS01 type-description hash of ROS 2 Iron and later.
//!
//! rosidl (`rosidl_generator_type_description`) describes a type as the JSON form of
//! `type_description_interfaces/msg/TypeDescription` without default values:
//! `{"type_description": {"type_name": ..., "fields": [...]}, "referenced_type_descriptions":
//! [...]}`, each field `{"name": ..., "type": {"type_id": ..., "capacity": ...,
//! "string_capacity": ..., "nested_type_name": ...}}`, referenced types sorted by name, written
//! by Python's `json.dumps` with separators `", "` and `": "`. The hash is `RIHS01_` followed by
//! the lowercase hex SHA-256 of that text. Constants and comments do not enter the hash.

use sha2::{Digest, Sha256};

use crate::ast::{ArrayKind, BaseType, Field, FieldType, Primitive, TypeRef};
use crate::set::MessageSet;

/// Name of the placeholder member rosidl gives a message without fields.
pub const EMPTY_STRUCT_MEMBER: &str = "structure_needs_at_least_one_member";

/// `type_description_interfaces/msg/FieldType` id of a scalar element type.
fn element_type_id(base: &BaseType) -> (u8, u64) {
    match base {
        BaseType::Nested { .. } => (1, 0),
        BaseType::Primitive(p) => match p {
            Primitive::Int8 => (2, 0),
            // `char` is mapped to IDL uint8 by rosidl_adapter.
            Primitive::Uint8 | Primitive::Char => (3, 0),
            Primitive::Int16 => (4, 0),
            Primitive::Uint16 => (5, 0),
            Primitive::Int32 => (6, 0),
            Primitive::Uint32 => (7, 0),
            Primitive::Int64 => (8, 0),
            Primitive::Uint64 => (9, 0),
            Primitive::Float32 => (10, 0),
            Primitive::Float64 => (11, 0),
            Primitive::Bool => (15, 0),
            Primitive::Byte => (16, 0),
            Primitive::String(None) => (17, 0),
            Primitive::WString(None) => (18, 0),
            Primitive::String(Some(n)) => (21, *n),
            Primitive::WString(Some(n)) => (22, *n),
        },
    }
}

/// `(type_id, capacity, string_capacity, nested_type_name)` of a field type.
pub fn field_type_description(ty: &FieldType) -> (u8, u64, u64, String) {
    let (id, string_capacity) = element_type_id(&ty.base);
    let (offset, capacity) = match ty.array {
        ArrayKind::Scalar => (0, 0),
        ArrayKind::Fixed(n) => (48, n),
        ArrayKind::Bounded(n) => (96, n),
        ArrayKind::Unbounded => (144, 0),
    };
    let nested = match &ty.base {
        BaseType::Nested { target, .. } => target.full_name(),
        BaseType::Primitive(_) => String::new(),
    };
    (id + offset, capacity, string_capacity, nested)
}

/// The JSON text that is hashed (exposed for tests and debugging).
pub fn type_description_json(set: &MessageSet, ty: &TypeRef) -> Option<String> {
    let mut out = String::from("{\"type_description\": ");
    out.push_str(&individual_description(set, ty)?);
    out.push_str(", \"referenced_type_descriptions\": [");
    // TypeRef order is (package, name); rosidl sorts by the full name string.
    let mut deps: Vec<TypeRef> = set.all_dependencies(ty).into_iter().collect();
    deps.sort_by_key(TypeRef::full_name);
    let parts = deps
        .iter()
        .map(|d| individual_description(set, d))
        .collect::<Option<Vec<_>>>()?;
    out.push_str(&parts.join(", "));
    out.push_str("]}");
    Some(out)
}

/// `RIHS01_<sha256 hex>` of `ty`; `None` if it or a dependency is not in the set.
pub fn rihs01(set: &MessageSet, ty: &TypeRef) -> Option<String> {
    let json = type_description_json(set, ty)?;
    let digest = Sha256::digest(json.as_bytes());
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    Some(format!("RIHS01_{hex}"))
}

fn individual_description(set: &MessageSet, ty: &TypeRef) -> Option<String> {
    let spec = set.get(ty)?;
    let placeholder;
    let fields: &[Field] = if spec.fields.is_empty() {
        placeholder = [Field {
            name: EMPTY_STRUCT_MEMBER.to_string(),
            ty: FieldType {
                base: BaseType::Primitive(Primitive::Uint8),
                array: ArrayKind::Scalar,
            },
            default: None,
            doc: String::new(),
            line: 0,
        }];
        &placeholder
    } else {
        &spec.fields
    };
    let fields: Vec<String> = fields
        .iter()
        .map(|f| {
            let (id, cap, scap, nested) = field_type_description(&f.ty);
            format!(
                "{{\"name\": {}, \"type\": {{\"type_id\": {id}, \"capacity\": {cap}, \
                 \"string_capacity\": {scap}, \"nested_type_name\": {}}}}}",
                json_string(&f.name),
                json_string(&nested)
            )
        })
        .collect();
    Some(format!(
        "{{\"type_name\": {}, \"fields\": [{}]}}",
        json_string(&ty.full_name()),
        fields.join(", ")
    ))
}

/// A JSON string literal as Python's `json.dumps(..., ensure_ascii=True)` writes it.
pub fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            c if (c as u32) < 0x20 || (c as u32) > 0x7e => {
                let mut buf = [0u16; 2];
                for unit in c.encode_utf16(&mut buf) {
                    out.push_str(&format!("\\u{unit:04x}"));
                }
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
