//! `riskmerge bag` end to end on bags written with the recorder library: info, export,
//! recover and rerisk (a recorded posterior changed by hand must be the one difference).

use std::path::PathBuf;
use std::process::Command;

use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, PerceivedVehicle, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_msgs::to_cdr;
use riskmerge_recorder::{BagWriter, ChannelSpec, WriterOptions};
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::stage::RiskStage;

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("riskmerge_cli_bag_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A plausible `Surroundings` (the risk stage checks its input): the AV in the merge lane
/// with a lead and a lag in the target lane, varying with `k`.
fn surroundings(k: u32) -> Surroundings {
    let k = f64::from(k);
    let vehicle = |gap_m: f64, speed_mps: f64| PerceivedVehicle {
        present: true,
        gap_m,
        speed_mps,
        length_m: 4.75,
        ..PerceivedVehicle::default()
    };
    Surroundings {
        header: Header {
            frame_id: "base_link".to_owned(),
            ..Header::default()
        },
        lane_index: 0,
        ego_speed_mps: 20.0 + k,
        lead: vehicle(12.0 + 3.0 * k, 24.0 - k),
        lag: vehicle(8.0 + 2.0 * k, 26.0),
        ..Surroundings::default()
    }
}

fn riskmerge(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_riskmerge"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn rerisk_finds_the_one_changed_posterior() {
    let dir = scratch("rerisk");
    let path = dir.join("r.mcap");
    let mut stage = RiskStage::new(RiskConfig::default()).unwrap();
    let mut w = BagWriter::create(&path, WriterOptions::default()).unwrap();
    let spec = |t: &str, ty: &str| ChannelSpec {
        topic: t.into(),
        type_name: ty.into(),
        offers: vec![],
    };
    let p = w
        .add_channel(spec(
            "/perception/surroundings",
            "riskmerge_msgs/msg/Surroundings",
        ))
        .unwrap();
    let r = w
        .add_channel(spec("/risk/merge", "riskmerge_msgs/msg/MergeRisk"))
        .unwrap();
    let mut n = 0u64;
    for k in 0..6u32 {
        let mut s = surroundings(k);
        s.header.stamp.sec = 100 + k as i32;
        s.header.stamp.nanosec = 0;
        let Ok(mut m): Result<MergeRisk, _> = stage.step(&s) else {
            continue;
        };
        if k == 3 {
            m.lead.posterior += 0.125;
        }
        let t = 1_000_000_000 * u64::from(k + 1);
        w.write(p, t, t, &to_cdr(&s), t).unwrap();
        w.write(r, t + 1, t + 1, &to_cdr(&m), t + 1).unwrap();
        n += 1;
    }
    w.finish().unwrap();
    assert!(n >= 4, "the stage rejected too many samples ({n})");
    let out = riskmerge(&["bag", "rerisk", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let last: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    assert_eq!(last["compared"], n);
    assert_eq!(last["differing"], 1);
    assert_eq!(last["unmatched"], 0);
    assert!(text.contains("stamp 103.000000000"), "{text}");
    assert!(text.contains("  lead.posterior: recorded"), "{text}");
    assert_eq!(text.matches(": recorded ").count(), 1, "{text}");

    let info = riskmerge(&["bag", "info", "--json", path.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert_eq!(v["message_count"], 2 * n);
    assert_eq!(v["finished"], true);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_bag_paths_exit_with_2() {
    for args in [
        &["bag", "info", "/nonexistent/x.mcap"][..],
        &["bag", "export", "/nonexistent", "--topic", "/a"][..],
        &["bag", "recover", "/nonexistent/x.mcap"][..],
    ] {
        let out = riskmerge(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}
