//! The per-row models of the CSV tools (`riskmerge risk prior|posterior`): which columns
//! a row must have, which it gets, and the evaluation. Column names are those of
//! `tests/vectors/*.csv`.

use crate::{MergeLagInputs, MergeLeadInputs, RiskError, RiskModel};

/// What one CSV row is evaluated with (`riskmerge risk prior|posterior`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowModel {
    /// Merge lead prior (`prior`).
    PriorLead,
    /// Merge lag prior (`prior`).
    PriorLag,
    /// Lane-change gap-selection model (`risk`).
    LcT1,
    /// Lane-change maneuvering model (`risk`).
    LcT2,
    /// Merge lead side: prior, both likelihoods, posterior.
    PosteriorLead,
    /// Merge lag side: prior, both likelihoods, posterior.
    PosteriorLag,
}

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
const POSTERIOR_OUT: &[&str] = &["prior", "lik_risky", "lik_safe", "posterior"];

impl RowModel {
    /// The input columns, in the order [`RowModel::eval`] reads them.
    pub fn inputs(self) -> &'static [&'static str] {
        match self {
            RowModel::PriorLead | RowModel::PosteriorLead => LEAD_IN,
            RowModel::PriorLag | RowModel::PosteriorLag => LAG_IN,
            RowModel::LcT1 => &["speed_lc_veh", "speed_front", "speed_lead"],
            RowModel::LcT2 => &["speed_lead", "acce_lag", "gap_lag"],
        }
    }

    /// The computed columns, in the order [`RowModel::eval`] writes them.
    pub fn outputs(self) -> &'static [&'static str] {
        match self {
            RowModel::PriorLead | RowModel::PriorLag => &["prior"],
            RowModel::LcT1 | RowModel::LcT2 => &["risk"],
            RowModel::PosteriorLead | RowModel::PosteriorLag => POSTERIOR_OUT,
        }
    }

    /// Evaluate one row: `v` holds the inputs in [`RowModel::inputs`] order (all finite).
    pub fn eval(self, m: &RiskModel, v: &[f64], out: &mut [f64]) -> Result<(), RiskError> {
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
        match self {
            RowModel::PriorLead => out[0] = c.merge.lead.prior(&lead()).p,
            RowModel::PriorLag => out[0] = c.merge.lag.prior(&lag()).p,
            RowModel::LcT1 => out[0] = c.lane_change.t1.risk(v[0], v[1], v[2]),
            RowModel::LcT2 => out[0] = c.lane_change.t2.risk(v[0], v[1], v[2]),
            RowModel::PosteriorLead | RowModel::PosteriorLag => {
                let s = match self {
                    RowModel::PosteriorLead => m.lead(Some(&lead()))?,
                    _ => m.lag(Some(&lag()))?,
                };
                out.copy_from_slice(&[
                    s.prior.p,
                    s.likelihoods.risky(),
                    s.likelihoods.safe(),
                    s.posterior.value,
                ]);
            }
        }
        Ok(())
    }
}
