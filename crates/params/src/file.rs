//! ROS 2 parameter files: `<node>: ros__parameters: {nested maps}`, flattened to dotted
//! names, and the node-name patterns (`/**`, `*`) that select entries for a node.

use std::path::Path;

use crate::error::ParamError;
use crate::set::ParamSet;
use crate::value::{Origin, ParamValue};
use crate::yaml::{self, Kind, Node};

const ROS_PARAMETERS: &str = "ros__parameters";

/// One `<node pattern>: ros__parameters:` entry of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeEntry {
    /// Fully qualified node-name pattern, always starting with `/` (`/**`,
    /// `/risk_assessment`, `/sim/*`); nested namespace maps are joined with `/`.
    pub pattern: String,
    /// 1-based line of the `ros__parameters` key.
    pub line: usize,
    /// The entry's parameters.
    pub params: ParamSet,
}

/// A parsed parameter file.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamFile {
    /// The file's path or name, as used in messages.
    pub file: String,
    /// Its node entries in file order.
    pub entries: Vec<NodeEntry>,
}

impl ParamFile {
    /// Read and parse a parameter file.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ParamError::Io {
            file: file.clone(),
            source,
        })?;
        Self::parse(&text, &file)
    }

    /// Parse the text of a parameter file; `file` names it in messages and origins.
    pub fn parse(text: &str, file: &str) -> Result<Self, ParamError> {
        let docs = yaml::parse(text).map_err(|e| ParamError::Syntax {
            file: file.to_owned(),
            line: e.line,
            col: e.col,
            msg: e.msg,
        })?;
        let structure = |line: usize, msg: String| ParamError::Structure {
            file: file.to_owned(),
            line,
            msg,
        };
        let mut out = ParamFile {
            file: file.to_owned(),
            entries: Vec::new(),
        };
        if docs.len() > 1 {
            return Err(structure(
                docs[1].line,
                "more than one YAML document".into(),
            ));
        }
        let Some(doc) = docs.into_iter().next() else {
            return Ok(out);
        };
        match &doc.kind {
            Kind::Map(items) => {
                for (k, v) in items {
                    let name = key_text(k, file)?;
                    out.walk_node(&[name], v)?;
                }
                Ok(out)
            }
            Kind::Scalar { text, .. } if text.is_empty() => Ok(out),
            _ => Err(structure(
                doc.line,
                "a parameter file is a map of node names".into(),
            )),
        }
    }

    fn walk_node(&mut self, names: &[String], node: &Node) -> Result<(), ParamError> {
        let Kind::Map(items) = &node.kind else {
            return Err(ParamError::Structure {
                file: self.file.clone(),
                line: node.line,
                msg: format!(
                    "`{}` must be a map holding `{ROS_PARAMETERS}`",
                    names.join("/")
                ),
            });
        };
        for (k, v) in items {
            let key = key_text(k, &self.file)?;
            if key == ROS_PARAMETERS {
                let mut params = ParamSet::new();
                match &v.kind {
                    Kind::Map(p) => flatten(&self.file, "", p, &mut params)?,
                    Kind::Scalar { text, .. } if text.is_empty() => {}
                    _ => {
                        return Err(ParamError::Structure {
                            file: self.file.clone(),
                            line: v.line,
                            msg: format!("`{ROS_PARAMETERS}` must be a map"),
                        });
                    }
                }
                self.entries.push(NodeEntry {
                    pattern: fq_pattern(names),
                    line: k.line,
                    params,
                });
            } else {
                let mut deeper = names.to_vec();
                deeper.push(key);
                self.walk_node(&deeper, v)?;
            }
        }
        Ok(())
    }

    /// The parameters this file gives the node of fully qualified name `fqn` (e.g.
    /// `/risk_assessment`): every matching entry, later entries replacing earlier ones.
    pub fn params_for(&self, fqn: &str) -> ParamSet {
        let mut set = ParamSet::new();
        for e in &self.entries {
            if node_pattern_matches(&e.pattern, fqn) {
                set.merge(e.params.clone());
            }
        }
        set
    }
}

fn key_text(k: &Node, file: &str) -> Result<String, ParamError> {
    match &k.kind {
        Kind::Scalar { text, .. } if !text.is_empty() => Ok(text.clone()),
        _ => Err(ParamError::Structure {
            file: file.to_owned(),
            line: k.line,
            msg: "keys must be non-empty scalars".into(),
        }),
    }
}

