//! Weibull MLE. With dᵢ = ln xᵢ − mean(ln x), the shape k solves the profile score equation
//!
//! ```text
//! f(k) = Σ dᵢ·e^(k·dᵢ) / Σ e^(k·dᵢ) − 1/k = 0,
//! ```
//!
//! f increases from −∞ (k → 0) to max dᵢ > 0 (k → ∞), so it has one root; Newton steps are kept
//! inside a bracket and replaced by bisection when they leave it. Then
//! λ = (mean xᵢ^k)^(1/k). Exponentials are shifted by max dᵢ so nothing overflows.

use super::Dist;

/// (f(k), f′(k)).
fn score(d: &[f64], dmax: f64, k: f64) -> (f64, f64) {
    let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for &di in d {
        let e = (k * (di - dmax)).exp();
        s0 += e;
        s1 += di * e;
        s2 += di * di * e;
    }
    let m1 = s1 / s0;
    (m1 - 1.0 / k, s2 / s0 - m1 * m1 + 1.0 / (k * k))
}

/// The MLE of a sample of positive, not all equal values.
pub fn mle(xs: &[f64]) -> Option<Dist> {
    let n = xs.len() as f64;
    let logs: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
    let mean_log = logs.iter().sum::<f64>() / n;
    let d: Vec<f64> = logs.iter().map(|l| l - mean_log).collect();
    let dmax = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let sd = (d.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    if sd.is_nan() || sd <= 0.0 {
        return None;
    }
    // Start: the Gumbel moment estimate π/(√6·sd(ln x)).
    let mut k = std::f64::consts::PI / (6f64.sqrt() * sd);
    let (mut lo, mut hi) = (0.0, f64::INFINITY);
    for _ in 0..200 {
        let (f, df) = score(&d, dmax, k);
        if f < 0.0 {
            lo = k;
        } else {
            hi = k;
        }
        let mut next = k - f / df;
        if !(next > lo && next < hi && next.is_finite()) {
            next = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * k
            };
        }
        let step = (next - k).abs();
        k = next;
        if step <= 1e-15 * k {
            break;
        }
    }
    let mean_pow = d.iter().map(|&di| (k * (di - dmax)).exp()).sum::<f64>() / n;
    let scale = (mean_log + dmax + mean_pow.ln() / k).exp();
    (k.is_finite() && k > 0.0 && scale.is_finite()).then_some(Dist::Weibull { shape: k, scale })
}
