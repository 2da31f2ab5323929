//! Parameter values (the ROS 2 parameter types) and where each value came from.

use std::fmt;

/// A parameter value: one of the ROS 2 parameter types (byte arrays are not used).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// `true` / `false` (also `yes`/`no`/`on`/`off`, as rcl).
    Bool(bool),
    /// A 64-bit integer.
    Integer(i64),
    /// A double (`1.0`, `1e-3`, `.inf`, `.nan`).
    Double(f64),
    /// A string (quoted in YAML, or a plain scalar that is not a number or a bool).
    String(String),
    /// A list of bools.
    BoolArray(Vec<bool>),
    /// A list of integers.
    IntegerArray(Vec<i64>),
    /// A list of doubles.
    DoubleArray(Vec<f64>),
    /// A list of strings.
    StringArray(Vec<String>),
}

impl ParamValue {
    /// Resolve one YAML scalar the way rcl's parameter parser does. `quoted` scalars (and
    /// those tagged `!!str`) are strings. Returns `None` for a null/empty plain scalar,
    /// which ROS 2 does not accept as a parameter value.
    pub fn from_scalar(text: &str, quoted: bool) -> Option<ParamValue> {
        if quoted {
            return Some(ParamValue::String(text.to_owned()));
        }
        match text {
            "" | "~" | "null" | "Null" | "NULL" => return None,
            "y" | "Y" | "yes" | "Yes" | "YES" | "true" | "True" | "TRUE" | "on" | "On" | "ON" => {
                return Some(ParamValue::Bool(true));
            }
            "n" | "N" | "no" | "No" | "NO" | "false" | "False" | "FALSE" | "off" | "Off"
            | "OFF" => return Some(ParamValue::Bool(false)),
            ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => {
                return Some(ParamValue::Double(f64::INFINITY));
            }
            "-.inf" | "-.Inf" | "-.INF" => return Some(ParamValue::Double(f64::NEG_INFINITY)),
            ".nan" | ".NaN" | ".NAN" => return Some(ParamValue::Double(f64::NAN)),
            _ => {}
        }
        let digits = text.trim_start_matches(['+', '-']);
        if !digits.is_empty()
            && digits.bytes().all(|b| b.is_ascii_digit())
            && let Ok(i) = text.parse::<i64>()
        {
            return Some(ParamValue::Integer(i));
        }
        // A double needs a digit and only number characters (Rust would accept "inf").
        let numeric = text.bytes().any(|b| b.is_ascii_digit())
            && text
                .bytes()
                .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
        if numeric && let Ok(x) = text.parse::<f64>() {
            return Some(ParamValue::Double(x));
        }
        Some(ParamValue::String(text.to_owned()))
    }

    /// The ROS 2 type name of this value (`double`, `string_array`, ...).
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Bool(_) => "bool",
            ParamValue::Integer(_) => "integer",
            ParamValue::Double(_) => "double",
            ParamValue::String(_) => "string",
            ParamValue::BoolArray(_) => "bool_array",
            ParamValue::IntegerArray(_) => "integer_array",
            ParamValue::DoubleArray(_) => "double_array",
            ParamValue::StringArray(_) => "string_array",
        }
    }
}

/// YAML text of a double that reads back as the same double (shortest round trip) and as
/// a double, not an integer (`1.0`, never `1`).
pub(crate) fn yaml_double(x: f64) -> String {
    if x.is_nan() {
        ".nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 {
            ".inf".to_owned()
        } else {
            "-.inf".to_owned()
        }
    } else if x == 0.0 || (1e-4..1e16).contains(&x.abs()) {
        let s = format!("{x}");
        if s.contains('.') { s } else { format!("{s}.0") }
    } else {
        // Scientific, in the form YAML 1.1 readers (PyYAML) also take as a float:
        // a dot in the mantissa and a signed exponent (`1.0e-300`, `1.5e+20`).
        let s = format!("{x:e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = if mantissa.contains('.') {
            mantissa.to_owned()
        } else {
            format!("{mantissa}.0")
        };
        let exp = if exp.starts_with('-') {
            exp.to_owned()
        } else {
            format!("+{exp}")
        };
        format!("{mantissa}e{exp}")
    }
}

