//! Scenes for the perception tests: straight-driving cars on the merge road, seen by the
//! shipped sensors.

use riskmerge_perception::PerceptionInputs;
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::SensorSuite;
use riskmerge_sim_bridge::road::Road;
use riskmerge_sim_bridge::{Origin, ScenarioKind, VehicleSnapshot};

/// A car `id` (0 = the AV) at (x, y), heading along the road at `speed`.
pub fn car(id: u32, x: f64, y: f64, speed: f64) -> VehicleSnapshot {
    VehicleSnapshot {
        id,
        x,
        y,
        heading: 0.0,
        speed,
        accel: 0.0,
        lane: None,
        target_lane: None,
        length: 4.8,
        width: 1.9,
        is_av: id == 0,
        origin: Origin::Freeway,
    }
}

/// The sensor messages of simulation steps `1..=steps` (0.02 s) of `scene(t)`, with sensor
/// noise seed `seed`.
pub fn inputs(
    steps: u32,
    seed: u64,
    scene: impl Fn(f64) -> Vec<VehicleSnapshot>,
) -> Vec<(f64, PerceptionInputs)> {
    let road = Road::shipped(ScenarioKind::Merge);
    let mut s = SensorSuite::new(&SensorsConfig::default(), seed).expect("valid");
    (1..=steps)
        .map(|k| {
            let t = f64::from(k) * 0.02;
            (
                t,
                PerceptionInputs::from_sensors(s.step(&scene(t), &road, t), None),
            )
        })
        .collect()
}
