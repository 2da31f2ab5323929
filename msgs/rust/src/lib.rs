//! Rust types for the riskmerge ROS 2 messages, generated at build time from the `.msg` files.
//!
//! The suite's nodes talk ROS 2 over DDS (via ros2-client) and record MCAP bags, so every
//! message needs a serde type whose CDR bytes equal ROS 2's, its `ros2msg` schema text and its
//! RIHS01 type hash. `build.rs` runs `riskmerge_msggen` on `msgs/msg/*.msg` (package
//! `riskmerge_msgs`) and on the copies of the standard packages in `msgs/std/<pkg>/msg`, and
//! generates one module per package: `riskmerge_msgs::<pkg>::msg::<Type>`, e.g.
//! [`std_msgs::msg::Header`], [`rosgraph_msgs::msg::Clock`],
//! [`riskmerge_msgs::msg::MergeRisk`]. Constants of a `.msg` file are associated constants
//! (`SideRisk::SIDE_LAG`); `Default` gives the ROS defaults (zeros, empty, `.msg` defaults).
//!
//! Every type implements [`RosMessage`] (names, schema, hash); [`to_cdr`] / [`from_cdr`] encode
//! and decode with the 4-byte encapsulation header (XCDR1, little endian), using the same
//! `cdr-encoding` version as rustdds, so the bytes are those ros2-client puts on the wire.
//! [`all_types`] lists every type for recorders and tests. [`time`] is the one seconds ↔
//! `builtin_interfaces/Time` conversion. With the `ros2` feature each type
//! also implements `ros2_client::Message`.

#![warn(missing_docs)]

mod cdr;
pub mod checks;
mod registry;
pub mod samples;
mod support;
pub mod time;

pub use cdr::{CDR_BE_HEADER, CDR_LE_HEADER, CdrError, from_cdr, to_cdr, try_to_cdr};
pub use registry::{TypeInfo, TypeVisitor, all_types, find_type};

/// What every generated message type provides.
pub trait RosMessage:
    serde::Serialize
    + serde::de::DeserializeOwned
    + Clone
    + std::fmt::Debug
    + PartialEq
    + Default
    + Send
    + Sync
    + 'static
{
    /// ROS 2 name, `pkg/msg/Type` (as in `ros2 topic info`, MCAP schema names).
    const TYPE_NAME: &'static str;
    /// DDS type name, `pkg::msg::dds_::Type_` (what ROS 2 middlewares register).
    const DDS_TYPE_NAME: &'static str;
    /// `ros2msg` schema text with dependency blocks, as rosbag2 writes into MCAP.
    const SCHEMA_TEXT: &'static str;
    /// RIHS01 type-description hash, `RIHS01_<64 hex digits>`.
    const TYPE_HASH: &'static str;
    /// Package name, e.g. `std_msgs`.
    fn package() -> &'static str;
    /// Type name without package, e.g. `Header`.
    fn name() -> &'static str;
}

include!(concat!(env!("OUT_DIR"), "/riskmerge_msgs_generated.rs"));

/// Test-only message types generated from `msgs/rust/testdata` (bounded strings and
/// sequences, defaults, an empty message, long arrays, keyword field names), with copies of
/// the standard types they use. Not listed by [`all_types`]; for the crate's own tests and
/// the rosbags cross-check only.
#[doc(hidden)]
pub mod test_types {
    include!(concat!(
        env!("OUT_DIR"),
        "/riskmerge_test_types_generated.rs"
    ));

    /// The test-only types, like [`crate::all_types`].
    pub fn all_types() -> &'static [crate::TypeInfo] {
        ALL_TYPES
    }
}