/// YAML text of a string: double-quoted with escapes (always valid, always a string).
pub(crate) fn yaml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\x{:02x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn join<T>(items: &[T], f: impl Fn(&T) -> String) -> String {
    let parts: Vec<String> = items.iter().map(f).collect();
    format!("[{}]", parts.join(", "))
}

impl fmt::Display for ParamValue {
    /// YAML text of the value (what a parameter file or `-p name:=value` would contain).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            ParamValue::Bool(b) => b.to_string(),
            ParamValue::Integer(i) => i.to_string(),
            ParamValue::Double(x) => yaml_double(*x),
            ParamValue::String(s) => yaml_string(s),
            ParamValue::BoolArray(v) => join(v, |b| b.to_string()),
            ParamValue::IntegerArray(v) => join(v, |i| i.to_string()),
            ParamValue::DoubleArray(v) => join(v, |x| yaml_double(*x)),
            ParamValue::StringArray(v) => join(v, |s| yaml_string(s)),
        };
        f.write_str(&s)
    }
}

/// Where a parameter value came from, for error messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A parameter file (its path or name as given) and the 1-based line of the key.
    File {
        /// The file's path or name.
        file: String,
        /// 1-based line of the key.
        line: usize,
    },
    /// A command-line override (`-p name:=value`), with the argument text.
    CommandLine(String),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::File { file, line } => write!(f, "{file}:{line}"),
            Origin::CommandLine(arg) => write!(f, "command line `-p {arg}`"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalars_resolve_as_rcl() {
        use ParamValue::*;
        assert_eq!(ParamValue::from_scalar("1", false), Some(Integer(1)));
        assert_eq!(ParamValue::from_scalar("-12", false), Some(Integer(-12)));
        assert_eq!(ParamValue::from_scalar("1.5", false), Some(Double(1.5)));
        assert_eq!(
            ParamValue::from_scalar("-4.997", false),
            Some(Double(-4.997))
        );
        assert_eq!(ParamValue::from_scalar("1e-3", false), Some(Double(1e-3)));
        assert_eq!(
            ParamValue::from_scalar(".inf", false),
            Some(Double(f64::INFINITY))
        );
        assert_eq!(ParamValue::from_scalar("yes", false), Some(Bool(true)));
        assert_eq!(ParamValue::from_scalar("False", false), Some(Bool(false)));
        assert_eq!(ParamValue::from_scalar("1", true), Some(String("1".into())));
        assert_eq!(
            ParamValue::from_scalar("inf", false),
            Some(String("inf".into()))
        );
        assert_eq!(
            ParamValue::from_scalar("weibull", false),
            Some(String("weibull".into()))
        );
        assert_eq!(
            ParamValue::from_scalar("1.2.3", false),
            Some(String("1.2.3".into()))
        );
        assert_eq!(ParamValue::from_scalar("", false), None);
        assert_eq!(ParamValue::from_scalar("~", false), None);
    }

    #[test]
    fn doubles_print_as_doubles_and_round_trip() {
        for x in [
            1.0,
            -0.0,
            0.1,
            49.766,
            1e-300,
            1.7976931348623157e308,
            5e-324,
        ] {
            let s = yaml_double(x);
            assert_eq!(
                ParamValue::from_scalar(&s, false),
                Some(ParamValue::Double(x)),
                "{s}"
            );
        }
        assert_eq!(yaml_double(3.0), "3.0");
        assert_eq!(yaml_double(-1e-300), "-1.0e-300");
        assert_eq!(yaml_double(1.5e20), "1.5e+20");
        assert_eq!(yaml_double(0.0001), "0.0001");
        assert_eq!(yaml_double(f64::NEG_INFINITY), "-.inf");
    }

    #[test]
    fn strings_are_quoted_and_escaped() {
        assert_eq!(yaml_string("a\"b\\c\n"), r#""a\"b\\c\n""#);
        let v = ParamValue::StringArray(vec!["x".into(), "1".into()]);
        assert_eq!(v.to_string(), r#"["x", "1"]"#);
    }
}
