//! Literal values in `.msg` files: constant values and field defaults.

use crate::ast::{ArrayKind, Literal, Primitive};

/// Parses a scalar literal of type `ty`. The error is a message without location.
pub fn parse_scalar(ty: Primitive, text: &str) -> Result<Literal, String> {
    let text = text.trim();
    match ty {
        Primitive::Bool => match text.to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(Literal::Bool(true)),
            "false" | "0" => Ok(Literal::Bool(false)),
            _ => Err(format!(
                "invalid bool value `{text}` (expected true or false)"
            )),
        },
        Primitive::Float32 | Primitive::Float64 => {
            let v: f64 = text
                .parse()
                .map_err(|_| format!("invalid {ty} value `{text}`"))?;
            if !v.is_finite() {
                return Err(format!("non-finite {ty} value `{text}`"));
            }
            if ty == Primitive::Float32 && v.abs() > f64::from(f32::MAX) {
                return Err(format!("value `{text}` is out of range for float32"));
            }
            Ok(Literal::Float(v))
        }
        Primitive::String(bound) | Primitive::WString(bound) => {
            let s = parse_string(text)?;
            if let Some(n) = bound {
                let len = s.chars().count() as u64;
                if len > n {
                    return Err(format!("string of {len} characters exceeds the bound {n}"));
                }
            }
            Ok(Literal::Str(s))
        }
        _ => {
            let v = parse_int(text).ok_or_else(|| format!("invalid {ty} value `{text}`"))?;
            let (lo, hi) = ty.integer_range().unwrap_or((i128::MIN, i128::MAX));
            if v < lo || v > hi {
                return Err(format!("value {v} is out of range for {ty} ({lo}..={hi})"));
            }
            Ok(Literal::Int(v))
        }
    }
}

/// Parses a field default: a scalar, or `[a, b, ...]` for arrays (length checked).
pub fn parse_default(ty: Primitive, array: ArrayKind, text: &str) -> Result<Literal, String> {
    if array == ArrayKind::Scalar {
        return parse_scalar(ty, text);
    }
    let text = text.trim();
    let inner = text
        .strip_prefix('[')
        .and_then(|t| t.strip_suffix(']'))
        .ok_or_else(|| format!("array default `{text}` must be written as [a, b, ...]"))?;
    let items = split_items(inner)?;
    let values = items
        .iter()
        .map(|item| parse_scalar(ty, item))
        .collect::<Result<Vec<_>, _>>()?;
    let n = values.len() as u64;
    match array {
        ArrayKind::Fixed(len) if n != len => Err(format!(
            "array default has {n} elements, the array has {len}"
        )),
        ArrayKind::Bounded(len) if n > len => Err(format!(
            "array default has {n} elements, the bound is {len}"
        )),
        _ => Ok(Literal::Array(values)),
    }
}

fn parse_int(text: &str) -> Option<i128> {
    let (neg, digits) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text.strip_prefix('+').unwrap_or(text)),
    };
    let magnitude = if let Some(hex) = digits
        .strip_prefix("0x")
        .or_else(|| digits.strip_prefix("0X"))
    {
        i128::from_str_radix(hex, 16).ok()?
    } else {
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        digits.parse::<i128>().ok()?
    };
    Some(if neg { -magnitude } else { magnitude })
}

/// A quoted string ('...' or "...", backslash escapes) or, unquoted, the text itself.
fn parse_string(text: &str) -> Result<String, String> {
    let Some(quote) = text.chars().next().filter(|c| *c == '"' || *c == '\'') else {
        return Ok(text.to_string());
    };
    let body = &text[1..];
    let mut out = String::new();
    let mut chars = body.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => match chars.next() {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some('r') => out.push('\r'),
                Some('0') => out.push('\0'),
                Some(other) => out.push(other),
                None => return Err("string ends with a lone backslash".into()),
            },
            c if c == quote => {
                let rest: String = chars.collect();
                if !rest.trim().is_empty() {
                    return Err(format!("unexpected text `{rest}` after the closing quote"));
                }
                return Ok(out);
            }
            c => out.push(c),
        }
    }
    Err(format!("unterminated string literal `{text}`"))
}

