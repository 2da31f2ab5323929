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
//!
//! Merging rule (as rcl): sources are applied in order and a later value replaces an
//! earlier one key by key. [`ParamSet::merge_tagged`] additionally replaces a whole group
//! when the later source sets the group's tag key (used for distributions whose `family`
//! changes the parameters that exist).
#![warn(missing_docs)]

mod config;
mod de;
mod error;
mod file;
mod rosargs;
mod ser;
mod set;
mod validate;
mod value;
mod yaml;

pub use config::{NodeConfig, from_params, load_node_config};
pub use error::ParamError;
pub use file::{NodeEntry, ParamFile, node_pattern_matches};
pub use rosargs::{LogLevel, ParamOverride, ParamSource, Remap, RosArgs};
pub use ser::to_param_yaml;
pub use set::{Param, ParamSet};
pub use validate::{Checker, Range, Violation};
pub use value::{Origin, ParamValue};
