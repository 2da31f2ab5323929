//! The `.msg` parser and generator used by the build (`riskmerge_msggen`).
//!
//! Input: UTF-8 text of a `.msg` file of `fuzz_pkg/msg/Fuzz` (non-UTF-8 input is lossily
//! converted). Checked: parsing never panics; a parsed message, alone or with a copy of
//! `std_msgs/Header` and `builtin_interfaces/Time` it may refer to, resolves or reports an
//! error, and when it resolves its schema text, RIHS01 hash and Rust code are produced
//! without panicking.

use std::path::Path;

use riskmerge_msggen::{
    MessageSet, TypeRef, generate_rust, parse_message, rihs01, ros2msg_text, type_description_json,
};

const TIME: &str = "int32 sec\nuint32 nanosec\n";
const HEADER: &str = "builtin_interfaces/Time stamp\nstring frame_id\n";

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let path = Path::new("fuzz_pkg/msg/Fuzz.msg");
    let Ok(spec) = parse_message("fuzz_pkg", "Fuzz", &text, path) else {
        return;
    };
    let mut set = MessageSet::new();
    let std = [
        ("builtin_interfaces", "Time", TIME),
        ("std_msgs", "Header", HEADER),
    ];
    for (pkg, name, text) in std {
        if set.add_text(pkg, name, text, Path::new("std.msg")).is_err() {
            panic!("{pkg}/{name}: the fixed dependency does not parse");
        }
    }
    if set.add(spec).is_err() || set.resolve().is_err() {
        return;
    }
    let ty = TypeRef::new("fuzz_pkg", "Fuzz");
    assert!(
        ros2msg_text(&set, &ty).is_some(),
        "resolved type has no schema"
    );
    assert!(rihs01(&set, &ty).is_some(), "resolved type has no hash");
    assert!(type_description_json(&set, &ty).is_some());
    let _ = generate_rust(&set);
}
