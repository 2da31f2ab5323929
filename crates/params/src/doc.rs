//! Documentation generated from a node's config type: the shipped parameter file, the JSON
//! schema and the README parameter table, all from one source.
//!
//! The source of a parameter is its Rust field: the name and type from serde, the default
//! from the config value (normally `C::default()`), the description from the field's doc
//! comment (read by [`schemars::JsonSchema`], which the config derives), the allowed range
//! from the config's own [`NodeConfig::validate`] run with a recording [`Checker`] (so a
//! range is written once, where it is enforced), and the unit from the key's suffix
//! (`_m`, `_s`, `_mps`, `_mps2`, `_hz`, `_rad`) or a unit the description names (`(m/s)`,
//! `…, s.`). [`describe`] gathers these into a [`NodeDoc`]; its renderers write the three
//! outputs, and [`Output`] checks or writes the committed files.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use schemars::JsonSchema;
use serde_json::{Map, Value, json};

use crate::config::{NodeConfig, from_param_text};
use crate::error::ParamError;
use crate::ser::{leaves, to_param_yaml, yaml_key};
use crate::validate::{Allowed, Checker, Range};
use crate::value::ParamValue;

/// The command that regenerates every generated parameter file, schema and README table.
pub const REGENERATE: &str = "cargo run --quiet -- params gen";

/// The marker line that opens a generated parameter table in a README.
pub const TABLE_BEGIN: &str = "<!-- params:begin -->";
/// The marker line that closes a generated parameter table in a README.
pub const TABLE_END: &str = "<!-- params:end -->";

/// Line width of the generated parameter files' comments.
const WIDTH: usize = 96;

/// One parameter, documented.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDoc {
    /// Full dotted name as it appears under `ros__parameters` (`merge.lead.intercept`).
    pub key: String,
    /// The default value.
    pub value: ParamValue,
    /// Physical unit (`m`, `m/s²`, …), if the key or the description names one.
    pub unit: Option<String>,
    /// The ranges and rules the config's validation applies to this key.
    pub allowed: Vec<Allowed>,
    /// The accepted strings of an enumeration (`lockstep`, `realtime`), else empty.
    pub choices: Vec<String>,
    /// The field's doc comment, on one line.
    pub description: String,
}

/// A documented parameter group (a nested struct).
#[derive(Debug, Clone, PartialEq)]
pub struct GroupDoc {
    /// Full dotted name of the group (`merge.lead`).
    pub key: String,
    /// The field's (or else the type's) doc comment, on one line.
    pub description: String,
}

/// Everything the generator writes about one node's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeDoc {
    /// The node-name key of the parameter file entry (`risk_assessment`, or `/**` for a
    /// group every node reads).
    pub entry: String,
    /// The Rust type the parameters come from (`riskmerge_…::RiskConfig`).
    pub type_name: String,
    /// What the value is (`RiskConfig::default()`).
    pub source: String,
    /// The type's doc comment, on one line.
    pub summary: String,
    /// Every parameter in declaration order.
    pub params: Vec<ParamDoc>,
    /// Every group, in declaration order.
    pub groups: Vec<GroupDoc>,
}

/// Documents `value` (normally `C::default()`) as node `C::NODE_NAME`'s own parameters.
/// Fails when the value does not pass `C::validate`, or when its parameter text does not
/// read back into the same parameters.
pub fn describe<C: NodeConfig + JsonSchema>(value: &C) -> Result<NodeDoc, ParamError> {
    describe_in::<C>(value, C::NODE_NAME, None)
}

/// Documents `value` as the group `group.*` that every node reads from the `/**` entry
/// (`suite.*`, `map.*`).
pub fn describe_shared<C: NodeConfig + JsonSchema>(
    value: &C,
    group: &str,
) -> Result<NodeDoc, ParamError> {
    describe_in::<C>(value, "/**", Some(group))
}

