//! Two traffic backends side by side: the report section that puts this experiment's
//! aggregates and realised flows beside those of another `summary.json` (typically the
//! built-in simulator's next to SUMO's, `riskmerge experiment ... --compare DIR`).
//!
//! Only the aggregates and the calibration passes of the other summary are read; a
//! `summary.json` written before it carried `backend` / `calibrations` reads as a
//! built-in run without calibrations (its flow cells are then "–").

use std::fmt::Write as _;
use std::path::Path;

use riskmerge_sim_bridge::BackendKind;
use serde::Deserialize;

use crate::calibration::Calibration;
use crate::error::ExperimentError;
use crate::result::{Aggregate, Summary};

/// The parts of another experiment's `summary.json` that the comparison needs.
#[derive(Debug, Clone, Deserialize)]
pub struct Comparison {
    /// Its traffic backend.
    #[serde(default)]
    pub backend: BackendKind,
    /// Its calibration passes.
    #[serde(default)]
    pub calibrations: Vec<Calibration>,
    /// Its aggregates.
    pub aggregates: Vec<Aggregate>,
}

impl Comparison {
    /// Reads `path` (a `summary.json`, or a directory holding one).
    pub fn load(path: &Path) -> Result<Comparison, ExperimentError> {
        let file = if path.is_dir() {
            path.join("summary.json")
        } else {
            path.to_path_buf()
        };
        let text = std::fs::read_to_string(&file).map_err(|source| ExperimentError::Io {
            path: file.clone(),
            source,
        })?;
        Comparison::parse(&text).map_err(|message| ExperimentError::Compare {
            path: file,
            message,
        })
    }

    /// Parses a `summary.json` text (the error names the line and column).
    pub fn parse(text: &str) -> Result<Comparison, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }

    /// The comparison view of a summary of this process.
    pub fn of(summary: &Summary) -> Comparison {
        Comparison {
            backend: summary.backend,
            calibrations: summary.calibrations.clone(),
            aggregates: summary.aggregates.clone(),
        }
    }

    fn aggregate(&self, scenario: &str, condition: &str, strategy: &str) -> Option<&Aggregate> {
        self.aggregates
            .iter()
            .find(|a| a.scenario == scenario && a.condition == condition && a.strategy == strategy)
    }

    fn calibration(&self, condition: &str) -> Option<&Calibration> {
        self.calibrations
            .iter()
            .find(|c| c.condition.name() == condition)
    }
}

/// The backend's name in the report.
pub fn backend_label(b: BackendKind) -> &'static str {
    match b {
        BackendKind::Builtin => "built-in",
        BackendKind::Sumo => "SUMO",
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".to_string(), |v| format!("{v:.digits$}"))
}

fn pair(a: String, b: String) -> String {
    format!("{a} / {b}")
}

