//! Prints cross-track and steering-smoothness figures of a 3.7 m MPC lane change at 20 and
//! 29 m/s (closed loop with the dynamics crate's RK4 bicycle model at 0.02 s), and where the
//! IDM stops the AV before the end of the 125 m merge lane.
//!
//! `cargo run -p riskmerge_control --example lane_change_report`

use riskmerge_control::metrics::LateralMetrics;
use riskmerge_control::{
    ControllerConfig, IdmController, IdmInput, LateralMpc, MpcInput, MpcStatus,
};
use riskmerge_dynamics::bicycle::{BicycleParams, BicycleState};
use riskmerge_dynamics::idm::integrate;

const DT: f64 = 0.02;
const LANE_WIDTH: f64 = 3.7;

fn lane_change(cfg: &ControllerConfig, v: f64) -> Result<(), String> {
    let mut mpc = LateralMpc::new(cfg.mpc, cfg.vehicle).map_err(|e| e.to_string())?;
    let plant = BicycleParams::default();
    let mut s = BicycleState {
        x: 0.0,
        y: 0.0,
        psi: 0.0,
        v,
    };
    let (mut ys, mut steer) = (Vec::new(), Vec::new());
    let (mut peak_psi, mut clarabel_steps, mut exact_steps, mut maxit, mut fallback) =
        (0.0f64, 0, 0, 0, 0);
    let mut qps = 0;
    for _ in 0..(6.0 / DT) as usize {
        let o = mpc.step(&MpcInput {
            x: s.x,
            y: s.y,
            psi: s.psi,
            v: s.v,
            accel: 0.0,
            y_ref: LANE_WIDTH,
        });
        qps += o.stats.sqp_iterations;
        if o.stats.clarabel_solves > 0 {
            clarabel_steps += 1;
        } else {
            exact_steps += 1;
        }
        maxit += usize::from(o.status == MpcStatus::MaxIterations);
        fallback += usize::from(o.stats.fallback);
        s = plant.step(&s, o.steering, 0.0, DT);
        peak_psi = peak_psi.max(s.psi.abs());
        ys.push(s.y);
        steer.push(o.steering);
    }
    let m = LateralMetrics::compute(&ys, &steer, DT, 0.0, LANE_WIDTH, 0.05);
    let m10 = LateralMetrics::compute(&ys, &steer, DT, 0.0, LANE_WIDTH, 0.10);
    let fmt = |t: Option<f64>| t.map_or("never".to_owned(), |t| format!("{t:.2} s"));
    println!(
        "lane change 0 → {LANE_WIDTH} m at {v} m/s (6 s, {} steps):",
        ys.len()
    );
    println!(
        "  settling time (±0.05 m): {}   (±0.10 m): {}",
        fmt(m.settling_time),
        fmt(m10.settling_time)
    );
    println!("  max overshoot: {:.4} m", m.max_overshoot);
    println!(
        "  RMS cross-track error: {:.4} m over the run, {:.2e} m after settling",
        m.rms_cross_track,
        m.rms_cross_track_settled.unwrap_or(f64::NAN)
    );
    println!(
        "  final |y − y_ref|: {:.2e} m, final |ψ|: {:.2e} rad",
        (s.y - LANE_WIDTH).abs(),
        s.psi.abs()
    );
    println!(
        "  max |δ|: {:.4} rad, peak |ψ|: {:.4} rad",
        m.max_steering, peak_psi
    );
    println!(
        "  max |Δδ| per step: {:.4} rad, RMS Δδ: {:.5} rad",
        m.max_steering_step, m.rms_steering_step
    );
    println!(
        "  steps with a Clarabel QP: {clarabel_steps}, exact-only steps: {exact_steps}, QPs: {qps}, \
         SQP max-iterations steps: {maxit}, fallbacks: {fallback}"
    );
    Ok(())
}

fn lane_end_stop(cfg: &ControllerConfig, v0: f64) -> Result<(), String> {
    let idm = IdmController::new(cfg.idm).map_err(|e| e.to_string())?;
    let (mut pos, mut v, mut t, mut min_a) = (0.0, v0, 0.0, 0.0f64);
    while t < 120.0 {
        let o = idm.step(&IdmInput {
            speed: v,
            front: None,
            lane_end_distance: Some(125.0 - pos),
        });
        min_a = min_a.min(o.accel);
        let (dx, vn) = integrate(v, o.accel, DT);
        pos += dx;
        v = vn;
        t += DT;
    }
    println!(
        "  entering at {v0:5.2} m/s: stops {:.3} m before the end (speed {v:.1e}), strongest braking {:.2} m/s²",
        125.0 - pos,
        min_a
    );
    Ok(())
}

fn main() -> Result<(), String> {
    let cfg = ControllerConfig::default();
    for v in [20.0, 29.0] {
        lane_change(&cfg, v)?;
    }
    println!("IDM in the 125 m merge lane, never merging (virtual standstill vehicle at the end):");
    for v in [5.0, 15.0, 25.0, cfg.idm.v0] {
        lane_end_stop(&cfg, v)?;
    }
    Ok(())
}
