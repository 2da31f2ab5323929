//! Plausibility of a `Surroundings` at the boundary of the nodes that read it
//! (risk_assessment, planner, controller): every number finite and physically possible for
//! a freeway, so that a corrupted or hostile message (gaps of 1e9 m, speeds of −50 m/s, an
//! empty frame id, a million stale-stream names) never reaches a stage. Perception's own
//! input checks (`riskmerge_perception::checks`) guard the raw sensors the same way.
//!
//! The bounds are wide: they reject the impossible, not the unusual.

use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};

/// Largest plausible bumper-to-bumper gap or relative position (m): longer than any road
/// of the scenarios (ground truth reports neighbours at any distance).
pub const MAX_DISTANCE_M: f64 = 10_000.0;
/// Most negative plausible gap (m): an overlap this deep is not sensing noise.
pub const MIN_GAP_M: f64 = -5.0;
/// Plausible speeds (m/s): slightly negative is noise around standstill.
pub const SPEED_RANGE_MPS: (f64, f64) = (-1.0, 100.0);
/// Largest plausible |acceleration| (m/s²).
pub const MAX_ACCEL_MPS2: f64 = 20.0;
/// Largest plausible |lateral offset from the lane centre| (m).
pub const MAX_CROSS_TRACK_M: f64 = 10.0;
/// Largest plausible distance to the merge-lane end (m).
pub const MAX_REMAINING_M: f64 = 10_000.0;
/// Most lanes a road may have (the lane index is −1 or below this).
pub const MAX_LANES: i32 = 64;
/// Most stale sensor streams a message may list.
pub const MAX_STALE_STREAMS: usize = 64;
/// Longest plausible vehicle (m).
pub const MAX_LENGTH_M: f64 = 30.0;

fn within(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("{name} = {v} is outside [{lo}, {hi}]"))
    }
}

fn vehicle(who: &str, v: &PerceivedVehicle) -> Result<(), String> {
    if !v.present {
        return Ok(());
    }
    let d = MAX_DISTANCE_M;
    within(&format!("{who}.gap_m"), v.gap_m, MIN_GAP_M, d)?;
    let (lo, hi) = SPEED_RANGE_MPS;
    within(&format!("{who}.speed_mps"), v.speed_mps, lo, hi)?;
    let a = MAX_ACCEL_MPS2;
    within(&format!("{who}.accel_mps2"), v.accel_mps2, -a, a)?;
    let p = &v.relative_position;
    within(&format!("{who}.relative_position.x"), p.x, -d, d)?;
    within(&format!("{who}.relative_position.y"), p.y, -d, d)?;
    within(&format!("{who}.relative_position.z"), p.z, -d, d)?;
    within(&format!("{who}.length_m"), v.length_m, 0.0, MAX_LENGTH_M)
}

/// `Ok` when `s` is plausible, else the first offending field and why.
pub fn check_surroundings(s: &Surroundings) -> Result<(), String> {
    if s.header.frame_id.is_empty() {
        return Err("header.frame_id is empty".to_owned());
    }
    let (lo, hi) = SPEED_RANGE_MPS;
    within("ego_speed_mps", s.ego_speed_mps, lo, hi)?;
    let a = MAX_ACCEL_MPS2;
    within("ego_accel_mps2", s.ego_accel_mps2, -a, a)?;
    if !(-1..MAX_LANES).contains(&s.lane_index) {
        return Err(format!(
            "lane_index = {} is outside [-1, {}]",
            s.lane_index,
            MAX_LANES - 1
        ));
    }
    let c = MAX_CROSS_TRACK_M;
    within("cross_track_error_m", s.cross_track_error_m, -c, c)?;
    let pi = std::f64::consts::PI;
    within("heading_error_rad", s.heading_error_rad, -pi, pi)?;
    if s.remaining_distance_valid {
        within(
            "remaining_distance_m",
            s.remaining_distance_m,
            -MAX_CROSS_TRACK_M,
            MAX_REMAINING_M,
        )?;
    }
    for (who, v) in [
        ("lead", &s.lead),
        ("lag", &s.lag),
        ("front", &s.front),
        ("following", &s.following),
        ("lag2", &s.lag2),
        ("far_lead", &s.far_lead),
        ("far_lag", &s.far_lag),
        ("merging", &s.merging),
    ] {
        vehicle(who, v)?;
    }
    if s.lag_view_limited {
        within("lag_view_m", s.lag_view_m, 0.0, MAX_DISTANCE_M)?;
    }
    if s.stale_sensors.len() > MAX_STALE_STREAMS {
        return Err(format!(
            "stale_sensors lists {} streams (> {MAX_STALE_STREAMS})",
            s.stale_sensors.len()
        ));
    }
    Ok(())
}

