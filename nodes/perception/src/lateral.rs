//! The AV's lateral state relative to the road, `[y, ψ]` (road-frame y of the centre, heading
//! relative to the straight road), as an extended Kalman filter.
//!
//! - **Prediction** integrates the kinematics `ẏ = v·sin ψ`, `ψ̇ = r` over `dt` with the
//!   speed `v` of the longitudinal filter and the yaw rate `r` of wheel odometry, at the
//!   interval's midpoint heading: `y += v·dt·sin(ψ + r·dt/2)`, `ψ += r·dt`, Jacobian
//!   `F = [[1, v·dt·cos(ψ + r·dt/2)], [0, 1]]`. Process noise: `q_y·dt` on y (unmodelled
//!   lateral slip), and on ψ the integrated yaw-rate noise `(σ_r·dt)²` when the interval's
//!   rate was measured, else `q_ψ,free·dt` (heading wanders freely while odometry is out).
//! - **Measurements** are scalar: a heading `ψ` (a camera's marking direction), a
//!   position `y` (GPS, or a camera's marking against the map).
//!
//! Between camera frames (20 Hz) the heading therefore follows the measured yaw rate
//! instead of being held: at 25 m/s and a yaw rate of 0.5 rad/s a held heading is 25 mrad
//! off by the next frame, and the lateral controller acts on exactly that error.

use nalgebra::{Matrix2, Vector2};

/// Heading random-walk density while no yaw rate is measured (rad²/s): about 0.1 rad of
/// drift per second unobserved **[choice]**.
pub const FREE_HEADING_PSD: f64 = 0.01;

/// The filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralFilter {
    /// `[y, ψ]`.
    pub x: Vector2<f64>,
    /// Covariance.
    pub p: Matrix2<f64>,
    /// Time of the state (s).
    pub t: f64,
}

/// Noise of the prediction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralNoise {
    /// White lateral-velocity density on y (m²/s).
    pub y_psd: f64,
    /// Standard deviation of one measured yaw rate (rad/s).
    pub yaw_rate_sd: f64,
}

impl LateralFilter {
    /// A filter at `(y, ψ)` with standard deviations `sd`, at time `t`.
    pub fn new(t: f64, y: f64, psi: f64, sd: [f64; 2]) -> Self {
        LateralFilter {
            x: Vector2::new(y, psi),
            p: Matrix2::new(sd[0] * sd[0], 0.0, 0.0, sd[1] * sd[1]),
            t,
        }
    }

    /// Propagates to `t` at speed `v` with yaw rate `r` (`None`: not measured, taken as 0
    /// with [`FREE_HEADING_PSD`]). Does nothing for `t` not after the state's time.
    pub fn predict(&mut self, t: f64, v: f64, r: Option<f64>, noise: &LateralNoise) {
        let dt = t - self.t;
        if dt.is_nan() || dt <= 0.0 || !v.is_finite() {
            return;
        }
        let rate = r.filter(|r| r.is_finite()).unwrap_or(0.0);
        let mid = self.x[1] + 0.5 * rate * dt;
        self.x[0] += v * dt * mid.sin();
        self.x[1] += rate * dt;
        let f = Matrix2::new(1.0, v * dt * mid.cos(), 0.0, 1.0);
        let q_psi = match r {
            Some(_) => (noise.yaw_rate_sd * dt).powi(2),
            None => FREE_HEADING_PSD * dt,
        };
        let q = Matrix2::new(noise.y_psd * dt, 0.0, 0.0, q_psi);
        self.p = f * self.p * f.transpose() + q;
        self.t = t;
    }

    /// Updates component `i` (0 = y, 1 = ψ) with measurement `z` of variance `var`.
    pub fn update(&mut self, i: usize, z: f64, var: f64) {
        let s = self.p[(i, i)] + var;
        if s.is_nan() || s <= 0.0 || !z.is_finite() {
            return;
        }
        let k: Vector2<f64> = self.p.column(i) / s;
        self.x += k * (z - self.x[i]);
        let row = self.p.row(i).into_owned();
        self.p -= k * row;
        self.p = (self.p + self.p.transpose()) * 0.5;
    }

    /// The state extrapolated to `t` with yaw rate `r` (the filter itself is unchanged).
    pub fn at(&self, t: f64, v: f64, r: Option<f64>) -> (f64, f64) {
        let mut f = *self;
        f.predict(
            t,
            v,
            r,
            &LateralNoise {
                y_psd: 0.0,
                yaw_rate_sd: 0.0,
            },
        );
        (f.x[0], f.x[1])
    }

    /// Whether state and covariance are finite.
    pub fn is_finite(&self) -> bool {
        self.x.iter().chain(self.p.iter()).all(|v| v.is_finite()) && self.t.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOISE: LateralNoise = LateralNoise {
        y_psd: 0.01,
        yaw_rate_sd: 0.002,
    };

    #[test]
    fn prediction_integrates_the_arc() {
        // 20 m/s, ψ0 = 0.1 rad, r = 0.2 rad/s for 0.5 s: ψ = 0.2; y = ∫ v·sin(0.1 + 0.2 τ) dτ
        // = v/r·(cos 0.1 − cos 0.2) = 100·(0.995004165 − 0.980066578) = 1.4937587 m.
        let mut f = LateralFilter::new(0.0, 0.0, 0.1, [0.1, 0.01]);
        for k in 1..=25 {
            f.predict(f64::from(k) * 0.02, 20.0, Some(0.2), &NOISE);
        }
        assert!((f.x[1] - 0.2).abs() < 1e-12, "{}", f.x[1]);
        let exact = 100.0 * (0.1f64.cos() - 0.2f64.cos());
        // Midpoint rule, 25 intervals: error ≈ v·r²·T·dt²/24·cos ≈ 1e-6 m.
        assert!((f.x[0] - exact).abs() < 1e-5, "{} vs {exact}", f.x[0]);
    }

    #[test]
    fn heading_measurements_pull_y_through_the_correlation() {
        // After driving, y and ψ are correlated (dy/dψ = v·dt > 0): a heading measurement
        // below the estimate must lower y too.
        let mut f = LateralFilter::new(0.0, 0.0, 0.0, [0.05, 0.05]);
        f.predict(0.1, 25.0, None, &NOISE);
        assert!(f.p[(0, 1)] > 0.0);
        let y0 = f.x[0];
        f.update(1, -0.05, 0.005f64.powi(2));
        assert!(f.x[1] < -0.04 && f.x[0] < y0, "{:?}", f.x);
    }

    #[test]
    fn unmeasured_yaw_rate_grows_the_heading_variance_faster() {
        let mut a = LateralFilter::new(0.0, 0.0, 0.0, [0.1, 0.01]);
        let mut b = a;
        a.predict(1.0, 10.0, Some(0.0), &NOISE);
        b.predict(1.0, 10.0, None, &NOISE);
        assert!(b.p[(1, 1)] > a.p[(1, 1)] + 0.9 * FREE_HEADING_PSD);
        // Non-finite or backwards inputs leave the state alone.
        let c = a;
        a.predict(0.5, 10.0, Some(0.0), &NOISE);
        a.predict(2.0, f64::NAN, Some(0.0), &NOISE);
        a.update(0, f64::INFINITY, 0.1);
        assert_eq!(a, c);
    }
}
