//! CDF values checked against closed forms and an independent series (not statrs).

use super::*;

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }
}

fn prep(d: GapDistribution) -> PreparedDistribution {
    d.prepare().expect("valid parameters")
}

const XS: [f64; 9] = [0.0, 0.25, 1.0, 4.5, 10.0, 37.0, 80.0, 150.0, 299.5];

#[test]
fn weibull_closed_form() {
    for (k, lam) in [(1.610, 49.766), (1.178, 15.061), (0.7, 3.0)] {
        let d = prep(GapDistribution::Weibull {
            shape: k,
            scale: lam,
        });
        for x in XS {
            let sf = (-(x / lam).powf(k)).exp();
            assert!(rel(d.sf(x), sf) < 1e-13, "sf {k} {lam} {x}");
            assert!((d.cdf(x) - (1.0 - sf)).abs() < 1e-15, "cdf {k} {lam} {x}");
        }
        assert_eq!(d.cdf(-0.3), 0.0);
        assert_eq!(d.sf(-0.3), 1.0);
    }
}

#[test]
fn uniform_closed_form() {
    let d = prep(GapDistribution::Uniform {
        min: -4.997,
        max: 52.100,
    });
    for x in [-4.997, -1.0, 0.0, 20.0, 52.0] {
        let f = (x + 4.997) / (52.100 + 4.997);
        assert!((d.cdf(x) - f).abs() < 1e-15, "{x}");
    }
    assert_eq!(d.cdf(-6.0), 0.0);
    assert_eq!(d.cdf(60.0), 1.0);
}

#[test]
fn gamma_integer_shape_closed_form() {
    // shape 3: F(x) = 1 − e^(−rx)(1 + rx + (rx)²/2).
    let r = 0.067;
    let d = prep(GapDistribution::Gamma {
        shape: 3.0,
        rate: r,
    });
    for x in XS {
        let y = r * x;
        let sf = (-y).exp() * (1.0 + y + y * y / 2.0);
        assert!(rel(d.sf(x), sf) < 1e-12, "sf {x}");
        assert!((d.cdf(x) - (1.0 - sf)).abs() < 1e-14, "cdf {x}");
    }
}

/// ln Γ(z) by Stirling's series after shifting z to ≥ 20 (error < 1e-15): independent of
/// statrs's Lanczos approximation.
fn ln_gamma_stirling(mut z: f64) -> f64 {
    let mut shift = 0.0;
    while z < 20.0 {
        shift -= z.ln();
        z += 1.0;
    }
    let z2 = z * z;
    let series = 1.0 / (12.0 * z) - 1.0 / (360.0 * z * z2) + 1.0 / (1260.0 * z * z2 * z2)
        - 1.0 / (1680.0 * z * z2 * z2 * z2);
    shift + (z - 0.5) * z.ln() - z + 0.5 * (2.0 * std::f64::consts::PI).ln() + series
}

/// Regularized lower incomplete gamma P(s, x) by its power series
/// x^s e^−x / Γ(s+1) · Σ xⁿ / ((s+1)…(s+n)).
fn gamma_p_series(s: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut n = 1.0;
    while term > 1e-18 * sum {
        term *= x / (s + n);
        sum += term;
        n += 1.0;
    }
    (s * x.ln() - x - ln_gamma_stirling(s + 1.0)).exp() * sum
}

