//! `--write-config`: put fitted coefficients or gap distributions into a complete
//! `risk_assessment` parameter file (the shipped defaults or `--base-config`, with the
//! fitted model replaced), written with `riskmerge_params::to_param_yaml` and checked by
//! loading it back through `RiskConfig::from_param_files`.

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use clap::ValueEnum;
use riskmerge_calib::INTERCEPT;
use riskmerge_calib::dist::Dist;
use riskmerge_calib::gaps::{GapFits, Side};
use riskmerge_calib::logit::Coefficient;
use riskmerge_params::{NodeConfig, to_param_yaml};
use riskmerge_risk_assessment::{GapDistribution, RiskConfig};
use serde_json::{Map, Value, json};

use super::usage;

/// A coefficient model of the risk node that a fit can replace.
#[derive(Clone, Copy, PartialEq, Eq, Debug, ValueEnum)]
pub enum Slot {
    /// `merge.lead` (Appendix C lead model; a GLMM in the dissertation).
    MergeLead,
    /// `merge.lag` (Appendix C lag model; a GLMM in the dissertation).
    MergeLag,
    /// `lane_change.t1` (Appendix D gap-selection model).
    LcT1,
    /// `lane_change.t2` (Appendix D maneuvering model).
    LcT2,
}

impl Slot {
    /// Dotted parameter group.
    pub fn key(self) -> &'static str {
        match self {
            Slot::MergeLead => "merge.lead",
            Slot::MergeLag => "merge.lag",
            Slot::LcT1 => "lane_change.t1",
            Slot::LcT2 => "lane_change.t2",
        }
    }

    fn pointer(self) -> String {
        format!("/{}", self.key().replace('.', "/"))
    }

    /// The model's inputs (its parameter names other than `intercept`), from the config type.
    fn inputs(self) -> Vec<String> {
        let v = serde_json::to_value(RiskConfig::default()).unwrap_or(Value::Null);
        v.pointer(&self.pointer())
            .and_then(Value::as_object)
            .map(|o| o.keys().filter(|k| *k != "intercept").cloned().collect())
            .unwrap_or_default()
    }

    /// The terms must be exactly this model's inputs (case-insensitive, any order).
    pub fn check_terms(self, terms: &[String]) -> Result<(), String> {
        let mut want = self.inputs();
        let mut got: Vec<String> = terms.iter().map(|t| t.to_lowercase()).collect();
        want.sort();
        got.sort();
        if want == got {
            Ok(())
        } else {
            Err(format!(
                "--model {}: the terms must be its inputs {} (case-insensitive), got {}",
                self.key(),
                want.join(","),
                terms.join(",")
            ))
        }
    }
}

fn base(base: Option<&Path>) -> Result<RiskConfig> {
    match base {
        Some(p) => RiskConfig::from_param_files(&[p], &[]).map_err(usage),
        None => Ok(RiskConfig::default()),
    }
}

fn group_mut<'a>(v: &'a mut Value, pointer: &str) -> Result<&'a mut Map<String, Value>> {
    v.pointer_mut(pointer)
        .and_then(Value::as_object_mut)
        .ok_or_else(|| anyhow!("config has no group {pointer}"))
}

fn write(out: &Path, v: Value, header: &str) -> Result<()> {
    let cfg: RiskConfig = serde_json::from_value(v).context("building the new config")?;
    write_config(out, &cfg, header)
}

fn write_config(out: &Path, cfg: &RiskConfig, header: &str) -> Result<()> {
    let text = format!(
        "{header}{}",
        to_param_yaml(RiskConfig::NODE_NAME, cfg).map_err(|e| anyhow!("{e}"))?
    );
    std::fs::write(out, text).with_context(|| format!("writing {}", out.display()))?;
    let back = RiskConfig::from_param_files(&[out], &[])
        .map_err(|e| usage(format!("the written {} does not load: {e}", out.display())))?;
    if &back != cfg {
        return Err(anyhow!("{} does not read back as written", out.display()));
    }
    Ok(())
}

/// Replaces `slot`'s coefficients by `coefs` (terms matched case-insensitively).
pub fn write_coefficients(
    base_file: Option<&Path>,
    out: &Path,
    slot: Slot,
    coefs: &[Coefficient],
) -> Result<()> {
    let mut v = serde_json::to_value(base(base_file)?)?;
    let group = group_mut(&mut v, &slot.pointer())?;
    for c in coefs {
        let key = if c.term == INTERCEPT {
            "intercept".to_string()
        } else {
            c.term.to_lowercase()
        };
        match group.get_mut(&key) {
            Some(slot_value) => *slot_value = json!(c.estimate),
            None => return Err(usage(format!("{} has no parameter `{key}`", slot.key()))),
        }
    }
    let header = format!(
        "# {}: coefficients refitted by `riskmerge fit`.\n",
        slot.key()
    );
    write(out, v, &header)
}

/// The risk node's gap distribution for a fitted one (the calibration crate's [`Dist`] and
/// the risk node's [`GapDistribution`] are the same five families; calibration does not
/// depend on the node, so the conversion lives here, typed and exhaustive).
fn distribution(d: &Dist) -> GapDistribution {
    match *d {
        Dist::Weibull { shape, scale } => GapDistribution::Weibull { shape, scale },
        Dist::Gamma { shape, rate } => GapDistribution::Gamma { shape, rate },
        Dist::Uniform { min, max } => GapDistribution::Uniform { min, max },
        Dist::Lognormal { meanlog, sdlog } => GapDistribution::Lognormal {
            mu: meanlog,
            sigma: sdlog,
        },
        Dist::Normal { mean, sd } => GapDistribution::Normal { mean, std_dev: sd },
    }
}

/// Replaces the four gap distributions by the lowest-AIC fits.
pub fn write_gap_distributions(base_file: Option<&Path>, out: &Path, fits: &GapFits) -> Result<()> {
    let mut cfg = base(base_file)?;
    for t in &fits.types {
        let Some(best) = &t.best else {
            return Err(usage(format!(
                "not writing {}: no distribution could be fitted to the {} gaps with risk status {} (n = {})",
                out.display(),
                t.side.name(),
                t.risk_status,
                t.n
            )));
        };
        let side = match t.side {
            Side::Lead => &mut cfg.likelihood.lead,
            Side::Lag => &mut cfg.likelihood.lag,
        };
        let slot = if t.risk_status == 1 {
            &mut side.risky
        } else {
            &mut side.safe
        };
        *slot = distribution(best);
    }
    write_config(
        out,
        &cfg,
        "# likelihood.lead/lag: gap distributions refitted by `riskmerge fit gaps`.\n",
    )
}
