//! Kinematic bicycle model (Kong, Pfeiffer, Schildbach & Borrelli 2015; METHOD.md §6).
//!
//! ```text
//! β = atan( l_r / (l_f + l_r) · tan δ )
//! ẋ = v·cos(ψ + β),  ẏ = v·sin(ψ + β),  ψ̇ = v / l_r · sin β,  v̇ = a
//! ```
//! `(x, y)` is the centre of gravity, which with the default geometry (l_f = l_r, equal
//! overhangs) is also the centre of the footprint. Speed is kept ≥ 0 (no reversing): the
//! longitudinal part integrates with [`crate::idm::integrate`]'s stopping rule.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Vehicle geometry. [`Default`] gives METHOD.md §6's **[choice]**: l_f = l_r = 1.4 m,
/// length 5 m, width 2 m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BicycleParams {
    /// Distance from the centre of gravity to the front axle (m).
    pub lf: f64,
    /// Distance from the centre of gravity to the rear axle (m).
    pub lr: f64,
    /// Overall length (m).
    pub length: f64,
    /// Overall width (m).
    pub width: f64,
}

impl Default for BicycleParams {
    fn default() -> Self {
        BicycleParams {
            lf: 1.4,
            lr: 1.4,
            length: 5.0,
            width: 2.0,
        }
    }
}

/// State of the bicycle model.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BicycleState {
    /// Longitudinal position of the centre of gravity (m).
    pub x: f64,
    /// Lateral position of the centre of gravity (m).
    pub y: f64,
    /// Heading ψ (rad), 0 along +x.
    pub psi: f64,
    /// Speed (m/s), ≥ 0.
    pub v: f64,
}

impl BicycleParams {
    /// Slip angle β at the centre of gravity for steering angle `steer` (rad).
    pub fn slip_angle(&self, steer: f64) -> f64 {
        (self.lr / (self.lf + self.lr) * steer.tan()).atan()
    }

    /// Yaw rate ψ̇ (rad/s) at speed `v` and steering angle `steer`: `v / l_r · sin β`.
    pub fn yaw_rate(&self, v: f64, steer: f64) -> f64 {
        v / self.lr * self.slip_angle(steer).sin()
    }

    /// Time derivative `[ẋ, ẏ, ψ̇, v̇]` of `s` under steering `steer` and acceleration `accel`.
    pub fn derivatives(&self, s: &BicycleState, steer: f64, accel: f64) -> [f64; 4] {
        let beta = self.slip_angle(steer);
        [
            s.v * (s.psi + beta).cos(),
            s.v * (s.psi + beta).sin(),
            s.v / self.lr * beta.sin(),
            accel,
        ]
    }

    /// One RK4 step of length `dt` with `steer` and `accel` held constant. When the speed
    /// would cross zero within the step, the vehicle stops: the step is split at the stopping
    /// time and the vehicle rests for the remainder.
    pub fn step(&self, s: &BicycleState, steer: f64, accel: f64, dt: f64) -> BicycleState {
        if s.v + accel * dt < 0.0 {
            let t_stop = if accel < 0.0 {
                (s.v.max(0.0) / -accel).min(dt)
            } else {
                0.0
            };
            let mut out = if t_stop > 0.0 {
                self.rk4(s, steer, accel, t_stop)
            } else {
                *s
            };
            out.v = 0.0;
            return out;
        }
        self.rk4(s, steer, accel, dt)
    }

    fn rk4(&self, s: &BicycleState, steer: f64, accel: f64, dt: f64) -> BicycleState {
        let add = |base: &BicycleState, k: &[f64; 4], h: f64| BicycleState {
            x: base.x + h * k[0],
            y: base.y + h * k[1],
            psi: base.psi + h * k[2],
            v: base.v + h * k[3],
        };
        let k1 = self.derivatives(s, steer, accel);
        let k2 = self.derivatives(&add(s, &k1, dt / 2.0), steer, accel);
        let k3 = self.derivatives(&add(s, &k2, dt / 2.0), steer, accel);
        let k4 = self.derivatives(&add(s, &k3, dt), steer, accel);
        let mut k = [0.0; 4];
        for i in 0..4 {
            k[i] = (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
        }
        let mut out = add(s, &k, dt);
        out.v = out.v.max(0.0);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_rate_closed_form() {
        let p = BicycleParams::default();
        // δ = 0.1 rad: tan δ = 0.100334672; β = atan(0.5·tan δ) = atan(0.050167336);
        // sin β = 0.050167336 / √(1 + 0.050167336²) = 0.05010434;
        // ψ̇ = 20 / 1.4 · sin β = 0.7157763 rad/s.
        let t = 0.1f64.tan() * 0.5;
        let expect = 20.0 / 1.4 * t / (1.0 + t * t).sqrt();
        assert!((expect - 0.715_776).abs() < 1e-5);
        assert!((p.yaw_rate(20.0, 0.1) - expect).abs() < 1e-12);
        assert_eq!(p.yaw_rate(20.0, 0.0), 0.0);
        // Integrated heading after 1 s at constant speed equals ψ̇·t.
        let mut s = BicycleState {
            v: 20.0,
            ..Default::default()
        };
        for _ in 0..50 {
            s = p.step(&s, 0.1, 0.0, 0.02);
        }
        assert!((s.psi - expect).abs() < 1e-10, "{}", s.psi);
    }

    #[test]
    fn constant_steer_drives_a_circle() {
        let p = BicycleParams::default();
        let steer = 0.2;
        let v = 10.0;
        // Radius of the centre of gravity's circle: R = l_r / sin β.
        let r = p.lr / p.slip_angle(steer).sin();
        let period = 2.0 * std::f64::consts::PI * r / v;
        let n = 20_000;
        let dt = period / n as f64;
        let mut s = BicycleState {
            v,
            ..Default::default()
        };
        let mut max_dev: f64 = 0.0;
        // Circle centre: perpendicular to the velocity direction β at the start.
        let beta = p.slip_angle(steer);
        let (cx, cy) = (-r * beta.sin(), r * beta.cos());
        for _ in 0..n {
            s = p.step(&s, steer, 0.0, dt);
            max_dev = max_dev.max((((s.x - cx).powi(2) + (s.y - cy).powi(2)).sqrt() - r).abs());
        }
        assert!(max_dev < 1e-6, "deviation {max_dev}");
        assert!(s.x.abs() < 1e-6 && s.y.abs() < 1e-6, "{s:?}");
    }

    #[test]
    fn braking_stops_without_reversing() {
        let p = BicycleParams::default();
        let mut s = BicycleState {
            v: 1.0,
            ..Default::default()
        };
        s = p.step(&s, 0.0, -10.0, 0.2);
        assert_eq!(s.v, 0.0);
        // Stopped after 0.1 s having travelled v²/(2|a|) = 0.05 m.
        assert!((s.x - 0.05).abs() < 1e-12, "{}", s.x);
        let again = p.step(&s, 0.0, -10.0, 0.2);
        assert_eq!(again, s);
    }

    #[test]
    fn straight_line_matches_ballistic() {
        let p = BicycleParams::default();
        let s = p.step(
            &BicycleState {
                v: 10.0,
                ..Default::default()
            },
            0.0,
            2.0,
            0.5,
        );
        assert!((s.x - 5.25).abs() < 1e-12 && (s.v - 11.0).abs() < 1e-12 && s.y == 0.0);
    }
}
