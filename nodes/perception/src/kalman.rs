//! One-dimensional kinematic Kalman filters on plain numbers.
//!
//! - constant acceleration (state p, v, a; white jerk of spectral density q):
//!   `F = [[1, dt, dt²/2], [0, 1, dt], [0, 0, 1]]`,
//!   `Q = q·[[dt⁵/20, dt⁴/8, dt³/6], [dt⁴/8, dt³/3, dt²/2], [dt³/6, dt²/2, dt]]`;
//! - constant velocity (state p, v; white acceleration q):
//!   `F = [[1, dt], [0, 1]]`, `Q = q·[[dt³/3, dt²/2], [dt²/2, dt]]`.
//!
//! Measurements are of one state component at a time (scalar updates), which is all the
//! sensors here provide (a position or a velocity along one axis).

use nalgebra::{SMatrix, SVector};

/// A linear Kalman filter of `N` kinematic states (N = 2: CV, N = 3: CA; N ≤ 3 is checked
/// at compile time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematic<const N: usize> {
    /// State (p, v[, a]).
    pub x: SVector<f64, N>,
    /// Covariance.
    pub p: SMatrix<f64, N, N>,
    /// Process noise spectral density.
    pub q: f64,
}

impl<const N: usize> Kinematic<N> {
    /// A filter at `x` with diagonal covariance `sd²`.
    pub fn new(x: [f64; N], sd: [f64; N], q: f64) -> Self {
        let mut p = SMatrix::<f64, N, N>::zeros();
        for i in 0..N {
            p[(i, i)] = sd[i] * sd[i];
        }
        Kinematic {
            x: SVector::<f64, N>::from(x),
            p,
            q,
        }
    }

    /// Propagate by `dt` seconds (`dt ≤ 0` does nothing).
    pub fn predict(&mut self, dt: f64) {
        const { assert!(N >= 1 && N <= 3, "Kinematic supports 1 to 3 states") };
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let mut f = SMatrix::<f64, N, N>::identity();
        let mut q = SMatrix::<f64, N, N>::zeros();
        // Integrals of white noise on the highest derivative.
        let t = [1.0, dt, dt * dt, dt.powi(3), dt.powi(4), dt.powi(5)];
        let fact = [1.0, 1.0, 2.0, 6.0, 24.0, 120.0];
        for i in 0..N {
            for j in i..N {
                f[(i, j)] = t[j - i] / fact[j - i];
            }
        }
        for i in 0..N {
            for j in 0..N {
                // Q_ij = q · dt^(k) / (k · a! · b!) with a = N−1−i, b = N−1−j, k = a + b + 1.
                let a = N - 1 - i;
                let b = N - 1 - j;
                let k = a + b + 1;
                q[(i, j)] = self.q * t[k] / (k as f64 * fact[a] * fact[b]);
            }
        }
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + q;
    }

    /// Innovation variance of a measurement of component `i` with variance `r`.
    pub fn innovation_var(&self, i: usize, r: f64) -> f64 {
        self.p[(i, i)] + r
    }

    /// Update with a measurement `z` of component `i` with variance `r`.
    pub fn update(&mut self, i: usize, z: f64, r: f64) {
        let s = self.innovation_var(i, r);
        if s.is_nan() || s <= 0.0 || !z.is_finite() {
            return;
        }
        let k: SVector<f64, N> = self.p.column(i) / s;
        let innov = z - self.x[i];
        self.x += k * innov;
        let row = self.p.row(i).into_owned();
        self.p -= k * row;
        self.p = (self.p + self.p.transpose()) * 0.5;
    }

    /// Whether state and covariance are finite.
    pub fn is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite()) && self.p.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn process_noise_matches_closed_form() {
        let mut ca = Kinematic::<3>::new([0.0; 3], [0.0; 3], 2.0);
        let dt: f64 = 0.1;
        ca.predict(dt);
        let want = [
            [dt.powi(5) / 20.0, dt.powi(4) / 8.0, dt.powi(3) / 6.0],
            [dt.powi(4) / 8.0, dt.powi(3) / 3.0, dt.powi(2) / 2.0],
            [dt.powi(3) / 6.0, dt.powi(2) / 2.0, dt],
        ];
        for (i, row) in want.iter().enumerate() {
            for (j, w) in row.iter().enumerate() {
                assert!((ca.p[(i, j)] - 2.0 * w).abs() < 1e-15, "{i}{j}");
            }
        }
        let mut cv = Kinematic::<2>::new([1.0, 2.0], [0.0; 2], 3.0);
        cv.predict(0.5);
        assert!((cv.x[0] - 2.0).abs() < 1e-12);
        assert!((cv.p[(0, 0)] - 3.0 * 0.125 / 3.0).abs() < 1e-15);
        assert!((cv.p[(0, 1)] - 3.0 * 0.25 / 2.0).abs() < 1e-15);
        assert!((cv.p[(1, 1)] - 3.0 * 0.5).abs() < 1e-15);
    }

    #[test]
    fn scalar_update_by_hand() {
        // Prior p ~ N(0, 4), measurement 1 with variance 4: posterior mean 0.5, variance 2.
        let mut f = Kinematic::<2>::new([0.0, 0.0], [2.0, 1.0], 1.0);
        f.update(0, 1.0, 4.0);
        assert!((f.x[0] - 0.5).abs() < 1e-12 && (f.p[(0, 0)] - 2.0).abs() < 1e-12);
        // Uncorrelated velocity untouched.
        assert!(f.x[1].abs() < 1e-12 && (f.p[(1, 1)] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ca_filter_recovers_constant_acceleration() {
        // Exact positions of p = 0.5·a·t², a = 1.2, every 0.05 s.
        let mut f = Kinematic::<3>::new([0.0; 3], [10.0, 10.0, 10.0], 0.01);
        for k in 1..=200 {
            f.predict(0.05);
            let t = f64::from(k) * 0.05;
            f.update(0, 0.6 * t * t, 0.01);
        }
        assert!((f.x[2] - 1.2).abs() < 1e-3, "{}", f.x[2]);
        assert!((f.x[1] - 1.2 * 10.0).abs() < 1e-2, "{}", f.x[1]);
    }
}
