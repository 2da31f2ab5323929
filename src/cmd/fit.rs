//! `riskmerge fit`: refit the risk models and the gap distributions from data.
//!
//! - `fit logit`: binary logistic regression by IRLS, the figures of R's
//!   `summary(glm(family = binomial))`; `--holdout F --seed S` adds the stratified hold-out
//!   evaluation of the dissertation's Appendix D.
//! - `fit glmm`: logistic regression with a random intercept per `--group`, maximum
//!   likelihood by the Laplace approximation (lme4's default), the figures of Appendix C.
//! - `fit gaps`: Weibull, lognormal, gamma, uniform and normal fits of the four gap types
//!   (lead/lag gap given risk status 0/1), the AIC table, the lowest-AIC choice and the
//!   comparison with Table 3.3. Input columns: `side` (`lead`|`lag`), `gap` (m, bumper to
//!   bumper), `risk_status` (`0`|`1`); other columns are ignored. Or, with `--simulate`,
//!   the gaps are recorded in our traffic simulator (see [`simgaps`]); `--save-gaps` writes
//!   them in the input format (plus a `condition` column).
//!
//! `--format json` prints one JSON object. `--write-config FILE` writes a complete parameter
//! file for node `risk_assessment` (the shipped defaults, or `--base-config`, with the
//! fitted model replaced) and checks that it loads back. Separation and non-convergence are
//! statuses in the output (exit 0); then no config can be written (exit 2). Bad input (a
//! missing column, a non-numeric cell, a response other than 0/1) is an error naming the
//! file, line and column, exit 2.

mod config;
mod simgaps;

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};
use riskmerge_calib::glmm::{GlmmOptions, GlmmStatus, fit_glmm};
use riskmerge_calib::holdout::holdout;
use riskmerge_calib::logit::{IrlsOptions, LogitStatus, fit_logit};
use riskmerge_calib::{Design, Grouping, Table, gaps};

use super::UsageError;
pub use config::Slot;

/// Arguments of `riskmerge fit`.
#[derive(Args)]
pub struct FitArgs {
    #[command(subcommand)]
    cmd: FitCmd,
}

#[derive(Subcommand)]
enum FitCmd {
    /// Logistic regression by IRLS (R's glm, family = binomial).
    ///
    /// Needs: a CSV file with a header row holding the --response column (0/1) and every
    /// --terms column (numbers; an intercept is always included); with --write-config, the
    /// --model whose inputs the terms are.
    Logit(LogitArgs),
    /// Logistic regression with a random intercept per group (lme4's glmer, Laplace).
    ///
    /// Needs: a CSV file with a header row holding the --response column (0/1), every
    /// --terms column (numbers) and the --group column (any text; one random intercept per
    /// value); with --write-config, the --model whose inputs the terms are.
    Glmm(GlmmArgs),
    /// Gap distributions of the four gap types, lowest AIC, compared with Table 3.3.
    ///
    /// Needs: either --input, a CSV with the columns side (lead or lag), gap (m) and
    /// risk_status (0/1), or --simulate (records the gaps in the traffic simulator, --hours
    /// per condition; nothing else needed).
    Gaps(GapsArgs),
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Text,
    Json,
}

#[derive(Args)]
struct CommonArgs {
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Write a `risk_assessment` parameter file with the fitted model in place.
    #[arg(long, value_name = "FILE")]
    write_config: Option<PathBuf>,
    /// Parameter file to start from when writing (default: the shipped defaults).
    #[arg(long, value_name = "FILE", requires = "write_config")]
    base_config: Option<PathBuf>,
}

#[derive(Args)]
struct ModelArgs {
    /// Input CSV (header row first).
    #[arg(long, value_name = "FILE.csv")]
    input: PathBuf,
    /// Binary response column (0/1).
    #[arg(long, value_name = "COL")]
    response: String,
    /// Comma-separated predictor columns; an intercept is always included.
    #[arg(long, value_name = "A,B,C", value_delimiter = ',')]
    terms: Vec<String>,
    /// Which model of the config the fit replaces (needed with --write-config): the terms
    /// must be that model's inputs (names compared case-insensitively).
    #[arg(long, value_enum)]
    model: Option<Slot>,
    /// Maximum Fisher-scoring iterations (R's glm.control maxit).
    #[arg(long, default_value_t = 25)]
    max_iter: usize,
}

#[derive(Args)]
struct LogitArgs {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    model: ModelArgs,
    /// Share of each class held out for testing, in (0, 1).
    #[arg(long, value_name = "FRACTION")]
    holdout: Option<f64>,
    /// Seed of the hold-out shuffle.
    #[arg(long, default_value_t = 1, requires = "holdout")]
    seed: u64,
    /// Classify a test row as 1 when its predicted probability exceeds this.
    #[arg(long, default_value_t = 0.5, requires = "holdout")]
    threshold: f64,
}

