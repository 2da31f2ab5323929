//! Simulation study: data generated from known (β, σ) are fitted, and the estimates must lie
//! within the tolerance their own standard errors imply. Plus the boundary and separation
//! statuses.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, StandardNormal};

use super::*;
use crate::design::{Design, Grouping};
use crate::special::logistic;

struct Sim {
    design: Design,
    grouping: Grouping,
}

fn simulate(seed: u64, beta: &[f64; 3], sigma: f64, groups: usize, per: usize) -> Sim {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let re = Normal::new(0.0, sigma).unwrap();
    let (mut x1, mut x2, mut y, mut g) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for gi in 0..groups {
        let b: f64 = if sigma > 0.0 {
            re.sample(&mut rng)
        } else {
            0.0
        };
        for _ in 0..per {
            let a: f64 = StandardNormal.sample(&mut rng);
            let c: f64 = rng.random::<f64>() * 2.0 - 1.0;
            let p = logistic(beta[0] + beta[1] * a + beta[2] * c + b);
            x1.push(a);
            x2.push(c);
            y.push(if rng.random::<f64>() < p { 1.0 } else { 0.0 });
            g.push(format!("g{gi}"));
        }
    }
    let terms = vec!["a".to_string(), "c".to_string()];
    Sim {
        design: Design::new("y", &terms, &[x1, x2], y).unwrap(),
        grouping: Grouping::new("id", &g),
    }
}

/// 12 data sets of 60 groups × 20 observations from β = (−0.4, 0.8, −0.6), σ = 1.0.
/// Per data set: each β within 4 SE, σ within 4 SE(σ). Over the study: the mean z-score of
/// each parameter within ±4/√R (its own standard error under correct SEs), and the spread
/// of the z-scores near 1 (SEs neither too small nor too large).
#[test]
fn simulation_study_recovers_beta_and_sigma() {
    let beta = [-0.4, 0.8, -0.6];
    let sigma = 1.0;
    let reps = 12;
    let mut z: Vec<Vec<f64>> = vec![Vec::new(); 4];
    for r in 0..reps {
        let s = simulate(100 + r, &beta, sigma, 60, 20);
        let fit = fit_glmm(&s.design, &s.grouping, "y", GlmmOptions::default()).unwrap();
        assert_eq!(
            fit.status,
            GlmmStatus::Converged,
            "rep {r}: {:?}",
            fit.message
        );
        let fe = fit.fixed_effects.as_ref().unwrap();
        for (k, c) in fe.iter().enumerate() {
            let zk = (c.estimate - beta[k]) / c.std_error;
            assert!(
                zk.abs() < 4.0,
                "rep {r} {}: {} (se {})",
                c.term,
                c.estimate,
                c.std_error
            );
            z[k].push(zk);
        }
        let (sd, se) = (
            fit.random_intercept_sd.unwrap(),
            fit.random_intercept_sd_se.unwrap(),
        );
        assert!(
            ((sd - sigma) / se).abs() < 4.0,
            "rep {r}: sigma {sd} (se {se})"
        );
        z[3].push((sd - sigma) / se);
        assert_eq!((fit.n_obs, fit.n_groups, fit.df_resid), (1200, 60, 1196));
        let (ll, aic, bic) = (fit.log_lik.unwrap(), fit.aic.unwrap(), fit.bic.unwrap());
        assert!(
            (aic - (-2.0 * ll + 8.0)).abs() < 1e-9
                && (bic - (-2.0 * ll + 4.0 * 1200f64.ln())).abs() < 1e-9
        );
    }
    for (k, zk) in z.iter().enumerate() {
        let mean = zk.iter().sum::<f64>() / reps as f64;
        let sd = (zk.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (reps - 1) as f64).sqrt();
        assert!(
            mean.abs() < 4.0 / (reps as f64).sqrt(),
            "parameter {k}: mean z {mean}"
        );
        assert!(sd > 0.4 && sd < 1.8, "parameter {k}: sd of z {sd}");
    }
}

