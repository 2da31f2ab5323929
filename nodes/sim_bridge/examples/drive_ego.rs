//! A minimal closed loop through the public API (not the project's controller): IDM on the
//! AV's leader (plus the standstill obstacle at the merge lane's end), a fixed-gap merge rule
//! and a proportional heading controller.
//! `cargo run -p riskmerge_sim_bridge --example drive_ego [-- <condition> <seed>]`

use riskmerge_dynamics::idm::{IdmParams, Leader};
use riskmerge_sim_bridge::{
    Condition, EGO_ID, EgoCommand, ScenarioConfig, ScenarioKind, Sim, StepOutcome,
};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let condition = match args.get(1).map(String::as_str) {
        Some("near-congested") => Condition::NearCongested,
        Some("congested") => Condition::Congested,
        _ => Condition::Uncongested,
    };
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let cfg = ScenarioConfig::new(ScenarioKind::Merge, condition);
    let mut sim = match Sim::new(&cfg, &cfg.kind.map(), seed) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let outcome = drive(&mut sim, &cfg.ego.idm);
    let e = sim.ego();
    println!("{outcome:?} at t = {:.2} s; ego {e:?}", sim.time());
}

fn drive(sim: &mut Sim, idm: &IdmParams) -> StepOutcome {
    let end = sim.road().merge_end_x().unwrap_or(f64::INFINITY);
    let mut target = 0u8;
    loop {
        let Some(e) = sim.ego() else {
            return StepOutcome::Running;
        };
        // Lateral move takes about 3 s: start only with room for it before the end.
        let room = end - (e.x + e.length / 2.0) >= 3.0 * e.speed + 6.0;
        if target == 0 && room && sim.road().in_merge_zone(e.x) {
            let lead_ok = sim
                .leader(EGO_ID, 1)
                .is_none_or(|l| l.gap >= 5.0 + 0.5 * e.speed);
            let lag_ok = sim.follower(EGO_ID, 1).is_none_or(|f| {
                f.gap >= 5.0 + 1.0 * (f.speed - e.speed).max(0.0) * 2.0 + 0.5 * f.speed
            });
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
                idm.accel(
                    e.speed,
                    Some(Leader {
                        gap: l.gap,
                        speed: l.speed,
                    }),
                )
            })
            .fold(idm.accel(e.speed, None), f64::min);
        if e.lane == Some(0) && target == 0 {
            // Virtual standstill vehicle 8 m before the end: room to merge from rest.
            let gap = end - 8.0 - (e.x + e.length / 2.0);
            accel = accel.min(idm.accel(e.speed, Some(Leader { gap, speed: 0.0 })));
        }
        let y_ref = sim.road().center_y(target);
        // Gentle at speed, steep when crawling (e.g. merging from a stop at the lane end).
        let max_heading = if e.speed > 10.0 { 0.08 } else { 0.35 };
        let heading_ref = (0.3 * (y_ref - e.y)).clamp(-max_heading, max_heading);
        let steer = (1.5 * (heading_ref - e.heading)).clamp(-0.25, 0.25);
        let o = sim.step(&EgoCommand { accel, steer });
        if o.is_terminal() {
            return o;
        }
    }
}
