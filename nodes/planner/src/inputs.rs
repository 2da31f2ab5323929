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
pub struct SurroundingsView {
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
pub struct SideRiskView {
    /// Whether a vehicle was seen on this side (no vehicle = no conflict).
    pub seen: bool,
    /// Posterior crash risk P(risk = 1 | gap) in [0, 1].
    pub posterior: f64,
}

/// The merge posteriors for both sides, with the risk node's threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MergeRiskView {
    /// Lead side.
    pub lead: SideRiskView,
    /// Lag side.
    pub lag: SideRiskView,
    /// Risk threshold the risk node compared the posteriors against (its
    /// `merge.threshold`); the planner decides at its own `merge.risk_threshold` and
    /// refuses a risk whose threshold differs ([`Invalid::ThresholdMismatch`]).
    pub threshold: f64,
}

/// Everything the planner reads in one step: the latest value of each stream, or `None`
/// if nothing has arrived yet.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlannerInputs {
    /// The AV's own state (perception).
    pub ego: Option<Stamped<EgoState>>,
    /// Surrounding vehicles (perception, radars).
    pub around: Option<Stamped<SurroundingsView>>,
    /// Merge posteriors (risk_assessment); only the merge `risk` strategy needs them.
    pub risk: Option<Stamped<MergeRiskView>>,
}

/// A planner input stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// The AV's own state ([`EgoState`], from `Surroundings`).
    Ego,
    /// The vehicles around the AV ([`SurroundingsView`]).
    Surroundings,
    /// The merge posteriors ([`MergeRiskView`]).
    Risk,
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Input::Ego => "ego",
            Input::Surroundings => "surroundings",
            Input::Risk => "risk",
        })
    }
}

/// Why a present value is unusable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "snake_case")]
pub enum Invalid {
    /// A number is NaN or infinite.
    #[error("{field} is not finite ({value})")]
    NotFinite {
        /// Dotted field name, e.g. `lead.gap_m`.
        field: String,
        /// Its value.
        value: f64,
    },
    /// A length that is not positive.
    #[error("{field} = {value} ≤ 0")]
    NonPositiveLength {
        /// Dotted field name, e.g. `ego.length_m`.
        field: String,
        /// Its value.
        value: f64,
    },
    /// Perception reports stale sensor streams behind the surroundings.
    #[error("perception reports {count} stale sensor stream(s)")]
    StaleSensors {
        /// How many streams are stale.
        count: u32,
    },
    /// A probability outside [0, 1].
    #[error("{field} = {value} is not in [0, 1]")]
    NotProbability {
        /// Dotted field name, e.g. `risk.lead.posterior`.
        field: String,
        /// Its value.
        value: f64,
    },
    /// The merge risk was compared against another threshold than the planner's.
    #[error("threshold {sent} differs from the planner's merge.risk_threshold {own}")]
    ThresholdMismatch {
        /// `MergeRisk.threshold`.
        sent: f64,
        /// The planner's `merge.risk_threshold`.
        own: f64,
    },
    /// The merge risk says no vehicle on a side where the surroundings have one.
    #[error("{side}: no vehicle seen, but the surroundings have one")]
    UnseenSide {
        /// `lead` or `lag`.
        side: String,
    },
}

/// Why an input stream's latest value cannot be used at `now`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[serde(rename_all = "snake_case")]
pub enum InputFault {
    /// Nothing has arrived yet (or the AV's lane is unknown).
    #[error("missing")]
    Missing,
    /// The stamp is NaN or infinite.
    #[error("stamp {stamp_s} is not finite")]
    StampNotFinite {
        /// The stamp (s).
        stamp_s: f64,
    },
    /// Older than the freshness bound.
    #[error("stale ({age_s:.3} s old > {max_age_s:.3} s)")]
    Stale {
        /// Its age at `now` (s).
        age_s: f64,
        /// The bound (s).
        max_age_s: f64,
    },
    /// Further in the future than the freshness bound.
    #[error("stamp {stamp_s:.3} s is {ahead_s:.3} s in the future")]
    Future {
        /// The stamp (s).
        stamp_s: f64,
        /// How far ahead of `now` (s).
        ahead_s: f64,
    },
    /// Fresh, but a value is unusable.
    #[error("{0}")]
    Invalid(Invalid),
}

/// An input that blocks a decision, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[error("{input}: {fault}")]
pub struct Unusable {
    /// Which input.
    pub input: Input,
    /// Why.
    pub fault: InputFault,
}

/// Why a value is unusable, or `None` when it is usable.
pub trait Validate {
    /// A reason naming the offending field, or `None`.
    fn invalid_reason(&self) -> Option<Invalid>;
}

fn finite(name: &str, v: f64) -> Option<Invalid> {
    (!v.is_finite()).then(|| Invalid::NotFinite {
        field: name.to_owned(),
        value: v,
    })
}

fn positive_length(name: &str, v: f64) -> Option<Invalid> {
    (v <= 0.0).then(|| Invalid::NonPositiveLength {
        field: name.to_owned(),
        value: v,
    })
}

