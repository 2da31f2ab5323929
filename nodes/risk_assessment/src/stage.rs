//! The risk node's per-cycle logic on wire messages: `Surroundings` → `MergeRisk`.
//!
//! The DDS node and the in-process experiment runner both call [`RiskStage::step`], so a
//! replay over DDS and a lockstep run in one process compute the same posteriors, and
//! reject the same inputs: a `Surroundings` failing
//! [`riskmerge_msgs::checks::check_surroundings`] gives no `MergeRisk` for that cycle
//! ([`RiskError::Implausible`]; the planner then sees no risk for it).
//!
//! Mapping (METHOD.md §1–4):
//! - lead side: `Acce_Merge` = `ego_accel_mps2`, `Remaining_Distance` =
//!   `remaining_distance_m`, `Speed_lead`/`Acce_lead`/`Gap_lead` from `lead`;
//! - lag side: `Speed_Merge`, `Acce_Merge` of the AV, `Speed_lag`/`Acce_lag`/`Gap_lag`
//!   from `lag`, `speed_dif = Speed_lag − Speed_Merge`;
//! - TTC: lead `ttc(gap, v_AV − v_lead, a_AV − a_lead)`, lag `ttc(gap, v_lag − v_AV,
//!   a_lag − a_AV)`; `conflict` = TTC ≤ τ (2 s); `risk_status` = either side in conflict;
//! - a side whose `PerceivedVehicle.present` is false: `vehicle_seen` false, posterior 0,
//!   no conflict (METHOD.md §4 **\[choice\]**);
//! - **\[choice\]** when `remaining_distance_valid` is false (no merge lane ahead) the
//!   models are evaluated with `Remaining_Distance = 0` and the message says 0; only the
//!   merge FSM's State 2 (inside the merge zone, where it is valid) acts on the result.
//!
//! The message's stamp is the perception stamp it was computed from; `cycle` counts the
//! stage's steps from 0.

use riskmerge_msgs::checks::check_surroundings;
use riskmerge_msgs::riskmerge_msgs::msg::{
    MergeRisk, PerceivedVehicle, SideRisk as SideRiskMsg, Surroundings,
};
use riskmerge_msgs::std_msgs::msg::Header;

use crate::config::RiskConfig;
use crate::error::{RiskError, finite};
use crate::model::{RiskModel, SideAssessment};
use crate::posterior::PosteriorRule;
use crate::prior::{MergeLagInputs, MergeLeadInputs};
use crate::ttc::ttc_case;

/// Seconds ↔ stamps: the one conversion of `riskmerge_msgs::time`, under the names the
/// stages use.
pub use riskmerge_msgs::time::{from_sec as sec_to_stamp, to_sec as stamp_to_sec};

/// The risk node's stage: the models of a config and the cycle counter.
#[derive(Debug, Clone)]
pub struct RiskStage {
    model: RiskModel,
    cycle: u32,
}

impl RiskStage {
    /// A stage with the models of `config`.
    pub fn new(config: RiskConfig) -> Result<Self, RiskError> {
        Ok(RiskStage {
            model: RiskModel::new(config)?,
            cycle: 0,
        })
    }

    /// The models in use.
    pub fn model(&self) -> &RiskModel {
        &self.model
    }

