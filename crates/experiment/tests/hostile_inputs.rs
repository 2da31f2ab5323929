//! The in-process runner rejects what the DDS boundary rejects: every case of
//! `tests/data/hostile_inputs.json` (the table `tests/python/test_bad_input.py` sends to the
//! risk_assessment, planner and controller processes over DDS) goes through the stages as
//! the runner chains them ([`riskmerge_experiment::run::Stack`]), and each stage's verdict
//! must be the case's hand-written one.

use riskmerge_control::ControllerConfig;
use riskmerge_control::stage::{ControllerStage, Fallback};
use riskmerge_experiment::run::Stack;
use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};
use riskmerge_planner::PlannerConfig;
use riskmerge_planner::node_params::PlannerNodeParams;
use riskmerge_planner::stage::PlannerStage;
use riskmerge_risk_assessment::stage::RiskStage;
use riskmerge_risk_assessment::{RiskConfig, RiskError};
use serde_json::Value;

const TABLE: &str = include_str!("../../../tests/data/hostile_inputs.json");

/// A number of the table: JSON numbers, or "NaN" / "inf" / "-inf".
fn number(path: &str, v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap_or_else(|| panic!("{path}: {n}")),
        Value::String(s) => s
            .parse()
            .unwrap_or_else(|e| panic!("{path}: {s:?} is not a number: {e}")),
        other => panic!("{path}: {other} is not a number"),
    }
}

fn flag(path: &str, v: &Value) -> bool {
    v.as_bool()
        .unwrap_or_else(|| panic!("{path}: {v} is not a bool"))
}

fn vehicle<'a>(s: &'a mut Surroundings, who: &str) -> &'a mut PerceivedVehicle {
    match who {
        "lead" => &mut s.lead,
        "lag" => &mut s.lag,
        "front" => &mut s.front,
        "following" => &mut s.following,
        "lag2" => &mut s.lag2,
        "far_lead" => &mut s.far_lead,
        "far_lag" => &mut s.far_lag,
        "merging" => &mut s.merging,
        other => panic!("no vehicle slot {other}"),
    }
}

/// Sets the field at dotted `path` of `s` to `v`.
fn set(s: &mut Surroundings, path: &str, v: &Value) {
    match path {
        "header.frame_id" => s.header.frame_id = v.as_str().expect("a string").to_owned(),
        "ego_speed_mps" => s.ego_speed_mps = number(path, v),
        "ego_accel_mps2" => s.ego_accel_mps2 = number(path, v),
        "lane_index" => s.lane_index = i32::try_from(v.as_i64().expect("int")).expect("i32"),
        "cross_track_error_m" => s.cross_track_error_m = number(path, v),
        "heading_error_rad" => s.heading_error_rad = number(path, v),
        "remaining_distance_valid" => s.remaining_distance_valid = flag(path, v),
        "remaining_distance_m" => s.remaining_distance_m = number(path, v),
        "lag_view_limited" => s.lag_view_limited = flag(path, v),
        "lag_view_m" => s.lag_view_m = number(path, v),
        "stale_sensors" => {
            let count = v["count"].as_u64().expect("count");
            let prefix = v["prefix"].as_str().expect("prefix");
            s.stale_sensors = (0..count).map(|i| format!("{prefix}{i}")).collect();
        }
        _ => {
            let (who, field) = path.split_once('.').unwrap_or_else(|| panic!("{path}"));
            let p = vehicle(s, who);
            match field {
                "present" => p.present = flag(path, v),
                "gap_m" => p.gap_m = number(path, v),
                "speed_mps" => p.speed_mps = number(path, v),
                "accel_mps2" => p.accel_mps2 = number(path, v),
                "length_m" => p.length_m = number(path, v),
                "relative_position.x" => p.relative_position.x = number(path, v),
                "relative_position.y" => p.relative_position.y = number(path, v),
                "relative_position.z" => p.relative_position.z = number(path, v),
                other => panic!("unknown field {other} in {path}"),
            }
        }
    }
}

fn apply(s: &mut Surroundings, fields: &Value) {
    for (path, v) in fields.as_object().expect("an object of fields") {
        set(s, path, v);
    }
}

