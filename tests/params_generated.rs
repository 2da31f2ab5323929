//! The drift test of the generated parameter documentation: every committed
//! `config/*.param.yaml`, `<crate>/schema/*.schema.json` and README parameter table must be
//! exactly what `riskmerge params gen` writes from the config types (one source per
//! default). On failure it names each stale file and the command that regenerates them.

use std::process::Command;

#[test]
fn committed_parameter_files_schemas_and_tables_are_generated() {
    let out = Command::new(env!("CARGO_BIN_EXE_riskmerge"))
        .args(["params", "check", "--root", env!("CARGO_MANIFEST_DIR")])
        .output()
        .expect("riskmerge runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "generated parameter files drifted:\n{stderr}"
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("generated files up to date"), "{stdout}");
}

#[test]
fn a_hand_edited_default_is_reported_with_the_regenerate_command() {
    // A copy of the tree's generated files with one default edited by hand.
    let root = std::env::temp_dir().join(format!("riskmerge_params_drift_{}", std::process::id()));
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let gen_out = Command::new(env!("CARGO_BIN_EXE_riskmerge"))
        .args(["params", "gen", "--root"])
        .arg(&root)
        .output()
        .expect("riskmerge runs");
    // gen needs the READMEs (it replaces their tables): it must say which one is missing.
    assert!(!gen_out.status.success());
    let msg = String::from_utf8_lossy(&gen_out.stderr);
    assert!(msg.contains("README.md"), "{msg}");
    for readme in [
        "nodes/risk_assessment/README.md",
        "nodes/planner/README.md",
        "nodes/control/README.md",
        "nodes/perception/README.md",
        "nodes/autoware_adapter/README.md",
        "crates/sensors/README.md",
        "nodes/sim_bridge/README.md",
        "nodes/recorder/README.md",
        "nodes/live_view/README.md",
        "nodes/suite/README.md",
        "crates/map/README.md",
    ] {
        let to = root.join(readme);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(src.join(readme), &to).unwrap();
    }
    let run = |cmd: &str| {
        Command::new(env!("CARGO_BIN_EXE_riskmerge"))
            .args(["params", cmd, "--root"])
            .arg(&root)
            .output()
            .expect("riskmerge runs")
    };
    assert!(run("gen").status.success());
    assert!(run("check").status.success());
    let file = root.join("config/planner.param.yaml");
    let text = std::fs::read_to_string(&file).unwrap();
    let edited = text.replacen("risk_threshold: 0.4\n", "risk_threshold: 0.45\n", 1);
    assert_ne!(edited, text, "the planner file holds risk_threshold: 0.4");
    std::fs::write(&file, edited).unwrap();
    let out = run("check");
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(msg.contains("config/planner.param.yaml:"), "{msg}");
    assert!(msg.contains("cargo run --quiet -- params gen"), "{msg}");
    std::fs::remove_dir_all(&root).unwrap();
}
