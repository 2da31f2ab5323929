//! Every row of the reference vectors (tests/vectors, copied from shared/vectors): prior,
//! both likelihoods, posterior and the lane-change risks within 1e-9 relative error.

use std::collections::HashMap;

use riskmerge_risk_assessment::{
    LaneChangeT1, LaneChangeT2, MergeLagInputs, MergeLeadInputs, RiskConfig, RiskModel,
};

const VECTORS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/vectors/");

struct Rows {
    rows: Vec<HashMap<String, f64>>,
}

fn read(name: &str) -> Rows {
    let path = format!("{VECTORS}{name}");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path}: {e} (shared/ must sit beside the repository)"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let rows: Vec<HashMap<String, f64>> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| {
                    (
                        h.to_string(),
                        v.trim().parse::<f64>().expect("numeric cell"),
                    )
                })
                .collect()
        })
        .collect();
    assert!(rows.len() >= 10, "{name}: too few rows");
    Rows { rows }
}

fn check(what: &str, got: f64, want: f64) {
    let err = if want == 0.0 {
        got.abs()
    } else {
        ((got - want) / want).abs()
    };
    assert!(
        err <= 1e-9,
        "{what}: got {got}, want {want}, rel err {err:e}"
    );
}

fn model() -> RiskModel {
    RiskModel::new(RiskConfig::default()).expect("shipped config is valid")
}

#[test]
fn merge_lead_rows() {
    let m = model();
    for (i, r) in read("merge_lead.csv").rows.iter().enumerate() {
        let x = MergeLeadInputs {
            acce_merge: r["acce_merge"],
            remaining_distance: r["remaining_distance"],
            speed_lead: r["speed_lead"],
            acce_lead: r["acce_lead"],
            gap_lead: r["gap_lead"],
        };
        let s = m.lead(Some(&x)).expect("finite row");
        let row = format!("merge_lead row {}", i + 1);
        check(&format!("{row} prior"), s.prior.p, r["prior"]);
        check(
            &format!("{row} lik_risky"),
            s.likelihoods.risky(),
            r["lik_risky"],
        );
        check(
            &format!("{row} lik_safe"),
            s.likelihoods.safe(),
            r["lik_safe"],
        );
        check(
            &format!("{row} posterior"),
            s.posterior.value,
            r["posterior"],
        );
    }
}

#[test]
fn merge_lag_rows() {
    let m = model();
    for (i, r) in read("merge_lag.csv").rows.iter().enumerate() {
        let x = MergeLagInputs {
            speed_merge: r["speed_merge"],
            acce_merge: r["acce_merge"],
            speed_lag: r["speed_lag"],
            acce_lag: r["acce_lag"],
            gap_lag: r["gap_lag"],
            remaining_distance: r["remaining_distance"],
        };
        let s = m.lag(Some(&x)).expect("finite row");
        let row = format!("merge_lag row {}", i + 1);
        check(&format!("{row} prior"), s.prior.p, r["prior"]);
        check(
            &format!("{row} lik_risky"),
            s.likelihoods.risky(),
            r["lik_risky"],
        );
        check(
            &format!("{row} lik_safe"),
            s.likelihoods.safe(),
            r["lik_safe"],
        );
        check(
            &format!("{row} posterior"),
            s.posterior.value,
            r["posterior"],
        );
    }
}

#[test]
fn lc_t1_rows() {
    let t1 = LaneChangeT1::default();
    for (i, r) in read("lc_t1.csv").rows.iter().enumerate() {
        let risk = t1.risk(r["speed_lc_veh"], r["speed_front"], r["speed_lead"]);
        check(&format!("lc_t1 row {}", i + 1), risk, r["risk"]);
    }
}

#[test]
fn lc_t2_rows() {
    let t2 = LaneChangeT2::default();
    for (i, r) in read("lc_t2.csv").rows.iter().enumerate() {
        let risk = t2.risk(r["speed_lead"], r["acce_lag"], r["gap_lag"]);
        check(&format!("lc_t2 row {}", i + 1), risk, r["risk"]);
    }
}
