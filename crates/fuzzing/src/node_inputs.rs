//! What the nodes do right after decoding a subscribed message: the boundary checks and
//! pure stages of `perception` (camera, radar, GPS, odometry, clock), `risk_assessment`
//! (`Surroundings`) and `planner` (`Surroundings`, `MergeRisk`).
//!
//! Input: byte 0 picks the node; the rest is a list of records `[tag: u8][len: u16 LE]
//! [len bytes of CDR with encapsulation header]`, decoded as the message type the tag
//! names (undecodable records are dropped, as the nodes do). Checked: no panic; perception
//! outputs only finite values; the risk stage's probabilities are in [0, 1] and nothing
//! but a TTC is infinite; the planner's command override and timers are finite, and it
//! starts a maneuver only on fresh (by its clock: `Clock` records), plausible surroundings
//! with no stale stream and a fresh risk below its own threshold ([`assert_safe_start`]).

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::nav_msgs::msg::Odometry;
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
            3 => inputs.odometry.extend(decode::<Odometry>(payload)),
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

/// The planner's safety property, judged from the inputs alone: a maneuver starts only on
/// a `Surroundings` that passes the boundary checks, lists no stale sensor stream and is
/// fresh at the planner's clock `now`, with a merge risk that is fresh too, compared
/// against the planner's own threshold, and below it on both sides (an unseen side counts
/// as 0 only when the surroundings have no vehicle there).
fn assert_safe_start(cfg: &PlannerConfig, s: &Surroundings, risk: Option<&MergeRisk>, now: f64) {
    let bound = f64::from(cfg.freshness_cycles) * cfg.input_period_s;
    let fresh = |t: &Time| (now - secs(t)).abs() <= bound + 1e-9;
    assert!(
        riskmerge_msgs::checks::check_surroundings(s).is_ok(),
        "start on implausible surroundings"
    );
    assert!(
        s.stale_sensors.is_empty(),
        "start with stale sensor streams"
    );
    assert!(
        fresh(&s.header.stamp),
        "start on surroundings of {} at {now}",
        secs(&s.header.stamp)
    );
    let Some(r) = risk else {
        panic!("maneuver start without a merge risk");
    };
    assert!(
        fresh(&r.header.stamp),
        "start on a risk of {} at {now}",
        secs(&r.header.stamp)
    );
    let own = cfg.merge.risk_threshold;
    assert!(
        r.threshold == own,
        "start on a risk at threshold {} (own {own})",
        r.threshold
    );
    for (side, x, there) in [
        ("lead", &r.lead, s.lead.present),
        ("lag", &r.lag, s.lag.present),
    ] {
        let used = if x.vehicle_seen {
            x.posterior
        } else {
            assert!(
                !there,
                "start on a risk calling the occupied {side} side empty"
            );
            0.0
        };
        assert!(used < own, "start with {side} posterior {used} >= {own}");
    }
}

fn planner(data: &[u8]) {
    let stage_cfg = StageConfig {
        ego_length_m: 4.5,
        neighbour_length_m: 4.5,
        scenario_label: "fuzz".to_owned(),
        seed: 1,
    };
    let cfg = PlannerConfig::default();
    let Ok(mut stage) = PlannerStage::new(cfg, stage_cfg) else {
        panic!("default planner config rejected");
    };
    let mut risk: Option<MergeRisk> = None;
    // The planner's clock: the newest `Clock` record (real time, judged at the node's
    // clock), else each surroundings' own stamp (lockstep).
    let mut clock: Option<Time> = None;
    for (tag, payload) in records(data) {
        match tag % 3 {
            0 => {
                risk = decode::<MergeRisk>(payload).or(risk);
                continue;
            }
            2 => {
                clock = decode::<Clock>(payload).map(|c| c.clock).or(clock);
                continue;
            }
            _ => {}
        }
        let Some(s) = decode::<Surroundings>(payload) else {
            continue;
        };
        let now = clock.clone().unwrap_or_else(|| s.header.stamp.clone());
        let out = stage.step(Some(&s), risk.as_ref(), &now);
        assert_finite("accel_override_mps2", out.state.accel_override_mps2);
        assert!(
            !out.state.time_in_state_s.is_nan(),
            "time_in_state_s is NaN"
        );
        let started = out.events.iter().any(|e| {
            e.event == riskmerge_msgs::riskmerge_msgs::msg::ManeuverEvent::EVENT_MANEUVER_START
        });
        if started {
            assert_safe_start(&cfg, &s, risk.as_ref(), secs(&now));
        }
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