    /// One cycle: the merge risk of both sides. An implausible `Surroundings` is
    /// [`RiskError::Implausible`] (the cycle counter does not advance: nothing was
    /// evaluated); a non-finite model input is an error naming it (the cycle counter still
    /// advances, so a gap in `cycle` shows a skipped message).
    pub fn step(&mut self, s: &Surroundings) -> Result<MergeRisk, RiskError> {
        check_surroundings(s)?;
        let cycle = self.cycle;
        self.cycle = self.cycle.wrapping_add(1);
        let cfg = self.model.config();
        let tau = cfg.merge.tau;
        let eps = cfg.ttc.accel_epsilon;
        // The AV's own state enters both sides and the message even when no vehicle is seen.
        let remaining = if s.remaining_distance_valid {
            finite("Remaining_Distance", s.remaining_distance_m)?
        } else {
            0.0
        };
        let v = finite("Speed_Merge", s.ego_speed_mps)?;
        let a = finite("Acce_Merge", s.ego_accel_mps2)?;
        let lead_in = s.lead.present.then_some(MergeLeadInputs {
            acce_merge: a,
            remaining_distance: remaining,
            speed_lead: s.lead.speed_mps,
            acce_lead: s.lead.accel_mps2,
            gap_lead: s.lead.gap_m,
        });
        let lag_in = s.lag.present.then_some(MergeLagInputs {
            speed_merge: v,
            acce_merge: a,
            speed_lag: s.lag.speed_mps,
            acce_lag: s.lag.accel_mps2,
            gap_lag: s.lag.gap_m,
            remaining_distance: remaining,
        });
        let lead = self.model.lead(lead_in.as_ref())?;
        let lag = self.model.lag(lag_in.as_ref())?;
        let lead_ttc = s.lead.present.then(|| {
            ttc_case(
                s.lead.gap_m,
                v - s.lead.speed_mps,
                a - s.lead.accel_mps2,
                eps,
            )
            .0
        });
        let lag_ttc = s
            .lag
            .present
            .then(|| ttc_case(s.lag.gap_m, s.lag.speed_mps - v, s.lag.accel_mps2 - a, eps).0);
        let side = |which: u8, p: &PerceivedVehicle, r: &SideAssessment, ttc: Option<f64>| {
            side_msg(which, p, r, ttc, v, a, remaining, tau)
        };
        let lead_msg = side(SideRiskMsg::SIDE_LEAD, &s.lead, &lead, lead_ttc);
        let lag_msg = side(SideRiskMsg::SIDE_LAG, &s.lag, &lag, lag_ttc);
        let threshold = cfg.merge.threshold;
        Ok(MergeRisk {
            header: Header {
                stamp: s.header.stamp.clone(),
                frame_id: s.header.frame_id.clone(),
            },
            safe_to_merge: lead_msg.posterior < threshold && lag_msg.posterior < threshold,
            risk_status: lead_msg.conflict || lag_msg.conflict,
            lead: lead_msg,
            lag: lag_msg,
            threshold,
            cycle,
        })
    }
}

fn rule_code(rule: PosteriorRule) -> u8 {
    match rule {
        PosteriorRule::Bayes => SideRiskMsg::POSTERIOR_BAYES,
        PosteriorRule::BothZeroOverlap => SideRiskMsg::POSTERIOR_BOTH_ZERO_OVERLAP,
        PosteriorRule::BothZeroPrior => SideRiskMsg::POSTERIOR_BOTH_ZERO_PRIOR,
        PosteriorRule::NoVehicle => SideRiskMsg::POSTERIOR_NO_VEHICLE,
    }
}

