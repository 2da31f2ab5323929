//! Small numerical functions: the logistic and its logs, two-sided normal p-values, trigamma,
//! sample quantiles.

/// `1 / (1 + exp(-eta))`, computed without overflow for any finite `eta`.
pub fn logistic(eta: f64) -> f64 {
    if eta >= 0.0 {
        1.0 / (1.0 + (-eta).exp())
    } else {
        let e = eta.exp();
        e / (1.0 + e)
    }
}

/// `ln(1 + exp(x))` without overflow or loss of precision.
pub fn log1pexp(x: f64) -> f64 {
    if x > 35.0 {
        x
    } else if x > -37.0 {
        x.exp().ln_1p()
    } else {
        x.exp()
    }
}

/// Bernoulli log-likelihood of `y ∈ {0,1}` with linear predictor `eta`:
/// `y·eta − ln(1 + exp(eta))`, exact in both tails.
pub fn bernoulli_loglik(y: f64, eta: f64) -> f64 {
    y * eta - log1pexp(eta)
}

/// Two-sided p-value of a standard-normal statistic: `2·Φ(−|z|)`, accurate far in the tail.
pub fn two_sided_p(z: f64) -> f64 {
    statrs::function::erf::erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// Trigamma ψ'(x) for x > 0: recurrence ψ'(x) = ψ'(x+1) + 1/x² up to x ≥ 10, then the
/// asymptotic series (error below 1e-15 there).
pub fn trigamma(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return f64::NAN;
    }
    let mut x = x;
    let mut acc = 0.0;
    while x < 10.0 {
        acc += 1.0 / (x * x);
        x += 1.0;
    }
    let r = 1.0 / x;
    let r2 = r * r;
    // 1/x + 1/(2x²) + Σ B_{2k}/x^{2k+1}
    let series = r
        + 0.5 * r2
        + r * r2
            * (1.0 / 6.0
                - r2 * (1.0 / 30.0 - r2 * (1.0 / 42.0 - r2 * (1.0 / 30.0 - r2 * (5.0 / 66.0)))));
    acc + series
}

/// Five-number summary (R's `quantile(x)`, type 7) of residuals.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FiveNumbers {
    /// Minimum.
    pub min: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Maximum.
    pub max: f64,
}

impl FiveNumbers {
    /// Summary of `values`; `None` if empty.
    pub fn of(mut values: Vec<f64>) -> Option<FiveNumbers> {
        if values.is_empty() {
            return None;
        }
        values.sort_by(f64::total_cmp);
        let q = |p| quantile_sorted(&values, p);
        Some(FiveNumbers {
            min: q(0.0),
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            max: q(1.0),
        })
    }
}

impl std::fmt::Display for FiveNumbers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{:>10} {:>10} {:>10} {:>10} {:>10}",
            "Min", "1Q", "Median", "3Q", "Max"
        )?;
        writeln!(
            f,
            "{:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4}",
            self.min, self.q1, self.median, self.q3, self.max
        )
    }
}

/// Sample quantile of sorted data at probability `q`, R's default (type 7) definition.
/// `sorted` must be non-empty and sorted ascending.
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let h = (n as f64 - 1.0) * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn trigamma_matches_known_values() {
        // ψ'(1) = π²/6, ψ'(1/2) = π²/2, ψ'(n+1) = π²/6 − Σ_{k≤n} 1/k².
        assert!((trigamma(1.0) - PI * PI / 6.0).abs() < 1e-13);
        assert!((trigamma(0.5) - PI * PI / 2.0).abs() < 1e-13);
        let h: f64 = (1..=20).map(|k| 1.0 / (k * k) as f64).sum();
        assert!((trigamma(21.0) - (PI * PI / 6.0 - h)).abs() < 1e-15);
        // Large x: ψ'(x) ≈ 1/x + 1/(2x²) + 1/(6x³).
        let x = 1e6;
        assert!((trigamma(x) - (1.0 / x + 0.5 / (x * x))).abs() < 1e-18);
        assert!(trigamma(0.0).is_nan());
    }

    #[test]
    fn logistic_and_logs_are_safe_in_the_tails() {
        assert_eq!(logistic(0.0), 0.5);
        assert!(logistic(800.0) == 1.0 && logistic(-800.0) == 0.0);
        assert!((bernoulli_loglik(1.0, -800.0) + 800.0).abs() < 1e-12);
        assert!((bernoulli_loglik(0.0, 800.0) + 800.0).abs() < 1e-12);
        assert!((log1pexp(0.0) - 2f64.ln()).abs() < 1e-16);
    }

    #[test]
    fn p_values_match_normal_tables() {
        // 2·(1 − Φ(1.959963984540054)) = 0.05; Φ(−5) = 2.866515718791933e-7 (scipy).
        // statrs' erfc is good to about 1e-10 relative; p-values are printed to 6 digits.
        assert!((two_sided_p(1.959963984540054) - 0.05).abs() < 1e-10);
        assert!((two_sided_p(-5.0) / (2.0 * 2.866515718791933e-7) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn type7_quantiles() {
        let s = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile_sorted(&s, 0.5), 2.5);
        assert_eq!(quantile_sorted(&s, 0.25), 1.75);
        assert_eq!(quantile_sorted(&s, 1.0), 4.0);
    }
}