fn short_type<C>() -> String {
    let full = std::any::type_name::<C>();
    full.rsplit("::").next().unwrap_or(full).to_owned()
}

fn describe_in<C: NodeConfig + JsonSchema>(
    value: &C,
    entry: &str,
    group: Option<&str>,
) -> Result<NodeDoc, ParamError> {
    let type_name = std::any::type_name::<C>().to_owned();
    let short = short_type::<C>();
    let defaults = leaves(value)?;
    // The value must be a valid config, and its text must load back to the same values.
    let mut check = Checker::recording();
    value.validate(&mut check);
    if let Some(v) = check.violations().first() {
        return Err(ParamError::OutOfRange {
            key: v.key.clone(),
            origin: format!("the documented value ({short})"),
            node: C::NODE_NAME.to_owned(),
            value: v.value.clone(),
            allowed: v.allowed.clone(),
        });
    }
    let text = to_param_yaml(C::NODE_NAME, value)?;
    let back: C = from_param_text(&text, &format!("<generated {short}>"))?;
    if leaves(&back)? != defaults {
        return Err(ParamError::Write {
            key: String::new(),
            msg: format!("the parameter text of {short} does not read back to the same values"),
        });
    }
    let schema = serde_json::to_value(schemars::schema_for!(C)).map_err(|e| ParamError::Write {
        key: String::new(),
        msg: format!("JSON schema of {short}: {e}"),
    })?;
    let full = |k: &str| match group {
        Some(g) => format!("{g}.{k}"),
        None => k.to_owned(),
    };
    let mut groups: Vec<GroupDoc> = Vec::new();
    if let Some(g) = group {
        groups.push(GroupDoc {
            key: g.to_owned(),
            description: one_line(text_of(&schema, "description")),
        });
    }
    let mut params = Vec::new();
    for (key, v) in &defaults {
        let segs: Vec<&str> = key.split('.').collect();
        let mut cur = &schema;
        let mut prefix = String::new();
        let mut choices = Vec::new();
        let mut description = String::new();
        for (i, seg) in segs.iter().enumerate() {
            let Some(hit) = find_prop(&schema, cur, seg, &prefix, &defaults) else {
                return Err(ParamError::Write {
                    key: key.clone(),
                    msg: format!("not in the JSON schema of {short} (serde and schemars disagree)"),
                });
            };
            let target = resolve(&schema, hit.prop);
            let desc = match text_of(hit.prop, "description") {
                "" => text_of(target, "description"),
                d => d,
            };
            prefix = if prefix.is_empty() {
                (*seg).to_owned()
            } else {
                format!("{prefix}.{seg}")
            };
            if i + 1 == segs.len() {
                description = one_line(desc);
                choices = if hit.tag_choices.is_empty() {
                    enum_strings(&schema, target)
                } else {
                    hit.tag_choices
                };
            } else if !groups.iter().any(|g| g.key == full(&prefix)) {
                groups.push(GroupDoc {
                    key: full(&prefix),
                    description: one_line(desc),
                });
            }
            cur = target;
        }
        let allowed = check
            .notes()
            .iter()
            .filter(|n| n.key == *key)
            .map(|n| n.allowed.clone())
            .collect();
        let last = segs.last().copied().unwrap_or_default();
        params.push(ParamDoc {
            key: full(key),
            value: v.clone(),
            unit: unit_of(last, &description),
            allowed,
            choices,
            description,
        });
    }
    Ok(NodeDoc {
        entry: entry.to_owned(),
        type_name,
        source: format!("{short}::default()"),
        summary: one_line(text_of(&schema, "description")),
        params,
        groups,
    })
}

fn text_of<'a>(v: &'a Value, key: &str) -> &'a str {
    v.get(key).and_then(Value::as_str).unwrap_or("")
}

/// A doc comment on one line, with rustdoc link brackets and escapes removed.
fn one_line(doc: &str) -> String {
    doc.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace("[`", "`")
        .replace("`]", "`")
        .replace("\\[", "[")
        .replace("\\]", "]")
}

