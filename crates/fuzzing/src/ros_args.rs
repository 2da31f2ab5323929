//! The `--ros-args` command-line parser (`riskmerge_params::RosArgs`, `-p` overrides).
//!
//! Input: the command line, arguments separated by NUL bytes (lossily UTF-8). Checked:
//! parsing never panics; node name, namespace and fully qualified name are derived; the
//! `-p` overrides are collected for the node (when no `--params-file` is given: the fuzzer
//! must not read arbitrary files); every `-p` value parsed alone gives the same value.

use riskmerge_params::{ParamOverride, ParamSource, RosArgs};

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let args: Vec<&str> = text.split('\0').collect();
    let Ok((ros, rest)) = RosArgs::parse(args.iter().copied()) else {
        return;
    };
    assert!(rest.len() <= args.len());
    let fqn = ros.fully_qualified_name("risk_assessment", "/");
    assert!(fqn.starts_with('/'), "fully qualified name {fqn:?}");
    let name = ros.node_name("risk_assessment");
    let ns = ros.namespace("risk_assessment", "/");
    assert!(ns.starts_with('/'), "namespace {ns:?}");
    let mut files = false;
    for src in &ros.params {
        match src {
            ParamSource::File(_) => files = true,
            ParamSource::Override(o) => match ParamOverride::parse(&o.arg) {
                Ok(again) => assert_eq!(
                    format!("{again:?}"),
                    format!("{o:?}"),
                    "-p {} parsed twice differs",
                    o.arg
                ),
                Err(e) => panic!("-p {} parsed once but not again: {e}", o.arg),
            },
        }
    }
    if !files {
        let _ = ros.params_for(&fqn, &name, "family");
    }
}
