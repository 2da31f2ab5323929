//! Line parser for `.msg` files (the rosidl message format).
//!
//! Each non-blank line, after removing a `#` comment (a `#` inside a quoted string does not
//! start one), is a field `TYPE name [default]` or a constant `TYPE NAME=value`. TYPE is a
//! primitive (`float64`, `string<=N`, ...), `pkg/Type`, a same-package `Type`, or `Header`
//! (shorthand for `std_msgs/Header`), optionally followed by `[N]`, `[<=N]` or `[]`.

use std::collections::HashSet;
use std::path::Path;

use crate::ast::{
    ArrayKind, BaseType, Constant, Field, FieldType, Literal, MessageSpec, Primitive, TypeRef,
};
use crate::error::ParseError;
use crate::literal::{parse_default, parse_scalar};
use crate::names::{is_lower_snake, is_type_name, is_upper_snake};

/// Parses the text of `package/msg/name.msg`; `path` is used in error messages only.
pub fn parse_message(
    package: &str,
    name: &str,
    text: &str,
    path: &Path,
) -> Result<MessageSpec, ParseError> {
    let err = |line: usize, msg: String| ParseError::new(path, line, msg);
    if !is_lower_snake(package) {
        return Err(err(0, format!("invalid package name `{package}`")));
    }
    if !is_type_name(name) {
        return Err(err(
            0,
            format!("invalid message name `{name}` (expected UpperCamel)"),
        ));
    }
    let mut spec = MessageSpec {
        type_ref: TypeRef::new(package, name),
        fields: Vec::new(),
        constants: Vec::new(),
        doc: String::new(),
        text: text.to_string(),
        path: path.to_path_buf(),
    };
    let mut names = HashSet::new();
    let mut pending_doc: Vec<String> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let (code, comment) = split_comment(raw);
        let code = code.trim();
        if code.is_empty() {
            match comment {
                Some(c) => pending_doc.push(c),
                None => {
                    // A blank line ends a comment block; the first one documents the message.
                    if spec.doc.is_empty() && spec.fields.is_empty() && spec.constants.is_empty() {
                        spec.doc = pending_doc.join("\n");
                    }
                    pending_doc.clear();
                }
            }
            continue;
        }
        if let Some(c) = comment {
            pending_doc.push(c);
        }
        let doc = std::mem::take(&mut pending_doc).join("\n");
        let item = parse_line(package, code).map_err(|m| err(line_no, m))?;
        let item_name = match &item {
            Item::Field(f) => f.name.clone(),
            Item::Constant(c) => c.name.clone(),
        };
        if !names.insert(item_name.clone()) {
            return Err(err(line_no, format!("`{item_name}` is declared twice")));
        }
        match item {
            Item::Field(mut f) => {
                f.doc = doc;
                f.line = line_no;
                spec.fields.push(f);
            }
            Item::Constant(mut c) => {
                c.doc = doc;
                c.line = line_no;
                spec.constants.push(c);
            }
        }
    }
    Ok(spec)
}

enum Item {
    Field(Field),
    Constant(Constant),
}

fn parse_line(package: &str, code: &str) -> Result<Item, String> {
    let (type_text, rest) = match code.find(char::is_whitespace) {
        Some(i) => (&code[..i], code[i..].trim_start()),
        None => return Err(format!("`{code}` has a type but no name")),
    };
    let ty = parse_type(package, type_text)?;
    // A constant is `TYPE NAME=value` (spaces around `=` allowed); a field default may
    // contain `=` only after the name and a space.
    if let Some(eq) = rest.find('=') {
        let lhs = rest[..eq].trim();
        if !lhs.is_empty() && !lhs.contains(char::is_whitespace) {
            return parse_constant(ty, lhs, &rest[eq + 1..]).map(Item::Constant);
        }
    }
    let (name, default_text) = match rest.find(char::is_whitespace) {
        Some(i) => (&rest[..i], rest[i..].trim()),
        None => (rest, ""),
    };
    if !is_lower_snake(name) {
        return Err(format!(
            "invalid field name `{name}` (expected lower_snake_case)"
        ));
    }
    let default = if default_text.is_empty() {
        None
    } else {
        match &ty.base {
            BaseType::Primitive(p) => Some(
                parse_default(*p, ty.array, default_text)
                    .map_err(|m| format!("default of `{name}`: {m}"))?,
            ),
            BaseType::Nested { .. } => {
                return Err(format!(
                    "field `{name}` of a message type cannot have a default value"
                ));
            }
        }
    };
    Ok(Item::Field(Field {
        name: name.to_string(),
        ty,
        default,
        doc: String::new(),
        line: 0,
    }))
}

