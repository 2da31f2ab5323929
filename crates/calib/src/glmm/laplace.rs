//! The Laplace approximation to the log-likelihood of a logistic model with one random
//! intercept per group, and its exact gradient.
//!
//! Group i with rows j: ηⱼ = xⱼᵀβ + bᵢ, bᵢ ~ N(0, σ²). With f(b) = Σⱼ ℓⱼ(b) − b²/(2σ²), its
//! mode b̂ and W = Σⱼ pⱼ(1 − pⱼ) at b̂,
//!
//! ```text
//! log Lᵢ ≈ f(b̂) − ½·ln(1 + σ²·W),
//! ```
//!
//! which is lme4's Laplace deviance (`nAGQ = 1`) divided by −2 for a scalar random intercept
//! (lme4 writes it with u = b/σ: Σ dev.resid + ‖u‖² + ln|LLᵀ|, LLᵀ = σ²ZᵀWZ + I).
//! The gradient uses the envelope theorem for f and the implicit derivative of b̂:
//! ∂b̂/∂βₖ = −c·Σⱼ wⱼxⱼₖ and ∂b̂/∂σ² = c·b̂/σ⁴, with c = σ²/(1 + σ²W).

use nalgebra::{DMatrix, DVector};

use crate::special::{bernoulli_loglik, logistic};

/// The data of a random-intercept logistic model.
#[derive(Debug, Clone, Copy)]
pub struct Problem<'a> {
    /// Model matrix (n × p).
    pub x: &'a DMatrix<f64>,
    /// Binary response.
    pub y: &'a DVector<f64>,
    /// Rows of each group.
    pub groups: &'a [Vec<usize>],
}

/// The Laplace log-likelihood at (β, s = ln σ), its gradient in (β, s), and the modes b̂.
#[derive(Debug, Clone)]
pub struct Eval {
    /// Laplace-approximate log-likelihood.
    pub loglik: f64,
    /// Gradient with respect to (β₁..β_p, ln σ).
    pub grad: DVector<f64>,
    /// Conditional mode b̂ of each group's intercept.
    pub modes: Vec<f64>,
}

/// Mode of f(b) = Σ [yⱼ(oⱼ + b) − ln(1 + e^(oⱼ+b))] − b²/(2σ²): f′ is strictly decreasing with
/// its root in (−m·σ², m·σ²) (m = group size), so Newton steps are kept inside a shrinking
/// bracket and replaced by bisection when they leave it.
fn group_mode(offsets: &[f64], y: &[f64], sigma2: f64, start: f64) -> f64 {
    let m = offsets.len() as f64;
    let (mut lo, mut hi) = (-m * sigma2 - 1e-300, m * sigma2 + 1e-300);
    let mut b = start.clamp(lo, hi);
    for _ in 0..200 {
        let (mut d1, mut w) = (-b / sigma2, 1.0 / sigma2);
        for (o, yj) in offsets.iter().zip(y) {
            let p = logistic(o + b);
            d1 += yj - p;
            w += p * (1.0 - p);
        }
        if d1 > 0.0 {
            lo = b;
        } else {
            hi = b;
        }
        let mut next = b + d1 / w;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let step = (next - b).abs();
        b = next;
        if step <= 1e-13 * (1.0 + b.abs()) || hi - lo <= 1e-13 * (1.0 + b.abs()) {
            break;
        }
    }
    b
}