/// Follows `$ref`s to the schema they name.
fn resolve<'a>(root: &'a Value, mut v: &'a Value) -> &'a Value {
    for _ in 0..64 {
        let Some(r) = v.get("$ref").and_then(Value::as_str) else {
            return v;
        };
        let Some(name) = r.strip_prefix("#/$defs/") else {
            return v;
        };
        match root.get("$defs").and_then(|d| d.get(name)) {
            Some(t) => v = t,
            None => return v,
        }
    }
    v
}

struct Hit<'a> {
    prop: &'a Value,
    /// The tag values of the alternatives when the property is an enum's tag (`family`).
    tag_choices: Vec<String>,
}

fn const_string(v: &Value) -> Option<String> {
    if let Some(s) = v.get("const").and_then(Value::as_str) {
        return Some(s.to_owned());
    }
    match v.get("enum").and_then(Value::as_array).map(Vec::as_slice) {
        Some([one]) => one.as_str().map(str::to_owned),
        _ => None,
    }
}

fn alternatives(v: &Value) -> impl Iterator<Item = &Value> {
    ["allOf", "anyOf", "oneOf"]
        .into_iter()
        .filter_map(|k| v.get(k).and_then(Value::as_array))
        .flatten()
}

/// Whether an alternative (a variant of an internally tagged enum) agrees with the
/// defaults: each of its constant properties equals the default of that key.
fn consistent(alt: &Value, prefix: &str, defaults: &[(String, ParamValue)]) -> bool {
    let Some(props) = alt.get("properties").and_then(Value::as_object) else {
        return true;
    };
    props.iter().all(|(name, p)| {
        let Some(c) = const_string(p) else {
            return true;
        };
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        match defaults.iter().find(|(d, _)| *d == key).map(|(_, v)| v) {
            Some(ParamValue::String(s)) => *s == c,
            _ => true,
        }
    })
}

fn find_prop<'a>(
    root: &'a Value,
    schema: &'a Value,
    name: &str,
    prefix: &str,
    defaults: &[(String, ParamValue)],
) -> Option<Hit<'a>> {
    let s = resolve(root, schema);
    if let Some(p) = s.get("properties").and_then(|p| p.get(name)) {
        return Some(Hit {
            prop: p,
            tag_choices: Vec::new(),
        });
    }
    let alts: Vec<&Value> = alternatives(s).map(|a| resolve(root, a)).collect();
    for alt in &alts {
        if !consistent(alt, prefix, defaults) {
            continue;
        }
        if let Some(mut hit) = find_prop(root, alt, name, prefix, defaults) {
            if const_string(hit.prop).is_some() {
                hit.tag_choices = alts
                    .iter()
                    .filter_map(|a| a.get("properties").and_then(|p| p.get(name)))
                    .filter_map(const_string)
                    .collect();
            }
            return Some(hit);
        }
    }
    None
}

/// The accepted strings of an enumeration schema (`enum`, or alternatives with `const`).
fn enum_strings(root: &Value, v: &Value) -> Vec<String> {
    let v = resolve(root, v);
    if let Some(items) = v.get("enum").and_then(Value::as_array) {
        return items
            .iter()
            .filter_map(Value::as_str)
            .map(str::to_owned)
            .collect();
    }
    let mut out = Vec::new();
    for alt in alternatives(v) {
        let alt = resolve(root, alt);
        if let Some(c) = alt.get("const").and_then(Value::as_str) {
            out.push(c.to_owned());
        } else {
            out.extend(enum_strings(root, alt));
        }
    }
    out
}

/// Units the suffix of a key names.
const SUFFIX_UNITS: &[(&str, &str)] = &[
    ("_mps2", "m/s²"),
    ("_mps", "m/s"),
    ("_kmh", "km/h"),
    ("_hz", "Hz"),
    ("_rad", "rad"),
    ("_deg", "deg"),
    ("_ms", "ms"),
    ("_m", "m"),
    ("_s", "s"),
];

