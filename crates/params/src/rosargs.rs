//! The ROS 2 command line: `--ros-args [-r from:=to] [-p name:=value] [--params-file F]
//! [--log-level L] ... [--]`, as rcl parses it.

use std::path::PathBuf;

use crate::error::ParamError;
use crate::file::{ParamFile, leaf_value, node_pattern_matches};
use crate::set::ParamSet;
use crate::value::{Origin, ParamValue};
use crate::yaml;

/// `-p [node:]name:=value`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamOverride {
    /// The node it is limited to (`node:name:=value`), if any.
    pub node: Option<String>,
    /// Full dotted parameter name.
    pub name: String,
    /// The value, parsed as a YAML scalar or flow list.
    pub value: ParamValue,
    /// The argument text (`name:=value`), for messages.
    pub arg: String,
}

/// A parameter source in command-line order (later sources win, as in rcl).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamSource {
    /// `--params-file FILE`.
    File(PathBuf),
    /// `-p name:=value`.
    Override(ParamOverride),
}

/// `-r [node:]from:=to` (including `__node:=name` and `__ns:=/ns`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remap {
    /// The node it is limited to, if any.
    pub node: Option<String>,
    /// Name being remapped (`chatter`, `__node`, `__ns`).
    pub from: String,
    /// Its replacement.
    pub to: String,
}

/// `--log-level [logger:=]level`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogLevel {
    /// The logger, or `None` for the default level.
    pub logger: Option<String>,
    /// `debug`, `info`, `warn`, `error`, `fatal` or `unset` (lower case).
    pub level: String,
}

/// Everything given inside `--ros-args` sections.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RosArgs {
    /// Remaps in order (node-name and namespace remaps included).
    pub remaps: Vec<Remap>,
    /// Parameter files and overrides in order.
    pub params: Vec<ParamSource>,
    /// Log levels in order.
    pub log_levels: Vec<LogLevel>,
    /// `-e/--enclave`.
    pub enclave: Option<String>,
    /// Other recognised options: logging switches (`--enable-rosout-logs`, ...) with no
    /// value, `--log-file-name`/`--log-config-file` with theirs.
    pub flags: Vec<(String, Option<String>)>,
}

const LEVELS: [&str; 6] = ["debug", "info", "warn", "error", "fatal", "unset"];
const SWITCHES: [&str; 6] = [
    "--enable-rosout-logs",
    "--disable-rosout-logs",
    "--enable-stdout-logs",
    "--disable-stdout-logs",
    "--enable-external-lib-logs",
    "--disable-external-lib-logs",
];

fn arg_err(arg: &str, msg: impl Into<String>) -> ParamError {
    ParamError::Argument {
        arg: arg.to_owned(),
        msg: msg.into(),
    }
}

/// Split `[node:]lhs:=rhs`.
fn split_assignment(arg: &str) -> Result<(Option<String>, String, String), ParamError> {
    let (lhs, rhs) = arg
        .split_once(":=")
        .ok_or_else(|| arg_err(arg, "expected `name:=value`"))?;
    let (node, name) = match lhs.split_once(':') {
        Some((n, rest)) => (Some(n.to_owned()), rest.to_owned()),
        None => (None, lhs.to_owned()),
    };
    if name.is_empty() || node.as_deref() == Some("") {
        return Err(arg_err(arg, "empty name"));
    }
    Ok((node, name, rhs.to_owned()))
}

/// Parse a `-p` value as YAML (a scalar or a flow list).
pub(crate) fn parse_override_value(arg: &str, text: &str) -> Result<ParamValue, ParamError> {
    let docs = yaml::parse(text)
        .map_err(|e| arg_err(arg, format!("value is not valid YAML: {}", e.msg)))?;
    match docs.first() {
        None => Err(arg_err(arg, "no value")),
        Some(node) => leaf_value(node).map_err(|m| arg_err(arg, format!("value {m}"))),
    }
}

impl ParamOverride {
    /// Parse `[node:]name:=value` (the argument of `-p`).
    pub fn parse(arg: &str) -> Result<Self, ParamError> {
        let (node, name, text) = split_assignment(arg)?;
        let value = parse_override_value(arg, &text)?;
        Ok(Self {
            node,
            name,
            value,
            arg: arg.to_owned(),
        })
    }
}

