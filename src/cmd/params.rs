//! `riskmerge params gen|check`: every generated parameter file, JSON schema and README
//! parameter table, from the nodes' config types (`riskmerge_params::doc`).
//!
//! The registry below is the only list of documented configs: a node registers its config
//! with one line (the type, the value documented, where its files go). Adding a parameter
//! to a registered config is a change in one place — its field (doc comment, `Default`
//! value, `validate` range) — followed by `params gen`; the drift test
//! (`tests/params_generated.rs`, running `params check`) fails until then.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Args, Subcommand};
use riskmerge_params::NodeConfig;
use riskmerge_params::doc::{self, NodeDoc, Output};
use schemars::JsonSchema;

use super::UsageError;

/// Arguments of `riskmerge params`.
#[derive(Args)]
pub struct ParamsArgs {
    #[command(subcommand)]
    cmd: ParamsCmd,
    /// Workspace root the paths are relative to.
    #[arg(long, global = true, default_value = env!("CARGO_MANIFEST_DIR"))]
    root: PathBuf,
}

#[derive(Subcommand)]
enum ParamsCmd {
    /// Write every generated config/*.param.yaml, <crate>/schema/*.schema.json and README
    /// parameter table (only files whose text changes are written).
    ///
    /// Needs: the repository's working tree at --root (default: the one this binary was
    /// built from); the config types are compiled in.
    Gen,
    /// Fail (exit 2) when a committed generated file differs from what `gen` writes.
    ///
    /// Needs: the repository's working tree at --root (default: the one this binary was
    /// built from).
    Check,
}

/// One registered config: its documentation and where each output goes (paths relative
/// to the workspace root; `None` = not written).
struct Entry {
    doc: NodeDoc,
    param_file: Option<&'static str>,
    schema: Option<&'static str>,
    readme: Option<&'static str>,
}

fn node<C: NodeConfig + JsonSchema + Default>(
    param_file: &'static str,
    schema: &'static str,
    readme: &'static str,
) -> anyhow::Result<Entry> {
    Ok(Entry {
        doc: doc::describe(&C::default())
            .with_context(|| format!("documenting {}", C::NODE_NAME))?,
        param_file: Some(param_file),
        schema: Some(schema),
        readme: Some(readme),
    })
}

/// A node whose section holds, beside its stage's config `C`, the binary's own keys `X`
/// (both documented in one file, schema and table).
fn node_with<C, X>(
    param_file: &'static str,
    schema: &'static str,
    readme: &'static str,
) -> anyhow::Result<Entry>
where
    C: NodeConfig + JsonSchema + Default,
    X: NodeConfig + JsonSchema + Default,
{
    let extra =
        doc::describe(&X::default()).with_context(|| format!("documenting {}", X::NODE_NAME))?;
    let mut e = node::<C>(param_file, schema, readme)?;
    e.doc = e
        .doc
        .with_extra(extra)
        .with_context(|| format!("documenting {}", C::NODE_NAME))?;
    Ok(e)
}

/// A shipped map (`config/map/<scenario>.param.yaml`, the `map.*` group under `/**`), from
/// its constructor `MapConfig::<scenario>()`; the schema and the table (in the map crate's
/// README) are written once, from the merge map (the lane-change map has no merge lane).
fn map(
    value: riskmerge_map::MapConfig,
    scenario: &'static str,
    documented: bool,
) -> anyhow::Result<Entry> {
    let mut doc = doc::describe_shared(&value, riskmerge_map::GROUP)
        .with_context(|| format!("documenting the {scenario} map"))?;
    doc.source = format!("MapConfig::{scenario}()");
    let files: [(&str, &str); 2] = [
        ("merge", "config/map/merge.param.yaml"),
        ("lane_change", "config/map/lane_change.param.yaml"),
    ];
    let param_file = files
        .iter()
        .find(|(s, _)| *s == scenario)
        .map(|(_, f)| *f)
        .with_context(|| format!("no map file for scenario {scenario}"))?;
    Ok(Entry {
        doc,
        param_file: Some(param_file),
        schema: documented.then_some("crates/map/schema/map.schema.json"),
        readme: documented.then_some("crates/map/README.md"),
    })
}

