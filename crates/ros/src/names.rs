//! ROS 2 names: expansion of relative and private topic names, and `-r from:=to` remapping.
//!
//! Follows the ROS 2 design article "Topic and Service name mapping to DDS" and `rcl`'s remap
//! semantics: a name is expanded against the node's namespace (`chatter` -> `/ns/chatter`,
//! `~/state` -> `/ns/node/state`, `{node}` and `{ns}`/`{namespace}` substituted), then the
//! **first** rule whose expanded `from` equals it replaces it by the rule's expanded `to`.
//! Rules may be node-specific (`node:from:=to`); `__node:=` and `__ns:=` rename the node and
//! move it to another namespace, and topic rules are expanded with the final names.

use thiserror::Error;

/// A node name, namespace or topic name that ROS 2 does not accept.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("invalid ROS name {name:?}: {reason}")]
pub struct NameError {
    /// The name as given.
    pub name: String,
    /// Which rule it breaks.
    pub reason: String,
}

fn name_err(name: &str, reason: impl Into<String>) -> NameError {
    NameError {
        name: name.to_owned(),
        reason: reason.into(),
    }
}

/// Checks a node base name: `[A-Za-z_][A-Za-z0-9_]*`.
pub fn validate_node_name(name: &str) -> Result<(), NameError> {
    let mut chars = name.chars();
    match chars.next() {
        None => return Err(name_err(name, "node name is empty")),
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        Some(c) => {
            return Err(name_err(
                name,
                format!("node name must not start with {c:?}"),
            ));
        }
    }
    if let Some(c) = chars.find(|c| !(c.is_ascii_alphanumeric() || *c == '_')) {
        return Err(name_err(
            name,
            format!("character {c:?} is not allowed in a node name"),
        ));
    }
    Ok(())
}

/// Normalises a node namespace: `""` -> `"/"`, `"ns"` -> `"/ns"`, a trailing `/` is dropped.
pub fn normalize_namespace(namespace: &str) -> Result<String, NameError> {
    let trimmed = namespace.trim_end_matches('/');
    if trimmed.is_empty() {
        return Ok("/".to_owned());
    }
    let ns = if trimmed.starts_with('/') {
        trimmed.to_owned()
    } else {
        format!("/{trimmed}")
    };
    validate_fully_qualified(&ns).map_err(|e| name_err(namespace, e.reason))?;
    Ok(ns)
}

/// Checks a fully qualified name (`/a/b`): absolute, tokens of `[A-Za-z0-9_]` not starting
/// with a digit, no empty tokens, no trailing slash.
pub fn validate_fully_qualified(name: &str) -> Result<(), NameError> {
    let Some(rest) = name.strip_prefix('/') else {
        return Err(name_err(name, "a fully qualified name must start with '/'"));
    };
    if rest.is_empty() {
        return Err(name_err(name, "name is only '/'"));
    }
    for token in rest.split('/') {
        let Some(first) = token.chars().next() else {
            return Err(name_err(name, "empty token ('//' or trailing '/')"));
        };
        if first.is_ascii_digit() {
            return Err(name_err(
                name,
                format!("token {token:?} starts with a digit"),
            ));
        }
        if let Some(c) = token
            .chars()
            .find(|c| !(c.is_ascii_alphanumeric() || *c == '_'))
        {
            return Err(name_err(name, format!("character {c:?} is not allowed")));
        }
    }
    Ok(())
}

/// Expands a topic name against a node's `namespace` (normalised, absolute) and base `node`.
pub fn expand_topic_name(name: &str, namespace: &str, node: &str) -> Result<String, NameError> {
    if name.is_empty() {
        return Err(name_err(name, "topic name is empty"));
    }
    let ns_prefix = if namespace == "/" { "" } else { namespace };
    let substituted = substitute(name, namespace, node)?;
    let expanded = if let Some(rest) = substituted.strip_prefix('~') {
        match rest {
            "" => format!("{ns_prefix}/{node}"),
            r if r.starts_with('/') => format!("{ns_prefix}/{node}{r}"),
            _ => return Err(name_err(name, "'~' must be followed by '/'")),
        }
    } else if substituted.starts_with('/') {
        substituted
    } else {
        format!("{ns_prefix}/{substituted}")
    };
    if expanded.contains('~') {
        return Err(name_err(name, "'~' is only allowed at the start"));
    }
    validate_fully_qualified(&expanded).map_err(|e| name_err(name, e.reason))?;
    Ok(expanded)
}

