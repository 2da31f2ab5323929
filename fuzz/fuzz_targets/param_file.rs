//! `param_file`: the body is `riskmerge_fuzzing::param_file::run` (see that module), shared with the
//! stable corpus replay test `crates/fuzzing/tests/replay.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| riskmerge_fuzzing::param_file::run(data));
