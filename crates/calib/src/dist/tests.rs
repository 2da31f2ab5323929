//! Reference values computed once in Python on the sample below: scipy.stats 1.17 `fit`
//! (floc=0) for gamma, lognormal and normal; for the Weibull, scipy's default optimiser stops
//! 5e-6 short of the maximum, so the reference is the root of the profile equation by
//! `scipy.optimize.brentq` (xtol 1e-15). The Python test suite repeats the comparison on
//! larger random samples through the CLI.

use super::*;

const X: [f64; 8] = [0.8, 1.7, 2.2, 3.1, 4.5, 5.0, 7.3, 9.9];

fn fitted(f: FamilyFit) -> (Dist, f64) {
    match f {
        FamilyFit::Fitted { dist, log_lik, .. } => (dist, log_lik),
        other => panic!("not fitted: {other:?}"),
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn weibull_and_gamma_match_scipy() {
    let (d, ll) = fitted(fit(Family::Weibull, &X));
    let Dist::Weibull { shape, scale } = d else {
        panic!()
    };
    assert!(
        close(shape, 1.550609505408119, 1e-10) && close(scale, 4.810247625010613, 1e-10),
        "{d:?}"
    );
    assert!(close(ll, -18.678194631540592, 1e-12));
    let (d, ll) = fitted(fit(Family::Gamma, &X));
    let Dist::Gamma { shape, rate } = d else {
        panic!()
    };
    assert!(
        close(shape, 2.0828696911453277, 1e-10) && close(rate, 0.48298427620761225, 1e-10),
        "{d:?}"
    );
    assert!(close(ll, -18.66890265791413, 1e-12));
}

#[test]
fn closed_forms_match_scipy() {
    let (d, ll) = fitted(fit(Family::Lognormal, &X));
    assert_eq!(d.family(), Family::Lognormal);
    let [(_, m), (_, s)] = d.params();
    assert!(close(m, 1.2026585732635744, 1e-12) && close(s, 0.7682686076320868, 1e-12));
    assert!(close(ll, -18.863849992052977, 1e-12));
    let (d, ll) = fitted(fit(Family::Normal, &X));
    assert_eq!(
        d,
        Dist::Normal {
            mean: 4.3125,
            sd: 2.866808983870394
        }
    );
    assert!(close(ll, -19.77710473679928, 1e-12));
    // Uniform: the likelihood is (max − min)^−n.
    let (d, ll) = fitted(fit(Family::Uniform, &X));
    assert_eq!(d, Dist::Uniform { min: 0.8, max: 9.9 });
    assert!(close(ll, -8.0 * 9.1f64.ln(), 1e-12));
}

#[test]
fn mle_is_a_stationary_maximum_of_the_likelihood() {
    // Independent of the profile equations: finite differences of the log-likelihood.
    for fam in [Family::Weibull, Family::Gamma] {
        let (d, ll) = fitted(fit(fam, &X));
        let [(_, a), (_, b)] = d.params();
        let make = |a: f64, b: f64| match fam {
            Family::Weibull => Dist::Weibull { shape: a, scale: b },
            _ => Dist::Gamma { shape: a, rate: b },
        };
        for (da, db) in [(1e-4, 0.0), (-1e-4, 0.0), (0.0, 1e-4), (0.0, -1e-4)] {
            let l2 = make(a * (1.0 + da), b * (1.0 + db)).log_lik(&X);
            assert!(l2 < ll && ll - l2 < 1e-6, "{fam:?} {da} {db}: {l2} vs {ll}");
        }
    }
}

#[test]
fn support_and_degenerate_samples_are_statuses() {
    let xs = [-1.0, 2.0, 3.0];
    for fam in [Family::Weibull, Family::Gamma, Family::Lognormal] {
        assert!(
            matches!(fit(fam, &xs), FamilyFit::NotApplicable { .. }),
            "{fam:?}"
        );
    }
    assert!(matches!(fit(Family::Normal, &xs), FamilyFit::Fitted { .. }));
    assert!(matches!(
        fit(Family::Uniform, &[2.0, 2.0]),
        FamilyFit::NotApplicable { .. }
    ));
    assert!(matches!(
        fit(Family::Normal, &[2.0]),
        FamilyFit::NotApplicable { .. }
    ));
}

#[test]
fn best_is_the_lowest_aic() {
    let fits = fit_all(&X);
    assert_eq!(fits.len(), 5);
    // On this sample the uniform wins (logLik −8·ln 9.1 = −17.66), then gamma (−18.669),
    // Weibull (−18.678), lognormal (−18.864), normal (−19.777).
    assert_eq!(best(&fits).map(FamilyFit::family), Some(Family::Uniform));
    let no_uniform: Vec<FamilyFit> = fits
        .into_iter()
        .filter(|f| f.family() != Family::Uniform)
        .collect();
    assert_eq!(
        best(&no_uniform).map(FamilyFit::family),
        Some(Family::Gamma)
    );
    let fits = fit_all(&[-3.0, -1.0, 0.5, 2.0]);
    assert!(best(&fits).is_some_and(|f| matches!(f.family(), Family::Normal | Family::Uniform)));
}

#[test]
fn large_and_tiny_scales_do_not_overflow() {
    let big: Vec<f64> = X.iter().map(|x| x * 1e150).collect();
    let (d, _) = fitted(fit(Family::Weibull, &big));
    let Dist::Weibull { shape, scale } = d else {
        panic!()
    };
    assert!(close(shape, 1.550609505408119, 1e-8) && close(scale, 4.810247625010613e150, 1e-8));
    let tiny: Vec<f64> = X.iter().map(|x| x * 1e-150).collect();
    let (d, _) = fitted(fit(Family::Gamma, &tiny));
    let Dist::Gamma { shape, rate } = d else {
        panic!()
    };
    assert!(close(shape, 2.0828696911453277, 1e-8) && close(rate, 4.829_842_762_076_123e149, 1e-8));
}