impl RosArgs {
    /// Parse a command line (without the program name). Returns the ROS arguments and the
    /// remaining (non-ROS) arguments in order. A section starts at `--ros-args` and ends
    /// at `--` or at the end; there may be several.
    pub fn parse<I, S>(args: I) -> Result<(RosArgs, Vec<String>), ParamError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let mut out = RosArgs::default();
        let mut rest = Vec::new();
        let mut it = args.into_iter().map(Into::into);
        let mut in_ros = false;
        while let Some(arg) = it.next() {
            if !in_ros {
                if arg == "--ros-args" {
                    in_ros = true;
                } else {
                    rest.push(arg);
                }
                continue;
            }
            let mut value = |opt: &str| it.next().ok_or_else(|| arg_err(opt, "needs a value"));
            match arg.as_str() {
                "--" => in_ros = false,
                "--ros-args" => {}
                "-r" | "--remap" => {
                    let v = value(&arg)?;
                    let (node, from, to) = split_assignment(&v)?;
                    out.remaps.push(Remap { node, from, to });
                }
                "-p" | "--param" => {
                    let v = value(&arg)?;
                    out.params
                        .push(ParamSource::Override(ParamOverride::parse(&v)?));
                }
                "--params-file" => out.params.push(ParamSource::File(value(&arg)?.into())),
                "--log-level" => {
                    let v = value(&arg)?;
                    let (logger, level) = match v.split_once(":=") {
                        Some((l, lvl)) => (Some(l.to_owned()), lvl.to_ascii_lowercase()),
                        None => (None, v.to_ascii_lowercase()),
                    };
                    if !LEVELS.contains(&level.as_str()) {
                        return Err(arg_err(
                            &v,
                            format!("log level must be one of {}", LEVELS.join(", ")),
                        ));
                    }
                    out.log_levels.push(LogLevel { logger, level });
                }
                "-e" | "--enclave" => out.enclave = Some(value(&arg)?),
                "--log-file-name" | "--log-config-file" => {
                    let v = value(&arg)?;
                    out.flags.push((arg, Some(v)));
                }
                s if SWITCHES.contains(&s) => out.flags.push((arg, None)),
                _ => return Err(arg_err(&arg, "unknown ROS argument")),
            }
        }
        Ok((out, rest))
    }

    fn remapped(&self, from: &str, node: &str) -> Option<&str> {
        self.remaps
            .iter()
            .rev()
            .find(|r| r.from == from && r.node.as_deref().is_none_or(|n| n == node))
            .map(|r| r.to.as_str())
    }

    /// The node name after `-r __node:=name` (or `__name`), else `default`.
    pub fn node_name(&self, default: &str) -> String {
        self.remapped("__node", default)
            .or_else(|| self.remapped("__name", default))
            .unwrap_or(default)
            .to_owned()
    }

    /// The namespace after `-r __ns:=/ns`, else `default`; always absolute.
    pub fn namespace(&self, default_node: &str, default: &str) -> String {
        let ns = self.remapped("__ns", default_node).unwrap_or(default);
        format!("/{}", ns.trim_matches('/'))
    }

    /// The fully qualified node name: `<namespace>/<name>` after remaps.
    pub fn fully_qualified_name(&self, default_node: &str, default_ns: &str) -> String {
        let ns = self.namespace(default_node, default_ns);
        let name = self.node_name(default_node);
        if ns == "/" {
            format!("/{name}")
        } else {
            format!("{ns}/{name}")
        }
    }

    /// The parameters the command line gives node `fqn` (whose plain name is `node`):
    /// each `--params-file` read and filtered by node pattern, and each `-p` (that names no
    /// other node), in command-line order. `tag` as in [`ParamSet::merge_tagged`].
    pub fn params_for(&self, fqn: &str, node: &str, tag: &str) -> Result<ParamSet, ParamError> {
        let mut set = ParamSet::new();
        for src in &self.params {
            match src {
                ParamSource::File(path) => {
                    set.merge_tagged(ParamFile::read(path)?.params_for(fqn), tag)
                }
                ParamSource::Override(o) => {
                    let applies = o
                        .node
                        .as_deref()
                        .is_none_or(|n| n == node || node_pattern_matches(n, fqn));
                    if applies {
                        let mut one = ParamSet::new();
                        one.insert(
                            o.name.clone(),
                            o.value.clone(),
                            Origin::CommandLine(o.arg.clone()),
                        );
                        set.merge_tagged(one, tag);
                    }
                }
            }
        }
        Ok(set)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<(RosArgs, Vec<String>), ParamError> {
        RosArgs::parse(args.iter().copied())
    }

    #[test]
    fn full_command_line() {
        let (ros, rest) = parse(&[
            "input.csv",
            "--ros-args",
            "-r",
            "__node:=risk2",
            "-r",
            "__ns:=/sim",
            "--remap",
            "chatter:=talk",
            "-p",
            "merge.threshold:=0.4",
            "--param",
            "names:=[a, b]",
            "--params-file",
            "a.yaml",
            "--log-level",
            "DEBUG",
            "--log-level",
            "rcl:=warn",
            "--enable-rosout-logs",
            "--",
            "--verbose",
        ])
        .expect("valid");
        assert_eq!(rest, ["input.csv", "--verbose"]);
        assert_eq!(ros.node_name("risk_assessment"), "risk2");
        assert_eq!(ros.namespace("risk_assessment", "/"), "/sim");
        assert_eq!(
            ros.fully_qualified_name("risk_assessment", "/"),
            "/sim/risk2"
        );
        assert_eq!(
            ros.remaps[2],
            Remap {
                node: None,
                from: "chatter".into(),
                to: "talk".into()
            }
        );
        assert_eq!(ros.params.len(), 3);
        match &ros.params[0] {
            ParamSource::Override(o) => {
                assert_eq!(o.name, "merge.threshold");
                assert_eq!(o.value, ParamValue::Double(0.4));
            }
            other => panic!("{other:?}"),
        }
        match &ros.params[1] {
            ParamSource::Override(o) => {
                assert_eq!(
                    o.value,
                    ParamValue::StringArray(vec!["a".into(), "b".into()])
                )
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(ros.params[2], ParamSource::File("a.yaml".into()));
        assert_eq!(
            ros.log_levels[0],
            LogLevel {
                logger: None,
                level: "debug".into()
            }
        );
        assert_eq!(ros.log_levels[1].logger.as_deref(), Some("rcl"));
        assert_eq!(ros.flags, [("--enable-rosout-logs".to_owned(), None)]);
    }

    #[test]
    fn defaults_without_ros_args() {
        let (ros, rest) = parse(&["a", "-p", "x:=1"]).expect("valid");
        assert_eq!(rest, ["a", "-p", "x:=1"]);
        assert_eq!(ros.fully_qualified_name("n", "/"), "/n");
        assert!(ros.params.is_empty());
    }

    #[test]
    fn node_prefixed_remaps_and_params() {
        let (ros, _) = parse(&[
            "--ros-args",
            "-r",
            "other:__node:=x",
            "-p",
            "other:a:=1",
            "-p",
            "b:=yes",
        ])
        .expect("valid");
        assert_eq!(ros.node_name("me"), "me");
        assert_eq!(ros.node_name("other"), "x");
        let set = ros.params_for("/me", "me", "family").expect("no files");
        assert!(set.get("a").is_none());
        assert_eq!(
            set.get("b").map(|p| &p.value),
            Some(&ParamValue::Bool(true))
        );
    }

    #[test]
    fn bad_arguments_are_named() {
        for (args, what) in [
            (&["--ros-args", "-p"][..], "needs a value"),
            (&["--ros-args", "-p", "novalue"][..], "name:=value"),
            (&["--ros-args", "-p", "x:="][..], "no value"),
            (&["--ros-args", "-p", "x:=[1, 2.5]"][..], "mixed types"),
            (&["--ros-args", "--bogus"][..], "unknown ROS argument"),
            (&["--ros-args", "--log-level", "loud"][..], "log level"),
        ] {
            let e = parse(args).expect_err(what).to_string();
            assert!(e.contains(what), "{e}");
        }
    }

    #[test]
    fn files_and_overrides_apply_in_order() {
        let dir = std::env::temp_dir().join(format!("riskmerge_params_{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("p.yaml");
        std::fs::write(&path, "/**:\n  ros__parameters:\n    a: 1\n    b: 2\n").expect("write");
        let p = path.display().to_string();
        let (ros, _) = parse(&[
            "--ros-args",
            "-p",
            "a:=10",
            "--params-file",
            &p,
            "-p",
            "b:=20",
        ])
        .expect("valid");
        let set = ros.params_for("/n", "n", "family").expect("readable");
        assert_eq!(
            set.get("a").map(|p| &p.value),
            Some(&ParamValue::Integer(1))
        );
        assert_eq!(
            set.get("b").map(|p| &p.value),
            Some(&ParamValue::Integer(20))
        );
        assert_eq!(
            set.origin("a"),
            Some(&Origin::File {
                file: p.clone(),
                line: 3
            })
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
