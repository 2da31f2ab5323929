//! The bodies of the `cargo fuzz` targets of `fuzz/` (one module per target, each with
//! `pub fn run(data: &[u8])`, which panics when a checked property fails).
//!
//! The fuzz package (`fuzz/`, nightly + libFuzzer) only wraps these functions, so that the
//! committed seeds `fuzz/corpus/<target>/*` and every crash input kept in
//! `fuzz/artifacts/<target>/*` replay on the stable toolchain as an ordinary test
//! (`tests/replay.rs`, part of `cargo test --workspace`): a fixed crash stays fixed.
#![warn(missing_docs)]

pub mod cdr_decode;
pub mod mcap_reader;
pub mod msg_parse;
pub mod node_inputs;
pub mod param_file;
pub mod risk_csv;
pub mod ros_args;
pub mod traci_codec;

/// A target's body: it takes the fuzzer's bytes and panics only on a bug.
pub type Body = fn(&[u8]);

/// Every target: its name (the directory under `fuzz/corpus` and `fuzz/artifacts`) and body.
pub const TARGETS: [(&str, Body); 8] = [
    ("cdr_decode", cdr_decode::run),
    ("mcap_reader", mcap_reader::run),
    ("msg_parse", msg_parse::run),
    ("node_inputs", node_inputs::run),
    ("param_file", param_file::run),
    ("risk_csv", risk_csv::run),
    ("ros_args", ros_args::run),
    ("traci_codec", traci_codec::run),
];
