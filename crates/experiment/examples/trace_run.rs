//! Traces the last seconds of one run as CSV (diagnosis of failed merges):
//! `cargo run --release -p riskmerge_experiment --example trace_run -- near-congested 13 5`
//! (condition, seed, seconds kept before the end; ground truth, risk strategy, merge).
//!
//! The loop is the runner's (`run.rs`): sim → ground truth → risk stage → planner stage →
//! controller stage → sim. Each row: planner state, the AV's pose and command, the lane end,
//! lead/lag/front as perceived, the posteriors, the lag vehicle's own acceleration and the
//! planner's reason. At
//! the end it prints the outcome and, for a collision, where the other vehicle was relative
//! to the AV (dx > 0: ahead).

use std::collections::VecDeque;

use riskmerge_experiment::run::scenario_config;
use riskmerge_experiment::source::{GroundTruth, PerceptionSource};
use riskmerge_experiment::trace::{Cycle, Stack};
use riskmerge_experiment::{ExperimentConfig, RunSpec, Strategy};
use riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle;
use riskmerge_risk_assessment::stage::sec_to_stamp;
use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioKind, Sim, StepOutcome};

fn nb(p: &PerceivedVehicle) -> String {
    if p.present {
        format!(
            "{},{:.2},{:.2},{:.2}",
            p.track_id, p.gap_m, p.speed_mps, p.accel_mps2
        )
    } else {
        ",,,".to_string()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let condition = match args.get(1).map(String::as_str) {
        Some("uncongested") => Condition::Uncongested,
        Some("congested") => Condition::Congested,
        _ => Condition::NearCongested,
    };
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let keep_s: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let spec = RunSpec {
        kind: ScenarioKind::Merge,
        condition,
        strategy: Strategy::Risk,
        seed,
    };
    let cfg = ExperimentConfig::default();
    let scfg = scenario_config(&spec, &cfg);
    let mut sim = Sim::new(&scfg, &scfg.kind.map(), seed)?;
    let mut stack = Stack::new(&spec, &cfg, &sim, None)?;
    let mut source = GroundTruth;
    let merge_end = sim.road().merge_end_x();
    let keep = (keep_s / scfg.dt).round() as usize;
    let mut rows: VecDeque<String> = VecDeque::new();
    let outcome = loop {
        let now = sim.time();
        let stamp = sec_to_stamp(now);
        let s = source.surroundings(&sim, &stamp)?;
        let Cycle {
            risk: r,
            planner: p,
            command: cmd,
        } = stack.step(&s, &stamp);
        let ego = sim.ego().ok_or("no ego")?;
        let lag_own = if s.lag.present {
            sim.vehicle(s.lag.track_id)
                .map_or(String::new(), |v| format!("{:.2}", v.accel))
        } else {
            String::new()
        };
        let (pl, pg) = r.as_ref().map_or((f64::NAN, f64::NAN), |r| {
            (r.lead.posterior, r.lag.posterior)
        });
        rows.push_back(format!(
            "{:.2},{},{:.2},{:.2},{:.3},{:.2},{:.2},{:.3},{},{},{},{},{},{},{:.3},{:.3},{:.2},{}",
            now - sim.run_start_time(),
            p.state.state,
            ego.x,
            ego.y,
            ego.heading,
            ego.speed,
            ego.accel,
            ego.steer,
            s.lane_index,
            if s.remaining_distance_valid {
                format!("{:.2}", s.remaining_distance_m)
            } else {
                String::new()
            },
            nb(&s.lead),
            nb(&s.lag),
            lag_own,
            nb(&s.front),
            pl,
            pg,
            cmd.drive.acceleration,
            p.output.reason.replace(',', ";"),
        ));
        if rows.len() > keep {
            rows.pop_front();
        }
        let out = sim.step(&EgoCommand {
            accel: f64::from(cmd.drive.acceleration),
            steer: f64::from(cmd.drive.steering_angle),
        });
        if out.is_terminal() || out == StepOutcome::InvalidCommand {
            break out;
        }
    };
    println!(
        "t,state,x,y,psi,v,a,steer,lane,lane_end_m,lead_id,lead_gap,lead_v,lead_a,\
         lag_id,lag_gap,lag_v,lag_a_perceived,lag_a_sim,front_id,front_gap,front_v,front_a,\
         p_lead,p_lag,cmd_a,reason"
    );
    for r in &rows {
        println!("{r}");
    }
    println!("# outcome: {outcome:?}; merge end x = {merge_end:?}");
    if let StepOutcome::Collision(c) = outcome
        && let Some(line) = riskmerge_experiment::trace::collision_line(&sim, &c)
    {
        println!("{line}");
    }
    Ok(())
}
