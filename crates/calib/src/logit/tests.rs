//! IRLS against closed forms, published R output and synthetic data with known coefficients.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::*;
use crate::design::Design;

fn design(terms: &[&str], cols: &[Vec<f64>], y: Vec<f64>) -> Design {
    let t: Vec<String> = terms.iter().map(|s| s.to_string()).collect();
    Design::new("y", &t, cols, y).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// One binary predictor: the MLE is the logit of each group's share of 1s, and the standard
/// errors are those of the two group logits: var = 1/(n·p·(1 − p)).
#[test]
fn binary_predictor_matches_the_closed_form() {
    // x = 0: 30 rows, 9 ones; x = 1: 50 rows, 35 ones.
    let (n0, k0, n1, k1) = (30usize, 9usize, 50usize, 35usize);
    let mut x = Vec::new();
    let mut y = Vec::new();
    for (n, k, xv) in [(n0, k0, 0.0), (n1, k1, 1.0)] {
        for i in 0..n {
            x.push(xv);
            y.push(if i < k { 1.0 } else { 0.0 });
        }
    }
    let fit = fit_logit(&design(&["x"], &[x], y), "y", IrlsOptions::default());
    assert_eq!(fit.status, LogitStatus::Converged);
    let (p0, p1) = (k0 as f64 / n0 as f64, k1 as f64 / n1 as f64);
    let logit = |p: f64| (p / (1.0 - p)).ln();
    let v0 = 1.0 / (n0 as f64 * p0 * (1.0 - p0));
    let v1 = 1.0 / (n1 as f64 * p1 * (1.0 - p1));
    let c = fit.coefficients.as_ref().unwrap();
    assert!(rel(c[0].estimate, logit(p0)) < 1e-9);
    assert!(rel(c[1].estimate, logit(p1) - logit(p0)) < 1e-9);
    assert!(rel(c[0].std_error, v0.sqrt()) < 1e-7);
    assert!(rel(c[1].std_error, (v0 + v1).sqrt()) < 1e-7);
    let binlik = |n: f64, p: f64| n * (p * p.ln() + (1.0 - p) * (1.0 - p).ln());
    let dev = -2.0 * (binlik(n0 as f64, p0) + binlik(n1 as f64, p1));
    let pall = (k0 + k1) as f64 / (n0 + n1) as f64;
    assert!(rel(fit.residual_deviance.unwrap(), dev) < 1e-10);
    assert!(rel(fit.null_deviance, -2.0 * binlik((n0 + n1) as f64, pall)) < 1e-12);
    assert!(rel(fit.aic.unwrap(), dev + 4.0) < 1e-10);
    assert_eq!((fit.df_null, fit.df_residual), (79, 78));
    assert!(rel(c[1].p, crate::special::two_sided_p(c[1].z)) < 1e-15);
}

/// A saturated model (one dummy per level of a 3-level factor): fitted probabilities are the
/// level shares, so the residual deviance is the sum of the levels' binomial deviances.
#[test]
fn saturated_factor_model_fits_the_level_shares() {
    let levels = [(20usize, 4usize), (25, 15), (40, 10)];
    let (mut a, mut b, mut y) = (Vec::new(), Vec::new(), Vec::new());
    for (l, &(n, k)) in levels.iter().enumerate() {
        for i in 0..n {
            a.push(f64::from(u8::from(l == 1)));
            b.push(f64::from(u8::from(l == 2)));
            y.push(if i < k { 1.0 } else { 0.0 });
        }
    }
    let fit = fit_logit(
        &design(&["a", "b"], &[a, b], y),
        "y",
        IrlsOptions::default(),
    );
    let dev: f64 = levels
        .iter()
        .map(|&(n, k)| {
            let p = k as f64 / n as f64;
            -2.0 * n as f64 * (p * p.ln() + (1.0 - p) * (1.0 - p).ln())
        })
        .sum();
    assert!(rel(fit.residual_deviance.unwrap(), dev) < 1e-10);
    let c = fit.coefficients.unwrap();
    assert!(rel(c[1].estimate, (15.0f64 / 10.0).ln() - (4.0f64 / 16.0).ln()) < 1e-9);
}

/// R, `summary(glm(am ~ wt, family = binomial, data = mtcars))` as widely reproduced:
/// estimates 12.040 (SE 4.510) and −4.024, null deviance 43.230 on 31, residual 19.176 on 30,
/// AIC 23.176, 6 Fisher-scoring iterations. The slope's SE (1.4365 at the MLE, statsmodels
/// 0.15: 1.43652774) is checked to statsmodels' figure, since R's comes from the weights of
/// the previous iterate (1.43642).
#[test]
fn mtcars_am_on_wt_matches_r() {
    let wt = vec![
        2.620, 2.875, 2.320, 3.215, 3.440, 3.460, 3.570, 3.190, 3.150, 3.440, 3.440, 4.070, 3.730,
        3.780, 5.250, 5.424, 5.345, 2.200, 1.615, 1.835, 2.465, 3.520, 3.435, 3.840, 3.845, 1.935,
        2.140, 1.513, 3.170, 2.770, 3.570, 2.780,
    ];
    let am: Vec<f64> = [
        1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1,
        1, 1,
    ]
    .iter()
    .map(|&v| f64::from(v))
    .collect();
    let fit = fit_logit(&design(&["wt"], &[wt], am), "am", IrlsOptions::default());
    let c = fit.coefficients.as_ref().unwrap();
    let r3 = |v: f64| (v * 1000.0).round() / 1000.0;
    assert_eq!(
        [r3(c[0].estimate), r3(c[0].std_error), r3(c[1].estimate)],
        [12.040, 4.510, -4.024]
    );
    assert!(rel(c[1].std_error, 1.43652774) < 1e-7, "{}", c[1].std_error);
    assert_eq!(
        [
            r3(fit.null_deviance),
            r3(fit.residual_deviance.unwrap()),
            r3(fit.aic.unwrap())
        ],
        [43.230, 19.176, 23.176]
    );
    assert_eq!(fit.iterations, 6);
}

/// Synthetic data with known coefficients: every estimate within 4 standard errors of the
/// truth, and the standard errors shrink like 1/√n.
#[test]
fn known_coefficients_are_recovered() {
    let beta = [-0.5, 1.2, -0.8];
    let mut rng = ChaCha8Rng::seed_from_u64(2021);
    let n = 4000;
    let mut x1 = Vec::new();
    let mut x2 = Vec::new();
    let mut y = Vec::new();
    for _ in 0..n {
        let a: f64 = StandardNormal.sample(&mut rng);
        let b: f64 = 2.0 * rand::Rng::random::<f64>(&mut rng);
        let p = crate::special::logistic(beta[0] + beta[1] * a + beta[2] * b);
        x1.push(a);
        x2.push(b);
        y.push(if rand::Rng::random::<f64>(&mut rng) < p {
            1.0
        } else {
            0.0
        });
    }
    let fit = fit_logit(
        &design(&["a", "b"], &[x1, x2], y),
        "y",
        IrlsOptions::default(),
    );
    assert_eq!(fit.status, LogitStatus::Converged);
    for (c, b) in fit.coefficients.unwrap().iter().zip(beta) {
        assert!(
            (c.estimate - b).abs() < 4.0 * c.std_error,
            "{}: {} vs {b} (se {})",
            c.term,
            c.estimate,
            c.std_error
        );
        assert!(c.std_error < 0.15, "{}", c.std_error);
    }
}

#[test]
fn separation_and_non_convergence_are_statuses() {
    let x = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let fit = fit_logit(
        &design(
            &["x"],
            std::slice::from_ref(&x),
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        ),
        "y",
        IrlsOptions::default(),
    );
    assert_eq!(fit.status, LogitStatus::CompleteSeparation);
    assert!(fit.coefficients.is_none() && fit.aic.is_none() && fit.residual_deviance.is_none());
    let json = serde_json::to_value(&fit).unwrap();
    assert_eq!(json["status"], "complete_separation");
    assert!(json["coefficients"].is_null());
    assert!(fit.to_string().contains("complete separation"));

    let quasi = vec![1.0, 2.0, 3.0, 3.0, 4.0, 5.0];
    let fit = fit_logit(
        &design(&["x"], &[quasi], vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
        "y",
        IrlsOptions::default(),
    );
    assert_eq!(fit.status, LogitStatus::QuasiCompleteSeparation);

    let y = vec![0.0, 1.0, 0.0, 1.0, 1.0, 1.0];
    let fit = fit_logit(
        &design(&["x"], std::slice::from_ref(&x), y.clone()),
        "y",
        IrlsOptions {
            epsilon: 1e-8,
            max_iter: 1,
        },
    );
    assert_eq!(fit.status, LogitStatus::NotConverged);
    assert!(fit.coefficients.is_none());
    let fit = fit_logit(&design(&["x"], &[x], y), "y", IrlsOptions::default());
    assert_eq!(fit.status, LogitStatus::Converged);
    assert!(
        fit.to_string()
            .contains("Number of Fisher Scoring iterations")
    );
}
