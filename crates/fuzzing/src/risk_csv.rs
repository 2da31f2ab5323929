//! The CSV reader of `riskmerge risk prior|posterior` (`riskmerge_numcsv`) and the model
//! evaluation of each row, with the CLI's own code (`riskmerge_risk_assessment::rows::RowModel`).
//!
//! Input: byte 0 picks the job (prior lead/lag, lc-t1, lc-t2, posterior lead/lag); the
//! rest is the CSV file. Checked: reading never panics and every row either errors or
//! yields finite values, for which the model gives probabilities in [0, 1] and finite,
//! non-negative likelihoods (finite input => finite output).

use riskmerge_numcsv::{ByteRecord, NumericCsv};
use riskmerge_risk_assessment::rows::RowModel;
use riskmerge_risk_assessment::{RiskConfig, RiskModel};

fn probability(what: &str, p: f64) {
    assert!((0.0..=1.0).contains(&p), "{what} = {p}");
}

const JOBS: [RowModel; 6] = [
    RowModel::PriorLead,
    RowModel::PriorLag,
    RowModel::LcT1,
    RowModel::LcT2,
    RowModel::PosteriorLead,
    RowModel::PosteriorLag,
];

/// The CLI's own evaluation of a row ([`RowModel::eval`]) and its output contract.
fn eval(job: RowModel, m: &RiskModel, v: &[f64]) {
    let mut out = vec![0.0; job.outputs().len()];
    // An input the model refuses is reported to the user (exit 2), not a crash.
    if job.eval(m, v, &mut out).is_err() {
        return;
    }
    for (name, x) in job.outputs().iter().zip(&out) {
        if name.starts_with("lik_") {
            assert!(x.is_finite() && *x >= 0.0, "{name} = {x}");
        } else {
            probability(name, *x);
        }
    }
}

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let Some((&pick, text)) = data.split_first() else {
        return;
    };
    let job = JOBS[usize::from(pick) % JOBS.len()];
    let wanted = job.inputs();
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
}
