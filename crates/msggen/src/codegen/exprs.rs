//! Rust type names, default-value expressions and sample-value expressions for fields.

use crate::ast::{ArrayKind, BaseType, Field, FieldType, Literal, Primitive, TypeRef};
use crate::error::CodegenError;
use crate::hash::EMPTY_STRUCT_MEMBER;

/// Rust keywords that cannot be field names even as raw identifiers.
const NON_RAW_KEYWORDS: &[&str] = &["self", "super", "crate", "Self"];

/// Keywords (strict and reserved, all editions) that need the `r#` prefix.
const KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "do", "dyn",
    "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl", "in", "let",
    "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref", "return",
    "static", "struct", "trait", "true", "try", "type", "typeof", "unsafe", "unsized", "use",
    "virtual", "where", "while", "yield",
];

/// The Rust identifier for a field name (`r#type` for keywords).
pub fn field_ident(name: &str) -> Option<String> {
    if NON_RAW_KEYWORDS.contains(&name) {
        None
    } else if KEYWORDS.contains(&name) {
        Some(format!("r#{name}"))
    } else {
        Some(name.to_string())
    }
}

/// The path of a generated message type; `root` is the module holding the package modules
/// (`crate` normally).
pub fn type_path(root: &str, t: &TypeRef) -> String {
    format!("{root}::{}::msg::{}", t.package, t.name)
}

/// The Rust type of a primitive (`wstring` is rejected by the caller).
pub fn primitive_type(p: Primitive) -> &'static str {
    match p {
        Primitive::Bool => "bool",
        Primitive::Byte | Primitive::Char | Primitive::Uint8 => "u8",
        Primitive::Int8 => "i8",
        Primitive::Int16 => "i16",
        Primitive::Uint16 => "u16",
        Primitive::Int32 => "i32",
        Primitive::Uint32 => "u32",
        Primitive::Int64 => "i64",
        Primitive::Uint64 => "u64",
        Primitive::Float32 => "f32",
        Primitive::Float64 => "f64",
        Primitive::String(_) | Primitive::WString(_) => "::std::string::String",
    }
}

fn element_type(root: &str, base: &BaseType) -> String {
    match base {
        BaseType::Primitive(p) => primitive_type(*p).to_string(),
        BaseType::Nested { target, .. } => type_path(root, target),
    }
}

/// The Rust type of a field.
pub fn rust_type(root: &str, ty: &FieldType) -> String {
    let elem = element_type(root, &ty.base);
    match ty.array {
        ArrayKind::Scalar => elem,
        ArrayKind::Fixed(n) => format!("[{elem}; {n}]"),
        ArrayKind::Bounded(_) | ArrayKind::Unbounded => format!("::std::vec::Vec<{elem}>"),
    }
}

/// Rejects what the CDR codec cannot represent faithfully.
pub fn check_supported(field: &Field, path: &std::path::Path) -> Result<(), CodegenError> {
    let err = |message: String| CodegenError {
        path: path.to_path_buf(),
        line: field.line,
        message,
    };
    if let BaseType::Primitive(Primitive::WString(_)) = field.ty.base {
        return Err(err(format!(
            "field `{}`: wstring is not supported (its CDR form differs between middlewares)",
            field.name
        )));
    }
    if let ArrayKind::Fixed(n) = field.ty.array
        && n > 1 << 20
    {
        return Err(err(format!(
            "field `{}`: fixed array of {n} elements is too large",
            field.name
        )));
    }
    if field_ident(&field.name).is_none() {
        return Err(err(format!(
            "field name `{}` is not usable in Rust",
            field.name
        )));
    }
    Ok(())
}

/// A Rust expression for a literal of primitive type `p`.
pub fn literal_expr(p: Primitive, lit: &Literal) -> String {
    match lit {
        Literal::Bool(b) => b.to_string(),
        Literal::Int(i) => format!("{i}{}", primitive_type(p)),
        Literal::Float(f) => format!("{f:?}{}", primitive_type(p)),
        Literal::Str(s) => format!("::std::string::String::from({s:?})"),
        Literal::Array(items) => {
            let parts: Vec<String> = items.iter().map(|l| literal_expr(p, l)).collect();
            format!("[{}]", parts.join(", "))
        }
    }
}

/// A Rust constant item type and value for a `.msg` constant.
pub fn constant_type_and_value(p: Primitive, lit: &Literal) -> (String, String) {
    match lit {
        Literal::Str(s) => ("&'static str".to_string(), format!("{s:?}")),
        Literal::Float(f) => (primitive_type(p).to_string(), format!("{f:?}")),
        other => (primitive_type(p).to_string(), literal_expr(p, other)),
    }
}

/// The expression giving the ROS default of a field.
pub fn default_expr(field: &Field) -> String {
    let prim = match &field.ty.base {
        BaseType::Primitive(p) => Some(*p),
        BaseType::Nested { .. } => None,
    };
    match (&field.default, prim, field.ty.array) {
        (Some(Literal::Array(items)), Some(p), ArrayKind::Fixed(_)) => {
            literal_expr(p, &Literal::Array(items.clone()))
        }
        (Some(Literal::Array(items)), Some(p), _) => {
            let parts: Vec<String> = items.iter().map(|l| literal_expr(p, l)).collect();
            format!("::std::vec![{}]", parts.join(", "))
        }
        (Some(lit), Some(p), ArrayKind::Scalar) => literal_expr(p, lit),
        (_, _, ArrayKind::Fixed(_)) => {
            "::core::array::from_fn(|_| ::core::default::Default::default())".to_string()
        }
        _ => "::core::default::Default::default()".to_string(),
    }
}

/// The expression building a deterministic non-default sample of a field from `k: u32`.
pub fn sample_expr(field: &Field) -> String {
    let elem = |index: &str| match &field.ty.base {
        BaseType::Primitive(Primitive::String(Some(n))) => {
            format!("crate::samples::bounded_string({index}, {n})")
        }
        _ => format!("crate::samples::Sample::sample({index})"),
    };
    match field.ty.array {
        ArrayKind::Scalar => elem("k"),
        ArrayKind::Fixed(_) => format!(
            "::core::array::from_fn(|j| {})",
            elem("k.wrapping_add(j as u32)")
        ),
        ArrayKind::Bounded(n) => format!(
            "(0..crate::samples::sequence_len(k, {n})).map(|j| {}).collect()",
            elem("k.wrapping_add(j)")
        ),
        ArrayKind::Unbounded => format!(
            "(0..crate::samples::sequence_len(k, u64::MAX)).map(|j| {}).collect()",
            elem("k.wrapping_add(j)")
        ),
    }
}

/// The fields to generate: a message without fields gets rosidl's `uint8` placeholder.
pub fn effective_fields(fields: &[Field]) -> Vec<Field> {
    if !fields.is_empty() {
        return fields.to_vec();
    }
    vec![Field {
        name: EMPTY_STRUCT_MEMBER.to_string(),
        ty: FieldType {
            base: BaseType::Primitive(Primitive::Uint8),
            array: ArrayKind::Scalar,
        },
        default: None,
        doc: "Placeholder member rosidl adds to a message without fields.".to_string(),
        line: 0,
    }]
}