/// Evaluates the Laplace log-likelihood and gradient; `warm` holds starting modes (updated).
pub fn evaluate(prob: Problem<'_>, beta: &DVector<f64>, s: f64, warm: &mut [f64]) -> Eval {
    let p = prob.x.ncols();
    let sigma2 = (2.0 * s).exp();
    let eta0 = prob.x * beta;
    let mut loglik = 0.0;
    let mut grad = DVector::zeros(p + 1);
    let mut modes = Vec::with_capacity(prob.groups.len());
    let mut u = DVector::zeros(p);
    let mut v = DVector::zeros(p);
    let mut r = DVector::zeros(p);
    for (g, rows) in prob.groups.iter().enumerate() {
        let offs: Vec<f64> = rows.iter().map(|&i| eta0[i]).collect();
        let ys: Vec<f64> = rows.iter().map(|&i| prob.y[i]).collect();
        let b = group_mode(&offs, &ys, sigma2, warm[g]);
        warm[g] = b;
        modes.push(b);
        u.fill(0.0);
        v.fill(0.0);
        r.fill(0.0);
        let (mut wsum, mut tsum, mut ll) = (0.0, 0.0, 0.0);
        for (k, &i) in rows.iter().enumerate() {
            let eta = offs[k] + b;
            let pr = logistic(eta);
            let w = pr * (1.0 - pr);
            let t = w * (1.0 - 2.0 * pr);
            ll += bernoulli_loglik(ys[k], eta);
            wsum += w;
            tsum += t;
            let xi = prob.x.row(i);
            for c in 0..p {
                u[c] += w * xi[c];
                v[c] += t * xi[c];
                r[c] += (ys[k] - pr) * xi[c];
            }
        }
        let one_plus = 1.0 + sigma2 * wsum;
        let c = sigma2 / one_plus;
        loglik += ll - b * b / (2.0 * sigma2) - 0.5 * one_plus.ln();
        for k in 0..p {
            let db = -c * u[k];
            grad[k] += r[k] - 0.5 * c * (v[k] + tsum * db);
        }
        let db_ds2 = c * b / (sigma2 * sigma2);
        let dl_ds2 =
            b * b / (2.0 * sigma2 * sigma2) - 0.5 * (wsum + sigma2 * tsum * db_ds2) / one_plus;
        grad[p] += 2.0 * sigma2 * dl_ds2;
    }
    Eval {
        loglik,
        grad,
        modes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toy() -> (DMatrix<f64>, DVector<f64>, Vec<Vec<usize>>) {
        let xs = [
            0.3, -1.2, 0.8, 1.5, -0.4, 0.1, 2.0, -0.7, 0.9, -1.6, 0.5, 1.1,
        ];
        let ys = [1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0];
        let x = DMatrix::from_fn(12, 2, |i, j| if j == 0 { 1.0 } else { xs[i] });
        (
            x,
            DVector::from_row_slice(&ys),
            vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7], vec![8, 9, 10, 11]],
        )
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let (x, y, groups) = toy();
        let prob = Problem {
            x: &x,
            y: &y,
            groups: &groups,
        };
        let beta = DVector::from_vec(vec![-0.2, 0.9]);
        let s = 0.3;
        let mut warm = vec![0.0; 3];
        let e = evaluate(prob, &beta, s, &mut warm);
        let h = 1e-6;
        for k in 0..3 {
            let mut bp = beta.clone();
            let mut bm = beta.clone();
            let (mut sp, mut sm) = (s, s);
            if k < 2 {
                bp[k] += h;
                bm[k] -= h;
            } else {
                sp += h;
                sm -= h;
            }
            let fd = (evaluate(prob, &bp, sp, &mut warm).loglik
                - evaluate(prob, &bm, sm, &mut warm).loglik)
                / (2.0 * h);
            assert!(
                (fd - e.grad[k]).abs() < 1e-7,
                "component {k}: fd {fd} analytic {}",
                e.grad[k]
            );
        }
    }

    #[test]
    fn laplace_is_close_to_the_integral_for_one_group() {
        // One group, intercept only: compare with the integral by the trapezoid rule.
        let x = DMatrix::from_element(6, 1, 1.0);
        let y = DVector::from_vec(vec![1.0, 0.0, 1.0, 1.0, 0.0, 1.0]);
        let groups = vec![(0..6).collect::<Vec<_>>()];
        let prob = Problem {
            x: &x,
            y: &y,
            groups: &groups,
        };
        let (beta0, sigma) = (0.2f64, 0.8f64);
        let e = evaluate(
            prob,
            &DVector::from_element(1, beta0),
            sigma.ln(),
            &mut [0.0],
        );
        let (n, lo, hi) = (20000, -10.0, 10.0);
        let dx = (hi - lo) / n as f64;
        let mut integral = 0.0;
        for k in 0..=n {
            let b: f64 = lo + k as f64 * dx;
            let ll: f64 = y.iter().map(|&yi| bernoulli_loglik(yi, beta0 + b)).sum();
            let dens = (-b * b / (2.0 * sigma * sigma)).exp()
                / (sigma * (2.0 * std::f64::consts::PI).sqrt());
            let wgt = if k == 0 || k == n { 0.5 } else { 1.0 };
            integral += wgt * ll.exp() * dens * dx;
        }
        // The Laplace error for 6 Bernoulli trials is small but not zero.
        assert!(
            (e.loglik - integral.ln()).abs() < 0.02,
            "laplace {} exact {}",
            e.loglik,
            integral.ln()
        );
    }
}