/// Units a description may name, as `(unit)`, `(unit, …)`, `(unit;`, or `, unit.` at the
/// end of a sentence. Longest first, so `m/s²` wins over `m`.
const TEXT_UNITS: &[&str] = &[
    "m/s²", "m/s^2", "m/s", "rad/s", "1/m", "1/s", "km/h", "Hz", "rad", "deg", "ms", "m²", "m", "s",
];

/// The unit of a parameter: from the key's suffix, else from its description.
pub fn unit_of(key: &str, description: &str) -> Option<String> {
    for (suffix, unit) in SUFFIX_UNITS {
        if key.ends_with(suffix) && key.len() > suffix.len() {
            return Some((*unit).to_owned());
        }
    }
    let d = description;
    for u in TEXT_UNITS {
        for (open, closes) in [
            ("(", &[")", ",", ";"][..]),
            (", ", &[".", ";", ",", ")"][..]),
            ("in ", &[".", ";", ",", ")"][..]),
        ] {
            let mut from = 0;
            while let Some(i) = d[from..].find(&format!("{open}{u}")) {
                let end = from + i + open.len() + u.len();
                let rest = &d[end..];
                if rest.is_empty() && open != "(" || closes.iter().any(|c| rest.starts_with(c)) {
                    return Some((*u).replace("^2", "²"));
                }
                from = end;
            }
        }
    }
    None
}

fn wrap(out: &mut String, indent: usize, text: &str) {
    wrap_into(out, &format!("{}# ", " ".repeat(indent)), text, WIDTH);
}

/// Writes `text` into `out` as lines of at most `width` bytes (words are never split; a word
/// longer than a line gets a line of its own), each starting with `prefix` (an indent, `# `
/// for a comment).
pub fn wrap_into(out: &mut String, prefix: &str, text: &str, width: usize) {
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && prefix.len() + line.len() + 1 + word.len() > width {
            let _ = writeln!(out, "{prefix}{line}");
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        let _ = writeln!(out, "{prefix}{line}");
    }
}

impl ParamDoc {
    /// What is allowed, in words: the ranges, the rules and the choices.
    pub fn allowed_text(&self) -> String {
        let mut parts: Vec<String> = self
            .allowed
            .iter()
            .map(|a| match a {
                Allowed::Range(r) if r.lo == f64::NEG_INFINITY && r.hi == f64::INFINITY => {
                    "finite".to_owned()
                }
                Allowed::Range(r) => r.to_string(),
                Allowed::Rule(s) => s.clone(),
            })
            .collect();
        parts.dedup();
        if !self.choices.is_empty() {
            parts.push(format!("one of {}", self.choices.join(" | ")));
        }
        parts.join("; ")
    }

    fn comment(&self) -> String {
        let mut c = self.description.clone();
        let allowed = self.allowed_text();
        if !allowed.is_empty() {
            if !c.is_empty() {
                c.push(' ');
            }
            let _ = write!(c, "Allowed: {allowed}.");
        }
        c
    }
}

fn json_number(x: f64) -> Option<Value> {
    serde_json::Number::from_f64(x).map(Value::Number)
}

fn json_value(v: &ParamValue) -> Option<Value> {
    Some(match v {
        ParamValue::Bool(b) => json!(b),
        ParamValue::Integer(i) => json!(i),
        ParamValue::Double(x) => json_number(*x)?,
        ParamValue::String(s) => json!(s),
        ParamValue::BoolArray(v) => json!(v),
        ParamValue::IntegerArray(v) => json!(v),
        ParamValue::DoubleArray(v) => {
            Value::Array(v.iter().map(|x| json_number(*x)).collect::<Option<_>>()?)
        }
        ParamValue::StringArray(v) => json!(v),
    })
}

