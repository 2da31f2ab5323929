//! ROS 2 parameter files (YAML) and `--ros-args` command lines, with errors that name the
//! file, the key and the allowed range.
//!
//! The problem: every riskmerge node reads its parameters the way a ROS 2 node does — from
//! parameter files (`node_name:` or `/**:` → `ros__parameters:` → nested maps whose keys
//! become dotted names such as `merge.lead.intercept`), merged in order, then `-p
//! name:=value` overrides from the command line — and turns them into one typed config
//! struct. A mistake in any of them must be reported with the file and line, the full key,
//! and for a range error the allowed range and the value found.
//!
//! Pieces, one concept per module:
//! - [`ParamValue`] / [`Origin`] / [`ParamSet`]: typed values, where each came from, and a
//!   flat set of dotted names with per-key merging ([`ParamSet::merge`]).
//! - [`ParamFile`]: parse a parameter file and select the entries that match a node's
//!   fully qualified name (`/**`, `*`, `/ns/node`, nested namespace maps).
//! - [`RosArgs`]: parse a `--ros-args ... --` command line (remaps, `-p`, `--params-file`,
//!   `--log-level`, `__node`, `__ns`).
//! - [`NodeConfig`], [`from_params`], [`Checker`]: deserialize a node's set into its typed
//!   config with serde (unknown keys are errors when the struct says
//!   `deny_unknown_fields`) and validate ranges.
//! - [`to_param_yaml`]: write a typed config back as parameter-file YAML that round-trips.
//! - [`doc`]: from one config type (serde + `schemars::JsonSchema` doc comments + its
//!   `validate` ranges), generate the shipped parameter file, the JSON schema and the README
//!   parameter table, and check the committed copies ([`doc::REGENERATE`]).
//!
//! One rule for defaults: a node's Rust `Default` is the single source of its defaults.
//! Every node loads them as its first layer ([`default_param_text`]); the shipped
//! `config/<node>.param.yaml`, `schema/<node>.schema.json` and README table are generated
//! from it and a test fails when a committed copy drifts.
//!
//! Merging rule (as rcl): sources are applied in order and a later value replaces an
//! earlier one key by key. [`ParamSet::merge_tagged`] additionally replaces a whole group
//! when the later source sets the group's tag key (used for distributions whose `family`
//! changes the parameters that exist).
#![warn(missing_docs)]

mod config;
mod de;
pub mod doc;
mod error;
mod file;
mod rosargs;
mod scope;
mod ser;
mod set;
mod validate;
mod value;
mod yaml;

pub use config::{
    NodeConfig, default_param_text, defaults_name, from_param_text, from_params, load_node_config,
};
pub use error::ParamError;
pub use file::{NodeEntry, ParamFile, node_pattern_matches};
pub use rosargs::{LogLevel, ParamOverride, ParamSource, Remap, RosArgs};
pub use scope::Scope;
pub use ser::to_param_yaml;
pub use set::{Param, ParamSet};
pub use validate::{Allowed, Checker, Noted, Range, Violation};
pub use value::{Origin, ParamValue};
