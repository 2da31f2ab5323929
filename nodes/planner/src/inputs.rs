//! What the planner reads: plain, serialisable structs, each stream with its own timestamp.
//!
//! Gaps are bumper to bumper (METHOD.md, "Units"); a negative gap means the two vehicles
//! overlap longitudinally. Vehicle names follow METHOD.md's table: `lead` and `lag` are in
//! the **target** lane (lane change: vehicles 3 and 1), `lag2` is upstream of the lag
//! vehicle (vehicle 2), `front` is ahead in the AV's **current** lane (vehicle 4).

use serde::{Deserialize, Serialize};

/// A value with the time it describes (s, on the same clock as the planner's `now`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stamped<T> {
    /// Time the value describes (s).
    pub stamp_s: f64,
    /// The value.
    pub value: T,
}

impl<T> Stamped<T> {
    /// Wraps `value` with its stamp.
    pub fn new(stamp_s: f64, value: T) -> Self {
        Stamped { stamp_s, value }
    }
}

/// The AV's own state, from perception (GPS, cameras).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EgoState {
    /// Index of the lane that contains the AV's centre.
    pub lane: u32,
    /// Signed offset of the AV's centre from the centreline of `lane` (m, left positive).
    pub lateral_offset_m: f64,
    /// Heading relative to the road direction (rad).
    pub heading_rad: f64,
    /// Longitudinal speed (m/s).
    pub speed_mps: f64,
    /// Longitudinal acceleration (m/s²).
    pub accel_mps2: f64,
    /// Vehicle length (m).
    pub length_m: f64,
    /// Distance from the AV's front to the end of the merge lane it is in (m); `None` when
    /// the AV is not in a lane that ends.
    pub merge_end_distance_m: Option<f64>,
}

/// A surrounding vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Neighbour {
    /// Bumper-to-bumper longitudinal gap to the AV (m), as `riskmerge_msgs`'
    /// `PerceivedVehicle`: for `lead` and `front` from the AV's front to this vehicle's
    /// rear; for `lag` and `lag2` from this vehicle's front to the AV's rear (measured as if
    /// the AV were in the target lane). So `lag2.gap_m = D_2,1 + L_1 + D_AV,1`.
    pub gap_m: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Acceleration (m/s²).
    pub accel_mps2: f64,
    /// Length (m).
    pub length_m: f64,
}

/// The vehicles around the AV; `None` = not seen (nothing in sensor range).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Surroundings {
    /// Target lane, downstream (merge: lead; lane change: vehicle 3).
    pub lead: Option<Neighbour>,
    /// Target lane, upstream (merge: lag; lane change: vehicle 1).
    pub lag: Option<Neighbour>,
    /// Target lane, upstream of `lag` (lane change: vehicle 2).
    pub lag2: Option<Neighbour>,
    /// Current lane, downstream (lane change: vehicle 4).
    pub front: Option<Neighbour>,
    /// Raw sensor streams perception reported stale (`Surroundings.stale_sensors`): while
    /// any is, the surroundings are not good enough to start a maneuver on.
    pub stale_sensors: u32,
    /// What the merge's feasibility gate checks beyond METHOD.md's roles.
    #[serde(default)]
    pub hazards: Hazards,
}

/// Beyond METHOD.md's roles **[choice]**: what else may be in the target lane when the AV
/// gets there (the merge's feasibility gate, [`crate::merge::feasibility`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Hazards {
    /// Lane beyond the target lane, downstream: it may move into the target lane too.
    pub far_lead: Option<Neighbour>,
    /// Lane beyond the target lane, upstream.
    pub far_lag: Option<Neighbour>,
    /// How far upstream of the AV's rear bumper the target lane is seen (m); `None` when
    /// perception reports no limit.
    pub lag_view_m: Option<f64>,
}

/// One side of the merge posterior, computed by the risk crate (METHOD.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SideRisk {
    /// Whether a vehicle was seen on this side (no vehicle = no conflict).
    pub seen: bool,
    /// Posterior crash risk P(risk = 1 | gap) in [0, 1].
    pub posterior: f64,
}

/// The merge posteriors for both sides, with the risk node's threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MergeRisk {
    /// Lead side.
    pub lead: SideRisk,
    /// Lag side.
    pub lag: SideRisk,
    /// Risk threshold the posteriors are compared against (risk_assessment's
    /// `merge.threshold`, 0.5 in the dissertation): one setting, owned by the risk node.
    pub threshold: f64,
}

/// Everything the planner reads in one step: the latest value of each stream, or `None`
/// if nothing has arrived yet.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlannerInputs {
    /// The AV's own state (perception).
    pub ego: Option<Stamped<EgoState>>,
    /// Surrounding vehicles (perception, radars).
    pub around: Option<Stamped<Surroundings>>,
    /// Merge posteriors (risk_assessment); only the merge `risk` strategy needs them.
    pub risk: Option<Stamped<MergeRisk>>,
}

/// Why a value is unusable, or `None` when it is usable.
pub trait Validate {
    /// A reason naming the offending field, or `None`.
    fn invalid_reason(&self) -> Option<String>;
}

fn finite(name: &str, v: f64) -> Option<String> {
    (!v.is_finite()).then(|| format!("{name} is not finite ({v})"))
}

