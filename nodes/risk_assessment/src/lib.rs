//! Crash-risk models of an AV merging onto a freeway or changing lanes (Jin 2021,
//! METHOD.md §1–4, 8, 9): the pure logic of the `risk_assessment` node, no middleware.
//!
//! The problem: from the AV's and the surrounding vehicles' speeds, accelerations and
//! gaps, estimate the probability that merging now leads to a conflict (TTC below τ)
//! with the lead or the lag vehicle. A logistic **prior** (fitted on NGSIM) is updated with
//! the **likelihood** of the measured gap under each risk status (distributions fitted on
//! SUMO) into a **posterior** by Bayes' theorem; the AV may merge when both posteriors are
//! below a threshold. Lane changing uses two plain logistic models (t1, t2).
//!
//! - [`mod@ttc`] — TTC with relative acceleration (every case of Table 3.1), conflict, risk
//!   status, event risk.
//! - [`mod@logistic`] — overflow-free sigmoid, log-odds.
//! - [`prior`] — lead/lag merge priors.
//! - [`distribution`], [`likelihood`] — gap distributions (statrs CDFs) and interval
//!   likelihoods in log space (finite at 300 m and beyond).
//! - [`mod@posterior`] — Bayes in log-odds with the both-zero and no-vehicle rules.
//! - [`model`] — one side's risk from its inputs.
//! - [`lane_change`] — t1/t2 models; [`metrics`] — Gipps safe gap, TET, TIT.
//! - [`config`] — [`RiskConfig`], defaults parsed from `config/risk_assessment.param.yaml`.
//!
//! Finite input always gives finite output in [0, 1]; non-finite input is an error
//! ([`RiskError`]); "risky" is a value, not an error.
#![warn(missing_docs)]

pub mod config;
pub mod distribution;
pub mod error;
pub mod lane_change;
pub mod likelihood;
pub mod logistic;
pub mod metrics;
pub mod model;
pub mod posterior;
pub mod prior;
pub mod rows;
pub mod stage;
pub mod ttc;

pub use config::RiskConfig;
pub use distribution::GapDistribution;
pub use error::RiskError;
pub use lane_change::{LaneChangeT1, LaneChangeT2};
pub use likelihood::Likelihoods;
pub use logistic::{Probability, log_odds, logistic};
pub use metrics::{Gipps, SurrogateSafety, gipps_safe_gap};
pub use model::{RiskModel, Side, SideAssessment};
pub use posterior::{Posterior, PosteriorRule, posterior};
pub use prior::{MergeLagInputs, MergeLagModel, MergeLeadInputs, MergeLeadModel};
pub use ttc::{TtcCase, conflict, event_risk, risk_status, ttc, ttc_case};
