//! What the nodes do right after decoding a subscribed message: the boundary checks and
//! pure stages of `perception` (camera, radar, GPS, odometry, clock), `risk_assessment`
//! (`Surroundings`) and `planner` (`Surroundings`, `MergeRisk`).
//!
//! Input: byte 0 picks the node; the rest is a list of records `[tag: u8][len: u16 LE]
//! [len bytes of CDR with encapsulation header]`, decoded as the message type the tag
//! names (undecodable records are dropped, as the nodes do). Checked: no panic; perception
//! outputs only finite values; the risk stage's probabilities are in [0, 1] and nothing
//! but a TTC is infinite; the planner's command override and timers are finite.

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::geometry_msgs::msg::TwistStamped;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::{
    LaneMarking, MergeRisk, PerceivedVehicle, SideRisk, Surroundings,
};
use riskmerge_msgs::rosgraph_msgs::msg::Clock;
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use riskmerge_msgs::{RosMessage, from_cdr};
use riskmerge_perception::{Perception, PerceptionConfig, PerceptionInputs};
use riskmerge_planner::PlannerConfig;
use riskmerge_planner::stage::{PlannerStage, StageConfig};
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::stage::RiskStage;

/// The records of `data`; a truncated last record is dropped.
fn records(mut data: &[u8]) -> Vec<(u8, &[u8])> {
    let mut out = Vec::new();
    while let [tag, lo, hi, rest @ ..] = data {
        let len = usize::from(u16::from_le_bytes([*lo, *hi])).min(rest.len());
        let (payload, tail) = rest.split_at(len);
        out.push((*tag, payload));
        data = tail;
    }
    out
}

fn decode<T: RosMessage>(payload: &[u8]) -> Option<T> {
    from_cdr(payload).ok()
}

fn secs(t: &Time) -> f64 {
    f64::from(t.sec) + f64::from(t.nanosec) * 1e-9
}

fn assert_finite(what: &str, v: f64) {
    assert!(v.is_finite(), "{what} = {v}");
}

fn check_vehicle(name: &str, v: &PerceivedVehicle) {
    for (field, x) in [
        ("gap_m", v.gap_m),
        ("speed_mps", v.speed_mps),
        ("accel_mps2", v.accel_mps2),
        ("relative_position.x", v.relative_position.x),
        ("relative_position.y", v.relative_position.y),
        ("relative_position.z", v.relative_position.z),
        ("length_m", v.length_m),
    ] {
        assert_finite(&format!("{name}.{field}"), x);
    }
}

fn check_surroundings(s: &Surroundings) {
    for (field, x) in [
        ("ego_speed_mps", s.ego_speed_mps),
        ("ego_accel_mps2", s.ego_accel_mps2),
        ("cross_track_error_m", s.cross_track_error_m),
        ("heading_error_rad", s.heading_error_rad),
        ("remaining_distance_m", s.remaining_distance_m),
        ("lag_view_m", s.lag_view_m),
    ] {
        assert_finite(field, x);
    }
    for (name, v) in riskmerge_msgs::checks::neighbours(s) {
        check_vehicle(name, v);
    }
}

fn check_side(name: &str, r: &SideRisk) {
    for (field, x) in [
        ("prior", r.prior),
        ("posterior", r.posterior),
        ("lik_risky", r.lik_risky),
        ("lik_safe", r.lik_safe),
    ] {
        assert!(
            (0.0..=1.0).contains(&x) || (field.starts_with("lik") && x.is_finite() && x >= 0.0),
            "{name}.{field} = {x}"
        );
    }
    for (field, x) in [
        ("gap_m", r.gap_m),
        ("av_speed_mps", r.av_speed_mps),
        ("av_accel_mps2", r.av_accel_mps2),
        ("other_speed_mps", r.other_speed_mps),
        ("other_accel_mps2", r.other_accel_mps2),
        ("remaining_distance_m", r.remaining_distance_m),
        ("speed_dif_mps", r.speed_dif_mps),
        ("ttc_threshold_s", r.ttc_threshold_s),
    ] {
        assert_finite(&format!("{name}.{field}"), x);
    }
    assert!(!r.ttc_s.is_nan(), "{name}.ttc_s is NaN");
    assert_eq!(r.ttc_finite, r.ttc_s.is_finite(), "{name}.ttc_finite");
}

fn perception(data: &[u8]) {
    let Ok(mut p) = Perception::new(
        PerceptionConfig::default(),
        riskmerge_map::MapConfig::merge(),
    ) else {
        panic!("default perception config rejected");
    };
    let mut inputs = PerceptionInputs::default();
    let mut now = 0.0;
    for (tag, payload) in records(data) {
        match tag % 6 {
            0 => inputs.cameras.extend(decode::<LaneMarking>(payload)),
            1 => inputs.radars.extend(decode::<RadarTracks>(payload)),
            2 => inputs.gps.extend(decode::<NavSatFix>(payload)),
            3 => inputs.odometry.extend(decode::<TwistStamped>(payload)),
            4 => inputs.target_lane = payload.first().copied(),
            _ => {
                if let Some(c) = decode::<Clock>(payload) {
                    now = secs(&c.clock);
                }
                check_surroundings(&p.step(&inputs, now));
                inputs = PerceptionInputs::default();
            }
        }
    }
    check_surroundings(&p.step(&inputs, now + 0.1));
}

fn risk(data: &[u8]) {
    let Ok(mut stage) = RiskStage::new(RiskConfig::default()) else {
        panic!("default risk config rejected");
    };
    for (_, payload) in records(data) {
        let Some(s) = decode::<Surroundings>(payload) else {
            continue;
        };
        if let Ok(m) = stage.step(&s) {
            check_side("lead", &m.lead);
            check_side("lag", &m.lag);
            assert_finite("threshold", m.threshold);
        }
    }
}

fn planner(data: &[u8]) {
    let stage_cfg = StageConfig {
        ego_length_m: 4.5,
        neighbour_length_m: 4.5,
        scenario_label: "fuzz".to_owned(),
        seed: 1,
    };
    let Ok(mut stage) = PlannerStage::new(PlannerConfig::default(), stage_cfg) else {
        panic!("default planner config rejected");
    };
    let mut risk: Option<MergeRisk> = None;
    for (tag, payload) in records(data) {
        if tag % 2 == 0 {
            risk = decode::<MergeRisk>(payload).or(risk);
            continue;
        }
        let Some(s) = decode::<Surroundings>(payload) else {
            continue;
        };
        let out = stage.step(Some(&s), risk.as_ref(), &s.header.stamp);
        assert_finite("accel_override_mps2", out.state.accel_override_mps2);
        assert!(
            !out.state.time_in_state_s.is_nan(),
            "time_in_state_s is NaN"
        );
    }
}

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    match pick % 3 {
        0 => perception(rest),
        1 => risk(rest),
        _ => planner(rest),
    }
}
