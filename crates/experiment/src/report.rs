//! `report.md`: the published tables of METHOD.md §10 beside ours, the critical gaps, the
//! safety counts, the direction checks of the dissertation's findings, and the figures.

use std::fmt::Write as _;

use crate::calibration::Calibration;
use crate::compare::{Comparison, backend_label, render_comparison};
use crate::result::{Aggregate, Summary};

/// Published merge totals (Table 4.1, 4.1.3–4.1.4): strategy, TET, TIT, mean duration,
/// speed drop %, lag decel share %, mean margin, n, mean lag accel.
/// One published merge row (see [`MERGE_PUBLISHED`]).
type MergeRow = (&'static str, f64, f64, f64, f64, f64, f64, u32, f64);

const MERGE_PUBLISHED: [MergeRow; 3] = [
    ("risk", 0.03, 0.02, 3.0, 2.0, 2.4, 32.9, 483, 0.22),
    ("gap50", 0.20, 0.08, 4.8, 3.6, 3.0, 45.1, 277, -0.03),
    ("gap85", 0.43, 7.32, 14.7, 4.0, 3.1, 112.8, 150, -0.07),
];

/// Published per-condition merge TET/TIT.
const MERGE_CONDITIONS: [(&str, &str, f64, f64); 9] = [
    ("risk", "uncongested", 0.0, 0.0),
    ("risk", "near-congested", 0.0, 0.0),
    ("risk", "congested", 0.03, 0.02),
    ("gap50", "uncongested", 0.2, 0.08),
    ("gap50", "near-congested", 0.0, 0.0),
    ("gap50", "congested", 0.0, 0.0),
    ("gap85", "uncongested", 0.0, 0.0),
    ("gap85", "near-congested", 0.1, 6.46),
    ("gap85", "congested", 0.33, 0.86),
];

/// Published lane-change results (4.2.3–4.2.4): TET, TIT, duration, speed drop %, min margin.
const LANE_CHANGE_PUBLISHED: [(&str, f64, f64, f64, f64, f64); 2] = [
    ("risk", 5.92, 0.19, 8.9, 1.0, 11.8),
    ("ttc", 10.54, 0.62, 7.3, 1.8, -25.4),
];

fn f(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".to_string(), |v| format!("{v:.digits$}"))
}

fn pct(v: Option<f64>) -> String {
    v.map_or("–".to_string(), |v| format!("{:.1} %", v * 100.0))
}

fn cmp(ours: Option<f64>, theirs: Option<f64>, le: bool) -> &'static str {
    match (ours, theirs) {
        (Some(a), Some(b)) if (le && a <= b) || (!le && a < b) => "holds",
        (Some(_), Some(_)) => "does **not** hold",
        _ => "cannot be checked (no data)",
    }
}

/// What the command line asked for, for the report's header.
#[derive(Debug, Clone)]
pub struct ReportContext {
    /// The command line (without the program path).
    pub command: String,
    /// Perception source name.
    pub perception: String,
    /// Another backend's results to show beside these (`--compare`).
    pub compare: Option<Comparison>,
}