#[allow(clippy::too_many_arguments)]
fn side_msg(
    which: u8,
    p: &PerceivedVehicle,
    r: &SideAssessment,
    ttc: Option<f64>,
    av_speed: f64,
    av_accel: f64,
    remaining: f64,
    tau: f64,
) -> SideRiskMsg {
    let seen = r.vehicle_seen;
    let ttc_s = ttc.unwrap_or(f64::INFINITY);
    let ttc_finite = ttc_s.is_finite();
    let value = |x: f64| if seen { x } else { 0.0 };
    SideRiskMsg {
        side: which,
        vehicle_seen: seen,
        track_id: if seen { p.track_id } else { 0 },
        gap_m: value(p.gap_m),
        av_speed_mps: av_speed,
        av_accel_mps2: av_accel,
        other_speed_mps: value(p.speed_mps),
        other_accel_mps2: value(p.accel_mps2),
        remaining_distance_m: remaining,
        speed_dif_mps: if which == SideRiskMsg::SIDE_LAG {
            value(p.speed_mps - av_speed)
        } else {
            0.0
        },
        prior: r.prior.p,
        lik_risky: r.likelihoods.risky(),
        lik_safe: r.likelihoods.safe(),
        posterior: r.posterior.value,
        posterior_rule: rule_code(r.posterior.rule),
        ttc_s,
        ttc_finite,
        ttc_threshold_s: tau,
        conflict: seen && ttc_s <= tau,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logistic::logistic;

    fn vehicle(gap: f64, speed: f64, accel: f64) -> PerceivedVehicle {
        PerceivedVehicle {
            present: true,
            track_id: 7,
            gap_m: gap,
            speed_mps: speed,
            accel_mps2: accel,
            ..PerceivedVehicle::default()
        }
    }

    fn scene() -> Surroundings {
        Surroundings {
            header: Header {
                stamp: sec_to_stamp(12.34),
                frame_id: "av".to_string(),
            },
            ego_speed_mps: 20.0,
            ego_accel_mps2: 0.5,
            lane_index: 0,
            remaining_distance_valid: true,
            remaining_distance_m: 80.0,
            lead: vehicle(10.0, 18.0, 0.0),
            lag: vehicle(30.0, 22.0, 0.0),
            ..Surroundings::default()
        }
    }

    #[test]
    fn implausible_ego_state_is_an_error_even_with_no_vehicle_seen() {
        let empty = Surroundings {
            lead: PerceivedVehicle::default(),
            lag: PerceivedVehicle::default(),
            ..scene()
        };
        let mut st = RiskStage::new(RiskConfig::default()).unwrap();
        assert!(st.step(&empty).is_ok());
        for (name, bad) in [
            (
                "ego_speed_mps",
                Surroundings {
                    ego_speed_mps: f64::NAN,
                    ..empty.clone()
                },
            ),
            (
                "ego_accel_mps2",
                Surroundings {
                    ego_accel_mps2: f64::INFINITY,
                    ..empty.clone()
                },
            ),
            (
                "remaining_distance_m",
                Surroundings {
                    remaining_distance_m: f64::NEG_INFINITY,
                    ..empty.clone()
                },
            ),
        ] {
            match st.step(&bad) {
                Err(RiskError::Implausible(e)) => assert_eq!(e.field(), name),
                other => panic!("{name}: {other:?}"),
            }
        }
        // Rejected before anything is evaluated: the cycle counter did not advance.
        assert_eq!(st.step(&empty).map(|m| m.cycle), Ok(1));
        // An invalid remaining distance is not read.
        let unread = Surroundings {
            remaining_distance_valid: false,
            remaining_distance_m: f64::NAN,
            ..empty
        };
        assert!(st.step(&unread).is_ok());
    }

    #[test]
    fn stamps_round_trip_on_the_step_grid() {
        for k in [0u64, 1, 7, 600, 123_456] {
            let t = k as f64 * 0.02;
            let s = sec_to_stamp(t);
            assert_eq!(u64::from(s.nanosec) % 20_000_000, 0, "{k}");
            assert!((stamp_to_sec(&s) - t).abs() < 1e-9);
        }
        let neg = sec_to_stamp(-0.5);
        assert_eq!((neg.sec, neg.nanosec), (-1, 500_000_000));
    }

    #[test]
    fn lead_prior_and_ttc_by_hand() {
        let mut st = RiskStage::new(RiskConfig::default()).unwrap();
        let m = st.step(&scene()).unwrap();
        // Lead prior, METHOD §2 coefficients:
        // 1.349326 − 0.443147·0.5 + 0.051307·80 − 0.634264·18 − 0.496883·0 − 0.574225·10
        let z = 1.349326 - 0.443147 * 0.5 + 0.051307 * 80.0 - 0.634264 * 18.0 - 5.74225;
        assert!((m.lead.prior - logistic(z)).abs() < 1e-12);
        // Lead TTC: closing 2 m/s, closing accel 0.5: ¼t² + 2t − 10 = 0 → t² + 8t − 40 = 0 → t = −4 + √56.
        assert!((m.lead.ttc_s - (-4.0 + 56f64.sqrt())).abs() < 1e-12);
        assert!(m.lead.conflict == (m.lead.ttc_s <= 2.0));
        // Lag: closing 2 m/s, accel −0.5: −¼t² + 2t − 30 = 0 has no real root → ∞.
        assert!(!m.lag.ttc_finite && m.lag.ttc_s.is_infinite());
        assert!((m.lag.speed_dif_mps - 2.0).abs() < 1e-12);
        assert_eq!(m.header.stamp, sec_to_stamp(12.34));
        assert_eq!(m.cycle, 0);
        assert_eq!(st.step(&scene()).unwrap().cycle, 1);
        let both = m.lead.posterior < 0.5 && m.lag.posterior < 0.5;
        assert_eq!(m.safe_to_merge, both);
        assert_eq!(m.risk_status, m.lead.conflict || m.lag.conflict);
    }

    #[test]
    fn unseen_side_has_no_risk_and_bad_input_is_named() {
        let mut st = RiskStage::new(RiskConfig::default()).unwrap();
        let mut s = scene();
        s.lag = PerceivedVehicle::default();
        let m = st.step(&s).unwrap();
        assert!(!m.lag.vehicle_seen && !m.lag.conflict);
        assert_eq!(m.lag.posterior, 0.0);
        assert_eq!(m.lag.posterior_rule, SideRiskMsg::POSTERIOR_NO_VEHICLE);
        assert_eq!(m.lag.side, SideRiskMsg::SIDE_LAG);
        s.lead.gap_m = f64::NAN;
        let e = st.step(&s).unwrap_err();
        assert!(
            matches!(&e, RiskError::Implausible(i) if i.field() == "lead.gap_m"),
            "{e}"
        );
        assert_eq!(e.to_string(), "lead.gap_m = NaN is outside [-30, 10000]");
    }
}