impl Validate for EgoState {
    fn invalid_reason(&self) -> Option<Invalid> {
        finite("ego.lateral_offset_m", self.lateral_offset_m)
            .or_else(|| finite("ego.heading_rad", self.heading_rad))
            .or_else(|| finite("ego.speed_mps", self.speed_mps))
            .or_else(|| finite("ego.accel_mps2", self.accel_mps2))
            .or_else(|| finite("ego.length_m", self.length_m))
            .or_else(|| {
                self.merge_end_distance_m
                    .and_then(|d| finite("ego.merge_end_distance_m", d))
            })
            .or_else(|| positive_length("ego.length_m", self.length_m))
    }
}

impl Neighbour {
    fn invalid_reason_named(&self, who: &str) -> Option<Invalid> {
        finite(&format!("{who}.gap_m"), self.gap_m)
            .or_else(|| finite(&format!("{who}.speed_mps"), self.speed_mps))
            .or_else(|| finite(&format!("{who}.accel_mps2"), self.accel_mps2))
            .or_else(|| finite(&format!("{who}.length_m"), self.length_m))
            .or_else(|| positive_length(&format!("{who}.length_m"), self.length_m))
    }
}

impl Validate for SurroundingsView {
    fn invalid_reason(&self) -> Option<Invalid> {
        if self.stale_sensors > 0 {
            return Some(Invalid::StaleSensors {
                count: self.stale_sensors,
            });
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

impl Validate for MergeRiskView {
    fn invalid_reason(&self) -> Option<Invalid> {
        let probability = |field: &str, value: f64| {
            (!(0.0..=1.0).contains(&value)).then(|| Invalid::NotProbability {
                field: field.to_owned(),
                value,
            })
        };
        [("risk.lead", self.lead), ("risk.lag", self.lag)]
            .iter()
            .find_map(|(who, s)| probability(&format!("{who}.posterior"), s.posterior))
            .or_else(|| probability("risk.threshold", self.threshold))
    }
}

/// The value of `input` if it is present, valid and fresh at `now`: its age
/// `now − stamp_s` must lie in `[−max_age_s, max_age_s]` (a stamp from the future beyond
/// the bound is as suspect as a stale one). Otherwise why, naming the input.
pub fn fresh<T: Validate>(
    name: Input,
    input: Option<&Stamped<T>>,
    now: f64,
    max_age_s: f64,
) -> Result<&T, Unusable> {
    let fail = |fault| Unusable { input: name, fault };
    let Some(s) = input else {
        return Err(fail(InputFault::Missing));
    };
    let age = now - s.stamp_s;
    if !age.is_finite() {
        return Err(fail(InputFault::StampNotFinite { stamp_s: s.stamp_s }));
    }
    if age > max_age_s {
        return Err(fail(InputFault::Stale {
            age_s: age,
            max_age_s,
        }));
    }
    if age < -max_age_s {
        return Err(fail(InputFault::Future {
            stamp_s: s.stamp_s,
            ahead_s: -age,
        }));
    }
    match s.value.invalid_reason() {
        Some(r) => Err(fail(InputFault::Invalid(r))),
        None => Ok(&s.value),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn risk(p: f64) -> MergeRiskView {
        let side = SideRiskView {
            seen: true,
            posterior: p,
        };
        MergeRiskView {
            lead: side,
            lag: side,
            threshold: 0.5,
        }
    }

    #[test]
    fn freshness_bounds_are_inclusive_and_named() {
        let r = Stamped::new(10.0, risk(0.1));
        let risk_fault = |e: Unusable| {
            assert_eq!(e.input, Input::Risk);
            e.fault
        };
        assert!(fresh(Input::Risk, Some(&r), 10.6, 0.6).is_ok());
        assert!(fresh(Input::Risk, Some(&r), 9.4, 0.6).is_ok());
        let e = fresh(Input::Risk, Some(&r), 10.61, 0.6).unwrap_err();
        assert!(e.to_string().starts_with("risk: stale (0.610 s old"), "{e}");
        assert!(matches!(risk_fault(e), InputFault::Stale { max_age_s, .. } if max_age_s == 0.6));
        let e = fresh(Input::Risk, Some(&r), 9.3, 0.6).unwrap_err();
        assert!(e.to_string().contains("future"), "{e}");
        assert!(matches!(risk_fault(e), InputFault::Future { stamp_s, .. } if stamp_s == 10.0));
        let e = fresh::<MergeRiskView>(Input::Risk, None, 10.0, 0.6).unwrap_err();
        assert_eq!(e.to_string(), "risk: missing");
        assert_eq!(risk_fault(e), InputFault::Missing);
        let bad = Stamped::new(10.0, risk(f64::NAN));
        let e = fresh(Input::Risk, Some(&bad), 10.0, 0.6).unwrap_err();
        assert_eq!(
            e.to_string(),
            "risk: risk.lead.posterior = NaN is not in [0, 1]"
        );
        assert!(matches!(
            risk_fault(e),
            InputFault::Invalid(Invalid::NotProbability { field, .. }) if field == "risk.lead.posterior"
        ));
        let mut t = risk(0.1);
        t.threshold = f64::NAN;
        let e = fresh(Input::Risk, Some(&Stamped::new(10.0, t)), 10.0, 0.6).unwrap_err();
        assert!(e.to_string().contains("risk.threshold"), "{e}");
    }
}
