//! `riskmerge bag rerisk`: re-runs the risk stage (`riskmerge_risk_assessment::stage::RiskStage`, the
//! code the `risk_assessment` node runs) offline on a bag's perception topic
//! (`riskmerge_msgs/msg/Surroundings`) and compares each result with the `MergeRisk` recorded
//! for the same perception stamp, field by field (exact unless `--tolerance`). `cycle` is
//! not compared (it counts the stage's steps, which start with the bag, not the run). A
//! regression tool for model changes: prints every difference and a JSON summary line.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use riskmerge_msgs::from_cdr;
use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, Surroundings};
use riskmerge_recorder::bag::{for_each_message, info_of, resolve_with};
use riskmerge_recorder::flatten::flatten;
use riskmerge_recorder::reader::Flow;
use riskmerge_recorder::reader::ReadOptions;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::stage::RiskStage;

use crate::cmd::UsageError;

/// Arguments of `bag rerisk`.
#[derive(Debug, Args)]
pub struct ReriskArgs {
    /// The bag.
    bag: PathBuf,
    /// Risk parameter file applied over the shipped defaults.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Perception topic (default: the bag's Surroundings topic).
    #[arg(long)]
    perception_topic: Option<String>,
    /// Recorded risk topic (default: the bag's MergeRisk topic).
    #[arg(long)]
    risk_topic: Option<String>,
    /// Largest |recorded − recomputed| of a number still counted equal.
    #[arg(long, default_value_t = 0.0)]
    tolerance: f64,
}

fn topic_of(info: &riskmerge_recorder::BagInfo, type_name: &str) -> Option<String> {
    info.summary
        .topics
        .iter()
        .find(|t| t.type_name == type_name)
        .map(|t| t.topic.clone())
}

fn key(stamp: &riskmerge_msgs::builtin_interfaces::msg::Time) -> (i32, u32) {
    (stamp.sec, stamp.nanosec)
}

fn equal(a: &str, b: &str, tol: f64) -> bool {
    if a == b {
        return true;
    }
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= tol,
        _ => false,
    }
}

/// Runs `bag rerisk`.
pub fn run(a: ReriskArgs, read: ReadOptions) -> anyhow::Result<()> {
    if !(a.tolerance.is_finite() && a.tolerance >= 0.0) {
        return Err(UsageError(format!("--tolerance {}: must be >= 0", a.tolerance)).into());
    }
    let config = match &a.config {
        Some(p) => {
            RiskConfig::from_param_files(&[p], &[]).map_err(|e| UsageError(e.to_string()))?
        }
        None => RiskConfig::default(),
    };
    let mut stage = RiskStage::new(config).map_err(|e| UsageError(e.to_string()))?;
    let files = resolve_with(&a.bag, read).map_err(|e| UsageError(e.to_string()))?;
    let info = info_of(files.clone()).map_err(|e| UsageError(e.to_string()))?;
    let perception = a
        .perception_topic
        .clone()
        .or_else(|| topic_of(&info, "riskmerge_msgs/msg/Surroundings"))
        .ok_or_else(|| UsageError("no Surroundings topic in the bag".into()))?;
    let risk = a
        .risk_topic
        .clone()
        .or_else(|| topic_of(&info, "riskmerge_msgs/msg/MergeRisk"))
        .ok_or_else(|| UsageError("no MergeRisk topic in the bag".into()))?;
    let mut recomputed: BTreeMap<(i32, u32), MergeRisk> = BTreeMap::new();
    let mut recorded: Vec<MergeRisk> = Vec::new();
    let mut decode_errors = 0u64;
    for_each_message(&files, |c, _h, d| {
        if c.topic == perception {
            match from_cdr::<Surroundings>(d) {
                Ok(s) => match stage.step(&s) {
                    Ok(m) => {
                        recomputed.insert(key(&m.header.stamp), m);
                    }
                    Err(e) => log::warn!("{perception}: {e}"),
                },
                Err(e) => {
                    decode_errors += 1;
                    log::warn!("{perception}: {e}");
                }
            }
        } else if c.topic == risk {
            match from_cdr::<MergeRisk>(d) {
                Ok(m) => recorded.push(m),
                Err(e) => {
                    decode_errors += 1;
                    log::warn!("{risk}: {e}");
                }
            }
        }
        Ok(Flow::Continue)
    })
    .map_err(anyhow::Error::new)?;
    let (mut compared, mut differing, mut unmatched) = (0u64, 0u64, 0u64);
    for r in &recorded {
        let k = key(&r.header.stamp);
        let Some(m) = recomputed.get(&k) else {
            unmatched += 1;
            continue;
        };
        compared += 1;
        let (rf, mf) = (flatten(r)?, flatten(m)?);
        let diffs: Vec<String> = rf
            .iter()
            .zip(&mf)
            .filter(|((name, x), (_, y))| name != "cycle" && !equal(x, y, a.tolerance))
            .map(|((name, x), (_, y))| format!("{name}: recorded {x}, recomputed {y}"))
            .collect();
        if !diffs.is_empty() {
            differing += 1;
            println!("stamp {}.{:09} (recorded cycle {}):", k.0, k.1, r.cycle);
            for d in diffs {
                println!("  {d}");
            }
        }
    }
    println!(
        "{}",
        serde_json::json!({
            "perception_topic": perception,
            "risk_topic": risk,
            "perception_messages": recomputed.len(),
            "recorded_risk_messages": recorded.len(),
            "compared": compared,
            "differing": differing,
            "unmatched": unmatched,
            "decode_errors": decode_errors,
        })
    );
    Ok(())
}
