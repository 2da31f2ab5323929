//! Every `riskmerge` subcommand's `--help` says what it needs (#20 item 5): its inputs, the
//! files or executables it reads, or that it needs nothing more.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_riskmerge");

const SUBCOMMANDS: &[&[&str]] = &[
    &["run"],
    &["experiment"],
    &["soak"],
    &["gaps"],
    &["risk", "ttc"],
    &["risk", "prior"],
    &["risk", "posterior"],
    &["fit", "logit"],
    &["fit", "glmm"],
    &["fit", "gaps"],
    &["bag", "info"],
    &["bag", "play"],
    &["bag", "export"],
    &["bag", "recover"],
    &["bag", "rerisk"],
    &["params", "gen"],
    &["params", "check"],
    &["topic", "list"],
    &["topic", "echo"],
    &["topic", "hz"],
];

/// The subcommand names `riskmerge [GROUP] --help` lists under `Commands:` (no `help`).
fn listed(group: &[&str]) -> Vec<String> {
    let out = Command::new(BIN)
        .args(group)
        .arg("--help")
        .output()
        .expect("riskmerge runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .filter(|n| n != "help")
        .collect()
}

#[test]
fn the_list_is_every_subcommand() {
    let mut all = Vec::new();
    for top in listed(&[]) {
        let subs = listed(&[top.as_str()]);
        if subs.is_empty() {
            all.push(top);
        } else {
            all.extend(subs.into_iter().map(|s| format!("{top} {s}")));
        }
    }
    let mut ours: Vec<String> = SUBCOMMANDS.iter().map(|a| a.join(" ")).collect();
    all.sort();
    ours.sort();
    assert_eq!(ours, all);
}

#[test]
fn every_help_says_what_the_command_needs() {
    let mut missing = Vec::new();
    for args in SUBCOMMANDS {
        let out = Command::new(BIN)
            .args(*args)
            .arg("--help")
            .output()
            .expect("riskmerge runs");
        assert!(out.status.success(), "{args:?} --help failed");
        let text = String::from_utf8_lossy(&out.stdout).to_lowercase();
        if !text.contains("needs") {
            missing.push(args.join(" "));
        }
    }
    assert!(
        missing.is_empty(),
        "--help without what it needs: {missing:?}"
    );
}
