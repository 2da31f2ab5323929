//! Side risks: the no-vehicle rule, the both-zero rule, large gaps.

use super::*;
use crate::logistic::logistic;
use riskmerge_params::ParamOverride;

fn model() -> RiskModel {
    RiskModel::new(RiskConfig::default()).expect("shipped config is valid")
}

fn lead(gap: f64) -> MergeLeadInputs {
    MergeLeadInputs {
        acce_merge: 0.2,
        remaining_distance: 60.0,
        speed_lead: 20.0,
        acce_lead: 0.0,
        gap_lead: gap,
    }
}

fn lag(gap: f64) -> MergeLagInputs {
    MergeLagInputs {
        speed_merge: 20.0,
        acce_merge: 0.5,
        speed_lag: 21.0,
        acce_lag: 0.1,
        gap_lag: gap,
        remaining_distance: 60.0,
    }
}

#[test]
fn no_vehicle_means_no_conflict() {
    let m = model();
    for r in [m.lead(None).expect("ok"), m.lag(None).expect("ok")] {
        assert!(!r.vehicle_seen);
        assert_eq!(
            r.posterior,
            Posterior {
                value: 0.0,
                rule: PosteriorRule::NoVehicle
            }
        );
        assert!(r.safe);
    }
}

#[test]
fn both_zero_below_the_supports_is_an_overlap() {
    let m = model();
    // Lead: Uniform support ends at −4.997 − 0.5 and Weibull at −0.5: at −6 m both are 0.
    let r = m.lead(Some(&lead(-6.0))).expect("ok");
    assert_eq!(
        r.posterior,
        Posterior {
            value: 1.0,
            rule: PosteriorRule::BothZeroOverlap
        }
    );
    // Lead at −1 m: only the Weibull is 0, so Bayes gives exactly 1.
    let r = m.lead(Some(&lead(-1.0))).expect("ok");
    assert_eq!(
        r.posterior,
        Posterior {
            value: 1.0,
            rule: PosteriorRule::Bayes
        }
    );
    // Lag at −0.5 m: Weibull and Gamma are both 0 below −0.5 m.
    let r = m.lag(Some(&lag(-0.5))).expect("ok");
    assert_eq!(
        r.posterior,
        Posterior {
            value: 1.0,
            rule: PosteriorRule::BothZeroOverlap
        }
    );
    assert!(!r.safe);
}

#[test]
fn both_zero_at_a_positive_gap_keeps_the_prior() {
    let o: Vec<ParamOverride> = [
        "likelihood.lead.risky.family:=uniform",
        "likelihood.lead.risky.min:=0.0",
        "likelihood.lead.risky.max:=10.0",
        "likelihood.lead.safe.family:=uniform",
        "likelihood.lead.safe.min:=0.0",
        "likelihood.lead.safe.max:=20.0",
    ]
    .iter()
    .map(|a| ParamOverride::parse(a).expect("valid"))
    .collect();
    let cfg = RiskConfig::from_param_files::<&str>(&[], &o).expect("valid");
    let m = RiskModel::new(cfg).expect("valid");
    let x = lead(30.0);
    let r = m.lead(Some(&x)).expect("ok");
    assert_eq!(r.posterior.rule, PosteriorRule::BothZeroPrior);
    assert_eq!(r.posterior.value, r.prior.p);
    assert_eq!(r.prior.p, logistic(m.config().merge.lead.linear(&x)));
}

#[test]
fn large_gaps_stay_finite_with_the_right_limit() {
    let m = model();
    let (k, lam): (f64, f64) = (1.178, 15.061);
    let mut last = f64::INFINITY;
    for gap in [100.0, 200.0, 300.0, 500.0, 1000.0, 5000.0] {
        let r = m.lag(Some(&lag(gap))).expect("ok");
        let l = r.likelihoods;
        assert!(
            l.ln_risky.is_finite() && l.ln_safe.is_finite(),
            "{gap}: {l:?}"
        );
        assert_eq!(r.posterior.rule, PosteriorRule::Bayes);
        assert!((0.0..=1.0).contains(&r.posterior.value));
        // The log posterior odds fall with the gap (Weibull tail thinner than Gamma).
        let odds = r.prior.log_odds + l.ln_risky - l.ln_safe;
        assert!(odds < last, "{gap}");
        last = odds;
        if gap == 300.0 {
            let exact = (-(299.5 / lam).powf(k)).exp() - (-(300.5 / lam).powf(k)).exp();
            assert!((l.risky() - exact).abs() <= 1e-12 * exact);
            assert!(r.posterior.value < 1e-300);
        }
    }
    // Lead side at 300 m: L1 is exactly 0 (beyond the Uniform), L0 is not: posterior 0.
    let r = m.lead(Some(&lead(300.0))).expect("ok");
    assert_eq!(r.likelihoods.ln_risky, f64::NEG_INFINITY);
    assert!(r.likelihoods.ln_safe.is_finite());
    assert_eq!(
        r.posterior,
        Posterior {
            value: 0.0,
            rule: PosteriorRule::Bayes
        }
    );
}

#[test]
fn extreme_priors_do_not_break_bayes() {
    // A huge positive linear predictor: p rounds to 1 but the log-odds stay finite.
    let m = model();
    let x = MergeLagInputs {
        speed_lag: 120.0,
        ..lag(5.0)
    };
    let r = m.lag(Some(&x)).expect("ok");
    assert_eq!(r.prior.p, 1.0);
    assert!(r.prior.log_odds.is_finite());
    assert_eq!(r.posterior.value, 1.0);
    assert_eq!(r.posterior.rule, PosteriorRule::Bayes);
}

#[test]
fn non_finite_input_is_an_error_naming_it() {
    let m = model();
    match m.lead(Some(&lead(f64::NAN))) {
        Err(RiskError::NonFinite {
            input: "gap_lead",
            value,
        }) => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    let x = MergeLagInputs {
        speed_lag: f64::INFINITY,
        ..lag(5.0)
    };
    assert!(
        m.lag(Some(&x))
            .expect_err("inf")
            .to_string()
            .contains("speed_lag")
    );
}

#[test]
fn merge_decision_needs_both_sides_safe() {
    let m = model();
    let safe = m.lead(None).expect("ok");
    let risky = m.lag(Some(&lag(-0.5))).expect("ok");
    assert!(m.may_merge(&safe, &safe));
    assert!(!m.may_merge(&safe, &risky));
}
