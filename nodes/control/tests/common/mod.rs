//! Shared test helpers: QP instances from the model, and an independent dense reference
//! (condensed QP built column by column from the affine rollout, solved with nalgebra).

#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use riskmerge_control::mpc::model::AxleGeometry;
use riskmerge_control::mpc::qp::{LateralQp, MpcWeights};

pub const WEIGHTS: MpcWeights = MpcWeights {
    cross_track: 1.0,
    heading_rate: 10.0,
    steering_rate: 10.0,
};

/// Linearises the model about `guess` from (y0, ψ0) at speed `v` (50 × 0.02 s).
pub fn qp_from(y0: f64, psi0: f64, v: f64, u_prev: f64, y_ref: f64, guess: &[f64]) -> LateralQp {
    let g = AxleGeometry { lf: 1.4, lr: 1.4 };
    let n = guess.len();
    let mut qp = LateralQp::zeros(n, WEIGHTS, 0.25);
    qp.y0 = y0;
    qp.psi0 = psi0;
    qp.u_prev = u_prev;
    qp.y_ref = y_ref;
    let (mut x, mut y, mut psi) = (0.0, y0, psi0);
    for (k, &gk) in guess.iter().enumerate() {
        let s = g.step(x, y, psi, v, gk, 0.02);
        qp.a[k] = s.dy_dpsi;
        qp.by[k] = s.dy_ddelta;
        qp.bpsi[k] = s.dpsi_ddelta;
        qp.cy[k] = s.y_next - y - s.dy_dpsi * psi - s.dy_ddelta * gk;
        qp.cpsi[k] = s.psi_next - psi - s.dpsi_ddelta * gk;
        (x, y, psi) = (s.x_next, s.y_next, s.psi_next);
    }
    qp
}

/// Residual vector r(u) with J(u) = |r(u)|²: √w1(y_i − y_ref), √w2(ψ_i − ψ_{i−1}), √w3(u_i − u_{i−1}).
fn residual(qp: &LateralQp, u: &[f64]) -> DVector<f64> {
    let n = qp.horizon();
    let (mut y, mut psi) = (vec![0.0; n], vec![0.0; n]);
    qp.rollout(u, &mut y, &mut psi);
    let w = qp.weights;
    let mut r = Vec::with_capacity(3 * n);
    for i in 0..n {
        let psi_prev = if i == 0 { qp.psi0 } else { psi[i - 1] };
        let u_prev = if i == 0 { qp.u_prev } else { u[i - 1] };
        r.push(w.cross_track.sqrt() * (y[i] - qp.y_ref));
        r.push(w.heading_rate.sqrt() * (psi[i] - psi_prev));
        r.push(w.steering_rate.sqrt() * (u[i] - u_prev));
    }
    DVector::from_vec(r)
}

/// Dense condensed form: J(u) = ½uᵀHu + gᵀu + const.
pub fn dense(qp: &LateralQp) -> (DMatrix<f64>, DVector<f64>) {
    let n = qp.horizon();
    let r0 = residual(qp, &vec![0.0; n]);
    let mut m = DMatrix::zeros(r0.len(), n);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        m.set_column(j, &(residual(qp, &e) - &r0));
    }
    let h = m.transpose() * &m * 2.0;
    let g = m.transpose() * &r0 * 2.0;
    (h, g)
}

/// Unconstrained minimiser by Cholesky.
pub fn dense_unconstrained(qp: &LateralQp) -> Vec<f64> {
    let (h, g) = dense(qp);
    let chol = h.cholesky().expect("H is positive definite for w3 > 0");
    chol.solve(&(-g)).iter().copied().collect()
}

/// Box-constrained minimiser by accelerated projected gradient (FISTA) to a projected-gradient
/// norm of 1e-11.
pub fn dense_box(qp: &LateralQp) -> Vec<f64> {
    let (h, g) = dense(qp);
    let lmax = h.clone().symmetric_eigenvalues().max();
    let step = 1.0 / lmax;
    let b = qp.max_steering;
    let n = qp.horizon();
    let proj = |v: DVector<f64>| v.map(|x| x.clamp(-b, b));
    let mut x = DVector::zeros(n);
    let mut z = x.clone();
    let mut t = 1.0f64;
    for _ in 0..2_000_000 {
        let grad = &h * &z + &g;
        let x_new = proj(&z - &grad * step);
        let t_new = 0.5 * (1.0 + (1.0 + 4.0 * t * t).sqrt());
        z = &x_new + (&x_new - &x) * ((t - 1.0) / t_new);
        x = x_new;
        t = t_new;
        let pg = (&x - proj(&x - (&h * &x + &g) * step)).norm() / step;
        if pg < 1e-11 {
            break;
        }
    }
    x.iter().copied().collect()
}

/// A deterministic pseudo-random sequence in [−1, 1) (64-bit LCG), for varied instances.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}