fn json_type(v: &ParamValue) -> (&'static str, Option<&'static str>) {
    match v {
        ParamValue::Bool(_) => ("boolean", None),
        ParamValue::Integer(_) => ("integer", None),
        ParamValue::Double(_) => ("number", None),
        ParamValue::String(_) => ("string", None),
        ParamValue::BoolArray(_) => ("array", Some("boolean")),
        ParamValue::IntegerArray(_) => ("array", Some("integer")),
        ParamValue::DoubleArray(_) => ("array", Some("number")),
        ParamValue::StringArray(_) => ("array", Some("string")),
    }
}

fn range_keywords(leaf: &mut Map<String, Value>, r: &Range) {
    if r.lo.is_finite()
        && let Some(lo) = json_number(r.lo)
    {
        let k = if r.lo_closed {
            "minimum"
        } else {
            "exclusiveMinimum"
        };
        leaf.insert(k.into(), lo);
    }
    if r.hi.is_finite()
        && let Some(hi) = json_number(r.hi)
    {
        let k = if r.hi_closed {
            "maximum"
        } else {
            "exclusiveMaximum"
        };
        leaf.insert(k.into(), hi);
    }
}

fn object(description: &str) -> Map<String, Value> {
    let mut m = Map::new();
    m.insert("type".into(), json!("object"));
    if !description.is_empty() {
        m.insert("description".into(), json!(description));
    }
    m.insert("properties".into(), Value::Object(Map::new()));
    m.insert("required".into(), Value::Array(Vec::new()));
    m.insert("additionalProperties".into(), json!(false));
    m
}

fn insert_at(
    obj: &mut Map<String, Value>,
    segs: &[&str],
    leaf: Value,
    groups: &dyn Fn(&str) -> String,
    prefix: &str,
) {
    let Some((first, rest)) = segs.split_first() else {
        return;
    };
    if let Some(Value::Array(req)) = obj.get_mut("required")
        && !req.iter().any(|r| r == first)
    {
        req.push(json!(first));
    }
    let Some(Value::Object(props)) = obj.get_mut("properties") else {
        return;
    };
    if rest.is_empty() {
        props.insert((*first).to_owned(), leaf);
        return;
    }
    let key = if prefix.is_empty() {
        (*first).to_owned()
    } else {
        format!("{prefix}.{first}")
    };
    let child = props
        .entry((*first).to_owned())
        .or_insert_with(|| Value::Object(object(&groups(&key))));
    if let Value::Object(child) = child {
        insert_at(child, rest, leaf, groups, &key);
    }
}

impl NodeDoc {
    /// Adds a parameter that is not a field of the config (e.g. `use_sim_time`, which the
    /// node runtime reads), before the others.
    pub fn with_leading(mut self, param: ParamDoc) -> Self {
        self.params.insert(0, param);
        self
    }

    /// Appends the parameters of `extra`, documented for the same entry (a node whose
    /// section holds, beside its stage's config, the binary's own keys: the planner's
    /// `ego_length_m`, …, sim_bridge's run keys). Fails when a key is in both.
    pub fn with_extra(mut self, extra: NodeDoc) -> Result<Self, ParamError> {
        if extra.entry != self.entry {
            return Err(ParamError::Write {
                key: String::new(),
                msg: format!(
                    "{} documents entry `{}`, not `{}`",
                    extra.type_name, extra.entry, self.entry
                ),
            });
        }
        let clash = |k: &str| {
            self.params
                .iter()
                .any(|p| p.key == k || p.key.starts_with(&format!("{k}.")))
                || self.groups.iter().any(|g| g.key == k)
        };
        if let Some(p) = extra.params.iter().find(|p| clash(&p.key)) {
            return Err(ParamError::Write {
                key: p.key.clone(),
                msg: format!(
                    "documented by both {} and {}",
                    self.type_name, extra.type_name
                ),
            });
        }
        self.type_name = format!("{} + {}", self.type_name, extra.type_name);
        self.source = format!("{} and {}", self.source, extra.source);
        self.params.extend(extra.params);
        self.groups.extend(extra.groups);
        Ok(self)
    }