impl Validate for EgoState {
    fn invalid_reason(&self) -> Option<String> {
        finite("ego.lateral_offset_m", self.lateral_offset_m)
            .or_else(|| finite("ego.heading_rad", self.heading_rad))
            .or_else(|| finite("ego.speed_mps", self.speed_mps))
            .or_else(|| finite("ego.accel_mps2", self.accel_mps2))
            .or_else(|| finite("ego.length_m", self.length_m))
            .or_else(|| {
                self.merge_end_distance_m
                    .and_then(|d| finite("ego.merge_end_distance_m", d))
            })
            .or_else(|| {
                (self.length_m <= 0.0).then(|| format!("ego.length_m = {} ≤ 0", self.length_m))
            })
    }
}

impl Neighbour {
    fn invalid_reason_named(&self, who: &str) -> Option<String> {
        finite(&format!("{who}.gap_m"), self.gap_m)
            .or_else(|| finite(&format!("{who}.speed_mps"), self.speed_mps))
            .or_else(|| finite(&format!("{who}.accel_mps2"), self.accel_mps2))
            .or_else(|| finite(&format!("{who}.length_m"), self.length_m))
            .or_else(|| {
                (self.length_m <= 0.0).then(|| format!("{who}.length_m = {} ≤ 0", self.length_m))
            })
    }
}

impl Validate for Surroundings {
    fn invalid_reason(&self) -> Option<String> {
        if self.stale_sensors > 0 {
            return Some(format!(
                "perception reports {} stale sensor stream(s)",
                self.stale_sensors
            ));
        }
        [
            ("lead", self.lead),
            ("lag", self.lag),
            ("lag2", self.lag2),
            ("front", self.front),
            ("far_lead", self.hazards.far_lead),
            ("far_lag", self.hazards.far_lag),
        ]
        .iter()
        .find_map(|(who, n)| n.and_then(|n| n.invalid_reason_named(who)))
        .or_else(|| {
            self.hazards
                .lag_view_m
                .and_then(|v| finite("hazards.lag_view_m", v))
        })
    }
}

impl Validate for MergeRisk {
    fn invalid_reason(&self) -> Option<String> {
        [("risk.lead", self.lead), ("risk.lag", self.lag)]
            .iter()
            .find_map(|(who, s)| {
                (!(0.0..=1.0).contains(&s.posterior))
                    .then(|| format!("{who}.posterior = {} is not in [0, 1]", s.posterior))
            })
            .or_else(|| {
                (!(0.0..=1.0).contains(&self.threshold))
                    .then(|| format!("risk.threshold = {} is not in [0, 1]", self.threshold))
            })
    }
}

/// The value of `input` if it is present, valid and fresh at `now`: its age
/// `now − stamp_s` must lie in `[−max_age_s, max_age_s]` (a stamp from the future beyond
/// the bound is as suspect as a stale one). Otherwise the reason, naming the input.
pub fn fresh<'a, T: Validate>(
    name: &str,
    input: Option<&'a Stamped<T>>,
    now: f64,
    max_age_s: f64,
) -> Result<&'a T, String> {
    let Some(s) = input else {
        return Err(format!("{name}: missing"));
    };
    let age = now - s.stamp_s;
    if !age.is_finite() {
        return Err(format!("{name}: stamp {} is not finite", s.stamp_s));
    }
    if age > max_age_s {
        return Err(format!("{name}: stale ({age:.3} s old > {max_age_s:.3} s)"));
    }
    if age < -max_age_s {
        return Err(format!(
            "{name}: stamp {:.3} s is {:.3} s in the future",
            s.stamp_s, -age
        ));
    }
    match s.value.invalid_reason() {
        Some(r) => Err(format!("{name}: {r}")),
        None => Ok(&s.value),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn risk(p: f64) -> MergeRisk {
        let side = SideRisk {
            seen: true,
            posterior: p,
        };
        MergeRisk {
            lead: side,
            lag: side,
            threshold: 0.5,
        }
    }

    #[test]
    fn freshness_bounds_are_inclusive_and_named() {
        let r = Stamped::new(10.0, risk(0.1));
        assert!(fresh("risk", Some(&r), 10.6, 0.6).is_ok());
        assert!(fresh("risk", Some(&r), 9.4, 0.6).is_ok());
        let e = fresh("risk", Some(&r), 10.61, 0.6).unwrap_err();
        assert!(e.contains("risk: stale"), "{e}");
        let e = fresh("risk", Some(&r), 9.3, 0.6).unwrap_err();
        assert!(e.contains("future"), "{e}");
        let e = fresh::<MergeRisk>("risk", None, 10.0, 0.6).unwrap_err();
        assert_eq!(e, "risk: missing");
        let bad = Stamped::new(10.0, risk(f64::NAN));
        let e = fresh("risk", Some(&bad), 10.0, 0.6).unwrap_err();
        assert!(e.contains("risk.lead.posterior"), "{e}");
        let mut t = risk(0.1);
        t.threshold = f64::NAN;
        let e = fresh("risk", Some(&Stamped::new(10.0, t)), 10.0, 0.6).unwrap_err();
        assert!(e.contains("risk.threshold"), "{e}");
    }
}
