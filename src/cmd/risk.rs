//! `riskmerge risk`: evaluate the risk models on CSV rows, and TTC on the command line.
//!
//! `prior` and `posterior` stream a CSV (constant memory): every input column is written
//! as it is, followed by the computed columns (`prior`; `risk` for lc-t1/lc-t2;
//! `prior,lik_risky,lik_safe,posterior` for posterior). Column names are those of
//! `tests/vectors/*.csv`. When the input already has a column of a computed name (the
//! reference vectors carry their expected values that way), the input column is kept as
//! it is and the computed one is written as `<name>_computed`, so the two can be compared
//! side by side; a note goes to stderr. Numbers are written in shortest round-trip form.
//! A missing column, an unparsable or non-finite cell, or a bad config is an error naming
//! the column and the 1-based line; the exit code is then 2.

use std::io::{self, BufReader, BufWriter, Read};
use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};
use riskmerge_params::ParamOverride;
use riskmerge_risk_assessment::rows::RowModel as Job;
use riskmerge_risk_assessment::{RiskConfig, RiskModel, ttc};

use super::UsageError;

mod csv_stream;
pub(crate) use csv_stream::push_f64;
use csv_stream::stream;

/// Arguments of `riskmerge risk`.
#[derive(Args)]
pub struct RiskArgs {
    #[command(subcommand)]
    cmd: RiskCmd,
}

#[derive(Subcommand)]
enum RiskCmd {
    /// Prior risk of each CSV row (merge-lead, merge-lag) or lane-change risk (lc-t1, lc-t2).
    #[command(after_help = columns_help(&[
        ("merge-lead", Job::PriorLead),
        ("merge-lag", Job::PriorLag),
        ("lc-t1", Job::LcT1),
        ("lc-t2", Job::LcT2),
    ]))]
    Prior(PriorArgs),
    /// Prior, both gap likelihoods and the posterior of each CSV row for one side.
    #[command(after_help = columns_help(&[
        ("--side lead", Job::PosteriorLead),
        ("--side lag", Job::PosteriorLag),
    ]))]
    Posterior(PosteriorArgs),
    /// Time to collision of a follower and its leader (prints seconds, or inf).
    ///
    /// Needs: --gap (m, bumper to bumper), --closing-speed (follower's minus leader's, m/s)
    /// and --closing-accel (m/s²), finite numbers (METHOD §1).
    Ttc(TtcArgs),
}

/// The input columns each model needs and the columns it adds, from the models themselves
/// (`RowModel::inputs` / `outputs`), for `--help`.
fn columns_help(models: &[(&str, Job)]) -> String {
    let mut s = String::from(
        "CSV columns (header row first; other columns are passed through; SI units: m, m/s, m/s²):\n",
    );
    for (name, job) in models {
        s.push_str(&format!(
            "  {name}: needs {}; adds {}\n",
            job.inputs().join(", "),
            job.outputs().join(", ")
        ));
    }
    s.push_str(
        "Output: the input columns, then the added ones (`<name>_computed` when the input \
                already has that column), to stdout.",
    );
    s
}

#[derive(Args)]
struct ConfigArgs {
    /// Parameter file(s) (ROS 2 YAML, node `risk_assessment`) applied over the shipped
    /// defaults, in order.
    #[arg(long = "config", value_name = "FILE")]
    config: Vec<PathBuf>,
    /// Parameter override `name:=value` (e.g. `merge.lead.intercept:=1.2`), after files.
    #[arg(short = 'p', long = "param", value_name = "NAME:=VALUE")]
    params: Vec<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum PriorModel {
    MergeLead,
    MergeLag,
    LcT1,
    LcT2,
}

#[derive(Clone, Copy, ValueEnum)]
enum SideArg {
    Lead,
    Lag,
}

#[derive(Args)]
struct PriorArgs {
    /// Which model.
    #[arg(long, value_enum)]
    model: PriorModel,
    /// Input CSV (`-` for stdin).
    #[arg(long, value_name = "FILE.csv")]
    input: PathBuf,
    #[command(flatten)]
    config: ConfigArgs,
}

#[derive(Args)]
struct PosteriorArgs {
    /// Which side of the merge.
    #[arg(long, value_enum)]
    side: SideArg,
    /// Input CSV (`-` for stdin).
    #[arg(long, value_name = "FILE.csv")]
    input: PathBuf,
    #[command(flatten)]
    config: ConfigArgs,
}

#[derive(Args)]
struct TtcArgs {
    /// Gap D, bumper to bumper, m.
    #[arg(long, allow_negative_numbers = true)]
    gap: f64,
    /// Closing speed V = v_follower − v_leader, m/s.
    #[arg(long, allow_negative_numbers = true)]
    closing_speed: f64,
    /// Closing acceleration a = a_follower − a_leader, m/s².
    #[arg(long, allow_negative_numbers = true)]
    closing_accel: f64,
}

/// Run `riskmerge risk ...`.
pub fn run(args: RiskArgs) -> Result<()> {
    match args.cmd {
        RiskCmd::Prior(a) => {
            let job = match a.model {
                PriorModel::MergeLead => Job::PriorLead,
                PriorModel::MergeLag => Job::PriorLag,
                PriorModel::LcT1 => Job::LcT1,
                PriorModel::LcT2 => Job::LcT2,
            };
            run_csv(job, &a.input, &a.config)
        }
        RiskCmd::Posterior(a) => {
            let job = match a.side {
                SideArg::Lead => Job::PosteriorLead,
                SideArg::Lag => Job::PosteriorLag,
            };
            run_csv(job, &a.input, &a.config)
        }
        RiskCmd::Ttc(a) => {
            for (name, v) in [
                ("--gap", a.gap),
                ("--closing-speed", a.closing_speed),
                ("--closing-accel", a.closing_accel),
            ] {
                if !v.is_finite() {
                    return Err(UsageError(format!("{name} must be finite, got {v}")).into());
                }
            }
            let mut s = String::new();
            push_f64(&mut s, ttc(a.gap, a.closing_speed, a.closing_accel));
            println!("{s}");
            Ok(())
        }
    }
}

fn load_model(c: &ConfigArgs) -> Result<RiskModel> {
    let overrides: Vec<ParamOverride> = c
        .params
        .iter()
        .map(|p| ParamOverride::parse(p).map_err(|e| UsageError(e.to_string())))
        .collect::<Result<_, _>>()?;
    let config = RiskConfig::from_param_files(&c.config, &overrides)
        .map_err(|e| UsageError(e.to_string()))?;
    Ok(RiskModel::new(config).map_err(|e| UsageError(e.to_string()))?)
}

fn usage(msg: String) -> anyhow::Error {
    UsageError(msg).into()
}

fn run_csv(job: Job, input: &Path, config: &ConfigArgs) -> Result<()> {
    let model = load_model(config)?;
    let name = input.display().to_string();
    let source: Box<dyn Read + Send> = if input == Path::new("-") {
        Box::new(io::stdin())
    } else {
        Box::new(
            std::fs::File::open(input).map_err(|e| usage(format!("{name}: cannot open: {e}")))?,
        )
    };
    let stdout = io::stdout().lock();
    match stream(
        job,
        &model,
        &name,
        BufReader::with_capacity(1 << 16, source),
        BufWriter::with_capacity(1 << 16, stdout),
    ) {
        Err(e)
            if e.downcast_ref::<io::Error>()
                .is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe) =>
        {
            Ok(())
        }
        other => other,
    }
}
