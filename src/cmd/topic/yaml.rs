//! A message as `ros2 topic echo` prints it: `rosidl_runtime_py.message_to_yaml`, i.e.
//! `yaml.dump(ordereddict, allow_unicode=True, width=sys.maxsize,
//! default_flow_style=False)` with PyYAML, after `_convert_value` (bytes to text, numpy and
//! array values to lists, `--truncate-length`).
//!
//! Written from PyYAML's documented behaviour (representer, resolver and emitter rules):
//! - floats: Python `repr`, lower case, `.0` inserted before `e` when there is no `.`
//!   (`1e-05` -> `1.0e-05`), `.nan`, `.inf`, `-.inf`; ints in decimal; `true`/`false`;
//! - strings plain when PyYAML allows a plain block scalar and the text would not read back
//!   as another type (`'true'`, `'1.5'`, `''`), else single-quoted when allowed, else
//!   double-quoted with PyYAML's escapes;
//! - block mappings and sequences, two-space indentation, sequences inside a mapping not
//!   indented (`key:\n- a`), `[]` and `{}` for empty ones.

use std::sync::OnceLock;

use regex::Regex;

use super::value::Value;

/// `ros2 topic echo`'s `--truncate-length` default.
pub const DEFAULT_TRUNCATE_LENGTH: usize = 128;

/// `_convert_value`'s truncation: strings (and bytes) longer than `n` characters keep `n`
/// and get `...`; arrays longer than `n` keep `n` elements and get a last element `'...'`.
pub fn truncate(v: Value, n: Option<usize>) -> Value {
    let Some(n) = n else { return v };
    match v {
        Value::Str(s) if s.chars().count() > n => {
            let mut t: String = s.chars().take(n).collect();
            t.push_str("...");
            Value::Str(t)
        }
        Value::Seq(items, kind) => {
            let long = items.len() > n;
            let mut out: Vec<Value> = items
                .into_iter()
                .take(n)
                .map(|x| truncate(x, Some(n)))
                .collect();
            if long {
                out.push(Value::Str("...".to_owned()));
            }
            Value::Seq(out, kind)
        }
        Value::Msg(fields) => Value::Msg(
            fields
                .into_iter()
                .map(|(k, x)| (k, truncate(x, Some(n))))
                .collect(),
        ),
        other => other,
    }
}

/// The YAML text of a message (as `message_to_yaml` returns it, ending in a newline).
pub fn message_to_yaml(v: &Value) -> String {
    let mut out = String::new();
    match v {
        Value::Msg(fields) if !fields.is_empty() => mapping(&mut out, fields, 0),
        Value::Msg(_) => out.push_str("{}\n"),
        Value::Seq(items, _) if !items.is_empty() => sequence(&mut out, items, 0),
        Value::Seq(..) => out.push_str("[]\n"),
        scalar => {
            // Top-level scalars end the document explicitly (PyYAML's `...`).
            out.push_str(&scalar_text(scalar, 0));
            out.push_str("\n...\n");
        }
    }
    out
}

/// Block mapping with its keys at column `indent`; the first key is written where the cursor
/// is (after `- ` in a sequence), the others on new lines.
fn mapping(out: &mut String, fields: &[(String, Value)], indent: usize) {
    for (i, (k, v)) in fields.iter().enumerate() {
        if i > 0 {
            push_indent(out, indent);
        }
        out.push_str(&scalar_text(&Value::Str(k.clone()), indent));
        out.push(':');
        match v {
            Value::Msg(f) if !f.is_empty() => {
                out.push('\n');
                push_indent(out, indent + 2);
                mapping(out, f, indent + 2);
            }
            Value::Seq(items, _) if !items.is_empty() => {
                out.push('\n');
                push_indent(out, indent);
                // A sequence in a mapping is not indented (PyYAML's indentless sequence).
                sequence(out, items, indent);
            }
            other => {
                out.push(' ');
                out.push_str(&scalar_text(other, indent));
                out.push('\n');
            }
        }
    }
}