/// The report text.
pub fn render(summary: &Summary, calibrations: &[Calibration], ctx: &ReportContext) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Experiment report\n");
    let _ = writeln!(
        s,
        "Command: `riskmerge {}`; perception source: `{}`; traffic: {}.",
        ctx.command,
        ctx.perception,
        backend_label(summary.backend)
    );
    let _ = writeln!(
        s,
        "Metrics as METHOD.md §9 defines them; aggregates as `summary.json` documents them (TET, TIT and collisions are totals over runs; margins and lag accelerations pool every sample).\n"
    );
    merge_section(&mut s, summary, calibrations);
    if let Some(other) = &ctx.compare {
        let ours = Comparison::of(summary);
        let ours_first = ours.backend == riskmerge_sim_bridge::BackendKind::Builtin;
        if ours_first {
            render_comparison(&mut s, &ours, other);
        } else {
            render_comparison(&mut s, other, &ours);
        }
    }
    lane_change_section(&mut s, summary);
    safety_section(&mut s, summary);
    let _ = writeln!(s, "## Figures\n");
    let has = |sc: &str| summary.runs.iter().any(|r| r.scenario == sc);
    let mut figures = Vec::new();
    if has("merge") {
        figures.push((
            "merge_lead_gap_margin_cdf.png",
            "merge: CDF of the lead-gap margin (Fig. 4.5)",
        ));
        figures.push((
            "merge_lag_accel_cdf.png",
            "merge: CDF of the lag acceleration (Fig. 4.6)",
        ));
    }
    if has("lane-change") {
        figures.push((
            "lane_change_lead_gap_margin_cdf.png",
            "lane change: CDF of the lead-gap margin (Fig. 4.11)",
        ));
        figures.push((
            "lane_change_lag_accel_cdf.png",
            "lane change: CDF of the lag acceleration (Fig. 4.12)",
        ));
    }
    figures.push(("tet_tit.png", "TET and TIT per strategy"));
    figures.push(("duration.png", "mean maneuver duration per strategy"));
    for (file, what) in figures {
        let _ = writeln!(s, "- {what}: ![{file}]({file})");
    }
    s
}

