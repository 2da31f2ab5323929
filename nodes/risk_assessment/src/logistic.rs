//! The logistic function, evaluated without overflow for any argument.

/// `1 / (1 + exp(-z))`, exact to rounding for every finite `z` (no overflow for |z| in
/// the hundreds or more: the exponential is only ever taken of a non-positive number).
/// `±inf` give 1 and 0; NaN gives NaN.
pub fn logistic(z: f64) -> f64 {
    if z >= 0.0 {
        1.0 / (1.0 + (-z).exp())
    } else {
        let e = z.exp();
        e / (1.0 + e)
    }
}

/// `ln(p / (1 - p))`, the inverse of [`logistic`]: `±inf` for `p` = 1 or 0, NaN outside
/// [0, 1].
pub fn log_odds(p: f64) -> f64 {
    if !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    p.ln() - (-p).ln_1p()
}

/// A probability from a logistic model together with its log-odds (the linear predictor
/// `X·β`); keeping the log-odds lets Bayes' rule run in log space without 0/0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probability {
    /// `logistic(log_odds)`.
    pub p: f64,
    /// The linear predictor.
    pub log_odds: f64,
}

impl Probability {
    /// The probability of a linear predictor.
    pub fn from_log_odds(log_odds: f64) -> Self {
        Self {
            p: logistic(log_odds),
            log_odds,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_definition_where_that_is_safe() {
        for z in [-30.0, -5.0, -0.5, 0.0, 0.25, 3.0, 30.0_f64] {
            let direct = 1.0 / (1.0 + (-z).exp());
            assert!((logistic(z) - direct).abs() <= 1e-15 * direct, "{z}");
        }
        assert_eq!(logistic(0.0), 0.5);
    }

    #[test]
    fn no_overflow_in_the_tails() {
        // exp(-800) underflows to 0 and exp(800) overflows; the result must not be NaN.
        assert_eq!(logistic(800.0), 1.0);
        assert_eq!(logistic(-800.0), 0.0);
        // exp(-700) = 9.86e-305 is representable: logistic(-700) is that value.
        let expected = (-700.0_f64).exp();
        assert!((logistic(-700.0) - expected).abs() <= 1e-15 * expected);
        assert_eq!(logistic(f64::INFINITY), 1.0);
        assert_eq!(logistic(f64::NEG_INFINITY), 0.0);
        assert!(logistic(f64::NAN).is_nan());
    }

    #[test]
    fn symmetric() {
        for z in [0.1, 1.0, 7.5, 36.0] {
            assert!((logistic(z) + logistic(-z) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn log_odds_inverts() {
        for z in [-40.0, -3.0, 0.0, 2.0, 15.0] {
            assert!(
                (log_odds(logistic(z)) - z).abs() < 1e-9 * (1.0 + z.abs()),
                "{z}"
            );
        }
        assert_eq!(log_odds(1.0), f64::INFINITY);
        assert_eq!(log_odds(0.0), f64::NEG_INFINITY);
        assert!(log_odds(1.5).is_nan());
    }
}
