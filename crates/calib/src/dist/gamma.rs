//! Gamma MLE: the shape k solves ln k − ψ(k) = s with s = ln x̄ − mean(ln x) > 0; the left side
//! decreases from +∞ to 0, so the root is unique. Newton in t = ln k (derivative 1 − k·ψ′(k)),
//! started at Minka's approximation and kept inside a bracket; then rate = k / x̄.

use statrs::function::gamma::digamma;

use super::Dist;
use crate::special::trigamma;

/// The MLE of a sample of positive, not all equal values.
pub fn mle(xs: &[f64]) -> Option<Dist> {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let mean_log = xs.iter().map(|x| x.ln()).sum::<f64>() / n;
    let s = mean.ln() - mean_log;
    if s.is_nan() || s <= 0.0 {
        return None;
    }
    let mut t = ((3.0 - s + ((s - 3.0) * (s - 3.0) + 24.0 * s).sqrt()) / (12.0 * s)).ln();
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for _ in 0..200 {
        let k = t.exp();
        let g = t - digamma(k) - s;
        if g > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let dg = 1.0 - k * trigamma(k);
        let mut next = t - g / dg;
        if !(next > lo && next < hi && next.is_finite()) {
            next = match (lo.is_finite(), hi.is_finite()) {
                (true, true) => 0.5 * (lo + hi),
                (true, false) => lo + 1.0,
                _ => hi - 1.0,
            };
        }
        let step = (next - t).abs();
        t = next;
        if step <= 1e-14 * (1.0 + t.abs()) {
            break;
        }
    }
    let shape = t.exp();
    (shape.is_finite() && shape > 0.0).then_some(Dist::Gamma {
        shape,
        rate: shape / mean,
    })
}
