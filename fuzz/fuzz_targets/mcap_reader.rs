//! `mcap_reader`: the body is `riskmerge_fuzzing::mcap_reader::run` (see that module), shared with the
//! stable corpus replay test `crates/fuzzing/tests/replay.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| riskmerge_fuzzing::mcap_reader::run(data));
