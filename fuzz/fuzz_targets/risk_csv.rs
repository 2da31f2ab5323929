//! The CSV reader of `riskmerge risk prior|posterior` (`riskmerge_numcsv`) and the model
//! evaluation of each row, as the CLI does it (`src/cmd/risk.rs`, `Job::eval`).
//!
//! Input: byte 0 picks the job (prior lead/lag, lc-t1, lc-t2, posterior lead/lag); the
//! rest is the CSV file. Checked: reading never panics and every row either errors or
//! yields finite values, for which the model gives probabilities in [0, 1] and finite,
//! non-negative likelihoods (finite input => finite output).
#![no_main]

use libfuzzer_sys::fuzz_target;
use riskmerge_numcsv::{ByteRecord, NumericCsv};
use riskmerge_risk::{MergeLagInputs, MergeLeadInputs, RiskConfig, RiskModel};

// The CLI's input columns (src/cmd/risk.rs).
const LEAD_IN: &[&str] = &[
    "acce_merge",
    "remaining_distance",
    "speed_lead",
    "acce_lead",
    "gap_lead",
];
const LAG_IN: &[&str] = &[
    "speed_merge",
    "acce_merge",
    "speed_lag",
    "acce_lag",
    "gap_lag",
    "remaining_distance",
];
const T1_IN: &[&str] = &["speed_lc_veh", "speed_front", "speed_lead"];
const T2_IN: &[&str] = &["speed_lead", "acce_lag", "gap_lag"];

fn probability(what: &str, p: f64) {
    assert!((0.0..=1.0).contains(&p), "{what} = {p}");
}

fn eval(job: u8, m: &RiskModel, v: &[f64]) {
    let c = m.config();
    let lead = || MergeLeadInputs {
        acce_merge: v[0],
        remaining_distance: v[1],
        speed_lead: v[2],
        acce_lead: v[3],
        gap_lead: v[4],
    };
    let lag = || MergeLagInputs {
        speed_merge: v[0],
        acce_merge: v[1],
        speed_lag: v[2],
        acce_lag: v[3],
        gap_lag: v[4],
        remaining_distance: v[5],
    };
    match job {
        0 => probability("lead prior", c.merge.lead.prior(&lead()).p),
        1 => probability("lag prior", c.merge.lag.prior(&lag()).p),
        2 => probability("lc t1", c.lane_change.t1.risk(v[0], v[1], v[2])),
        3 => probability("lc t2", c.lane_change.t2.risk(v[0], v[1], v[2])),
        _ => {
            let side = if job == 4 {
                m.lead(Some(&lead()))
            } else {
                m.lag(Some(&lag()))
            };
            // An input the model refuses is reported to the user (exit 2), not a crash.
            let Ok(s) = side else {
                return;
            };
            probability("prior", s.prior.p);
            probability("posterior", s.posterior.value);
            for (what, l) in [
                ("lik_risky", s.likelihoods.risky()),
                ("lik_safe", s.likelihoods.safe()),
            ] {
                assert!(l.is_finite() && l >= 0.0, "{what} = {l}");
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, text)) = data.split_first() else {
        return;
    };
    let job = pick % 6;
    let wanted = match job {
        0 | 4 => LEAD_IN,
        1 | 5 => LAG_IN,
        2 => T1_IN,
        _ => T2_IN,
    };
    let Ok(model) = RiskModel::new(RiskConfig::default()) else {
        panic!("default risk config rejected");
    };
    let Ok(mut rdr) = NumericCsv::new("fuzz.csv", text, wanted) else {
        return;
    };
    let mut record = ByteRecord::new();
    let mut values = vec![0.0; wanted.len()];
    while let Ok(Some(_)) = rdr.read_row(&mut record, &mut values) {
        assert!(values.iter().all(|v| v.is_finite()), "{values:?}");
        eval(job, &model, &values);
    }
});