fn fq_pattern(names: &[String]) -> String {
    let parts: Vec<&str> = names
        .iter()
        .map(|n| n.trim_matches('/'))
        .filter(|n| !n.is_empty())
        .collect();
    format!("/{}", parts.join("/"))
}

fn flatten(
    file: &str,
    prefix: &str,
    items: &[(Node, Node)],
    out: &mut ParamSet,
) -> Result<(), ParamError> {
    let err = |line: usize, msg: String| ParamError::Structure {
        file: file.to_owned(),
        line,
        msg,
    };
    for (k, v) in items {
        let key = key_text(k, file)?;
        let name = if prefix.is_empty() {
            key
        } else {
            format!("{prefix}.{key}")
        };
        match &v.kind {
            Kind::Map(inner) => flatten(file, &name, inner, out)?,
            _ => {
                if let Some(first) = out.origin(&name) {
                    return Err(err(
                        k.line,
                        format!("parameter `{name}` set twice (first at {first})"),
                    ));
                }
                let value =
                    leaf_value(v).map_err(|m| err(k.line, format!("parameter `{name}`: {m}")))?;
                out.insert(
                    name,
                    value,
                    Origin::File {
                        file: file.to_owned(),
                        line: k.line,
                    },
                );
            }
        }
    }
    Ok(())
}

/// The value of a scalar or a list of scalars (a ROS 2 parameter value).
pub(crate) fn leaf_value(v: &Node) -> Result<ParamValue, String> {
    match &v.kind {
        Kind::Scalar { text, quoted } => ParamValue::from_scalar(text, *quoted)
            .ok_or_else(|| "has no value (null); ROS 2 parameters need one".to_owned()),
        Kind::Map(_) => Err("a map is not a value".into()),
        Kind::Seq(items) => {
            let mut values = Vec::with_capacity(items.len());
            for it in items {
                match &it.kind {
                    Kind::Scalar { text, quoted } => values.push(
                        ParamValue::from_scalar(text, *quoted)
                            .ok_or_else(|| "a list element is null".to_owned())?,
                    ),
                    _ => return Err("list elements must be scalars".into()),
                }
            }
            array_value(values)
        }
    }
}

