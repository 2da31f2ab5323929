//! Discrete prediction model of the MPC: the kinematic bicycle (METHOD §6) integrated exactly
//! over one step for a constant speed and steering angle, and its Jacobian in (y, ψ, δ).
//!
//! With v and δ constant over a step of length `dt`, the slip angle β and the yaw rate
//! ω = v/l_r·sin β are constant, so ψ grows linearly and the position integrates in closed form:
//!
//! ```text
//! ψ⁺ = ψ + ω·dt
//! y⁺ = y + v·dt·sin(ψ + β + φ)·sinc φ,   x⁺ = x + v·dt·cos(ψ + β + φ)·sinc φ,   φ = ω·dt/2
//! ```
//!
//! x and v do not enter the y/ψ dynamics nor the cost, so the QP only carries (y, ψ).

/// Geometry the prediction needs (distances from the centre of gravity to the axles, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleGeometry {
    /// Centre of gravity to front axle (m).
    pub lf: f64,
    /// Centre of gravity to rear axle (m).
    pub lr: f64,
}

/// One step of the model and its partial derivatives at (ψ, δ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLinearisation {
    /// Predicted lateral position after the step (m).
    pub y_next: f64,
    /// Predicted heading after the step (rad).
    pub psi_next: f64,
    /// Predicted longitudinal position after the step (m).
    pub x_next: f64,
    /// ∂y⁺/∂ψ.
    pub dy_dpsi: f64,
    /// ∂y⁺/∂δ.
    pub dy_ddelta: f64,
    /// ∂ψ⁺/∂δ.
    pub dpsi_ddelta: f64,
}

/// sin(φ)/φ and its derivative, with series near 0 (exact to double precision for |φ| < 1e-4).
fn sinc_and_derivative(phi: f64) -> (f64, f64) {
    if phi.abs() < 1e-4 {
        let p2 = phi * phi;
        (1.0 - p2 / 6.0, -phi / 3.0 + phi * p2 / 30.0)
    } else {
        let (s, c) = phi.sin_cos();
        (s / phi, (phi * c - s) / (phi * phi))
    }
}

impl AxleGeometry {
    /// Slip angle β(δ) = atan(l_r/(l_f+l_r)·tan δ) and dβ/dδ.
    pub fn slip_angle(&self, delta: f64) -> (f64, f64) {
        let kappa = self.lr / (self.lf + self.lr);
        let t = delta.tan();
        let beta = (kappa * t).atan();
        let sec2 = 1.0 + t * t;
        let dbeta = kappa * sec2 / (1.0 + kappa * kappa * t * t);
        (beta, dbeta)
    }

    /// Integrates one step of length `dt` from (x, y, ψ) at speed `v` with steering `delta`,
    /// returning the next state and the Jacobian entries the QP needs.
    pub fn step(&self, x: f64, y: f64, psi: f64, v: f64, delta: f64, dt: f64) -> StepLinearisation {
        let (beta, dbeta) = self.slip_angle(delta);
        let (sb, cb) = beta.sin_cos();
        let rate = v / self.lr; // ψ̇ = rate·sin β
        let phi = 0.5 * dt * rate * sb;
        let dphi = 0.5 * dt * rate * cb * dbeta;
        let (sinc, dsinc) = sinc_and_derivative(phi);
        let theta = psi + beta + phi;
        let (st, ct) = theta.sin_cos();
        let vdt = v * dt;
        StepLinearisation {
            y_next: y + vdt * st * sinc,
            psi_next: psi + dt * rate * sb,
            x_next: x + vdt * ct * sinc,
            dy_dpsi: vdt * ct * sinc,
            dy_ddelta: vdt * (ct * (dbeta + dphi) * sinc + st * dsinc * dphi),
            dpsi_ddelta: dt * rate * cb * dbeta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: AxleGeometry = AxleGeometry { lf: 1.4, lr: 1.4 };

    #[test]
    fn straight_step_is_v_dt() {
        let s = G.step(1.0, 2.0, 0.0, 20.0, 0.0, 0.02);
        assert!((s.x_next - 1.4).abs() < 1e-12);
        assert!((s.y_next - 2.0).abs() < 1e-12);
        assert_eq!(s.psi_next, 0.0);
        assert!((s.dy_dpsi - 0.4).abs() < 1e-12);
        // d/dδ at δ=0: β' = κ = 0.5, ψ' = dt·v/lr·κ; y' = v·dt·(β' + φ') with φ' = ψ'/2.
        let dpsi = 0.02 * 20.0 / 1.4 * 0.5;
        assert!((s.dpsi_ddelta - dpsi).abs() < 1e-12);
        assert!((s.dy_ddelta - 0.4 * (0.5 + dpsi / 2.0)).abs() < 1e-12);
    }

    #[test]
    fn closed_form_matches_fine_euler_integration() {
        let (v, delta, dt) = (29.0, 0.2, 0.02);
        let (mut x, mut y, mut psi) = (0.0, 0.0, 0.3);
        let (beta, _) = G.slip_angle(delta);
        let n = 20_000;
        let h = dt / n as f64;
        for _ in 0..n {
            // midpoint rule on ψ (which is linear in t) for each substep
            let psi_mid = psi + 0.5 * h * v / G.lr * beta.sin();
            x += h * v * (psi_mid + beta).cos();
            y += h * v * (psi_mid + beta).sin();
            psi += h * v / G.lr * beta.sin();
        }
        let s = G.step(0.0, 0.0, 0.3, v, delta, dt);
        assert!((s.x_next - x).abs() < 1e-9, "{} {}", s.x_next, x);
        assert!((s.y_next - y).abs() < 1e-9);
        assert!((s.psi_next - psi).abs() < 1e-12);
    }

    #[test]
    fn jacobian_matches_central_differences() {
        for &(psi, delta, v) in &[(0.0, 0.0, 20.0), (0.3, 0.2, 29.0), (-0.2, -0.25, 5.0)] {
            let s = G.step(0.0, 0.0, psi, v, delta, 0.02);
            let h = 1e-6;
            let dpsi = (G.step(0.0, 0.0, psi + h, v, delta, 0.02).y_next
                - G.step(0.0, 0.0, psi - h, v, delta, 0.02).y_next)
                / (2.0 * h);
            let p = G.step(0.0, 0.0, psi, v, delta + h, 0.02);
            let m = G.step(0.0, 0.0, psi, v, delta - h, 0.02);
            assert!((s.dy_dpsi - dpsi).abs() < 1e-8);
            assert!((s.dy_ddelta - (p.y_next - m.y_next) / (2.0 * h)).abs() < 1e-8);
            assert!((s.dpsi_ddelta - (p.psi_next - m.psi_next) / (2.0 * h)).abs() < 1e-8);
        }
    }
}
