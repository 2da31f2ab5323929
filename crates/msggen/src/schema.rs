//! The `ros2msg` schema text that rosbag2 stores in MCAP files.
//!
//! Same algorithm as rosbag2's `LocalMessageDefinitionSource::get_full_text`: the main
//! `.msg` file verbatim, then for each dependency not yet written (depth first, each file's
//! dependencies in sorted order of their spelling `pkg/Type`) a newline, a line of 80 `=`, a
//! line `MSG: pkg/Type` and that file's text verbatim.

use std::collections::{BTreeMap, HashSet};

use crate::ast::{BaseType, TypeRef};
use crate::set::MessageSet;

/// The 80-character delimiter line (without newline).
pub const DELIMITER: &str =
    "================================================================================";

/// The full `ros2msg` text of `ty` with its dependency blocks; `None` if `ty` is unknown or a
/// dependency is missing (call [`MessageSet::resolve`] first).
pub fn ros2msg_text(set: &MessageSet, ty: &TypeRef) -> Option<String> {
    let mut seen = HashSet::new();
    append(set, ty, &mut seen)
}

fn append(set: &MessageSet, ty: &TypeRef, seen: &mut HashSet<String>) -> Option<String> {
    let spec = set.get(ty)?;
    let mut out = spec.text.clone();
    // rosbag2 keys dependencies by their spelling; ours is always `pkg/Type`.
    let deps: BTreeMap<&str, &TypeRef> = spec
        .fields
        .iter()
        .filter_map(|f| match &f.ty.base {
            BaseType::Nested { target, spelled } => Some((spelled.as_str(), target)),
            BaseType::Primitive(_) => None,
        })
        .collect();
    for (spelled, target) in deps {
        if seen.insert(spelled.to_string()) {
            out.push('\n');
            out.push_str(DELIMITER);
            out.push_str("\nMSG: ");
            out.push_str(spelled);
            out.push('\n');
            out.push_str(&append(set, target, seen)?);
        }
    }
    Some(out)
}
