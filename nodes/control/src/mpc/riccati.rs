//! Exact solve of the lateral QP without the steering bound, by a Riccati recursion.
//!
//! With the augmented state ξ_k = (y_k, ψ_k, u_{k−1}) the QP of [`LateralQp`] is a
//! time-varying LQ problem with affine dynamics ξ_{k+1} = A_k ξ_k + B_k u_k + c_k and stage
//! cost ½ξᵀQξ + qᵀξ + ½R u² + r u + u·Sᵀξ. Its minimiser is found in O(N) by the backward
//! recursion of the value function V_k(ξ) = ½ξᵀP_kξ + s_kᵀξ and a forward rollout. When the
//! minimiser satisfies |u_k| ≤ u_max it is also the optimum of the bounded QP (the bound is
//! then inactive and the problem is convex).

use super::qp::LateralQp;

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

/// Reusable buffers of the recursion (no allocation per solve once sized).
#[derive(Debug, Clone, Default)]
pub struct RiccatiSolver {
    gain: Vec<V3>,
    feedforward: Vec<f64>,
}

fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn mat_vec(m: &M3, v: &V3) -> V3 {
    [dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)]
}

/// Aᵀ v for A = [[1, a, 0], [0, 1, 0], [0, 0, 0]].
fn at_vec(a: f64, v: &V3) -> V3 {
    [v[0], a * v[0] + v[1], 0.0]
}

/// M A for the same A.
fn mat_a(m: &M3, a: f64) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        r[i] = [m[i][0], a * m[i][0] + m[i][1], 0.0];
    }
    r
}

impl RiccatiSolver {
    /// Writes the unconstrained minimiser of `qp` into `u` (length N). Returns false when a
    /// pivot is not positive and finite (cannot happen for positive w3; kept as a guard).
    pub fn solve(&mut self, qp: &LateralQp, u: &mut [f64]) -> bool {
        let n = qp.horizon();
        self.gain.resize(n, [0.0; 3]);
        self.feedforward.resize(n, 0.0);
        let w = qp.weights;
        let (w1, w2, w3) = (w.cross_track, w.heading_rate, w.steering_rate);
        // Terminal value: w1·(y_N − y_ref)².
        let mut p: M3 = [[2.0 * w1, 0.0, 0.0], [0.0; 3], [0.0; 3]];
        let mut s: V3 = [-2.0 * w1 * qp.y_ref, 0.0, 0.0];
        for k in (0..n).rev() {
            let a = qp.a[k];
            let b: V3 = [qp.by[k], qp.bpsi[k], 1.0];
            let c: V3 = [qp.cy[k], qp.cpsi[k], 0.0];
            let state_w = if k >= 1 { 2.0 * w1 } else { 0.0 };
            // Stage cost pieces.
            let r_uu = 2.0 * w2 * b[1] * b[1] + 2.0 * w3;
            let r_u = 2.0 * w2 * b[1] * c[1];
            let s_xu: V3 = [0.0, 0.0, -2.0 * w3];
            // Propagated value function terms.
            let pb = mat_vec(&p, &b);
            let pc_s = {
                let pc = mat_vec(&p, &c);
                [pc[0] + s[0], pc[1] + s[1], pc[2] + s[2]]
            };
            let h_uu = r_uu + dot(&b, &pb);
            // G = Sᵀ + BᵀPA = Sᵀ + (PB)ᵀA  (P symmetric)
            let bpa = at_vec(a, &pb);
            let g: V3 = [s_xu[0] + bpa[0], s_xu[1] + bpa[1], s_xu[2] + bpa[2]];
            let h_u = r_u + dot(&b, &pc_s);
            if !(h_uu.is_finite() && h_uu > 0.0) {
                return false;
            }
            let kgain: V3 = [-g[0] / h_uu, -g[1] / h_uu, -g[2] / h_uu];
            let kff = -h_u / h_uu;
            self.gain[k] = kgain;
            self.feedforward[k] = kff;
            // P_k = Q + AᵀPA − GᵀG/H ; s_k = q + Aᵀ(Pc + s) − Gᵀh/H
            let pa = mat_a(&p, a);
            let mut p_new = [[0.0; 3]; 3];
            for j in 0..3 {
                let col = [pa[0][j], pa[1][j], pa[2][j]];
                let atcol = at_vec(a, &col);
                for i in 0..3 {
                    p_new[i][j] = atcol[i] - g[i] * g[j] / h_uu;
                }
            }
            p_new[0][0] += state_w;
            p_new[2][2] += 2.0 * w3;
            // symmetrise against round-off
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                let m = 0.5 * (p_new[i][j] + p_new[j][i]);
                p_new[i][j] = m;
                p_new[j][i] = m;
            }
            let atg = at_vec(a, &pc_s);
            let mut s_new: V3 = [0.0; 3];
            for i in 0..3 {
                s_new[i] = atg[i] + g[i] * kff;
            }
            s_new[0] -= if k >= 1 { 2.0 * w1 * qp.y_ref } else { 0.0 };
            p = p_new;
            s = s_new;
        }
        // Forward rollout.
        let mut xi: V3 = [qp.y0, qp.psi0, qp.u_prev];
        for (k, out) in u.iter_mut().enumerate().take(n) {
            let uk = dot(&self.gain[k], &xi) + self.feedforward[k];
            if !uk.is_finite() {
                return false;
            }
            *out = uk;
            xi = [
                xi[0] + qp.a[k] * xi[1] + qp.by[k] * uk + qp.cy[k],
                xi[1] + qp.bpsi[k] * uk + qp.cpsi[k],
                uk,
            ];
        }
        true
    }
}