fn merge_section(s: &mut String, summary: &Summary, calibrations: &[Calibration]) {
    let agg = |st: &str| summary.aggregate("merge", "all", st);
    if agg("risk").or(agg("gap50")).or(agg("gap85")).is_none() {
        return;
    }
    let _ = writeln!(s, "## Merging\n");
    if !calibrations.is_empty() {
        let _ = writeln!(
            s,
            "Critical gaps from the simulator's human merges (one traffic-only pass per condition), and the realised freeway flow of that pass:\n"
        );
        let _ = writeln!(
            s,
            "| condition | merges (lead/lag samples) | G50 lead | G50 lag | G85 lead | G85 lag | realised / demand (veh/h/lane) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|");
        for c in calibrations {
            let g = &c.gaps;
            let _ = writeln!(
                s,
                "| {} | {} ({}/{}) | {:.1} m | {:.1} m | {:.1} m | {:.1} m | {:.0} / {:.0} ({:.3}) |",
                c.condition.name(),
                c.merges,
                c.lead_samples,
                c.lag_samples,
                g.gap50.lead_m,
                g.gap50.lag_m,
                g.gap85.lead_m,
                g.gap85.lag_m,
                c.realised_flow_veh_h_per_lane,
                c.demand_veh_h_per_lane,
                c.flow_ratio()
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "Totals over all conditions, published (Jin 2021) / ours:\n"
    );
    let _ = writeln!(
        s,
        "| strategy | runs (completed) | TET (s) | TIT | mean duration (s) | target-lane speed change | lag decel > 4.2 m/s² | mean lead-gap margin (m, n) | min margin (m) | mean lag accel (m/s²) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for (st, tet, tit, dur, drop, share, margin, n, lag) in MERGE_PUBLISHED {
        let Some(a) = agg(st) else { continue };
        let _ = writeln!(
            s,
            "| {st} | {} ({}) | {tet} / {:.2} | {tit} / {:.2} | {dur} / {} | −{drop} % / {} % | {share} % / {} | {margin} (n = {n}) / {} (n = {}) | – / {} | {lag} / {} |",
            a.runs,
            a.completed,
            a.tet_s,
            a.tit,
            f(a.duration_s, 1),
            f(a.target_lane_speed_change_pct, 1),
            pct(a.lag_hard_brake_share),
            f(a.mean_lead_gap_margin_m, 1),
            a.margin_samples,
            f(a.min_lead_gap_margin_m, 1),
            f(a.mean_lag_accel, 2)
        );
    }
    let _ = writeln!(s, "\nTET / TIT per condition, published / ours:\n");
    let _ = writeln!(
        s,
        "| strategy | condition | TET (s) | TIT | collisions | mean duration (s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for (st, c, tet, tit) in MERGE_CONDITIONS {
        let Some(a) = summary.aggregate("merge", c, st) else {
            continue;
        };
        let _ = writeln!(
            s,
            "| {st} | {c} | {tet} / {:.2} | {tit} / {:.2} | {} | {} |",
            a.tet_s,
            a.tit,
            a.collisions,
            f(a.duration_s, 1)
        );
    }
    let (r, g85) = (agg("risk"), agg("gap85"));
    let _ = writeln!(s, "\nDirection of the findings (ours):\n");
    let _ = writeln!(
        s,
        "- risk TET ≤ gap-85 TET: {}",
        cmp(r.map(|a| a.tet_s), g85.map(|a| a.tet_s), true)
    );
    let _ = writeln!(
        s,
        "- risk TIT ≤ gap-85 TIT: {}",
        cmp(r.map(|a| a.tit), g85.map(|a| a.tit), true)
    );
    let _ = writeln!(
        s,
        "- risk mean duration < gap-85 mean duration: {}\n",
        cmp(
            r.and_then(|a| a.duration_s),
            g85.and_then(|a| a.duration_s),
            false
        )
    );
}

fn lane_change_section(s: &mut String, summary: &Summary) {
    let agg = |st: &str| summary.aggregate("lane-change", "near-congested", st);
    if agg("risk").or(agg("ttc")).is_none() {
        return;
    }
    let _ = writeln!(s, "## Lane changing\n");
    let _ = writeln!(s, "Published (Jin 2021) / ours:\n");
    let _ = writeln!(
        s,
        "| strategy | runs (completed) | TET (s) | TIT | mean duration (s) | target-lane speed change | min lead-gap margin (m) | mean lead-gap margin (m) | lag decel > 4.2 m/s² | mean lag accel (m/s²) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for (st, tet, tit, dur, drop, margin) in LANE_CHANGE_PUBLISHED {
        let Some(a) = agg(st) else { continue };
        let _ = writeln!(
            s,
            "| {st} | {} ({}) | {tet} / {:.2} | {tit} / {:.2} | {dur} / {} | −{drop} % / {} % | {margin} / {} | – / {} | ≈ 40 % / {} | – / {} |",
            a.runs,
            a.completed,
            a.tet_s,
            a.tit,
            f(a.duration_s, 1),
            f(a.target_lane_speed_change_pct, 1),
            f(a.min_lead_gap_margin_m, 1),
            f(a.mean_lead_gap_margin_m, 1),
            pct(a.lag_hard_brake_share),
            f(a.mean_lag_accel, 2)
        );
    }
    let (r, t) = (agg("risk"), agg("ttc"));
    let m = |a: Option<&Aggregate>| a.and_then(|a| a.min_lead_gap_margin_m);
    let _ = writeln!(s, "\nDirection of the findings (ours):\n");
    let _ = writeln!(
        s,
        "- risk min lead-gap margin ≥ 0: {}",
        cmp(Some(0.0), m(r), true)
    );
    let _ = writeln!(
        s,
        "- risk min lead-gap margin ≥ TTC baseline's: {}\n",
        cmp(m(t), m(r), true)
    );
}

fn safety_section(s: &mut String, summary: &Summary) {
    let _ = writeln!(s, "## Safety and completion\n");
    let _ = writeln!(
        s,
        "| scenario | condition | strategy | runs | completed | collisions (any) | collisions with the AV | AV off road |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for a in summary.aggregates.iter().filter(|a| a.condition != "all") {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            a.scenario,
            a.condition,
            a.strategy,
            a.runs,
            a.completed,
            a.collisions,
            a.av_collisions,
            a.off_road
        );
    }
    let _ = writeln!(s);
    let failed: Vec<_> = summary
        .runs
        .iter()
        .filter(|r| r.collisions > 0 || !r.completed)
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "Runs that collided or did not complete:\n");
        for r in failed {
            let _ = writeln!(
                s,
                "- {} {} {} seed {}: {}",
                r.scenario, r.condition, r.strategy, r.seed, r.detail.outcome
            );
        }
        let _ = writeln!(s);
    }
}
