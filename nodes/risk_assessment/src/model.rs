//! The merge risk of one side from its inputs: prior → likelihoods → posterior, with the
//! no-vehicle rule. Built once from a [`RiskConfig`] (distributions prepared up front).

use crate::config::RiskConfig;
use crate::error::{RiskError, finite};
use crate::likelihood::{GapLikelihood, Likelihoods};
use crate::logistic::Probability;
use crate::posterior::{Posterior, PosteriorRule, posterior};
use crate::prior::{MergeLagInputs, MergeLeadInputs};

/// A side of the merge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Target lane, downstream of the AV.
    Lead,
    /// Target lane, upstream of the AV.
    Lag,
}

/// Everything computed for one side (what the risk message carries).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideAssessment {
    /// Whether a vehicle was seen on this side; if not, every number below is 0 and the
    /// rule is [`PosteriorRule::NoVehicle`].
    pub vehicle_seen: bool,
    /// Prior probability (and log-odds).
    pub prior: Probability,
    /// Both likelihoods (logs).
    pub likelihoods: Likelihoods,
    /// The posterior and its rule.
    pub posterior: Posterior,
    /// Whether the posterior is below the merge threshold.
    pub safe: bool,
}

/// The risk models of a config, ready to evaluate.
#[derive(Debug, Clone)]
pub struct RiskModel {
    config: RiskConfig,
    lead: GapLikelihood,
    lag: GapLikelihood,
}

impl RiskModel {
    /// Prepare the models of a (validated) config.
    pub fn new(config: RiskConfig) -> Result<Self, RiskError> {
        let d = config.likelihood.delta_gap;
        let lead = GapLikelihood::new(&config.likelihood.lead, d)?;
        let lag = GapLikelihood::new(&config.likelihood.lag, d)?;
        Ok(Self { config, lead, lag })
    }

    /// The config.
    pub fn config(&self) -> &RiskConfig {
        &self.config
    }

    /// Both likelihoods of a gap on a side.
    pub fn likelihoods(&self, side: Side, gap: f64) -> Likelihoods {
        match side {
            Side::Lead => self.lead.at(gap),
            Side::Lag => self.lag.at(gap),
        }
    }

    fn no_vehicle(&self) -> SideAssessment {
        SideAssessment {
            vehicle_seen: false,
            prior: Probability {
                p: 0.0,
                log_odds: f64::NEG_INFINITY,
            },
            likelihoods: Likelihoods {
                ln_risky: f64::NEG_INFINITY,
                ln_safe: f64::NEG_INFINITY,
            },
            posterior: Posterior {
                value: 0.0,
                rule: PosteriorRule::NoVehicle,
            },
            safe: self.config.merge.threshold > 0.0,
        }
    }

    fn side(&self, side: Side, prior: Probability, gap: f64) -> Result<SideAssessment, RiskError> {
        let likelihoods = self.likelihoods(side, gap);
        let posterior = posterior(prior, likelihoods, gap)?;
        let safe = posterior.value < self.config.merge.threshold;
        Ok(SideAssessment {
            vehicle_seen: true,
            prior,
            likelihoods,
            posterior,
            safe,
        })
    }

    /// The lead side; `None` when no lead vehicle is seen (posterior 0). Any non-finite
    /// input is an error naming it.
    pub fn lead(&self, x: Option<&MergeLeadInputs>) -> Result<SideAssessment, RiskError> {
        let Some(x) = x else {
            return Ok(self.no_vehicle());
        };
        finite("acce_merge", x.acce_merge)?;
        finite("remaining_distance", x.remaining_distance)?;
        finite("speed_lead", x.speed_lead)?;
        finite("acce_lead", x.acce_lead)?;
        finite("gap_lead", x.gap_lead)?;
        self.side(Side::Lead, self.config.merge.lead.prior(x), x.gap_lead)
    }

    /// The lag side; `None` when no lag vehicle is seen (posterior 0).
    pub fn lag(&self, x: Option<&MergeLagInputs>) -> Result<SideAssessment, RiskError> {
        let Some(x) = x else {
            return Ok(self.no_vehicle());
        };
        finite("speed_merge", x.speed_merge)?;
        finite("acce_merge", x.acce_merge)?;
        finite("speed_lag", x.speed_lag)?;
        finite("acce_lag", x.acce_lag)?;
        finite("gap_lag", x.gap_lag)?;
        finite("remaining_distance", x.remaining_distance)?;
        self.side(Side::Lag, self.config.merge.lag.prior(x), x.gap_lag)
    }

    /// The risk-based merge decision (4.1.2): both posteriors below the threshold.
    pub fn may_merge(&self, lead: &SideAssessment, lag: &SideAssessment) -> bool {
        lead.safe && lag.safe
    }
}

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