/// What a reading node passes on in place of an implausible `s`: its header, the lane
/// unknown (`-1`) and nothing else, so the stages fail safe on it ("ego: missing").
pub fn unknown(s: &Surroundings) -> Surroundings {
    Surroundings {
        header: s.header.clone(),
        lane_index: -1,
        ..Surroundings::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sane() -> Surroundings {
        let mut s = Surroundings {
            ego_speed_mps: 25.0,
            lane_index: 0,
            cross_track_error_m: 0.2,
            remaining_distance_valid: true,
            remaining_distance_m: 80.0,
            ..Surroundings::default()
        };
        s.header.frame_id = "base_link".to_owned();
        s.lead.present = true;
        s.lead.gap_m = 20.0;
        s.lead.speed_mps = 24.0;
        s.lead.length_m = 4.8;
        s.lead.relative_position.x = 24.9;
        s.lead.relative_position.y = 3.7;
        s
    }

    #[test]
    fn a_normal_message_passes() {
        assert_eq!(check_surroundings(&sane()), Ok(()));
        // Absent vehicles carry no numbers worth checking.
        let mut s = sane();
        s.lag.gap_m = f64::NAN;
        assert_eq!(check_surroundings(&s), Ok(()));
    }

    #[test]
    fn each_absurd_value_is_named() {
        type Breaker = Box<dyn Fn(&mut Surroundings)>;
        let cases: Vec<(Breaker, &str)> = vec![
            (Box::new(|s| s.lead.gap_m = 1e9), "lead.gap_m = 1000000000"),
            (Box::new(|s| s.lead.gap_m = -6.0), "lead.gap_m = -6"),
            (
                Box::new(|s| s.lead.speed_mps = -50.0),
                "lead.speed_mps = -50",
            ),
            (
                Box::new(|s| s.lead.accel_mps2 = f64::INFINITY),
                "lead.accel_mps2 = inf",
            ),
            (
                Box::new(|s| s.lead.relative_position.y = f64::NAN),
                "relative_position.y",
            ),
            (Box::new(|s| s.ego_speed_mps = -1.5), "ego_speed_mps = -1.5"),
            (Box::new(|s| s.ego_accel_mps2 = 25.0), "ego_accel_mps2 = 25"),
            (Box::new(|s| s.lane_index = -2), "lane_index = -2"),
            (Box::new(|s| s.lane_index = 64), "lane_index = 64"),
            (
                Box::new(|s| s.cross_track_error_m = 11.0),
                "cross_track_error_m",
            ),
            (Box::new(|s| s.heading_error_rad = 4.0), "heading_error_rad"),
            (
                Box::new(|s| s.remaining_distance_m = 2e4),
                "remaining_distance_m",
            ),
            (Box::new(|s| s.header.frame_id.clear()), "frame_id is empty"),
            (
                Box::new(|s| s.stale_sensors = vec!["x".to_owned(); 1_000_000]),
                "1000000 streams",
            ),
            (
                Box::new(|s| {
                    s.merging = s.lead.clone();
                    s.merging.gap_m = f64::NAN;
                }),
                "merging.gap_m = NaN",
            ),
            (
                Box::new(|s| {
                    s.far_lag = s.lead.clone();
                    s.far_lag.speed_mps = 500.0;
                }),
                "far_lag.speed_mps = 500",
            ),
            (
                Box::new(|s| {
                    s.lag_view_limited = true;
                    s.lag_view_m = -1.0;
                }),
                "lag_view_m = -1",
            ),
        ];
        for (break_it, want) in cases {
            let mut s = sane();
            break_it(&mut s);
            let e = check_surroundings(&s).expect_err(want);
            assert!(e.contains(want), "{e} (want {want})");
        }
    }

    #[test]
    fn limits_are_inclusive() {
        let mut s = sane();
        s.lead.gap_m = MAX_DISTANCE_M;
        s.lead.speed_mps = SPEED_RANGE_MPS.0;
        s.ego_speed_mps = SPEED_RANGE_MPS.1;
        s.lane_index = -1;
        assert_eq!(check_surroundings(&s), Ok(()));
    }
}