/// Appends the side-by-side section: `left` and `right` are the two experiments (the
/// built-in one first when there is one).
pub fn render_comparison(s: &mut String, left: &Comparison, right: &Comparison) {
    let (l, r) = (backend_label(left.backend), backend_label(right.backend));
    let _ = writeln!(s, "## {l} vs {r} traffic\n");
    let _ = writeln!(
        s,
        "Every cell is {l} / {r}: the same command, seeds, AV stack and configurations; only the human traffic differs.\n"
    );
    let mut conditions: Vec<String> = Vec::new();
    for a in left.aggregates.iter().chain(&right.aggregates) {
        if a.scenario == "merge" && a.condition != "all" && !conditions.contains(&a.condition) {
            conditions.push(a.condition.clone());
        }
    }
    let order = |c: &str| {
        ["uncongested", "near-congested", "congested"]
            .iter()
            .position(|k| *k == c)
            .unwrap_or(9)
    };
    conditions.sort_by_key(|c| order(c));
    if !left.calibrations.is_empty() || !right.calibrations.is_empty() {
        let _ = writeln!(
            s,
            "Traffic (calibration passes: no AV, after the warm-up; flow = mean over lanes 1–3 at the upstream detector):\n"
        );
        let _ = writeln!(
            s,
            "| condition | demand (veh/h/lane) | realised flow (veh/h/lane) | realised / demand | human merges | G50 lead / lag (m) | G85 lead / lag (m) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|");
        for c in &conditions {
            let (a, b) = (left.calibration(c), right.calibration(c));
            let demand = a.or(b).map(|k| k.demand_veh_h_per_lane);
            let cell = |f: &dyn Fn(&Calibration) -> String, k: Option<&Calibration>| {
                k.map_or("–".to_string(), f)
            };
            let flow = |k: &Calibration| format!("{:.0}", k.realised_flow_veh_h_per_lane);
            let ratio = |k: &Calibration| format!("{:.3}", k.flow_ratio());
            let merges = |k: &Calibration| k.merges.to_string();
            let g50 =
                |k: &Calibration| format!("{:.1}, {:.1}", k.gaps.gap50.lead_m, k.gaps.gap50.lag_m);
            let g85 =
                |k: &Calibration| format!("{:.1}, {:.1}", k.gaps.gap85.lead_m, k.gaps.gap85.lag_m);
            let _ = writeln!(
                s,
                "| {c} | {} | {} | {} | {} | {} | {} |",
                opt(demand, 0),
                pair(cell(&flow, a), cell(&flow, b)),
                pair(cell(&ratio, a), cell(&ratio, b)),
                pair(cell(&merges, a), cell(&merges, b)),
                pair(cell(&g50, a), cell(&g50, b)),
                pair(cell(&g85, a), cell(&g85, b)),
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "Merge results per strategy and condition:\n");
    let _ = writeln!(
        s,
        "| strategy | condition | runs | completed | collisions (with the AV) | AV off road | TET (s) | TIT | mean duration (s) | mean lead-gap margin (m) | lag decel > 4.2 m/s² | target-lane speed change |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut all = conditions.clone();
    all.push("all".to_string());
    for st in ["risk", "gap50", "gap85"] {
        for c in &all {
            let (a, b) = (
                left.aggregate("merge", c, st),
                right.aggregate("merge", c, st),
            );
            if a.is_none() && b.is_none() {
                continue;
            }
            let cell = |f: &dyn Fn(&Aggregate) -> String| {
                pair(a.map_or("–".to_string(), f), b.map_or("–".to_string(), f))
            };
            let share = |x: &Aggregate| {
                x.lag_hard_brake_share
                    .map_or("–".to_string(), |v| format!("{:.1} %", v * 100.0))
            };
            let _ = writeln!(
                s,
                "| {st} | {c} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                cell(&|x| x.runs.to_string()),
                cell(&|x| x.completed.to_string()),
                cell(&|x| format!("{} ({})", x.collisions, x.av_collisions)),
                cell(&|x| x.off_road.to_string()),
                cell(&|x| format!("{:.2}", x.tet_s)),
                cell(&|x| format!("{:.2}", x.tit)),
                cell(&|x| opt(x.duration_s, 1)),
                cell(&|x| opt(x.mean_lead_gap_margin_m, 1)),
                cell(&share),
                cell(&|x| {
                    x.target_lane_speed_change_pct
                        .map_or("–".to_string(), |v| format!("{v:.1} %"))
                }),
            );
        }
    }
    let _ = writeln!(s);
}

#[cfg(test)]
mod tests {
    use super::*;

    const OLD: &str = r#"{"runs": [], "aggregates": [{"scenario": "merge", "condition": "congested",
      "strategy": "risk", "runs": 2, "completed": 1, "collisions": 1, "av_collisions": 1,
      "off_road": 0, "tet_s": 1.5, "tit": 0.25, "duration_s": 3.0,
      "min_lead_gap_margin_m": -1.0, "mean_lead_gap_margin_m": 4.0, "margin_samples": 3,
      "lag_hard_brake_share": 0.5, "mean_lag_accel": -1.0, "lag_samples": 2,
      "target_lane_speed_change_pct": null, "critical_gaps": null}]}"#;

    #[test]
    fn reads_a_summary_without_backend_and_renders_both_columns() {
        let left = Comparison::parse(OLD).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(left.backend, BackendKind::Builtin);
        assert!(left.calibrations.is_empty());
        let right = Comparison {
            backend: BackendKind::Sumo,
            ..left.clone()
        };
        let mut s = String::new();
        render_comparison(&mut s, &left, &right);
        assert!(s.contains("## built-in vs SUMO traffic"), "{s}");
        let row = s
            .lines()
            .find(|l| l.starts_with("| risk | congested |"))
            .unwrap_or_else(|| panic!("{s}"));
        assert!(row.contains("| 2 / 2 | 1 / 1 | 1 (1) / 1 (1) |"), "{row}");
        assert!(row.contains("| 50.0 % / 50.0 % |"), "{row}");
        assert!(row.ends_with("| – / – |"), "{row}");
        let bad = Comparison::parse("{\"aggregates\": 3}").expect_err("not a list");
        assert!(bad.contains("line 1"), "{bad}");
    }
}