/// Block sequence with its dashes at column `indent`, the first written at the cursor.
fn sequence(out: &mut String, items: &[Value], indent: usize) {
    for (i, v) in items.iter().enumerate() {
        if i > 0 {
            push_indent(out, indent);
        }
        out.push_str("- ");
        match v {
            Value::Msg(f) if !f.is_empty() => mapping(out, f, indent + 2),
            Value::Seq(items, _) if !items.is_empty() => sequence(out, items, indent + 2),
            other => {
                out.push_str(&scalar_text(other, indent));
                out.push('\n');
            }
        }
    }
}

fn push_indent(out: &mut String, indent: usize) {
    out.extend(std::iter::repeat_n(' ', indent));
}

/// One scalar (or an empty collection) as PyYAML writes it, inside a collection whose
/// entries start at column `indent` (continuation lines of a quoted scalar go to
/// `indent + 2`).
fn scalar_text(v: &Value, indent: usize) -> String {
    match v {
        Value::Bool(b) => if *b { "true" } else { "false" }.to_owned(),
        Value::Int(i) => i.to_string(),
        Value::Float(f) => yaml_float(*f),
        Value::Byte(b) => string_scalar(&char::from(*b).to_string(), indent + 2),
        Value::Str(s) => string_scalar(s, indent + 2),
        Value::Seq(..) => "[]".to_owned(),
        Value::Msg(..) => "{}".to_owned(),
    }
}

/// PyYAML's float representer.
pub fn yaml_float(f: f64) -> String {
    if f.is_nan() {
        return ".nan".to_owned();
    }
    if f == f64::INFINITY {
        return ".inf".to_owned();
    }
    if f == f64::NEG_INFINITY {
        return "-.inf".to_owned();
    }
    let r = py_repr(f).to_lowercase();
    if !r.contains('.') && r.contains('e') {
        r.replacen('e', ".0e", 1)
    } else {
        r
    }
}

/// Python's `repr(float)`: the risk CSV tools' formatter (shortest round trip, Python's
/// layout and tie rule), shared.
pub fn py_repr(f: f64) -> String {
    let mut s = String::new();
    crate::cmd::risk::push_f64(&mut s, f);
    s
}

/// Whether a plain scalar with this text would be read back as something other than a
/// string by PyYAML's resolver (bool, int, float, null, timestamp, merge, value).
fn resolves_to_non_string(s: &str) -> bool {
    static RE: OnceLock<Vec<Regex>> = OnceLock::new();
    let res = RE.get_or_init(|| {
        [
            r"^(?:yes|Yes|YES|no|No|NO|true|True|TRUE|false|False|FALSE|on|On|ON|off|Off|OFF)$",
            r"^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+][0-9]+)?|\.[0-9][0-9_]*(?:[eE][-+][0-9]+)?|[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+\.[0-9_]*|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
            r"^(?:[-+]?0b[0-1_]+|[-+]?0[0-7_]+|[-+]?(?:0|[1-9][0-9_]*)|[-+]?0x[0-9a-fA-F_]+|[-+]?[1-9][0-9_]*(?::[0-5]?[0-9])+)$",
            r"^(?:<<)$",
            r"^(?:~|null|Null|NULL|)$",
            r"^(?:[0-9][0-9][0-9][0-9]-[0-9][0-9]-[0-9][0-9]|[0-9][0-9][0-9][0-9]-[0-9][0-9]?-[0-9][0-9]?(?:[Tt]|[ \t]+)[0-9][0-9]?:[0-9][0-9]:[0-9][0-9](?:\.[0-9]*)?(?:[ \t]*(?:Z|[-+][0-9][0-9]?(?::[0-9][0-9])?))?)$",
            r"^(?:=)$",
        ]
        .iter()
        .filter_map(|p| Regex::new(p).ok())
        .collect()
    });
    res.iter().any(|r| r.is_match(s))
}

fn is_break(c: char) -> bool {
    matches!(c, '\n' | '\u{85}' | '\u{2028}' | '\u{2029}')
}

fn is_space_or_break(c: char) -> bool {
    matches!(c, '\0' | ' ' | '\t' | '\r') || is_break(c)
}

/// What PyYAML's `analyze_scalar` allows for a non-empty text (block context).
struct Analysis {
    block_plain: bool,
    single_quoted: bool,
}

