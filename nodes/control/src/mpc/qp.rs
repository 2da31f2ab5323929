//! The lateral QP of one SQP iteration: dynamics linearised about a predicted trajectory.
//!
//! Decision variables are the steering angles u_0..u_{N−1} (u_k held over [t_k, t_{k+1}]);
//! u_{−1} is the steering applied before this step. The affine dynamics are
//!
//! ```text
//! y_{k+1} = y_k + a_k·ψ_k + by_k·u_k + cy_k
//! ψ_{k+1} = ψ_k +           bψ_k·u_k + cψ_k
//! ```
//!
//! and the cost (METHOD §6, with ψ_0 and u_{−1} known)
//!
//! ```text
//! J = Σ_{i=1..N} w1·(y_i − y_ref)² + w2·(ψ_i − ψ_{i−1})² + w3·(u_{i−1} − u_{i−2})²,  |u_k| ≤ u_max
//! ```

use serde::Serialize;

/// The three weights of the MPC cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MpcWeights {
    /// w1, cross-track error (1/m²).
    pub cross_track: f64,
    /// w2, heading change per step (1/rad²).
    pub heading_rate: f64,
    /// w3, steering change per step (1/rad²).
    pub steering_rate: f64,
}

/// One linearised lateral QP (see the module docs). All vectors have the horizon length N.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralQp {
    /// Current lateral position y_0 (m).
    pub y0: f64,
    /// Current heading ψ_0 (rad).
    pub psi0: f64,
    /// Steering applied before this step, u_{−1} (rad).
    pub u_prev: f64,
    /// Target lateral position (m).
    pub y_ref: f64,
    /// Cost weights.
    pub weights: MpcWeights,
    /// Steering bound u_max (rad).
    pub max_steering: f64,
    /// ∂y_{k+1}/∂ψ_k.
    pub a: Vec<f64>,
    /// ∂y_{k+1}/∂u_k.
    pub by: Vec<f64>,
    /// ∂ψ_{k+1}/∂u_k.
    pub bpsi: Vec<f64>,
    /// Affine term of the y dynamics.
    pub cy: Vec<f64>,
    /// Affine term of the ψ dynamics.
    pub cpsi: Vec<f64>,
}

impl LateralQp {
    /// An empty QP with horizon `n` (all coefficients zero).
    pub fn zeros(n: usize, weights: MpcWeights, max_steering: f64) -> Self {
        Self {
            y0: 0.0,
            psi0: 0.0,
            u_prev: 0.0,
            y_ref: 0.0,
            weights,
            max_steering,
            a: vec![0.0; n],
            by: vec![0.0; n],
            bpsi: vec![0.0; n],
            cy: vec![0.0; n],
            cpsi: vec![0.0; n],
        }
    }

    /// Horizon length N.
    pub fn horizon(&self) -> usize {
        self.a.len()
    }

    /// Rolls the affine dynamics forward under `u`, writing y_1..y_N and ψ_1..ψ_N.
    pub fn rollout(&self, u: &[f64], y: &mut [f64], psi: &mut [f64]) {
        let (mut yk, mut pk) = (self.y0, self.psi0);
        for k in 0..self.horizon() {
            let yn = yk + self.a[k] * pk + self.by[k] * u[k] + self.cy[k];
            let pn = pk + self.bpsi[k] * u[k] + self.cpsi[k];
            y[k] = yn;
            psi[k] = pn;
            yk = yn;
            pk = pn;
        }
    }

    /// The cost J of `u` under the affine dynamics.
    pub fn objective(&self, u: &[f64]) -> f64 {
        let w = self.weights;
        let (mut yk, mut pk, mut uk_prev) = (self.y0, self.psi0, self.u_prev);
        let mut j = 0.0;
        for (k, &uk) in u.iter().enumerate().take(self.horizon()) {
            let yn = yk + self.a[k] * pk + self.by[k] * uk + self.cy[k];
            let pn = pk + self.bpsi[k] * uk + self.cpsi[k];
            j += w.cross_track * (yn - self.y_ref).powi(2)
                + w.heading_rate * (pn - pk).powi(2)
                + w.steering_rate * (uk - uk_prev).powi(2);
            yk = yn;
            pk = pn;
            uk_prev = uk;
        }
        j
    }

    /// True when every coefficient is finite.
    pub fn is_finite(&self) -> bool {
        [self.y0, self.psi0, self.u_prev, self.y_ref]
            .iter()
            .all(|v| v.is_finite())
            && [&self.a, &self.by, &self.bpsi, &self.cy, &self.cpsi]
                .iter()
                .all(|v| v.iter().all(|x| x.is_finite()))
    }
}