/// The fit is a stationary point: the analytic gradient vanishes and small moves lower the
/// Laplace log-likelihood; and the GLMM log-likelihood is at least the GLM's (σ = 0 is in the
/// model).
#[test]
fn maximum_is_stationary_and_beats_the_glm() {
    let s = simulate(7, &[0.3, -0.5, 1.0], 1.5, 40, 15);
    let fit = fit_glmm(&s.design, &s.grouping, "y", GlmmOptions::default()).unwrap();
    assert_eq!(fit.status, GlmmStatus::Converged);
    let beta = DVector::from_iterator(
        3,
        fit.fixed_effects
            .as_ref()
            .unwrap()
            .iter()
            .map(|c| c.estimate),
    );
    let ls = fit.random_intercept_sd.unwrap().ln();
    let prob = Problem {
        x: &s.design.x,
        y: &s.design.y,
        groups: &s.grouping.members,
    };
    let mut warm = vec![0.0; 40];
    let e = evaluate(prob, &beta, ls, &mut warm);
    assert!(e.grad.amax() < 1e-5, "{:?}", e.grad);
    assert!((e.loglik - fit.log_lik.unwrap()).abs() < 1e-9);
    for k in 0..4 {
        for h in [1e-3, -1e-3] {
            let mut b = beta.clone();
            let mut l = ls;
            if k < 3 {
                b[k] += h
            } else {
                l += h
            }
            assert!(evaluate(prob, &b, l, &mut warm).loglik < e.loglik);
        }
    }
    let glm = irls(&s.design.x, &s.design.y, IrlsOptions::default());
    assert!(fit.log_lik.unwrap() > -0.5 * glm.deviance);
    assert!(fit.to_string().contains("Random effects:"));
}

#[test]
fn no_group_effect_gives_a_boundary_fit() {
    // σ = 0 in truth; on this data set the maximum is on the boundary (lme4: "boundary
    // (singular) fit"), and the fit is then the GLM's.
    let s = simulate(11, &[0.2, 0.7, -0.3], 0.0, 30, 30);
    let fit = fit_glmm(&s.design, &s.grouping, "y", GlmmOptions::default()).unwrap();
    assert_eq!(fit.status, GlmmStatus::Singular, "{:?}", fit.message);
    assert_eq!(fit.random_intercept_variance, Some(0.0));
    let glm = irls(&s.design.x, &s.design.y, IrlsOptions::default());
    assert!((fit.deviance.unwrap() - glm.deviance).abs() < 1e-9);
    let fe = fit.fixed_effects.unwrap();
    assert!((fe[1].estimate - glm.beta[1]).abs() < 1e-12);
    assert!((fe[1].std_error - glm.cov[(1, 1)].sqrt()).abs() < 1e-12);
    // The Laplace log-likelihood at σ > 0 is below the boundary's.
    let prob = Problem {
        x: &s.design.x,
        y: &s.design.y,
        groups: &s.grouping.members,
    };
    for sigma in [0.05f64, 0.2, 0.5] {
        let e = evaluate(prob, &glm.beta, sigma.ln(), &mut vec![0.0; 30]);
        assert!(
            e.loglik < -0.5 * glm.deviance,
            "sigma {sigma}: {}",
            e.loglik
        );
    }
}

#[test]
fn separation_and_bad_groupings_are_reported() {
    let x = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let d = Design::new(
        "y",
        &["x".to_string()],
        &[x],
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    )
    .unwrap();
    let g: Vec<String> = ["a", "a", "b", "b", "c", "c"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let fit = fit_glmm(&d, &Grouping::new("id", &g), "y", GlmmOptions::default()).unwrap();
    assert_eq!(fit.status, GlmmStatus::Separated);
    assert!(fit.fixed_effects.is_none() && fit.log_lik.is_none());
    let one = vec!["a".to_string(); 6];
    assert!(matches!(
        fit_glmm(&d, &Grouping::new("id", &one), "y", GlmmOptions::default()),
        Err(ModelError::TooFewGroups { .. })
    ));
}
