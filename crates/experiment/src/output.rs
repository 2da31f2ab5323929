//! Writing an experiment's outputs: `summary.json`, `report.md` and the PNG figures.

use std::path::Path;

use crate::error::ExperimentError;
use crate::parallel::Experiment;
use crate::plots::{Series, bar_plot, cdf_plot, file, load_font};
use crate::report::{ReportContext, render};
use crate::result::{RunResult, Summary};
use crate::spec::Strategy;

fn write(path: &Path, text: &str) -> Result<(), ExperimentError> {
    std::fs::write(path, text).map_err(|source| ExperimentError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `summary.json` only.
pub fn write_summary(dir: &Path, summary: &Summary) -> Result<(), ExperimentError> {
    std::fs::create_dir_all(dir).map_err(|source| ExperimentError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    write(&dir.join("summary.json"), &summary.to_json())
}

/// Writes `summary.json`, `report.md` and the figures into `dir`; `font` is the TrueType
/// file for the figures' text.
pub fn write_all(
    dir: &Path,
    e: &Experiment,
    ctx: &ReportContext,
    font: &Path,
) -> Result<(), ExperimentError> {
    write_summary(dir, &e.summary)?;
    write(
        &dir.join("report.md"),
        &render(&e.summary, &e.calibrations, ctx),
    )?;
    load_font(font)?;
    plots(dir, &e.summary)
}

fn pooled<'a>(
    runs: &'a [RunResult],
    scenario: &str,
    st: Strategy,
    f: fn(&'a RunResult) -> &'a [f64],
) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.scenario == scenario && r.strategy == st.name())
        .flat_map(|r| f(r).iter().copied())
        .collect()
}

fn series(v: &[(Strategy, Vec<f64>)]) -> Vec<Series<'_>> {
    v.iter()
        .map(|(st, xs)| Series {
            name: st.name().to_string(),
            samples: xs,
        })
        .collect()
}

fn plots(dir: &Path, s: &Summary) -> Result<(), ExperimentError> {
    let merge = [Strategy::Risk, Strategy::Gap50, Strategy::Gap85];
    let lc = [Strategy::Risk, Strategy::Ttc];
    for (scenario, prefix, strategies, tag) in [
        ("merge", "merge", &merge[..], "merge"),
        ("lane-change", "lane_change", &lc[..], "lane change"),
    ] {
        if !s.runs.iter().any(|r| r.scenario == scenario) {
            continue;
        }
        let margins: Vec<(Strategy, Vec<f64>)> = strategies
            .iter()
            .map(|&st| (st, pooled(&s.runs, scenario, st, |r| &r.detail.margins)))
            .collect();
        let lags: Vec<(Strategy, Vec<f64>)> = strategies
            .iter()
            .map(|&st| (st, pooled(&s.runs, scenario, st, |r| &r.detail.lag_accels)))
            .collect();
        cdf_plot(
            &file(dir, &format!("{prefix}_lead_gap_margin_cdf.png")),
            &format!("{tag}: lead gap − Gipps safe gap"),
            "margin (m)",
            &series(&margins),
        )?;
        cdf_plot(
            &file(dir, &format!("{prefix}_lag_accel_cdf.png")),
            &format!("{tag}: lag-vehicle acceleration during the maneuver"),
            "acceleration (m/s²)",
            &series(&lags),
        )?;
    }
    let all: Vec<_> = s
        .aggregates
        .iter()
        .filter(|a| (a.scenario == "merge" && a.condition == "all") || a.scenario == "lane-change")
        .collect();
    let cats: Vec<String> = all
        .iter()
        .map(|a| format!("{} {}", a.scenario, a.strategy))
        .collect();
    bar_plot(
        &file(dir, "tet_tit.png"),
        "TET and TIT (totals over runs)",
        "TET (s) / TIT",
        &cats,
        &[
            ("TET (s)".to_string(), all.iter().map(|a| a.tet_s).collect()),
            ("TIT".to_string(), all.iter().map(|a| a.tit).collect()),
        ],
    )?;
    bar_plot(
        &file(dir, "duration.png"),
        "mean maneuver duration (completed runs)",
        "duration (s)",
        &cats,
        &[(
            "duration (s)".to_string(),
            all.iter()
                .map(|a| a.duration_s.unwrap_or(f64::NAN))
                .collect(),
        )],
    )
}
