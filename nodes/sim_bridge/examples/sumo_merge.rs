//! The AV merging over SUMO traffic with a simple driver (not the project's controller:
//! IDM on its leaders + the standstill vehicle 8 m before the merge lane's end, a fixed-gap
//! merge rule, a proportional heading law), per condition and seed, through the
//! `TrafficBackend` interface: `cargo run -p riskmerge_sim_bridge --example sumo_merge [-- <seeds>]`.

use riskmerge_dynamics::idm::{IdmParams, Leader};
use riskmerge_sim_bridge::sumo::SumoConfig;
use riskmerge_sim_bridge::{
    BackendKind, Condition, EGO_ID, EgoCommand, ScenarioConfig, ScenarioKind, StepOutcome,
    TrafficBackend, open_backend,
};

fn drive(sim: &mut dyn TrafficBackend, idm: &IdmParams) -> Result<(StepOutcome, bool), String> {
    let end = sim.road().merge_end_x().unwrap_or(f64::INFINITY);
    let mut target = 0u8;
    let mut merged = false;
    loop {
        let Some(e) = sim.ego() else {
            return Ok((StepOutcome::Running, merged));
        };
        merged |= e.lane == Some(1) && (e.y - sim.road().center_y(1)).abs() < 0.3;
        let room = end - (e.x + e.length / 2.0) >= 3.0 * e.speed + 6.0;
        if target == 0 && room && sim.road().in_merge_zone(e.x) {
            let lead_ok = sim
                .leader(EGO_ID, 1)
                .is_none_or(|l| l.gap >= 5.0 + 0.5 * e.speed);
            let lag_ok = sim
                .follower(EGO_ID, 1)
                .is_none_or(|f| f.gap >= 5.0 + 2.0 * (f.speed - e.speed).max(0.0) + 0.5 * f.speed);
            if lead_ok && lag_ok {
                target = 1;
            }
        }
        let mut leaders = vec![sim.leader(EGO_ID, target)];
        if target == 1 {
            leaders.push(sim.leader(EGO_ID, 0));
        }
        let mut accel = leaders
            .into_iter()
            .flatten()
            .map(|l| {
                let leader = Leader {
                    gap: l.gap,
                    speed: l.speed,
                };
                idm.accel(e.speed, Some(leader))
            })
            .fold(idm.accel(e.speed, None), f64::min);
        if e.lane == Some(0) && target == 0 {
            let gap = end - 8.0 - (e.x + e.length / 2.0);
            accel = accel.min(idm.accel(e.speed, Some(Leader { gap, speed: 0.0 })));
        }
        let y_ref = sim.road().center_y(target);
        let max_heading = if e.speed > 10.0 { 0.08 } else { 0.35 };
        let heading_ref = (0.3 * (y_ref - e.y)).clamp(-max_heading, max_heading);
        let steer = (1.5 * (heading_ref - e.heading)).clamp(-0.25, 0.25);
        let o = sim
            .step(&EgoCommand { accel, steer })
            .map_err(|err| err.to_string())?;
        if o.is_terminal() || (merged && e.x > end + 150.0) {
            return Ok((o, merged));
        }
    }
}

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    for condition in Condition::ALL {
        for seed in 1..=seeds {
            let mut cfg = ScenarioConfig::new(ScenarioKind::Merge, condition);
            cfg.warm_up_s = 60.0;
            cfg.max_run_s = 60.0;
            let result = open_backend(
                BackendKind::Sumo,
                &cfg,
                &cfg.kind.map(),
                seed,
                &SumoConfig::default(),
            )
            .map_err(|e| e.to_string())
            .and_then(|mut sim| {
                let r = drive(sim.as_mut(), &cfg.ego.idm)?;
                Ok((r, sim.time() - sim.run_start_time(), sim.ego()))
            });
            match result {
                Ok(((o, merged), t, e)) => println!(
                    "{} seed {seed}: merged {merged}, {o:?} after {t:.1} s, AV x {:.0} m lane {:?}",
                    condition.name(),
                    e.map_or(f64::NAN, |e| e.x),
                    e.and_then(|e| e.lane)
                ),
                Err(e) => println!("{} seed {seed}: error {e}", condition.name()),
            }
        }
    }
}
