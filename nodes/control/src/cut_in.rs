//! Defensive speed next to a merge lane (**[choice]**, not in METHOD.md).
//!
//! A vehicle in a merge lane that ends has to leave it, and an impatient driver there may
//! pull out in front of the AV at walking pace. Perception places such a vehicle in the
//! AV's lane only once its footprint reaches it: from standstill that takes about 2 s
//! (heading 0.3 rad, 1.5–2.5 m/s²), by which time an AV passing at freeway speed has no
//! room left to stop (the soak's collisions, `docs/experiments/soak/README.md`). So while a
//! vehicle is ahead in the merge lane beside the AV (`Surroundings.merging`), the AV keeps
//! a speed from which it could still stop behind it if it pulled out now: noticing it
//! `reaction_s` later, then braking at `brake_decel_mps2`, with `min_gap_m` left,
//!
//! `Δv·τ + Δv² / (2·b) ≤ gap − g_min`, Δv = v_AV − v_other, so
//! `v_max = v_other + b·(√(τ² + 2·(gap − g_min)/b) − τ)` (v_other when gap ≤ g_min).
//!
//! The AV approaches `v_max` with time constant `time_constant_s`:
//! `a = (v_max − v_AV) / time_constant_s`, and the smaller of this and the IDM acceleration
//! is applied. Passing a queue of stopped ramp vehicles, the AV slows to their speed
//! beside the first, which then merges in front of it (its lag gap is open).

use riskmerge_dynamics::idm::Leader;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::config::{ConfigError, check};

/// The defensive speed next to a merge lane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CutInConfig {
    /// Whether the AV limits its speed for a vehicle ahead in the merge lane.
    pub enabled: bool,
    /// Time from the vehicle's pull-out until the AV brakes (s, >= 0).
    pub reaction_s: f64,
    /// Braking the AV then applies (m/s², > 0, at most `idm.max_decel`).
    pub brake_decel_mps2: f64,
    /// Gap left behind the vehicle once stopped closing (m, >= 0).
    pub min_gap_m: f64,
    /// Time constant of the approach to the speed limit (s, > 0).
    pub time_constant_s: f64,
}

impl Default for CutInConfig {
    fn default() -> Self {
        CutInConfig {
            enabled: true,
            reaction_s: 2.0,
            brake_decel_mps2: 6.0,
            min_gap_m: 2.0,
            time_constant_s: 1.0,
        }
    }
}

impl CutInConfig {
    /// Checks every field (`max_decel`: the IDM's physical braking limit).
    pub fn validate(&self, max_decel: f64) -> Result<(), ConfigError> {
        check(
            "cut_in.reaction_s",
            self.reaction_s,
            self.reaction_s >= 0.0,
            ">= 0 s",
        )?;
        let b = self.brake_decel_mps2;
        check(
            "cut_in.brake_decel_mps2",
            b,
            b > 0.0 && b <= max_decel,
            "in (0, idm.max_decel]",
        )?;
        check(
            "cut_in.min_gap_m",
            self.min_gap_m,
            self.min_gap_m >= 0.0,
            ">= 0 m",
        )?;
        check(
            "cut_in.time_constant_s",
            self.time_constant_s,
            self.time_constant_s > 0.0,
            "> 0 s",
        )
    }

    /// The highest speed from which the AV could still stop behind `other` (m/s).
    pub fn max_speed(&self, other: &Leader) -> f64 {
        let v = other.speed.max(0.0);
        let room = other.gap - self.min_gap_m;
        if room <= 0.0 {
            return v;
        }
        let (b, t) = (self.brake_decel_mps2, self.reaction_s);
        v + b * ((t * t + 2.0 * room / b).sqrt() - t)
    }

    /// The acceleration that keeps the AV at or below [`Self::max_speed`], or `None` when
    /// disabled or an input is not finite (the caller then has its own guard).
    pub fn accel(&self, speed: f64, other: &Leader) -> Option<f64> {
        if !(self.enabled && speed.is_finite() && other.gap.is_finite() && other.speed.is_finite())
        {
            return None;
        }
        Some((self.max_speed(other) - speed.max(0.0)) / self.time_constant_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_speed_against_hand_values() {
        let c = CutInConfig::default();
        // Stopped vehicle 50 m ahead: room 48 m, b = 6, τ = 2:
        // Δv = 6·(√(4 + 16) − 2) = 14.83 m/s; check: 14.83·2 + 14.83²/12 = 48.
        let v = c.max_speed(&Leader {
            gap: 50.0,
            speed: 0.0,
        });
        assert!((v - 6.0 * (20.0f64.sqrt() - 2.0)).abs() < 1e-12);
        let dv = v;
        assert!((dv * 2.0 + dv * dv / 12.0 - 48.0).abs() < 1e-9);
        // Moving at 5 m/s: the same closing speed on top.
        let w = c.max_speed(&Leader {
            gap: 50.0,
            speed: 5.0,
        });
        assert!((w - 5.0 - dv).abs() < 1e-12);
        // Within the minimum gap (or beside it): its own speed.
        for gap in [2.0, 0.5, -3.0] {
            assert_eq!(c.max_speed(&Leader { gap, speed: 3.0 }), 3.0);
        }
        // No reaction time: plain stopping distance, Δv = √(2·b·room).
        let z = CutInConfig {
            reaction_s: 0.0,
            ..c
        };
        let u = z.max_speed(&Leader {
            gap: 14.0,
            speed: 0.0,
        });
        assert!((u - (2.0f64 * 6.0 * 12.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn accel_approaches_the_limit_and_guards_its_inputs() {
        let c = CutInConfig::default();
        let stopped = Leader {
            gap: 50.0,
            speed: 0.0,
        };
        let vmax = c.max_speed(&stopped);
        let a = c.accel(vmax + 5.0, &stopped).unwrap();
        assert!((a + 5.0).abs() < 1e-12, "{a}");
        assert!(c.accel(vmax - 1.0, &stopped).unwrap() > 0.0);
        assert_eq!(c.accel(f64::NAN, &stopped), None);
        let bad = Leader {
            gap: f64::INFINITY,
            speed: 0.0,
        };
        assert_eq!(c.accel(10.0, &bad), None);
        let off = CutInConfig {
            enabled: false,
            ..c
        };
        assert_eq!(off.accel(30.0, &stopped), None);
    }

    #[test]
    fn validation_names_the_field() {
        let c = CutInConfig {
            brake_decel_mps2: 9.0,
            ..CutInConfig::default()
        };
        let e = c.validate(8.0).unwrap_err().to_string();
        assert!(
            e.contains("cut_in.brake_decel_mps2") && e.contains("idm.max_decel"),
            "{e}"
        );
        assert!(CutInConfig::default().validate(8.0).is_ok());
        let t = CutInConfig {
            time_constant_s: 0.0,
            ..CutInConfig::default()
        };
        assert!(t.validate(8.0).is_err());
    }
}
