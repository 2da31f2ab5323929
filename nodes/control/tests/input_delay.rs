//! Input-delay compensation (`mpc.input_delay_steps`): in real time a command computed from
//! the state of t acts from the clock's next step (sim_bridge's zero-order hold), one step
//! later than in lockstep. Without compensation the MPC's full-lock lane change overshoots
//! the target lane by far more than without the delay, and at freeway speed with a longer
//! delay leaves a 3-lane road (the real-time sensors-mode lane change of seed 3 did:
//! off the left edge at 8–10 m/s after a 0.6 rad heading). With the compensation the
//! delayed loop overshoots about as little as the undelayed one.
//!
//! The plant is the dynamics crate's RK4 kinematic bicycle (not the MPC's closed-form
//! step); the delay is a queue between controller and plant, as sim_bridge's hold is.

use std::collections::VecDeque;

use riskmerge_control::{ControllerConfig, LateralMpc, MpcInput};
use riskmerge_dynamics::bicycle::{BicycleParams, BicycleState};

const DT: f64 = 0.02;
const FROM: f64 = 7.4; // lane 2's centerline
const TO: f64 = 11.1; // lane 3's

/// The peak lateral position of a 6 s lane change at speed `v` with the plant `delay`
/// steps behind the controller, the MPC compensating `compensate` steps.
fn peak_y(v: f64, delay: usize, compensate: u32) -> f64 {
    let mut cfg = ControllerConfig::default();
    cfg.mpc.input_delay_steps = compensate;
    let mut mpc = LateralMpc::new(cfg.mpc, cfg.vehicle).expect("mpc");
    let plant = BicycleParams::default();
    let mut s = BicycleState {
        x: 0.0,
        y: FROM,
        psi: 0.0,
        v,
    };
    // Commands sent but not yet acting (the first `delay` steps act with straight wheels).
    let mut pipe: VecDeque<f64> = std::iter::repeat_n(0.0, delay).collect();
    // The commands the controller sent, the last `compensate` of them, oldest first.
    let mut sent: VecDeque<(f64, f64)> =
        std::iter::repeat_n((0.0, 0.0), compensate as usize).collect();
    let mut peak = f64::MIN;
    for _ in 0..(6.0 / DT) as usize {
        let measured = MpcInput {
            x: s.x,
            y: s.y,
            psi: s.psi,
            v: s.v,
            accel: 0.0,
            y_ref: TO,
        };
        let input = mpc.predict_ahead(&measured, sent.iter().copied());
        let u = mpc.step(&input).steering;
        if compensate > 0 {
            sent.push_back((u, 0.0));
            sent.pop_front();
        }
        pipe.push_back(u);
        let acting = pipe.pop_front().expect("queue");
        s = plant.step(&s, acting, 0.0, DT);
        peak = peak.max(s.y);
    }
    peak - TO
}

#[test]
fn a_one_step_delay_is_compensated() {
    for v in [8.0, 21.0, 29.0] {
        let none = peak_y(v, 0, 0);
        let delayed = peak_y(v, 1, 0);
        let compensated = peak_y(v, 1, 1);
        println!(
            "{v} m/s: overshoot {none:.3} m undelayed, {delayed:.3} m one step late, {compensated:.3} m compensated"
        );
        // The delay hurts (the failure is real) ...
        assert!(delayed > none + 0.08, "{v} m/s: {delayed} vs {none}");
        // ... and the compensation takes (nearly) all of it back.
        assert!(
            compensated < none + 0.05,
            "{v} m/s: {compensated} vs {none}"
        );
    }
}

#[test]
fn longer_delays_leave_the_road_unless_compensated() {
    // The AV (2 m wide) leaves a 3.7 m lane 3 at its left edge when its centre passes
    // TO + 3.7/2 − 1 m.
    let off_road = 3.7 / 2.0 - 1.0;
    let late = peak_y(21.0, 3, 0);
    assert!(late > off_road, "{late}");
    let compensated = peak_y(21.0, 3, 3);
    assert!(compensated < 0.3, "{compensated}");
}

#[test]
fn no_delay_means_no_prediction() {
    let cfg = ControllerConfig::default();
    let mpc = LateralMpc::new(cfg.mpc, cfg.vehicle).expect("mpc");
    let i = MpcInput {
        x: 1.0,
        y: 2.0,
        psi: 0.1,
        v: 20.0,
        accel: 1.0,
        y_ref: 3.7,
    };
    assert_eq!(mpc.predict_ahead(&i, std::iter::empty()), i);
    // One step at 20 m/s, straight wheels, heading 0.1: 0.4 m along the heading.
    let p = mpc.predict_ahead(&i, [(0.0, 1.0)]);
    assert!((p.y - (2.0 + 0.4 * 0.1f64.sin())).abs() < 1e-12, "{p:?}");
    assert!((p.v - 20.02).abs() < 1e-12);
}
