//! Typed node configs: deserialize a node's parameter set, then validate it.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::de::{DeError, DeKind, NodeDe, Tree};
use crate::error::ParamError;
use crate::file::ParamFile;
use crate::rosargs::ParamOverride;
use crate::set::ParamSet;
use crate::validate::Checker;
use crate::value::Origin;

/// A node's typed configuration (one struct per node, `deny_unknown_fields`).
pub trait NodeConfig: DeserializeOwned + Serialize {
    /// The node name its parameter file uses (`risk_assessment`).
    const NODE_NAME: &'static str;
    /// The tag key of groups that a later source replaces as a whole
    /// ([`ParamSet::merge_tagged`]).
    const TAG_KEY: &'static str = "family";
    /// Check value ranges, recording violations under full dotted keys.
    fn validate(&self, check: &mut Checker);
}

fn origin_text(set: &ParamSet, key: &str) -> String {
    if let Some(o) = set.origin(key) {
        return o.to_string();
    }
    let dotted = format!("{key}.");
    set.iter()
        .find(|(k, _)| k.starts_with(&dotted))
        .map(|(_, p)| p.origin.to_string())
        .unwrap_or_else(|| "<unknown origin>".to_owned())
}

fn first_origin_under(set: &ParamSet, key: &str) -> Option<Origin> {
    if let Some(o) = set.origin(key) {
        return Some(o.clone());
    }
    let dotted = format!("{key}.");
    set.iter()
        .find(|(k, _)| k.starts_with(&dotted))
        .map(|(_, p)| p.origin.clone())
}

fn convert(e: DeError, set: &ParamSet, node: &str) -> ParamError {
    let key = e.key.unwrap_or_default();
    let node = node.to_owned();
    match e.kind {
        DeKind::Missing(_) => {
            let group = key.rsplit_once('.').map(|(g, _)| g).unwrap_or("");
            let near = match (group.is_empty(), first_origin_under(set, group)) {
                (false, Some(o)) => format!(" (its group `{group}` is set at {o})"),
                _ => String::new(),
            };
            ParamError::Missing { key, node, near }
        }
        DeKind::Unknown(_) => match first_origin_under(set, &key) {
            Some(origin) => ParamError::Unknown {
                key,
                origin,
                node,
                hint: e.msg,
            },
            None => ParamError::Invalid {
                origin: origin_text(set, &key),
                key,
                node,
                msg: format!("unknown parameter{}", e.msg),
            },
        },
        DeKind::Custom | DeKind::Conflict => ParamError::Invalid {
            origin: origin_text(set, &key),
            key,
            node,
            msg: e.msg,
        },
    }
}

/// Deserialize a node's parameter set into its config and validate it. Errors name the
/// key and where it was set (file:line or the command-line argument).
pub fn from_params<C: NodeConfig>(set: &ParamSet) -> Result<C, ParamError> {
    let node = C::NODE_NAME;
    let tree = Tree::build(set).map_err(|e| convert(e, set, node))?;
    let config = C::deserialize(NodeDe {
        path: String::new(),
        node: &tree,
    })
    .map_err(|e| convert(e, set, node))?;
    let mut check = Checker::new();
    config.validate(&mut check);
    match check.into_violations().into_iter().next() {
        None => Ok(config),
        Some(v) => Err(ParamError::OutOfRange {
            origin: origin_text(set, &v.key),
            key: v.key,
            node: node.to_owned(),
            value: v.value,
            allowed: v.allowed,
        }),
    }
}

/// Parse one complete parameter file's text (`name` names it in messages) and read the
/// entries for `/<C::NODE_NAME>` into the config.
pub fn from_param_text<C: NodeConfig>(text: &str, name: &str) -> Result<C, ParamError> {
    let set = ParamFile::parse(text, name)?.params_for(&format!("/{}", C::NODE_NAME));
    from_params(&set)
}

/// The name under which [`default_param_text`] is reported in messages (`<defaults of
/// risk_assessment>`): a value that no file or `-p` changed comes from there.
pub fn defaults_name<C: NodeConfig>() -> String {
    format!("<defaults of {}>", C::NODE_NAME)
}

/// The shipped defaults of a node as parameter-file text, written from `C::default()`:
/// every node's first parameter layer (the one rule: the Rust `Default` is the single
/// source; `config/<node>.param.yaml` is generated from it).
pub fn default_param_text<C: NodeConfig + Default>() -> Result<String, ParamError> {
    crate::ser::to_param_yaml(C::NODE_NAME, &C::default())
}

/// Load a node's config the usual way: `defaults` (the text and name of the shipped
/// parameter file, if any), then each file in order, then the overrides that name no
/// other node; each layer replaces the earlier values key by key (tagged groups whole),
/// and only the entries matching `/<NODE_NAME>` are used. Returns the config and the
/// merged parameter set (for reporting where each value came from).
pub fn load_node_config<C: NodeConfig, P: AsRef<Path>>(
    defaults: Option<(&str, &str)>,
    files: &[P],
    overrides: &[ParamOverride],
) -> Result<(C, ParamSet), ParamError> {
    let fqn = format!("/{}", C::NODE_NAME);
    let mut set = ParamSet::new();
    if let Some((text, name)) = defaults {
        set.merge(ParamFile::parse(text, name)?.params_for(&fqn));
    }
    for f in files {
        set.merge_tagged(ParamFile::read(f)?.params_for(&fqn), C::TAG_KEY);
    }
    for o in overrides {
        if o.node.as_deref().is_none_or(|n| n == C::NODE_NAME) {
            let mut one = ParamSet::new();
            one.insert(
                o.name.clone(),
                o.value.clone(),
                Origin::CommandLine(o.arg.clone()),
            );
            set.merge_tagged(one, C::TAG_KEY);
        }
    }
    let config = from_params(&set)?;
    Ok((config, set))
}
