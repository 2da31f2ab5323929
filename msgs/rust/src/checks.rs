//! Plausibility of a `Surroundings` at the boundary of the stages that read it
//! (risk_assessment, planner, controller): every number finite and physically possible for
//! a freeway, so that a corrupted or hostile message (gaps of 1e9 m, speeds of −50 m/s, an
//! empty frame id, a million stale-stream names) never reaches a stage's arithmetic.
//! Perception's own input checks (`riskmerge_perception::checks`) guard the raw sensors the
//! same way.
//!
//! The stages call [`check_surroundings`] themselves on every message, so the in-process
//! runner and the DDS nodes reject exactly the same inputs. The bounds are wide: they
//! reject the impossible, not the unusual.

use crate::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};

/// Largest plausible bumper-to-bumper gap or relative position (m): longer than any road
/// of the scenarios (ground truth reports neighbours at any distance).
pub const MAX_DISTANCE_M: f64 = 10_000.0;
/// Most negative plausible gap (m): a neighbour ahead of another by centre overlaps it along
/// x by less than the longer one's length ([`MAX_LENGTH_M`]); a neighbour alongside has a
/// gap of about minus a vehicle length, and an estimate a little beyond.
pub const MIN_GAP_M: f64 = -MAX_LENGTH_M;
/// Plausible speeds (m/s): negative is estimation noise around standstill (perception's
/// filter reaches −2.5 m/s for a stopped vehicle); reversing on a freeway faster than
/// 10 m/s is not noise.
pub const SPEED_RANGE_MPS: (f64, f64) = (-10.0, 100.0);
/// Largest plausible |acceleration| (m/s²): 10 g, far beyond any road vehicle (≈ 1 g) but
/// wide enough for a tracker's transient estimate (perception's constant-acceleration
/// filter reaches 25 m/s² for a moment after a track switch; perception saturates what it
/// publishes to this bound, so it never publishes what the stages reject).
pub const MAX_ACCEL_MPS2: f64 = 100.0;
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

/// Why a `Surroundings` is implausible: the first offending field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Implausible {
    /// `header.frame_id` is empty.
    #[error("header.frame_id is empty")]
    EmptyFrameId,
    /// A number is NaN, infinite or outside its plausible range.
    #[error("{}{field} = {value} is outside [{lo}, {hi}]", vehicle.map(|v| format!("{v}.")).unwrap_or_default())]
    OutOfRange {
        /// The neighbour slot the field belongs to (`lead`, `lag`, …); `None` for the
        /// AV's own fields.
        vehicle: Option<&'static str>,
        /// The field, e.g. `gap_m` or `relative_position.y`.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Lower bound (inclusive).
        lo: f64,
        /// Upper bound (inclusive).
        hi: f64,
    },
    /// `lane_index` is neither −1 (unknown) nor a lane of a plausible road.
    #[error("lane_index = {value} is outside [-1, {}]", MAX_LANES - 1)]
    LaneIndex {
        /// The offending lane index.
        value: i32,
    },
    /// More stale sensor streams than any sensor suite has.
    #[error("stale_sensors lists {count} streams (> {MAX_STALE_STREAMS})")]
    TooManyStaleStreams {
        /// How many were listed.
        count: usize,
    },
}

impl Implausible {
    /// The dotted name of the offending field (`lead.gap_m`, `header.frame_id`, …).
    pub fn field(&self) -> String {
        match self {
            Implausible::EmptyFrameId => "header.frame_id".to_owned(),
            Implausible::OutOfRange { vehicle, field, .. } => match vehicle {
                Some(v) => format!("{v}.{field}"),
                None => (*field).to_owned(),
            },
            Implausible::LaneIndex { .. } => "lane_index".to_owned(),
            Implausible::TooManyStaleStreams { .. } => "stale_sensors".to_owned(),
        }
    }
}

fn within(
    vehicle: Option<&'static str>,
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), Implausible> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Implausible::OutOfRange {
            vehicle,
            field,
            value,
            lo,
            hi,
        })
    }
}

fn vehicle(who: &'static str, v: &PerceivedVehicle) -> Result<(), Implausible> {
    if !v.present {
        return Ok(());
    }
    let w = Some(who);
    let d = MAX_DISTANCE_M;
    within(w, "gap_m", v.gap_m, MIN_GAP_M, d)?;
    let (lo, hi) = SPEED_RANGE_MPS;
    within(w, "speed_mps", v.speed_mps, lo, hi)?;
    let a = MAX_ACCEL_MPS2;
    within(w, "accel_mps2", v.accel_mps2, -a, a)?;
    let p = &v.relative_position;
    within(w, "relative_position.x", p.x, -d, d)?;
    within(w, "relative_position.y", p.y, -d, d)?;
    within(w, "relative_position.z", p.z, -d, d)?;
    within(w, "length_m", v.length_m, 0.0, MAX_LENGTH_M)
}