/// Splits `a, 'b,c', d` on commas outside quotes.
fn split_items(inner: &str) -> Result<Vec<String>, String> {
    if inner.trim().is_empty() {
        return Ok(Vec::new());
    }
    let mut items = Vec::new();
    let mut current = String::new();
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for c in inner.chars() {
        match quote {
            Some(q) => {
                current.push(c);
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None if c == ',' => items.push(std::mem::take(&mut current)),
            None => {
                if c == '"' || c == '\'' {
                    quote = Some(c);
                }
                current.push(c);
            }
        }
    }
    if quote.is_some() {
        return Err("unterminated string in array default".into());
    }
    items.push(current);
    if items.iter().any(|s| s.trim().is_empty()) {
        return Err("empty element in array default".into());
    }
    Ok(items)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_are_range_checked() {
        assert_eq!(parse_scalar(Primitive::Uint8, "255"), Ok(Literal::Int(255)));
        assert!(parse_scalar(Primitive::Uint8, "256").is_err());
        assert!(parse_scalar(Primitive::Uint8, "-1").is_err());
        assert_eq!(
            parse_scalar(Primitive::Int8, "-128"),
            Ok(Literal::Int(-128))
        );
        assert_eq!(parse_scalar(Primitive::Int32, "0x10"), Ok(Literal::Int(16)));
        assert_eq!(
            parse_scalar(Primitive::Uint64, "18446744073709551615"),
            Ok(Literal::Int(u64::MAX as i128))
        );
        assert!(parse_scalar(Primitive::Int16, "1.5").is_err());
        assert!(parse_scalar(Primitive::Int16, "").is_err());
    }

    #[test]
    fn floats_bools_strings() {
        assert_eq!(
            parse_scalar(Primitive::Float64, "-2.5e3"),
            Ok(Literal::Float(-2500.0))
        );
        assert!(parse_scalar(Primitive::Float64, "nan").is_err());
        assert!(parse_scalar(Primitive::Float32, "1e39").is_err());
        assert_eq!(
            parse_scalar(Primitive::Bool, "True"),
            Ok(Literal::Bool(true))
        );
        assert!(parse_scalar(Primitive::Bool, "yes").is_err());
        assert_eq!(
            parse_scalar(Primitive::String(None), r#""a \"b\" # c""#),
            Ok(Literal::Str("a \"b\" # c".into()))
        );
        assert_eq!(
            parse_scalar(Primitive::String(None), "plain text"),
            Ok(Literal::Str("plain text".into()))
        );
        assert!(parse_scalar(Primitive::String(Some(3)), "'abcd'").is_err());
        assert!(parse_scalar(Primitive::String(None), "'abc").is_err());
    }

    #[test]
    fn array_defaults() {
        assert_eq!(
            parse_default(Primitive::Int32, ArrayKind::Fixed(3), "[1, -2, 3]"),
            Ok(Literal::Array(vec![
                Literal::Int(1),
                Literal::Int(-2),
                Literal::Int(3)
            ]))
        );
        assert!(parse_default(Primitive::Int32, ArrayKind::Fixed(2), "[1, 2, 3]").is_err());
        assert!(parse_default(Primitive::Int32, ArrayKind::Bounded(2), "[1, 2, 3]").is_err());
        assert_eq!(
            parse_default(
                Primitive::String(None),
                ArrayKind::Unbounded,
                "['a,b', \"c\"]"
            ),
            Ok(Literal::Array(vec![
                Literal::Str("a,b".into()),
                Literal::Str("c".into())
            ]))
        );
        assert_eq!(
            parse_default(Primitive::Float64, ArrayKind::Unbounded, "[]"),
            Ok(Literal::Array(vec![]))
        );
        assert!(parse_default(Primitive::Float64, ArrayKind::Unbounded, "1.0").is_err());
        assert!(parse_default(Primitive::Float64, ArrayKind::Unbounded, "[1.0,,2.0]").is_err());
    }
}
