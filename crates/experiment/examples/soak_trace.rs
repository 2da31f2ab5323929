//! Traces the last seconds of one soak run as CSV (diagnosis of a soak collision):
//! `cargo run --release -p riskmerge_experiment --example soak_trace -- 487 risk 6`
//! (seed, strategy, seconds kept before the end; a fourth argument, a simulator vehicle id,
//! appends that vehicle's true offset, y, heading, speed and target lane to every row). The run is the soak's: condition
//! `seed mod 3`, the seed's demand factor, yielding share and noise scale
//! (`riskmerge_experiment::soak::draw`), simulated sensors + perception, the calibrated
//! critical gaps for the gap strategies.
//!
//! The loop is the runner's (`run.rs`, until the simulator's terminal outcome). Each row:
//! planner state, the AV's pose and command, then lead / lag / front as perceived
//! (id, gap, speed) beside the ground truth (id, gap, speed), the posteriors and whether
//! the planner was in fail-safe, and the planner's reason. At the end: the outcome and, for a collision, where the
//! other vehicle was relative to the AV (dx > 0: ahead).

use std::collections::VecDeque;

use riskmerge_experiment::calibration::calibrate;
use riskmerge_experiment::run::{SENSOR_NOISE_SEED, scenario_config};
use riskmerge_experiment::soak::draw;
use riskmerge_experiment::source::{GroundTruth, PerceptionSource, Sensors};
use riskmerge_experiment::trace::{Cycle, Stack};
use riskmerge_experiment::{ExperimentConfig, RunSpec, Strategy};
use riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle;
use riskmerge_risk_assessment::stage::sec_to_stamp;
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::{EgoCommand, ScenarioKind, Sim, StepOutcome};

fn nb(p: &PerceivedVehicle) -> String {
    if p.present {
        format!("{},{:.2},{:.2}", p.track_id, p.gap_m, p.speed_mps)
    } else {
        ",,".to_string()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let seed: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let strategy = match args.get(2).map(String::as_str) {
        Some("gap50") => Strategy::Gap50,
        Some("gap85") => Strategy::Gap85,
        _ => Strategy::Risk,
    };
    let keep_s: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(6.0);
    // Optional: a simulator vehicle id whose true state is appended to every row.
    let watch: Option<u32> = args.get(4).and_then(|s| s.parse().ok());
    let d = draw(seed);
    let spec = RunSpec {
        kind: ScenarioKind::Merge,
        condition: d.condition,
        strategy,
        seed,
    };
    let cfg = ExperimentConfig::default();
    let mut scfg = scenario_config(&spec, &cfg);
    d.perturbation.apply_scenario(&mut scfg);
    let mut sim = Sim::new(&scfg, &scfg.kind.map(), seed)?;
    let sensors = d.perturbation.sensors(&SensorsConfig::default());
    let mut source = Sensors::with_config(&sim, &sensors, seed ^ SENSOR_NOISE_SEED)?;
    let gaps = if strategy == Strategy::Risk {
        None
    } else {
        Some(calibrate(d.condition, &cfg)?.gaps)
    };
    let mut stack = Stack::new(&spec, &cfg, &sim, gaps)?;
    let keep = (keep_s / scfg.dt).round() as usize;
    let mut rows: VecDeque<String> = VecDeque::new();
    let outcome = loop {
        let now = sim.time();
        let stamp = sec_to_stamp(now);
        let s = source.surroundings(&sim, &stamp)?;
        let truth = GroundTruth.surroundings(&sim, &stamp)?;
        let Cycle {
            risk: r,
            planner: p,
            command: cmd,
        } = stack.step(&s, &stamp);
        let ego = sim.ego().ok_or("no ego")?;
        let (pl, pg) = r.as_ref().map_or((f64::NAN, f64::NAN), |r| {
            (r.lead.posterior, r.lag.posterior)
        });
        let watched = watch
            .and_then(|id| sim.vehicle(id))
            .map_or(String::new(), |w| {
                format!(
                    ",{:.2},{:.2},{:.3},{:.2},{:?}",
                    w.x - ego.x,
                    w.y,
                    w.heading,
                    w.speed,
                    w.target_lane
                )
            });
        rows.push_back(format!(
            "{:.2},{},{:.2},{:.2},{:.3},{:.2},{:.2},{},{},{},{},{},{},{},{:.3},{:.3},{:.2},{},{}{}",
            now - sim.run_start_time(),
            p.state.state,
            ego.x,
            ego.y,
            ego.heading,
            ego.speed,
            ego.accel,
            s.lane_index,
            nb(&s.lead),
            nb(&truth.lead),
            nb(&s.lag),
            nb(&truth.lag),
            nb(&s.front),
            nb(&truth.front),
            pl,
            pg,
            cmd.drive.acceleration,
            p.output.fail_safe.is_some(),
            p.output.reason.replace(',', ";"),
            watched,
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
    println!("# seed {seed}: {d:?}, strategy {}", strategy.name());
    println!(
        "t,state,x,y,psi,v,a,lane,lead_id,lead_gap,lead_v,true_lead_id,true_lead_gap,true_lead_v,\
         lag_id,lag_gap,lag_v,true_lag_id,true_lag_gap,true_lag_v,front_id,front_gap,front_v,\
         true_front_id,true_front_gap,true_front_v,p_lead,p_lag,cmd_a,fail_safe,reason{}",
        if watch.is_some() {
            ",w_dx,w_y,w_psi,w_v,w_target"
        } else {
            ""
        }
    );
    for r in &rows {
        println!("{r}");
    }
    println!("# outcome: {outcome:?}");
    if let StepOutcome::Collision(c) = outcome
        && let Some(line) = riskmerge_experiment::trace::collision_line(&sim, &c)
    {
        println!("{line}");
    }
    Ok(())
}