    /// The generated parameter file: a header, then `<entry>: ros__parameters:` with each
    /// group and parameter preceded by its description as a comment.
    pub fn param_yaml(&self) -> String {
        let mut out = String::new();
        wrap(
            &mut out,
            0,
            &format!(
                "Parameters `{}` ({}), generated from {}. Do not edit: change the Rust \
                 default or doc comment and regenerate (a test fails when this file differs):",
                self.entry, self.type_name, self.source
            ),
        );
        let _ = writeln!(out, "#   {REGENERATE}");
        wrap(&mut out, 0, &self.summary);
        let _ = writeln!(out, "{}:\n  ros__parameters:", yaml_key(&self.entry));
        let mut open: Vec<&str> = Vec::new();
        for p in &self.params {
            let segs: Vec<&str> = p.key.split('.').collect();
            let (leaf, groups) = segs.split_last().unwrap_or((&"", &[]));
            let common = open
                .iter()
                .zip(groups.iter())
                .take_while(|(a, b)| a == b)
                .count();
            open.truncate(common);
            for g in &groups[common..] {
                open.push(g);
                let indent = 2 + 2 * open.len();
                let key = open.join(".");
                if let Some(d) = self.groups.iter().find(|d| d.key == key) {
                    wrap(&mut out, indent, &d.description);
                }
                let _ = writeln!(out, "{}{}:", " ".repeat(indent), yaml_key(g));
            }
            let indent = 4 + 2 * open.len();
            wrap(&mut out, indent, &p.comment());
            let _ = writeln!(out, "{}{}: {}", " ".repeat(indent), yaml_key(leaf), p.value);
        }
        out
    }