#[derive(Args)]
struct GlmmArgs {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    model: ModelArgs,
    /// Grouping column of the random intercept (e.g. a vehicle id).
    #[arg(long, value_name = "COL")]
    group: String,
}

#[derive(Args)]
struct GapsArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Gap table (columns side, gap, risk_status).
    #[arg(
        long,
        value_name = "GAPS.csv",
        required_unless_present = "simulate",
        conflicts_with = "simulate"
    )]
    input: Option<PathBuf>,
    /// Record the gaps in the traffic simulator instead of reading them.
    #[arg(long)]
    simulate: bool,
    /// Simulated hours per condition (--simulate only; default 1).
    #[arg(long)]
    hours: Option<f64>,
    /// Traffic conditions to simulate, comma separated (--simulate only; default
    /// uncongested,near-congested,congested).
    #[arg(long, value_delimiter = ',')]
    conditions: Option<Vec<ConditionArg>>,
    /// Sampling interval of the gaps, s (--simulate only; default NGSIM's 0.1 s).
    #[arg(long = "sample-interval")]
    sample_s: Option<f64>,
    /// Seed of the simulation (--simulate only; default 1).
    #[arg(long)]
    seed: Option<u64>,
    /// Write the recorded gaps to this CSV (--simulate only).
    #[arg(long, value_name = "FILE.csv")]
    save_gaps: Option<PathBuf>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ConditionArg {
    Uncongested,
    NearCongested,
    Congested,
}

impl ConditionArg {
    fn condition(self) -> riskmerge_sim_bridge::Condition {
        match self {
            ConditionArg::Uncongested => riskmerge_sim_bridge::Condition::Uncongested,
            ConditionArg::NearCongested => riskmerge_sim_bridge::Condition::NearCongested,
            ConditionArg::Congested => riskmerge_sim_bridge::Condition::Congested,
        }
    }
}

/// Runs `riskmerge fit`.
pub fn run(args: FitArgs) -> Result<()> {
    match args.cmd {
        FitCmd::Logit(a) => logit(a),
        FitCmd::Glmm(a) => glmm(a),
        FitCmd::Gaps(a) => fit_gaps(a),
    }
}

fn usage(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(UsageError(e.to_string()))
}

fn read(path: &Path) -> Result<Table> {
    Table::read(path).map_err(usage)
}

fn print(format: Format, text: &dyn std::fmt::Display, json: serde_json::Value) -> Result<()> {
    match format {
        Format::Text => print!("{text}"),
        Format::Json => println!("{}", serde_json::to_string_pretty(&json)?),
    }
    Ok(())
}

fn checked_slot(common: &CommonArgs, model: &ModelArgs) -> Result<Option<Slot>> {
    if common.write_config.is_none() {
        return Ok(None);
    }
    let slot = model
        .model
        .ok_or_else(|| usage("--write-config needs --model (which model the fit replaces)"))?;
    slot.check_terms(&model.terms).map_err(usage)?;
    Ok(Some(slot))
}

fn logit(a: LogitArgs) -> Result<()> {
    let slot = checked_slot(&a.common, &a.model)?;
    let table = read(&a.model.input)?;
    let design = Design::from_table(&table, &a.model.response, &a.model.terms).map_err(usage)?;
    let opts = IrlsOptions {
        max_iter: a.model.max_iter,
        ..IrlsOptions::default()
    };
    let fit = fit_logit(&design, &a.model.response, opts);
    let ho = match a.holdout {
        Some(f) => {
            Some(holdout(&design, &a.model.response, f, a.seed, a.threshold, opts).map_err(usage)?)
        }
        None => None,
    };
    let mut json = serde_json::to_value(&fit)?;
    if let (Some(h), Some(obj)) = (&ho, json.as_object_mut()) {
        obj.insert("holdout".into(), serde_json::to_value(h)?);
    }
    let text = match &ho {
        Some(h) => format!("{fit}\n{h}"),
        None => fit.to_string(),
    };
    print(a.common.format, &text, json)?;
    if let (Some(path), Some(slot)) = (&a.common.write_config, slot) {
        let coefs = match (&fit.coefficients, fit.status) {
            (Some(c), LogitStatus::Converged) => c,
            _ => {
                return Err(usage(format!(
                    "not writing {}: the fit has no estimates",
                    path.display()
                )));
            }
        };
        config::write_coefficients(a.common.base_config.as_deref(), path, slot, coefs)?;
        eprintln!("wrote {} ({} replaced)", path.display(), slot.key());
    }
    Ok(())
}