fn analyze(s: &str) -> Analysis {
    let chars: Vec<char> = s.chars().collect();
    let mut block_indicators = s.starts_with("---") || s.starts_with("...");
    let mut line_breaks = false;
    let mut special = false;
    let (mut leading_space, mut leading_break) = (false, false);
    let (mut trailing_space, mut trailing_break) = (false, false);
    let (mut break_space, mut space_break) = (false, false);
    let (mut previous_space, mut previous_break) = (false, false);
    let mut preceded_by_ws = true;
    let n = chars.len();
    for (i, &ch) in chars.iter().enumerate() {
        let followed_by_ws = i + 1 >= n || is_space_or_break(chars[i + 1]);
        if i == 0 {
            if "#,[]{}&*!|>'\"%@`".contains(ch) {
                block_indicators = true;
            }
            if (ch == '?' || ch == ':') && followed_by_ws {
                block_indicators = true;
            }
            if ch == '-' && followed_by_ws {
                block_indicators = true;
            }
        } else {
            if ch == ':' && followed_by_ws {
                block_indicators = true;
            }
            if ch == '#' && preceded_by_ws {
                block_indicators = true;
            }
        }
        if is_break(ch) {
            line_breaks = true;
        }
        if !(ch == '\n' || (' '..='~').contains(&ch)) {
            let unicode = (ch == '\u{85}'
                || ('\u{A0}'..='\u{D7FF}').contains(&ch)
                || ('\u{E000}'..='\u{FFFD}').contains(&ch)
                || ('\u{10000}'..'\u{10FFFF}').contains(&ch))
                && ch != '\u{FEFF}';
            if !unicode {
                special = true;
            }
        }
        if ch == ' ' {
            leading_space |= i == 0;
            trailing_space |= i == n - 1;
            break_space |= previous_break;
            previous_space = true;
            previous_break = false;
        } else if is_break(ch) {
            leading_break |= i == 0;
            trailing_break |= i == n - 1;
            space_break |= previous_space;
            previous_space = false;
            previous_break = true;
        } else {
            previous_space = false;
            previous_break = false;
        }
        preceded_by_ws = is_space_or_break(ch);
    }
    let mut block_plain = true;
    let mut single_quoted = true;
    if leading_space || leading_break || trailing_space || trailing_break {
        block_plain = false;
    }
    if break_space {
        block_plain = false;
        single_quoted = false;
    }
    if space_break || special {
        block_plain = false;
        single_quoted = false;
    }
    if line_breaks || block_indicators {
        block_plain = false;
    }
    Analysis {
        block_plain,
        single_quoted,
    }
}

/// A string scalar; `indent` is where continuation lines of a single-quoted text start.
fn string_scalar(s: &str, indent: usize) -> String {
    if s.is_empty() {
        // Empty reads back as null: quoted.
        return "''".to_owned();
    }
    let a = analyze(s);
    if a.block_plain && !resolves_to_non_string(s) {
        return s.to_owned();
    }
    if a.single_quoted {
        return single_quoted(s, indent);
    }
    double_quoted(s)
}

fn single_quoted(s: &str, indent: usize) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::from("'");
    let mut i = 0;
    while i < chars.len() {
        let ch = chars[i];
        if is_break(ch) {
            // A run of line breaks: an extra newline first when it starts with `\n`, then
            // each break, then the indentation.
            let start = i;
            while i < chars.len() && is_break(chars[i]) {
                i += 1;
            }
            if chars[start] == '\n' {
                out.push('\n');
            }
            for &br in &chars[start..i] {
                out.push(br);
            }
            push_indent(&mut out, indent);
            continue;
        }
        if ch == '\'' {
            out.push_str("''");
        } else {
            out.push(ch);
        }
        i += 1;
    }
    out.push('\'');
    out
}

