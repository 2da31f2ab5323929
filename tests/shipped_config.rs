//! Settings of different nodes that must agree in the shipped `config/` files.

use riskmerge_control::ControllerConfig;
use riskmerge_planner::PlannerConfig;

/// The AV stops in State 2 where the planner's feasibility gate still allows a merge:
/// otherwise an AV that has stopped at the lane end could never merge.
#[test]
fn lane_end_stop_point_leaves_the_lane_the_merge_gate_needs() {
    let stop = ControllerConfig::default().idm.lane_end_stop_margin;
    let gate = PlannerConfig::default().merge.feasibility;
    assert!(gate.enabled);
    assert!(
        stop > gate.min_lane_left_m,
        "controller idm.lane_end_stop_margin {stop} m <= planner merge.feasibility.min_lane_left_m {} m",
        gate.min_lane_left_m
    );
}

/// The gate's lane need is the S-curve at the MPC's steering bound (config/planner.param.yaml
/// derives it): recomputed here from the controller's vehicle and the road's lane width.
#[test]
fn merge_gate_lane_need_covers_the_s_curve_at_the_steering_bound() {
    let c = ControllerConfig::default();
    let (lf, lr, width) = (c.vehicle.lf, c.vehicle.lr, c.vehicle.width);
    let delta = c.mpc.max_steering;
    let lane_width = 3.7; // config/sim_bridge.param.yaml road.lane_width
    let beta = (lr * delta.tan() / (lf + lr)).atan();
    let radius = lr / beta.sin();
    let y = (lane_width + width) / 2.0;
    let s_curve = 2.0 * (radius * y - y * y / 4.0).sqrt();
    let need = PlannerConfig::default().merge.feasibility.min_lane_left_m;
    assert!((10.8..=10.9).contains(&s_curve), "{s_curve}");
    assert!(need >= s_curve, "gate needs {need} m < S-curve {s_curve} m");
}

/// The planner's input cycle is the period of the slowest sensor behind the surroundings
/// (config/planner.param.yaml `input_period_s`), so its freshness bound is that many of
/// the sensors' own cycles.
#[test]
fn planner_input_period_is_the_slowest_sensor_period() {
    let s = riskmerge_sensors::SensorsConfig::default();
    let r = &s.radars;
    let slowest = [
        s.camera_left.rate_hz,
        s.camera_right.rate_hz,
        s.gps.rate_hz,
        s.odometry.rate_hz,
        r.front.rate_hz,
        r.rear.rate_hz,
        r.left.rate_hz,
        r.right.rate_hz,
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min);
    let p = PlannerConfig::default();
    assert!(
        (p.input_period_s - 1.0 / slowest).abs() < 1e-12,
        "planner input_period_s {} s, slowest sensor {slowest} Hz",
        p.input_period_s
    );
}
