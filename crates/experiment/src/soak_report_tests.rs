use super::*;
use crate::perturb::Perturbation;
use crate::soak::SoakDraw;

fn rec(seed: u64, strategy: Strategy) -> SoakRecord {
    SoakRecord {
        draw: SoakDraw {
            seed,
            condition: Condition::ALL[(seed % 3) as usize],
            perturbation: Perturbation {
                demand_factor: 1.0,
                yielding_share: 0.5,
                noise_scale: 1.0,
            },
        },
        strategy,
        end: RunEnd::Finished,
        av_collision: false,
        collision: false,
        off_road: false,
        completed: true,
        fail_safe_cycles: 0,
        fail_safe_after_start_cycles: 0,
        last_fail_safe_s: None,
        tet_s: 0.0,
        tit: 0.0,
        min_lead_gap_margin_m: None,
        duration_s: Some(4.0),
        lag_hard_brake_share: Some(0.0),
    }
}

fn sample() -> Vec<SoakRecord> {
    let mut a = rec(0, Strategy::Risk);
    a.tet_s = 1.5;
    a.min_lead_gap_margin_m = Some(3.0);
    a.fail_safe_cycles = 4;
    a.fail_safe_after_start_cycles = 2;
    let mut b = rec(1, Strategy::Risk);
    b.tet_s = 1.5; // ties seed 0: seed 0 stays the worst
    b.tit = 0.2;
    b.min_lead_gap_margin_m = Some(-0.5);
    b.duration_s = Some(9.0);
    let mut c = rec(2, Strategy::Risk);
    c.end = RunEnd::TimeLimit;
    c.completed = false;
    c.duration_s = None;
    c.fail_safe_cycles = 1;
    let mut d = rec(0, Strategy::Gap50);
    d.end = RunEnd::Collision;
    d.av_collision = true;
    d.collision = true;
    d.completed = false;
    d.tet_s = 7.0;
    let mut e = rec(1, Strategy::Gap50);
    e.end = RunEnd::OffRoad;
    e.off_road = true;
    e.completed = false;
    vec![a, d, b, e, c]
}

#[test]
fn counts_and_worst_values_by_hand() {
    let runs = sample();
    let r = strategy_soak(Strategy::Risk, &runs);
    assert_eq!(r.all.runs, 3);
    assert_eq!(r.all.completed, 2);
    assert_eq!(r.all.timeouts, 1);
    assert_eq!(r.all.av_collisions, 0);
    assert_eq!(r.all.fail_safe_runs, 2);
    assert_eq!(r.all.fail_safe_cycles, 5);
    assert_eq!(r.all.fail_safe_runs_after_start, 1);
    assert_eq!(r.all.fail_safe_cycles_after_start, 2);
    let tet = r.max_tet_s.unwrap();
    assert_eq!((tet.value, tet.seed), (1.5, 0));
    let tit = r.max_tit.unwrap();
    assert_eq!((tit.value, tit.seed), (0.2, 1));
    let m = r.min_lead_gap_margin_m.unwrap();
    assert_eq!(
        (m.value, m.seed, m.condition),
        (-0.5, 1, Condition::NearCongested)
    );
    assert_eq!(r.max_duration_s.unwrap().value, 9.0);
    let h = r.max_lag_hard_brake_share.unwrap();
    assert_eq!((h.value, h.seed), (0.0, 0));
    assert_eq!(r.by_condition.len(), 3);
    assert_eq!(r.by_condition[2].counts.timeouts, 1);

    let g = strategy_soak(Strategy::Gap50, &runs);
    assert_eq!(g.all.runs, 2);
    assert_eq!(g.all.av_collisions, 1);
    assert_eq!(g.all.collisions, 1);
    assert_eq!(g.all.off_road, 1);
    assert_eq!(g.all.completed, 0);
    assert_eq!(g.max_tet_s.unwrap().seed, 0);
    assert!(g.min_lead_gap_margin_m.is_none());
    assert_eq!(g.by_condition.len(), 2);
}

#[test]
fn csv_has_one_row_per_run_with_empty_cells_for_missing_metrics() {
    let runs = sample();
    let csv = runs_csv(&runs);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + runs.len());
    assert_eq!(lines[0], CSV_HEADER);
    let cols = CSV_HEADER.split(',').count();
    assert!(lines.iter().all(|l| l.split(',').count() == cols));
    assert_eq!(
        lines[2],
        "0,uncongested,1,0.5,1,gap50,collision,true,true,false,false,0,0,,7,0,,4,0"
    );
}

#[test]
fn report_and_json_name_every_strategy() {
    let runs = sample();
    let soak = Soak {
        settings: SoakSettings {
            first_seed: 0,
            seeds: 3,
            strategies: vec![Strategy::Risk, Strategy::Gap50],
            perception: PerceptionKind::Sensors,
        },
        calibrations: Vec::new(),
        runs,
    };
    let sum = SoakSummary::new(&soak);
    let md = render(&sum);
    assert!(md.contains("## risk") && md.contains("## gap50"));
    assert!(
        md.contains("| **all** | 2 | 0 | 1 | 1 | 1 | 0 | 0 / 0 | 0 / 0 |"),
        "{md}"
    );
    let v: serde_json::Value = serde_json::from_str(&sum.to_json()).unwrap();
    assert_eq!(v["strategies"][1]["av_collisions"], 1);
    assert_eq!(v["strategies"][0]["min_lead_gap_margin_m"]["seed"], 1);
    assert_eq!(v["randomisation"]["noise_scale"]["max"], 2.0);
}
