//! Closed-form maximum-likelihood estimates: normal, lognormal, uniform.

use super::Dist;

/// Mean and the divisor-n standard deviation.
fn mean_sd(xs: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = xs.clone().count() as f64;
    let mean = xs.clone().sum::<f64>() / n;
    let var = xs.map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// Normal: sample mean and SD with divisor n.
pub fn normal(xs: &[f64]) -> Dist {
    let (mean, sd) = mean_sd(xs.iter().copied());
    Dist::Normal { mean, sd }
}

/// Lognormal: the normal MLE of ln x (every x > 0).
pub fn lognormal(xs: &[f64]) -> Dist {
    let (meanlog, sdlog) = mean_sd(xs.iter().map(|x| x.ln()));
    Dist::Lognormal { meanlog, sdlog }
}

/// Uniform: sample minimum and maximum.
pub fn uniform(xs: &[f64]) -> Dist {
    let min = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let max = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Dist::Uniform { min, max }
}