/// 500 s + k · 20 ms, as the DDS test stamps its messages.
fn stamp(k: u32) -> Time {
    let ns = 500_000_000_000u64 + u64::from(k) * 20_000_000;
    Time {
        sec: i32::try_from(ns / 1_000_000_000).expect("small"),
        nanosec: u32::try_from(ns % 1_000_000_000).expect("small"),
    }
}

/// The shipped fail-safe deceleration, from the controller's parameter file.
fn safe_decel() -> f32 {
    let text = include_str!("../../../config/controller.param.yaml");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("safe_decel_mps2:"))
        .expect("fail_safe.safe_decel_mps2 in controller.param.yaml");
    let v = line.split(':').nth(1).expect("value");
    v.split('#')
        .next()
        .expect("value")
        .trim()
        .parse()
        .expect("a number")
}

#[test]
fn the_runner_rejects_what_the_dds_boundary_rejects() {
    let table: Value = serde_json::from_str(TABLE).expect("hostile_inputs.json parses");
    let mut base = Surroundings::default();
    apply(&mut base, &table["base"]);
    let stack = || {
        Stack::from_stages(
            RiskStage::new(RiskConfig::default()).expect("risk"),
            PlannerStage::new(
                PlannerConfig::default(),
                PlannerNodeParams::default().stage_config(),
            )
            .expect("planner"),
            ControllerStage::new(
                &ControllerConfig::default(),
                &riskmerge_map::MapConfig::merge(),
            )
            .expect("controller"),
        )
    };
    let mut runner = stack();
    let cases = table["cases"].as_array().expect("cases");
    assert!(cases.len() >= 20, "the table lost its cases");
    let mut k = 0;
    let (mut accepted, mut rejected) = (0, 0);
    for case in cases {
        let name = case["name"].as_str().expect("name");
        // A good message, then the case (as the DDS test sends them).
        let mut good = base.clone();
        good.header.stamp = stamp(k);
        let g = runner.step_detail(&good, &good.header.stamp);
        assert!(g.risk.is_ok() && g.planner.rejected.is_none() && g.control.fallback.is_none());
        k += 1;
        let mut s = base.clone();
        s.header.stamp = stamp(k);
        apply(&mut s, &case["set"]);
        k += 1;
        let c = runner.step_detail(&s, &s.header.stamp);
        // The planner answers the cycle of the message's stamp either way.
        assert_eq!(c.planner.state.header.stamp, s.header.stamp, "{name}");
        match case["verdict"].as_str().expect("verdict") {
            "reject" => {
                rejected += 1;
                let field = case["field"].as_str().expect("a rejection names its field");
                match &c.risk {
                    Err(RiskError::Implausible(e)) => assert_eq!(e.field(), field, "{name}"),
                    other => panic!("{name}: risk {other:?}"),
                }
                let e = c.planner.rejected.as_ref().expect(name);
                assert_eq!(e.field(), field, "{name}");
                assert_eq!(c.planner.state.current_lane, -1, "{name}: nothing known");
                assert!(c.planner.output.fail_safe.is_some(), "{name}");
                match &c.control.fallback {
                    Some(Fallback::Implausible(e)) => assert_eq!(e.field(), field, "{name}"),
                    other => panic!("{name}: controller {other:?}"),
                }
                let d = &c.control.command.drive;
                assert_eq!(d.steering_angle, 0.0, "{name}: hold");
                assert_eq!(d.acceleration, -safe_decel(), "{name}: hold");
            }
            "accept" => {
                accepted += 1;
                assert!(c.risk.is_ok(), "{name}: {:?}", c.risk);
                assert_eq!(c.planner.rejected, None, "{name}");
                assert_eq!(c.planner.state.current_lane, s.lane_index, "{name}");
                assert_eq!(c.control.fallback, None, "{name}");
                let d = &c.control.command.drive;
                assert!(
                    d.acceleration.is_finite() && d.steering_angle.is_finite(),
                    "{name}"
                );
            }
            other => panic!("{name}: verdict {other}"),
        }
    }
    assert!(
        accepted >= 3 && rejected >= 15,
        "{accepted} accepted, {rejected} rejected"
    );
}