fn array_value(values: Vec<ParamValue>) -> Result<ParamValue, String> {
    let Some(first) = values.first() else {
        return Err("an empty list has no ROS 2 type".into());
    };
    let kind = first.type_name();
    if let Some(other) = values.iter().find(|v| v.type_name() != kind) {
        return Err(format!(
            "mixed types in a list ({kind} and {}); write every element alike (e.g. 1.0 for a double)",
            other.type_name()
        ));
    }
    Ok(match first {
        ParamValue::Bool(_) => ParamValue::BoolArray(
            values
                .into_iter()
                .filter_map(|v| {
                    if let ParamValue::Bool(b) = v {
                        Some(b)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        ParamValue::Integer(_) => ParamValue::IntegerArray(
            values
                .into_iter()
                .filter_map(|v| {
                    if let ParamValue::Integer(i) = v {
                        Some(i)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        ParamValue::Double(_) => ParamValue::DoubleArray(
            values
                .into_iter()
                .filter_map(|v| {
                    if let ParamValue::Double(x) = v {
                        Some(x)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
        _ => ParamValue::StringArray(
            values
                .into_iter()
                .filter_map(|v| {
                    if let ParamValue::String(s) = v {
                        Some(s)
                    } else {
                        None
                    }
                })
                .collect(),
        ),
    })
}

/// Whether a node-name pattern of a parameter file matches a fully qualified node name.
/// Tokens are separated by `/`; `*` matches exactly one token, `**` any number (also
/// none); a pattern without a leading `/` is taken as absolute (rclcpp's rule).
pub fn node_pattern_matches(pattern: &str, fqn: &str) -> bool {
    fn tokens(s: &str) -> Vec<&str> {
        s.split('/').filter(|t| !t.is_empty()).collect()
    }
    fn go(p: &[&str], n: &[&str]) -> bool {
        match p.split_first() {
            None => n.is_empty(),
            Some((&"**", rest)) => (0..=n.len()).any(|i| go(rest, &n[i..])),
            Some((&t, rest)) => match n.split_first() {
                Some((&first, nrest)) => (t == "*" || t == first) && go(rest, nrest),
                None => false,
            },
        }
    }
    go(&tokens(pattern), &tokens(fqn))
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "\
/**:
  ros__parameters:
    use_sim_time: true
risk_assessment:
  ros__parameters:
    merge:
      lead:
        intercept: 1.349326   # comment
        names: [a, b]
      threshold: 0.5
    tau.merge: 2
sim:
  planner:
    ros__parameters:
      rate: 10.0
";

    fn value<'a>(set: &'a ParamSet, k: &str) -> Option<&'a ParamValue> {
        set.get(k).map(|p| &p.value)
    }

    #[test]
    fn nested_keys_become_dotted_names_with_lines() {
        let f = ParamFile::parse(FILE, "x.yaml").expect("valid");
        assert_eq!(f.entries.len(), 3);
        assert_eq!(f.entries[1].pattern, "/risk_assessment");
        assert_eq!(f.entries[2].pattern, "/sim/planner");
        let set = f.params_for("/risk_assessment");
        assert_eq!(
            value(&set, "merge.lead.intercept"),
            Some(&ParamValue::Double(1.349326))
        );
        assert_eq!(value(&set, "tau.merge"), Some(&ParamValue::Integer(2)));
        assert_eq!(value(&set, "use_sim_time"), Some(&ParamValue::Bool(true)));
        assert_eq!(
            value(&set, "merge.lead.names"),
            Some(&ParamValue::StringArray(vec!["a".into(), "b".into()]))
        );
        assert_eq!(
            set.origin("merge.threshold"),
            Some(&Origin::File {
                file: "x.yaml".into(),
                line: 10
            })
        );
        assert!(set.get("rate").is_none());
        let planner = f.params_for("/sim/planner");
        assert_eq!(value(&planner, "rate"), Some(&ParamValue::Double(10.0)));
    }

    #[test]
    fn patterns() {
        assert!(node_pattern_matches("/**", "/a"));
        assert!(node_pattern_matches("/**", "/ns/a"));
        assert!(node_pattern_matches("a", "/a"));
        assert!(!node_pattern_matches("a", "/ns/a"));
        assert!(node_pattern_matches("/**/a", "/ns/deep/a"));
        assert!(node_pattern_matches("/**/a", "/a"));
        assert!(node_pattern_matches("/ns/*", "/ns/a"));
        assert!(!node_pattern_matches("/ns/*", "/ns/x/a"));
        assert!(!node_pattern_matches("/b", "/a"));
    }

    #[test]
    fn structural_errors_name_file_and_line() {
        let cases = [
            (
                "n:\n  ros__parameters:\n    a: 1\n    a: 2\n",
                4,
                "set twice",
            ),
            ("n:\n  ros__parameters:\n    a:\n", 3, "no value"),
            (
                "n:\n  ros__parameters:\n    a: [1, 2.0]\n",
                3,
                "mixed types",
            ),
            ("n:\n  ros__parameters:\n    a: []\n", 3, "empty list"),
            ("n: 3\n", 1, "must be a map"),
            ("n:\n  ros__parameters: 3\n", 2, "must be a map"),
        ];
        for (text, line, what) in cases {
            let e = ParamFile::parse(text, "bad.yaml").expect_err(text);
            let msg = e.to_string();
            assert!(msg.starts_with(&format!("bad.yaml:{line}:")), "{msg}");
            assert!(msg.contains(what), "{msg}");
        }
    }

    #[test]
    fn syntax_error_gives_file_line() {
        let e =
            ParamFile::parse("n:\n  ros__parameters:\n    a: [1, 2\n", "s.yaml").expect_err("bad");
        match e {
            ParamError::Syntax { file, line, .. } => {
                assert_eq!(file, "s.yaml");
                assert!(line >= 3);
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn empty_file_has_no_entries() {
        assert!(
            ParamFile::parse("", "e.yaml")
                .expect("ok")
                .entries
                .is_empty()
        );
        assert!(
            ParamFile::parse("# only a comment\n", "e.yaml")
                .expect("ok")
                .entries
                .is_empty()
        );
    }

    #[test]
    fn read_missing_file_names_it() {
        let e = ParamFile::read("/nonexistent/p.yaml").expect_err("missing");
        assert!(e.to_string().contains("/nonexistent/p.yaml"));
    }
}
