//! Intelligent Driver Model (Treiber, Hennecke & Helbing 2000; METHOD.md §5).
//!
//! ```text
//! dv/dt = a·[1 − (v/v0)^δ − (s*(v, Δv)/s)²]
//! s*(v, Δv) = s0 + max(0, v·T + v·Δv / (2·√(a·b)))
//! ```
//! with `v` the own speed, `Δv = v − v_leader` the approach rate and `s` the bumper-to-bumper
//! gap to the leader.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// IDM parameters. [`Default`] gives the values of METHOD.md §5 (the dissertation's AV).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IdmParams {
    /// Desired speed v0 (m/s).
    pub v0: f64,
    /// Minimum standstill gap s0 (m).
    pub s0: f64,
    /// Desired time headway T (s).
    pub time_headway: f64,
    /// Maximum acceleration a (m/s², > 0).
    pub a_max: f64,
    /// Comfortable deceleration b (m/s², > 0).
    pub b_comf: f64,
    /// Acceleration exponent δ.
    pub delta: f64,
}

impl Default for IdmParams {
    fn default() -> Self {
        IdmParams {
            v0: 105.0 / 3.6,
            s0: 2.0,
            time_headway: 1.5,
            a_max: 4.73,
            b_comf: 1.7,
            delta: 4.0,
        }
    }
}

/// The vehicle ahead as IDM sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leader {
    /// Bumper-to-bumper gap (m). Values ≤ 0 mean the vehicles overlap.
    pub gap: f64,
    /// Leader's speed (m/s).
    pub speed: f64,
}

/// Smallest gap used in the interaction term, so that an overlap (gap ≤ 0) gives a large
/// finite braking demand instead of a division by zero.
const MIN_GAP: f64 = 0.01;

impl IdmParams {
    /// Why a parameter set is unusable, or `None` when every parameter is finite and in range.
    pub fn invalid_reason(&self) -> Option<String> {
        let checks: [(&str, f64, bool); 6] = [
            ("v0", self.v0, self.v0 > 0.0),
            ("s0", self.s0, self.s0 >= 0.0),
            ("time_headway", self.time_headway, self.time_headway >= 0.0),
            ("a_max", self.a_max, self.a_max > 0.0),
            ("b_comf", self.b_comf, self.b_comf > 0.0),
            ("delta", self.delta, self.delta > 0.0),
        ];
        checks
            .iter()
            .find(|(_, v, ok)| !v.is_finite() || !ok)
            .map(|(name, v, _)| format!("IDM parameter {name} = {v} is out of range"))
    }

    /// Desired dynamic gap s*(v, Δv) (m), with `dv = v − v_leader`.
    pub fn desired_gap(&self, v: f64, dv: f64) -> f64 {
        let dynamic = v * self.time_headway + v * dv / (2.0 * (self.a_max * self.b_comf).sqrt());
        self.s0 + dynamic.max(0.0)
    }

    /// Free-road term a·[1 − (v/v0)^δ] (m/s²).
    pub fn free_accel(&self, v: f64) -> f64 {
        self.a_max * (1.0 - (v.max(0.0) / self.v0).powf(self.delta))
    }

    /// IDM acceleration (m/s²) at own speed `v` behind `leader` (or on a free road).
    pub fn accel(&self, v: f64, leader: Option<Leader>) -> f64 {
        let free = self.free_accel(v);
        match leader {
            None => free,
            Some(l) => {
                let s_star = self.desired_gap(v, v - l.speed);
                let ratio = s_star / l.gap.max(MIN_GAP);
                free - self.a_max * ratio * ratio
            }
        }
    }

    /// Equilibrium gap at speed `v` behind a leader at the same speed: the `s` where
    /// `accel(v, s) = 0`, i.e. `s = s*(v, 0) / √(1 − (v/v0)^δ)`. Infinite at and above v0.
    pub fn equilibrium_gap(&self, v: f64) -> f64 {
        let rest = 1.0 - (v.max(0.0) / self.v0).powf(self.delta);
        if rest <= 0.0 {
            f64::INFINITY
        } else {
            self.desired_gap(v, 0.0) / rest.sqrt()
        }
    }
}

/// Ballistic update over `dt` with constant acceleration `a`, stopping at zero speed instead
/// of reversing. Returns `(distance travelled, new speed)`.
pub fn integrate(v: f64, a: f64, dt: f64) -> (f64, f64) {
    let v_new = v + a * dt;
    if v_new >= 0.0 {
        (v * dt + 0.5 * a * dt * dt, v_new)
    } else if a < 0.0 {
        // Stops within the step: travels v²/(2|a|) and rests.
        (v.max(0.0) * v.max(0.0) / (2.0 * -a), 0.0)
    } else {
        (0.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_road_acceleration_hand_values() {
        let p = IdmParams::default();
        // At standstill: a.
        assert!((p.accel(0.0, None) - 4.73).abs() < 1e-12);
        // At v0/2: a·(1 − 1/16) = 4.73·15/16 = 4.434375.
        assert!((p.accel(p.v0 / 2.0, None) - 4.434375).abs() < 1e-12);
        // At v0: zero.
        assert!(p.accel(p.v0, None).abs() < 1e-12);
    }

    #[test]
    fn equilibrium_gap_hand_value() {
        let p = IdmParams::default();
        // v = 20 m/s: s* = 2 + 20·1.5 = 32; (20/29.1667)^4 = (0.685714)^4 = 0.221096;
        // s = 32 / √(0.778904) = 32 / 0.882556 = 36.2583.
        let r: f64 = 20.0 / (105.0 / 3.6);
        let expect = 32.0 / (1.0 - r.powi(4)).sqrt();
        assert!((expect - 36.2583).abs() < 1e-3);
        let s = p.equilibrium_gap(20.0);
        assert!((s - expect).abs() < 1e-9);
        // At that gap, with equal speeds, the acceleration is zero.
        let a = p.accel(
            20.0,
            Some(Leader {
                gap: s,
                speed: 20.0,
            }),
        );
        assert!(a.abs() < 1e-9, "{a}");
        assert!(p.equilibrium_gap(p.v0).is_infinite());
    }

    #[test]
    fn desired_gap_braking_term() {
        let p = IdmParams::default();
        // v = 10, dv = 5: 2 + 15 + 50/(2·√(4.73·1.7)) = 17 + 50/5.671 = 25.8167.
        let expect = 17.0 + 50.0 / (2.0 * (4.73f64 * 1.7).sqrt());
        assert!((p.desired_gap(10.0, 5.0) - expect).abs() < 1e-12);
        // Opening gap fast: dynamic part clipped at zero.
        assert!((p.desired_gap(10.0, -50.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn overlap_gives_finite_hard_braking() {
        let p = IdmParams::default();
        let a = p.accel(
            10.0,
            Some(Leader {
                gap: -1.0,
                speed: 0.0,
            }),
        );
        assert!(a.is_finite() && a < -100.0);
    }

    #[test]
    fn ballistic_never_reverses() {
        assert_eq!(integrate(1.0, -10.0, 1.0), (0.05, 0.0));
        assert_eq!(integrate(0.0, -3.0, 0.1), (0.0, 0.0));
        let (dx, v) = integrate(10.0, 2.0, 0.5);
        assert!((dx - 5.25).abs() < 1e-12 && (v - 11.0).abs() < 1e-12);
    }

    #[test]
    fn validation_names_parameter() {
        let p = IdmParams {
            b_comf: 0.0,
            ..IdmParams::default()
        };
        assert!(p.invalid_reason().unwrap().contains("b_comf"));
        assert!(IdmParams::default().invalid_reason().is_none());
    }
}