    /// The JSON schema (draft-07, as Autoware's `schema/*.schema.json`) of a parameter file
    /// holding these parameters: name, type, default, unit, range and description of each.
    pub fn json_schema(&self) -> String {
        let mut params = object(&self.summary);
        let group_desc = |k: &str| {
            self.groups
                .iter()
                .find(|g| g.key == k)
                .map(|g| g.description.clone())
                .unwrap_or_default()
        };
        for p in &self.params {
            let mut leaf = Map::new();
            let (ty, items) = json_type(&p.value);
            leaf.insert("type".into(), json!(ty));
            if let Some(items) = items {
                leaf.insert("items".into(), json!({ "type": items }));
            }
            let mut description = p.description.clone();
            for a in &p.allowed {
                match a {
                    Allowed::Range(r) => range_keywords(&mut leaf, r),
                    Allowed::Rule(rule) => {
                        let _ = write!(description, " Allowed: {rule}.");
                    }
                }
            }
            leaf.insert("description".into(), json!(description.trim()));
            if let Some(d) = json_value(&p.value) {
                leaf.insert("default".into(), d);
            }
            if let Some(u) = &p.unit {
                leaf.insert("unit".into(), json!(u));
            }
            if !p.choices.is_empty() {
                leaf.insert("enum".into(), json!(p.choices));
            }
            let segs: Vec<&str> = p.key.split('.').collect();
            insert_at(&mut params, &segs, Value::Object(leaf), &group_desc, "");
        }
        let name = self.entry.trim_start_matches('/');
        let name = if name == "**" { "all_nodes" } else { name };
        let schema = json!({
            "$schema": "http://json-schema.org/draft-07/schema#",
            "title": format!("Parameters `{}` ({})", self.entry, self.type_name),
            "description": format!("Generated from {} by `{REGENERATE}`; do not edit.", self.source),
            "type": "object",
            "definitions": { name: Value::Object(params) },
            "properties": {
                self.entry.clone(): {
                    "type": "object",
                    "properties": {
                        "ros__parameters": { "$ref": format!("#/definitions/{name}") }
                    },
                    "required": ["ros__parameters"],
                    "additionalProperties": false
                }
            },
            "required": [self.entry.clone()],
            "additionalProperties": false
        });
        let mut text = serde_json::to_string_pretty(&schema).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The README parameter table (name, type, default, unit, range, description), between
    /// [`TABLE_BEGIN`] and [`TABLE_END`].
    pub fn markdown_table(&self) -> String {
        let cell = |s: &str| s.replace('|', "\\|");
        let mut out = format!(
            "{TABLE_BEGIN}\n<!-- generated from {} by `{REGENERATE}`; do not edit -->\n\n\
             | Name | Type | Default | Unit | Range | Description |\n\
             | --- | --- | --- | --- | --- | --- |\n",
            self.source
        );
        for p in &self.params {
            let default = match &p.value {
                ParamValue::String(s) => s.clone(),
                v => v.to_string(),
            };
            let _ = writeln!(
                out,
                "| `{}` | {} | `{}` | {} | {} | {} |",
                p.key,
                p.value.type_name(),
                cell(&default),
                p.unit.as_deref().unwrap_or(""),
                cell(&p.allowed_text()),
                cell(&p.description)
            );
        }
        out.push('\n');
        out.push_str(TABLE_END);
        out
    }
}

/// `readme` (the text of `file`) with the part from [`TABLE_BEGIN`] to [`TABLE_END`]
/// replaced by `table` (which includes both markers). Errors name the file when the markers
/// are missing or out of order.
pub fn replace_table(readme: &str, file: &str, table: &str) -> Result<String, ParamError> {
    let missing = |msg: &str| ParamError::Structure {
        file: file.to_owned(),
        line: 1,
        msg: format!(
            "{msg}: put the lines `{TABLE_BEGIN}` and `{TABLE_END}` where the parameter table goes"
        ),
    };
    let Some(begin) = readme.find(TABLE_BEGIN) else {
        return Err(missing("no parameter table marker"));
    };
    let Some(end) = readme[begin..].find(TABLE_END).map(|e| begin + e) else {
        return Err(missing("parameter table not closed"));
    };
    Ok(format!(
        "{}{table}{}",
        &readme[..begin],
        &readme[end + TABLE_END.len()..]
    ))
}

/// One generated file: where it goes (relative to the workspace root) and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Path relative to the workspace root.
    pub path: PathBuf,
    /// The generated text.
    pub text: String,
}

impl Output {
    /// The README at `path` (relative to `root`) with its parameter table replaced.
    pub fn readme(
        root: &Path,
        path: impl Into<PathBuf>,
        doc: &NodeDoc,
    ) -> Result<Self, ParamError> {
        let path = path.into();
        let full = root.join(&path);
        let text = std::fs::read_to_string(&full).map_err(|source| ParamError::Io {
            file: full.display().to_string(),
            source,
        })?;
        let text = replace_table(&text, &path.display().to_string(), &doc.markdown_table())?;
        Ok(Self { path, text })
    }

    /// Whether the committed file under `root` differs: `None` when equal, else what
    /// differs (missing, or the first differing line).
    pub fn drift(&self, root: &Path) -> Option<String> {
        let full = root.join(&self.path);
        let Ok(have) = std::fs::read_to_string(&full) else {
            return Some(format!("{}: missing", self.path.display()));
        };
        if have == self.text {
            return None;
        }
        let line = have
            .lines()
            .zip(self.text.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| have.lines().count().min(self.text.lines().count()))
            + 1;
        Some(format!(
            "{}:{line}: differs from the generated text",
            self.path.display()
        ))
    }

    /// Writes the file under `root` when its text differs; returns whether it wrote.
    pub fn write(&self, root: &Path) -> std::io::Result<bool> {
        let full = root.join(&self.path);
        if std::fs::read_to_string(&full).is_ok_and(|t| t == self.text) {
            return Ok(false);
        }
        if let Some(dir) = full.parent() {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(&full, &self.text)?;
        Ok(true)
    }
}