fn glmm(a: GlmmArgs) -> Result<()> {
    let slot = checked_slot(&a.common, &a.model)?;
    let table = read(&a.model.input)?;
    let design = Design::from_table(&table, &a.model.response, &a.model.terms).map_err(usage)?;
    let grouping = Grouping::new(&a.group, &table.labels(&a.group).map_err(usage)?);
    let opts = GlmmOptions {
        irls: IrlsOptions {
            max_iter: a.model.max_iter,
            ..IrlsOptions::default()
        },
        ..GlmmOptions::default()
    };
    let fit = fit_glmm(&design, &grouping, &a.model.response, opts).map_err(usage)?;
    print(a.common.format, &fit, serde_json::to_value(&fit)?)?;
    if let (Some(path), Some(slot)) = (&a.common.write_config, slot) {
        let coefs = match (&fit.fixed_effects, fit.status) {
            (Some(c), GlmmStatus::Converged | GlmmStatus::Singular) => c,
            _ => {
                return Err(usage(format!(
                    "not writing {}: the fit has no estimates",
                    path.display()
                )));
            }
        };
        config::write_coefficients(a.common.base_config.as_deref(), path, slot, coefs)?;
        eprintln!(
            "wrote {} ({} replaced by the fixed effects)",
            path.display(),
            slot.key()
        );
    }
    Ok(())
}

fn fit_gaps(a: GapsArgs) -> Result<()> {
    // The simulation's options do nothing on a table read with --input: refuse them there
    // (clap's `requires` cannot, as the --simulate flag always has a value).
    if !a.simulate {
        for (given, name) in [
            (a.hours.is_some(), "--hours"),
            (a.conditions.is_some(), "--conditions"),
            (a.sample_s.is_some(), "--sample-interval"),
            (a.seed.is_some(), "--seed"),
            (a.save_gaps.is_some(), "--save-gaps"),
        ] {
            if given {
                return Err(usage(format!("{name} applies to --simulate only")));
            }
        }
    }
    let hours = a.hours.unwrap_or(1.0);
    let sample_s = a.sample_s.unwrap_or(0.1);
    let seed = a.seed.unwrap_or(1);
    let conditions = a.conditions.clone().unwrap_or_else(|| {
        vec![
            ConditionArg::Uncongested,
            ConditionArg::NearCongested,
            ConditionArg::Congested,
        ]
    });
    let (records, source, source_json) = match &a.input {
        Some(path) => {
            let table = read(path)?;
            let records = gaps::read_gaps(&table).map_err(usage)?;
            let source = format!(
                "Gaps read from {} ({} rows)\n\n",
                path.display(),
                records.len()
            );
            (
                records,
                source,
                serde_json::json!({"input": path.display().to_string()}),
            )
        }
        None => {
            let conditions: Vec<_> = conditions.iter().map(|c| c.condition()).collect();
            let sim = simgaps::simulate(&conditions, hours, sample_s, seed)?;
            if let Some(path) = &a.save_gaps {
                save_gaps(path, &sim.records)?;
            }
            let mut source = format!(
                "Gaps recorded in the traffic simulator (merge scenario, no AV), every {} s, seed {}:\n",
                sample_s, seed
            );
            for (c, h) in &sim.hours {
                let n = sim.records.iter().filter(|(rc, _)| rc == c).count();
                source += &format!("  {:<15} {h:.3} h simulated, {n} gaps\n", c.name());
            }
            for e in &sim.early_ends {
                source += &format!("  note: {e}\n");
            }
            source += "\n";
            let json = serde_json::json!({
                "simulated": sim.hours.iter().map(|(c, h)| serde_json::json!({"condition": c.name(), "hours": h}))
                    .collect::<Vec<_>>(),
                "sample_interval_s": sample_s,
                "seed": seed,
                "early_ends": sim.early_ends,
            });
            (
                sim.records.into_iter().map(|(_, r)| r).collect(),
                source,
                json,
            )
        }
    };
    let fits = gaps::fit_gaps(&records);
    let mut json = serde_json::to_value(&fits)?;
    if let Some(obj) = json.as_object_mut() {
        obj.insert("source".into(), source_json);
    }
    print(a.common.format, &format!("{source}{fits}"), json)?;
    if let Some(path) = &a.common.write_config {
        config::write_gap_distributions(a.common.base_config.as_deref(), path, &fits)?;
        eprintln!(
            "wrote {} (likelihood.lead and likelihood.lag replaced)",
            path.display()
        );
    }
    Ok(())
}

fn save_gaps(
    path: &Path,
    records: &[(riskmerge_sim_bridge::Condition, gaps::GapRecord)],
) -> Result<()> {
    let mut text = String::from("side,gap,risk_status,condition\n");
    for (c, r) in records {
        text += &format!(
            "{},{},{},{}\n",
            r.side.name(),
            r.gap,
            r.risk_status,
            c.name()
        );
    }
    std::fs::write(path, text).map_err(|e| usage(format!("{}: cannot write: {e}", path.display())))
}