/// Every neighbour slot of `s` with its field name, in message order.
pub fn neighbours(s: &Surroundings) -> [(&'static str, &PerceivedVehicle); 8] {
    [
        ("lead", &s.lead),
        ("lag", &s.lag),
        ("front", &s.front),
        ("following", &s.following),
        ("lag2", &s.lag2),
        ("far_lead", &s.far_lead),
        ("far_lag", &s.far_lag),
        ("merging", &s.merging),
    ]
}

/// `Ok` when `s` is plausible, else the first offending field and why.
pub fn check_surroundings(s: &Surroundings) -> Result<(), Implausible> {
    if s.header.frame_id.is_empty() {
        return Err(Implausible::EmptyFrameId);
    }
    let (lo, hi) = SPEED_RANGE_MPS;
    within(None, "ego_speed_mps", s.ego_speed_mps, lo, hi)?;
    let a = MAX_ACCEL_MPS2;
    within(None, "ego_accel_mps2", s.ego_accel_mps2, -a, a)?;
    if !(-1..MAX_LANES).contains(&s.lane_index) {
        return Err(Implausible::LaneIndex {
            value: s.lane_index,
        });
    }
    let c = MAX_CROSS_TRACK_M;
    within(None, "cross_track_error_m", s.cross_track_error_m, -c, c)?;
    let pi = std::f64::consts::PI;
    within(None, "heading_error_rad", s.heading_error_rad, -pi, pi)?;
    if s.remaining_distance_valid {
        within(
            None,
            "remaining_distance_m",
            s.remaining_distance_m,
            -MAX_CROSS_TRACK_M,
            MAX_REMAINING_M,
        )?;
    }
    for (who, v) in neighbours(s) {
        vehicle(who, v)?;
    }
    if s.lag_view_limited {
        within(None, "lag_view_m", s.lag_view_m, 0.0, MAX_DISTANCE_M)?;
    }
    if s.stale_sensors.len() > MAX_STALE_STREAMS {
        return Err(Implausible::TooManyStaleStreams {
            count: s.stale_sensors.len(),
        });
    }
    Ok(())
}

/// What a reading stage uses in place of an implausible `s`: its header, the lane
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
        let cases: Vec<(Breaker, &str, &str)> = vec![
            (
                Box::new(|s| s.lead.gap_m = 1e9),
                "lead.gap_m",
                "lead.gap_m = 1000000000 is outside [-30, 10000]",
            ),
            (
                Box::new(|s| s.lead.gap_m = -31.0),
                "lead.gap_m",
                "lead.gap_m = -31",
            ),
            (
                Box::new(|s| s.lead.speed_mps = -50.0),
                "lead.speed_mps",
                "lead.speed_mps = -50",
            ),
            (
                Box::new(|s| s.lead.accel_mps2 = f64::INFINITY),
                "lead.accel_mps2",
                "lead.accel_mps2 = inf",
            ),
            (
                Box::new(|s| s.lead.relative_position.y = f64::NAN),
                "lead.relative_position.y",
                "lead.relative_position.y = NaN",
            ),
            (
                Box::new(|s| s.ego_speed_mps = -11.5),
                "ego_speed_mps",
                "ego_speed_mps = -11.5 is outside [-10, 100]",
            ),
            (
                Box::new(|s| s.ego_accel_mps2 = 150.0),
                "ego_accel_mps2",
                "ego_accel_mps2 = 150",
            ),
            (
                Box::new(|s| s.lane_index = -2),
                "lane_index",
                "lane_index = -2 is outside [-1, 63]",
            ),
            (
                Box::new(|s| s.lane_index = 64),
                "lane_index",
                "lane_index = 64",
            ),
            (
                Box::new(|s| s.cross_track_error_m = 11.0),
                "cross_track_error_m",
                "cross_track_error_m",
            ),
            (
                Box::new(|s| s.heading_error_rad = 4.0),
                "heading_error_rad",
                "heading_error_rad",
            ),
            (
                Box::new(|s| s.remaining_distance_m = 2e4),
                "remaining_distance_m",
                "remaining_distance_m",
            ),
            (
                Box::new(|s| s.header.frame_id.clear()),
                "header.frame_id",
                "header.frame_id is empty",
            ),
            (
                Box::new(|s| s.stale_sensors = vec!["x".to_owned(); 1_000_000]),
                "stale_sensors",
                "stale_sensors lists 1000000 streams (> 64)",
            ),
            (
                Box::new(|s| {
                    s.merging = s.lead.clone();
                    s.merging.gap_m = f64::NAN;
                }),
                "merging.gap_m",
                "merging.gap_m = NaN",
            ),
            (
                Box::new(|s| {
                    s.far_lag = s.lead.clone();
                    s.far_lag.speed_mps = 500.0;
                }),
                "far_lag.speed_mps",
                "far_lag.speed_mps = 500",
            ),
            (
                Box::new(|s| {
                    s.lag_view_limited = true;
                    s.lag_view_m = -1.0;
                }),
                "lag_view_m",
                "lag_view_m = -1",
            ),
        ];
        for (break_it, field, text) in cases {
            let mut s = sane();
            break_it(&mut s);
            let e = check_surroundings(&s).expect_err(field);
            assert_eq!(e.field(), field);
            assert!(e.to_string().contains(text), "{e} (want {text})");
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

    #[test]
    fn unknown_keeps_only_the_header() {
        let u = unknown(&sane());
        assert_eq!(u.header.frame_id, "base_link");
        assert_eq!(u.lane_index, -1);
        assert!(!u.lead.present);
        assert_eq!(check_surroundings(&u), Ok(()));
    }
}