/// The registry: every node's config, once.
fn entries() -> anyhow::Result<Vec<Entry>> {
    use riskmerge_autoware_adapter::AdapterConfig;
    use riskmerge_control::ControllerConfig;
    use riskmerge_live_view::LiveViewConfig;
    use riskmerge_map::MapConfig;
    use riskmerge_node::params::SuiteParams;
    use riskmerge_perception::PerceptionConfig;
    use riskmerge_planner::config::PlannerConfig;
    use riskmerge_planner::node_params::PlannerNodeParams;
    use riskmerge_recorder::RecorderConfig;
    use riskmerge_risk_assessment::RiskConfig;
    use riskmerge_sensors::SensorsConfig;
    use riskmerge_sim_bridge::ScenarioConfig;
    use riskmerge_suite::bridge_params::BridgeParams;

    let suite = SuiteParams::doc().context("documenting suite")?;
    Ok(vec![
        node::<RiskConfig>(
            "config/risk_assessment.param.yaml",
            "nodes/risk_assessment/schema/risk_assessment.schema.json",
            "nodes/risk_assessment/README.md",
        )?,
        node_with::<PlannerConfig, PlannerNodeParams>(
            "config/planner.param.yaml",
            "nodes/planner/schema/planner.schema.json",
            "nodes/planner/README.md",
        )?,
        node::<ControllerConfig>(
            "config/controller.param.yaml",
            "nodes/control/schema/controller.schema.json",
            "nodes/control/README.md",
        )?,
        node::<PerceptionConfig>(
            "config/perception.param.yaml",
            "nodes/perception/schema/perception.schema.json",
            "nodes/perception/README.md",
        )?,
        node::<AdapterConfig>(
            "config/autoware_adapter.param.yaml",
            "nodes/autoware_adapter/schema/autoware_adapter.schema.json",
            "nodes/autoware_adapter/README.md",
        )?,
        node::<SensorsConfig>(
            "config/sensors.param.yaml",
            "crates/sensors/schema/sensors.schema.json",
            "crates/sensors/README.md",
        )?,
        node_with::<ScenarioConfig, BridgeParams>(
            "config/sim_bridge.param.yaml",
            "nodes/sim_bridge/schema/sim_bridge.schema.json",
            "nodes/sim_bridge/README.md",
        )?,
        map(MapConfig::merge(), "merge", true)?,
        map(MapConfig::lane_change(), "lane_change", false)?,
        node::<RecorderConfig>(
            "config/recorder.param.yaml",
            "nodes/recorder/schema/recorder.schema.json",
            "nodes/recorder/README.md",
        )?,
        node::<LiveViewConfig>(
            "config/live_view.param.yaml",
            "nodes/live_view/schema/live_view.schema.json",
            "nodes/live_view/README.md",
        )?,
        Entry {
            doc: suite,
            param_file: Some("config/suite.param.yaml"),
            schema: Some("nodes/suite/schema/suite.schema.json"),
            readme: Some("nodes/suite/README.md"),
        },
    ])
}

/// Every generated file with its text.
fn outputs(root: &Path) -> anyhow::Result<Vec<Output>> {
    let mut out = Vec::new();
    for e in entries()? {
        if let Some(p) = e.param_file {
            out.push(Output {
                path: p.into(),
                text: e.doc.param_yaml(),
            });
        }
        if let Some(p) = e.schema {
            out.push(Output {
                path: p.into(),
                text: e.doc.json_schema(),
            });
        }
        if let Some(p) = e.readme {
            out.push(Output::readme(root, p, &e.doc).map_err(|e| UsageError(e.to_string()))?);
        }
    }
    Ok(out)
}

/// Runs `riskmerge params`.
pub fn run(args: ParamsArgs) -> anyhow::Result<()> {
    let root = &args.root;
    let outputs = outputs(root)?;
    match args.cmd {
        ParamsCmd::Gen => {
            for o in &outputs {
                let wrote = o
                    .write(root)
                    .with_context(|| format!("writing {}", o.path.display()))?;
                if wrote {
                    println!("wrote {}", o.path.display());
                }
            }
            println!("{} generated files up to date", outputs.len());
        }
        ParamsCmd::Check => {
            let drift: Vec<String> = outputs.iter().filter_map(|o| o.drift(root)).collect();
            if !drift.is_empty() {
                for d in &drift {
                    eprintln!("{d}");
                }
                bail!(UsageError(format!(
                    "{} generated parameter file(s) differ from the config types; \
                     regenerate with `{}`",
                    drift.len(),
                    doc::REGENERATE
                )));
            }
            println!("{} generated files up to date", outputs.len());
        }
    }
    Ok(())
}