fn substitute(name: &str, namespace: &str, node: &str) -> Result<String, NameError> {
    let mut out = String::with_capacity(name.len());
    let mut rest = name;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let Some(close) = after.find('}') else {
            return Err(name_err(name, "unbalanced '{'"));
        };
        match &after[..close] {
            "node" => out.push_str(node),
            "ns" | "namespace" => out.push_str(if namespace == "/" { "" } else { namespace }),
            other => return Err(name_err(name, format!("unknown substitution {{{other}}}"))),
        }
        rest = &after[close + 1..];
    }
    if rest.contains('}') {
        return Err(name_err(name, "unbalanced '}'"));
    }
    out.push_str(rest);
    Ok(out)
}

/// One `--ros-args -r [node:]from:=to` rule, as given on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RemapRule {
    /// Only applies to the node with this base name, when set.
    pub node: Option<String>,
    /// Name to match (`__node` and `__ns` rename the node itself).
    pub from: String,
    /// Replacement name.
    pub to: String,
}

impl RemapRule {
    /// A rule for every node.
    pub fn new(from: impl Into<String>, to: impl Into<String>) -> Self {
        Self {
            node: None,
            from: from.into(),
            to: to.into(),
        }
    }
}

impl From<&riskmerge_params::Remap> for RemapRule {
    fn from(r: &riskmerge_params::Remap) -> Self {
        Self {
            node: r.node.clone(),
            from: r.from.clone(),
            to: r.to.clone(),
        }
    }
}

/// The `-r` rules of a parsed `--ros-args` command line, in order.
pub fn remap_rules(args: &riskmerge_params::RosArgs) -> Vec<RemapRule> {
    args.remaps.iter().map(RemapRule::from).collect()
}

/// The remapping in effect for one node: its final name and namespace and the topic rules.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remapper {
    node: String,
    namespace: String,
    topic_rules: Vec<(String, String)>,
}

impl Remapper {
    /// Applies `__node`/`__ns` rules, then expands the topic rules that apply to this node.
    pub fn new(rules: &[RemapRule], node: &str, namespace: &str) -> Result<Self, NameError> {
        let applies = |r: &&RemapRule| r.node.as_deref().is_none_or(|n| n == node);
        let mine: Vec<&RemapRule> = rules.iter().filter(applies).collect();
        let final_node = mine
            .iter()
            .find(|r| r.from == "__node" || r.from == "__name")
            .map_or(node, |r| r.to.as_str());
        validate_node_name(final_node)?;
        let final_ns = match mine.iter().find(|r| r.from == "__ns") {
            Some(r) => normalize_namespace(&r.to)?,
            None => normalize_namespace(namespace)?,
        };
        let mut topic_rules = Vec::new();
        for r in mine
            .iter()
            .filter(|r| !matches!(r.from.as_str(), "__node" | "__name" | "__ns"))
        {
            let from = expand_topic_name(&r.from, &final_ns, final_node)?;
            let to = expand_topic_name(&r.to, &final_ns, final_node)?;
            topic_rules.push((from, to));
        }
        Ok(Self {
            node: final_node.to_owned(),
            namespace: final_ns,
            topic_rules,
        })
    }

    /// The node's base name after `__node:=`.
    pub fn node_name(&self) -> &str {
        &self.node
    }

    /// The node's namespace after `__ns:=` (absolute, no trailing slash except `/`).
    pub fn namespace(&self) -> &str {
        &self.namespace
    }

    /// `/ns/node`.
    pub fn fully_qualified_node_name(&self) -> String {
        if self.namespace == "/" {
            format!("/{}", self.node)
        } else {
            format!("{}/{}", self.namespace, self.node)
        }
    }

    /// Expands `topic` and applies the first matching rule.
    pub fn resolve(&self, topic: &str) -> Result<String, NameError> {
        let expanded = expand_topic_name(topic, &self.namespace, &self.node)?;
        Ok(self
            .topic_rules
            .iter()
            .find(|(from, _)| *from == expanded)
            .map_or(expanded, |(_, to)| to.clone()))
    }
}