fn double_quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        let plain = (' '..='~').contains(&ch)
            || ('\u{A0}'..='\u{D7FF}').contains(&ch)
            || ('\u{E000}'..='\u{FFFD}').contains(&ch);
        if plain
            && !matches!(
                ch,
                '"' | '\\' | '\u{85}' | '\u{2028}' | '\u{2029}' | '\u{FEFF}'
            )
        {
            out.push(ch);
            continue;
        }
        let esc = match ch {
            '\0' => Some('0'),
            '\x07' => Some('a'),
            '\x08' => Some('b'),
            '\t' => Some('t'),
            '\n' => Some('n'),
            '\x0B' => Some('v'),
            '\x0C' => Some('f'),
            '\r' => Some('r'),
            '\x1B' => Some('e'),
            '"' => Some('"'),
            '\\' => Some('\\'),
            '\u{85}' => Some('N'),
            '\u{A0}' => Some('_'),
            '\u{2028}' => Some('L'),
            '\u{2029}' => Some('P'),
            _ => None,
        };
        match esc {
            Some(e) => {
                out.push('\\');
                out.push(e);
            }
            None => {
                let c = u32::from(ch);
                if c <= 0xFF {
                    out.push_str(&format!("\\x{c:02X}"));
                } else if c <= 0xFFFF {
                    out.push_str(&format!("\\u{c:04X}"));
                } else {
                    out.push_str(&format!("\\U{c:08X}"));
                }
            }
        }
    }
    out.push('"');
    out
}

/// Python's `str()` of a field value that is not a message, as `ros2 topic echo --field`
/// prints it (`print(submsg)`): `True`/`False`, `repr` of floats, text as is, `bytes` as
/// `b'\x00'`. Arrays are Python objects whose text this tool does not reproduce: `None`.
pub fn python_str(v: &Value) -> Option<String> {
    Some(match v {
        Value::Bool(b) => if *b { "True" } else { "False" }.to_owned(),
        Value::Int(i) => i.to_string(),
        Value::Float(f) => py_repr(*f),
        Value::Str(s) => s.clone(),
        Value::Byte(b) => py_bytes_repr(*b),
        Value::Seq(..) | Value::Msg(..) => return None,
    })
}

fn py_bytes_repr(b: u8) -> String {
    let quote = if b == b'\'' { '"' } else { '\'' };
    let body = match b {
        b'\\' => "\\\\".to_owned(),
        b'\t' => "\\t".to_owned(),
        b'\n' => "\\n".to_owned(),
        b'\r' => "\\r".to_owned(),
        b'\'' => "'".to_owned(),
        0x20..=0x7e => char::from(b).to_string(),
        _ => format!("\\x{b:02x}"),
    };
    format!("b{quote}{body}{quote}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_as_python_repr_with_pyyaml_dot_zero() {
        // Figures from Python 3: repr(x) and yaml.dump(x).
        for (x, want) in [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (0.1, "0.1"),
            (1e-5, "1.0e-05"),
            (1.5e-5, "1.5e-05"),
            (0.0001, "0.0001"),
            (1e16, "1.0e+16"),
            (1e15, "1000000000000000.0"),
            (123456789012345680.0, "1.2345678901234568e+17"),
            (f64::from(0.1f32), "0.10000000149011612"),
            // An exact tie between ...562 and ...563: Python takes the even digit.
            (f64::from(2.313_392_6_f32), "2.3133926391601562"),
            (f64::INFINITY, ".inf"),
            (f64::NEG_INFINITY, "-.inf"),
            (f64::NAN, ".nan"),
            (-2.5, "-2.5"),
        ] {
            assert_eq!(yaml_float(x), want, "{x}");
        }
        assert_eq!(py_repr(1e-5), "1e-05");
    }

    #[test]
    fn strings_quoted_as_pyyaml_does() {
        for (s, want) in [
            ("map", "map"),
            ("", "''"),
            ("true", "'true'"),
            ("1.5", "'1.5'"),
            ("1e-05", "1e-05"), // PyYAML's float pattern needs a `.`
            ("1.0e-05", "'1.0e-05'"),
            ("012", "'012'"),
            ("null", "'null'"),
            ("a: b", "'a: b'"),
            ("a:b", "a:b"),
            ("- x", "'- x'"),
            (" lead", "' lead'"),
            ("it's", "it's"),
            ("'q'", "'''q'''"),
            ("tab\there", "\"tab\\there\""),
            ("\0", "\"\\0\""),
            ("é", "é"),
        ] {
            assert_eq!(string_scalar(s, 2), want, "{s:?}");
        }
    }
}
