//! The TraCI client reading what "SUMO" sends: message framing, status records, typed
//! values (nested compounds, string lists), subscription results.
//!
//! Input: byte 0 picks the client call (get version, a batch + simulation step, get a
//! vehicle variable, subscribe, or one typed value decoded directly); the rest is SUMO's
//! answer stream. Checked: no panic, no allocation from a length or count field (the
//! message cap, counts bounded by the bytes left, a nesting-depth limit); a typed value that
//! decodes re-encodes to exactly its bytes. The body is
//! `riskmerge_sim_bridge::sumo::traci::fuzz_answers` (it needs the crate's private codec).

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    riskmerge_sim_bridge::sumo::traci::fuzz_answers(data);
}
