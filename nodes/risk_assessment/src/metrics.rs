//! Evaluation metrics (METHOD §9): Gipps' minimum safe gap, time exposed TTC (TET) and
//! time integrated TTC (TIT, the dissertation's inverse-TTC form).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Gipps' minimum safe gap (Eq. 4-1):
/// `S = v_av·τ + v_av²/(2·b_av) − v_lead²/(2·b_lead)` (m), with speeds in m/s, τ in s and
/// the decelerations as positive magnitudes (m/s²).
pub fn gipps_safe_gap(v_av: f64, v_lead: f64, tau: f64, b_av: f64, b_lead: f64) -> f64 {
    v_av * tau + v_av * v_av / (2.0 * b_av) - v_lead * v_lead / (2.0 * b_lead)
}

/// Parameters of the Gipps safe gap (parameter group `metrics.gipps`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Gipps {
    /// Reaction time τ, s.
    pub tau: f64,
    /// The AV's maximum deceleration (positive), m/s².
    pub b_av: f64,
    /// The lead vehicle's maximum deceleration (positive), m/s².
    pub b_lead: f64,
}

impl Gipps {
    /// The minimum safe gap S, m.
    pub fn safe_gap(&self, v_av: f64, v_lead: f64) -> f64 {
        gipps_safe_gap(v_av, v_lead, self.tau, self.b_av, self.b_lead)
    }

    /// `measured gap − S` (≥ 0: the requirement is met).
    pub fn margin(&self, gap: f64, v_av: f64, v_lead: f64) -> f64 {
        gap - self.safe_gap(v_av, v_lead)
    }
}

/// TET and TIT accumulated over time steps k and vehicles n (Eq. 4-2 to 4-5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurrogateSafety {
    /// TTC threshold τ, s.
    pub tau: f64,
    /// Step Δk, s.
    pub dt: f64,
    /// Σ 1[0 ≤ TTC ≤ τ]·Δk, s.
    pub tet: f64,
    /// Σ (1/TTC − 1/τ)·Δk over the same indicator.
    pub tit: f64,
    /// Samples with TTC = 0 (overlaps): counted in TET, left out of TIT where 1/TTC is
    /// infinite **\[choice\]**; collisions are reported on their own.
    pub overlaps: u64,
}

impl SurrogateSafety {
    /// Start with τ and Δk.
    pub fn new(tau: f64, dt: f64) -> Self {
        Self {
            tau,
            dt,
            tet: 0.0,
            tit: 0.0,
            overlaps: 0,
        }
    }

    /// Add one vehicle-step with its TTC (s; ∞ for never, NaN is ignored).
    pub fn add(&mut self, ttc: f64) {
        if (0.0..=self.tau).contains(&ttc) {
            self.tet += self.dt;
            if ttc > 0.0 {
                self.tit += (1.0 / ttc - 1.0 / self.tau) * self.dt;
            } else {
                self.overlaps += 1;
            }
        }
    }

    /// Add one time step k: the TTC of every vehicle n against its own leader.
    pub fn add_step(&mut self, ttcs: impl IntoIterator<Item = f64>) {
        for t in ttcs {
            self.add(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gipps_by_hand() {
        // v_av = 20, v_lead = 21, τ = 0.9, b_av = 4.6, b_lead = 4.2:
        // 18 + 400/9.2 − 441/8.4 = 18 + 43.47826… − 52.5 = 8.97826…
        let g = Gipps {
            tau: 0.9,
            b_av: 4.6,
            b_lead: 4.2,
        };
        let expected = 18.0 + 400.0 / 9.2 - 52.5;
        assert!((g.safe_gap(20.0, 21.0) - expected).abs() < 1e-12);
        assert!((g.margin(30.0, 20.0, 21.0) - (30.0 - expected)).abs() < 1e-12);
        assert_eq!(gipps_safe_gap(0.0, 0.0, 0.9, 4.6, 4.2), 0.0);
    }

    #[test]
    fn tet_and_tit_by_hand() {
        // τ = 2, Δk = 0.2: TTCs 1.0 and 0.5 count; 2.5, ∞ and NaN do not; 2.0 counts
        // with zero TIT.
        let mut s = SurrogateSafety::new(2.0, 0.2);
        s.add_step([1.0, 2.5, f64::INFINITY]);
        s.add_step([0.5, 2.0, f64::NAN]);
        assert!((s.tet - 0.6).abs() < 1e-12);
        // (1 − 0.5)·0.2 + (2 − 0.5)·0.2 + 0 = 0.4
        assert!((s.tit - 0.4).abs() < 1e-12);
        s.add(0.0);
        assert_eq!(s.overlaps, 1);
        assert!((s.tet - 0.8).abs() < 1e-12);
        assert!(s.tit.is_finite());
    }
}