fn parse_constant(ty: FieldType, name: &str, value: &str) -> Result<Constant, String> {
    if !is_upper_snake(name) {
        return Err(format!(
            "invalid constant name `{name}` (expected UPPER_SNAKE_CASE)"
        ));
    }
    let prim = match (&ty.base, ty.array) {
        (BaseType::Primitive(p), ArrayKind::Scalar) => *p,
        _ => {
            return Err(format!(
                "constant `{name}` must have a primitive non-array type"
            ));
        }
    };
    let value_text = value.trim();
    if value_text.is_empty() {
        return Err(format!("constant `{name}` has no value"));
    }
    let value: Literal =
        parse_scalar(prim, value_text).map_err(|m| format!("constant `{name}`: {m}"))?;
    Ok(Constant {
        name: name.to_string(),
        ty: prim,
        value,
        doc: String::new(),
        line: 0,
    })
}

/// Parses a type such as `float64[3]`, `string<=8[<=4]`, `geometry_msgs/Point[]`, `Header`.
pub fn parse_type(package: &str, text: &str) -> Result<FieldType, String> {
    let (base_text, array) = match text.strip_suffix(']') {
        Some(head) => {
            let open = head
                .rfind('[')
                .ok_or_else(|| format!("unbalanced `]` in type `{text}`"))?;
            let inner = &head[open + 1..];
            let array = if inner.is_empty() {
                ArrayKind::Unbounded
            } else if let Some(n) = inner.strip_prefix("<=") {
                ArrayKind::Bounded(parse_size(n, text)?)
            } else {
                ArrayKind::Fixed(parse_size(inner, text)?)
            };
            (&head[..open], array)
        }
        None => (text, ArrayKind::Scalar),
    };
    if base_text.contains(['[', ']']) {
        return Err(format!("invalid array syntax in type `{text}`"));
    }
    if let Some(prim) = Primitive::from_name(base_text) {
        let prim = prim.map_err(|m| format!("type `{text}`: {m}"))?;
        return Ok(FieldType {
            base: BaseType::Primitive(prim),
            array,
        });
    }
    let (target, spelled) = match base_text.split_once('/') {
        Some((pkg, name)) => {
            if !is_lower_snake(pkg) || !is_type_name(name) {
                return Err(format!(
                    "invalid type `{base_text}` (expected a primitive, pkg/Type or Type)"
                ));
            }
            (TypeRef::new(pkg, name), base_text.to_string())
        }
        None if base_text == "Header" => (
            TypeRef::new("std_msgs", "Header"),
            "std_msgs/Header".to_string(),
        ),
        None => {
            if !is_type_name(base_text) {
                return Err(format!(
                    "unknown type `{base_text}` (expected a primitive, pkg/Type or Type)"
                ));
            }
            (
                TypeRef::new(package, base_text),
                format!("{package}/{base_text}"),
            )
        }
    };
    Ok(FieldType {
        base: BaseType::Nested { target, spelled },
        array,
    })
}

fn parse_size(digits: &str, whole: &str) -> Result<u64, String> {
    match digits.parse::<u64>() {
        Ok(n) if n > 0 && digits.bytes().all(|b| b.is_ascii_digit()) => Ok(n),
        _ => Err(format!("invalid array size `{digits}` in type `{whole}`")),
    }
}

/// Splits off a `#` comment that is not inside a quoted string; returns (code, comment text).
fn split_comment(line: &str) -> (&str, Option<String>) {
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for (i, c) in line.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '#' => {
                let text = line[i..].trim_start_matches('#');
                let text = text.strip_prefix(' ').unwrap_or(text).trim_end();
                return (&line[..i], Some(text.to_string()));
            }
            _ => {}
        }
    }
    (line, None)
}