#[test]
fn stirling_reference_is_itself_right() {
    // Γ(5) = 24, Γ(0.5) = √π.
    assert!((ln_gamma_stirling(5.0) - 24.0_f64.ln()).abs() < 1e-14);
    assert!((ln_gamma_stirling(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-14);
    // The series against the integer-shape closed form.
    let y: f64 = 2.5;
    assert!(
        rel(
            gamma_p_series(3.0, y),
            1.0 - (-y).exp() * (1.0 + y + y * y / 2.0)
        ) < 1e-13
    );
}

#[test]
fn gamma_lag_safe_against_series() {
    let (s, r) = (3.821, 0.067);
    let d = prep(GapDistribution::Gamma { shape: s, rate: r });
    for x in [0.25, 1.0, 4.5, 10.0, 37.0, 57.0, 80.0, 150.0] {
        let p = gamma_p_series(s, r * x);
        assert!(rel(d.cdf(x), p) < 1e-11, "cdf at {x}: {} vs {p}", d.cdf(x));
    }
    // Upper tail: 1 − P loses ~1e-10 relative at these magnitudes, so compare loosely.
    for x in [200.0, 300.0] {
        let q = 1.0 - gamma_p_series(s, r * x);
        assert!(rel(d.sf(x), q) < 1e-8, "sf at {x}: {} vs {q}", d.sf(x));
    }
}

#[test]
fn normal_and_lognormal_quantiles() {
    let n = prep(GapDistribution::Normal {
        mean: 10.0,
        std_dev: 4.0,
    });
    assert!((n.cdf(10.0) - 0.5).abs() < 1e-15);
    // Φ(1.959963984540054) = 0.975.
    let got = n.cdf(10.0 + 4.0 * 1.959963984540054);
    assert!((got - 0.975).abs() < 1e-11, "{got}");
    assert!((n.sf(10.0 - 4.0 * 1.959963984540054) - 0.975).abs() < 1e-11);
    let l = prep(GapDistribution::Lognormal {
        mu: 2.0,
        sigma: 0.5,
    });
    assert!((l.cdf(2.0_f64.exp()) - 0.5).abs() < 1e-15);
    assert!((l.cdf((2.0 + 0.5 * 1.959963984540054_f64).exp()) - 0.975).abs() < 1e-11);
    assert_eq!(l.cdf(-1.0), 0.0);
}

#[test]
fn interval_is_zero_exactly_outside_the_support() {
    let w = prep(GapDistribution::Weibull {
        shape: 1.61,
        scale: 49.766,
    });
    assert_eq!(w.ln_interval(-1.0, 0.0), f64::NEG_INFINITY);
    assert!(w.ln_interval(-1.0, 1e-9).is_finite());
    let u = prep(GapDistribution::Uniform {
        min: -4.997,
        max: 52.1,
    });
    assert_eq!(u.ln_interval(52.1, 53.1), f64::NEG_INFINITY);
    assert_eq!(u.ln_interval(-6.0, -4.997), f64::NEG_INFINITY);
    // Partly inside: only the covered part counts: (52.1 − 51.6) / 57.097.
    assert!(rel(u.ln_interval(51.6, 52.6).exp(), 0.5 / 57.097) < 1e-12);
}

#[test]
fn interval_at_300_m_does_not_cancel() {
    // Lag-risky Weibull at a = 300 m: F ≈ 1 − 2e-15, so F(300.5) − F(299.5) in plain
    // arithmetic is mostly rounding; the survival-function form is exact.
    let (k, lam): (f64, f64) = (1.178, 15.061);
    let d = prep(GapDistribution::Weibull {
        shape: k,
        scale: lam,
    });
    let exact = (-(299.5 / lam).powf(k)).exp() - (-(300.5 / lam).powf(k)).exp();
    let got = d.ln_interval(299.5, 300.5).exp();
    assert!(exact > 0.0);
    assert!(rel(got, exact) < 1e-12, "{got} vs {exact}");
}

#[test]
fn far_tail_falls_back_to_the_density() {
    // 20 km: exp(−(20000/15.061)^1.178) underflows; the log stays finite and close to
    // the closed-form log of the interval, −A + ln(1 − e^(A−B)).
    let (k, lam): (f64, f64) = (1.178, 15.061);
    let d = prep(GapDistribution::Weibull {
        shape: k,
        scale: lam,
    });
    let (a, b) = ((19999.5 / lam).powf(k), (20000.5 / lam).powf(k));
    let exact_ln = -a + (-(a - b).exp()).ln_1p();
    let got = d.ln_interval(19999.5, 20000.5);
    assert!(got.is_finite());
    assert!(rel(got, exact_ln) < 1e-4, "{got} vs {exact_ln}");
    let g = prep(GapDistribution::Gamma {
        shape: 3.821,
        rate: 0.067,
    });
    assert!(g.ln_interval(19999.5, 20000.5).is_finite());
}

#[test]
fn validation_names_parameters() {
    let mut c = Checker::new();
    GapDistribution::Weibull {
        shape: 0.0,
        scale: 1.0,
    }
    .validate(&mut c);
    GapDistribution::Uniform { min: 3.0, max: 2.0 }.validate(&mut c);
    GapDistribution::Gamma {
        shape: 1.0,
        rate: f64::NAN,
    }
    .validate(&mut c);
    let keys: Vec<&str> = c.violations().iter().map(|v| v.key.as_str()).collect();
    assert_eq!(keys, ["shape", "max", "rate"]);
    assert!(
        GapDistribution::Weibull {
            shape: -1.0,
            scale: 1.0
        }
        .prepare()
        .is_err()
    );
}