/// DDS topic name of a fully qualified ROS topic name (`/a/b` -> `rt/a/b`).
pub fn dds_topic_name(fully_qualified: &str) -> String {
    format!("rt{fully_qualified}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expansion_follows_the_design_article() {
        let cases = [
            ("chatter", "/", "talker", "/chatter"),
            ("chatter", "/robot", "talker", "/robot/chatter"),
            ("/clock", "/robot", "talker", "/clock"),
            ("~", "/robot", "talker", "/robot/talker"),
            ("~/state", "/robot", "talker", "/robot/talker/state"),
            ("~/state", "/", "talker", "/talker/state"),
            ("{node}/out", "/a/b", "n1", "/a/b/n1/out"),
            ("{ns}/y", "/a", "n", "/a/y"),
            ("{namespace}/y", "/", "n", "/y"),
            ("risk/merge", "/", "r", "/risk/merge"),
        ];
        for (name, ns, node, want) in cases {
            assert_eq!(
                expand_topic_name(name, ns, node).unwrap(),
                want,
                "{name} in {ns}"
            );
        }
    }

    #[test]
    fn invalid_names_are_rejected_with_the_name() {
        for bad in [
            "", "a//b", "a/", "1abc", "/a/2b", "a-b", "~x", "a~b", "{bad}", "{node",
        ] {
            let err = expand_topic_name(bad, "/", "n").unwrap_err();
            assert_eq!(err.name, bad);
        }
        assert!(validate_node_name("9lives").is_err());
        assert!(validate_node_name("sim-bridge").is_err());
        assert!(validate_node_name("sim_bridge").is_ok());
    }

    #[test]
    fn namespaces_are_normalised() {
        assert_eq!(normalize_namespace("").unwrap(), "/");
        assert_eq!(normalize_namespace("/").unwrap(), "/");
        assert_eq!(normalize_namespace("robot").unwrap(), "/robot");
        assert_eq!(normalize_namespace("/a/b/").unwrap(), "/a/b");
        assert!(normalize_namespace("/a b").is_err());
    }

    #[test]
    fn first_matching_rule_wins_and_relative_rules_expand_in_namespace() {
        let rules = [
            RemapRule::new("/risk/merge", "/risk/merge_v2"),
            RemapRule::new("/risk/merge", "/never"),
            RemapRule::new("cmd", "/control/command"),
            RemapRule::new("~/state", "/planner_state"),
        ];
        let r = Remapper::new(&rules, "planner", "/av").unwrap();
        assert_eq!(r.resolve("/risk/merge").unwrap(), "/risk/merge_v2");
        assert_eq!(r.resolve("risk/merge").unwrap(), "/av/risk/merge");
        assert_eq!(r.resolve("cmd").unwrap(), "/control/command");
        assert_eq!(r.resolve("/cmd").unwrap(), "/cmd");
        assert_eq!(r.resolve("~/state").unwrap(), "/planner_state");
        assert_eq!(r.resolve("/clock").unwrap(), "/clock");
    }

    #[test]
    fn node_specific_rules_and_renames() {
        let rules = [
            RemapRule {
                node: Some("controller".to_owned()),
                from: "/clock".to_owned(),
                to: "/sim/clock".to_owned(),
            },
            RemapRule {
                node: Some("planner".to_owned()),
                from: "__node".to_owned(),
                to: "planner2".to_owned(),
            },
            RemapRule::new("__ns", "/fleet"),
            RemapRule::new("~/out", "/shared_out"),
        ];
        let c = Remapper::new(&rules, "controller", "/").unwrap();
        assert_eq!(c.resolve("/clock").unwrap(), "/sim/clock");
        assert_eq!(c.namespace(), "/fleet");
        assert_eq!(c.fully_qualified_node_name(), "/fleet/controller");
        let p = Remapper::new(&rules, "planner", "/").unwrap();
        assert_eq!(p.resolve("/clock").unwrap(), "/clock");
        assert_eq!(p.node_name(), "planner2");
        assert_eq!(p.fully_qualified_node_name(), "/fleet/planner2");
        assert_eq!(p.resolve("~/out").unwrap(), "/shared_out");
        assert_eq!(p.resolve("~/in").unwrap(), "/fleet/planner2/in");
    }

    #[test]
    fn bad_rules_are_errors() {
        assert!(Remapper::new(&[RemapRule::new("a//b", "/c")], "n", "/").is_err());
        assert!(Remapper::new(&[RemapRule::new("__node", "1x")], "n", "/").is_err());
        assert!(Remapper::new(&[], "n", "/bad ns").is_err());
    }

    #[test]
    fn rules_come_from_ros_args() {
        let (args, rest) = riskmerge_params::RosArgs::parse([
            "--count",
            "3",
            "--ros-args",
            "-r",
            "/risk/merge:=/x/merge",
            "-r",
            "talker:__ns:=/t",
        ])
        .unwrap();
        assert_eq!(rest, ["--count", "3"]);
        let rules = remap_rules(&args);
        assert_eq!(rules[0], RemapRule::new("/risk/merge", "/x/merge"));
        let r = Remapper::new(&rules, "talker", "/").unwrap();
        assert_eq!(r.namespace(), "/t");
        assert_eq!(r.resolve("/risk/merge").unwrap(), "/x/merge");
        let other = Remapper::new(&rules, "listener", "/").unwrap();
        assert_eq!(other.namespace(), "/");
    }

    #[test]
    fn dds_names_have_the_rt_prefix() {
        assert_eq!(dds_topic_name("/risk/merge"), "rt/risk/merge");
    }
}
