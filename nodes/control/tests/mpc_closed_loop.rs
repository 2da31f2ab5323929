//! Closed loop: the lateral MPC steering the dynamics crate's RK4 bicycle model at 0.02 s.

use riskmerge_control::metrics::LateralMetrics;
use riskmerge_control::mpc::solver::QpPath;
use riskmerge_control::{ControllerConfig, LateralMpc, MpcInput, MpcStatus};
use riskmerge_dynamics::bicycle::{BicycleParams, BicycleState};

struct Run {
    y: Vec<f64>,
    psi: Vec<f64>,
    steering: Vec<f64>,
    statuses: Vec<MpcStatus>,
    clarabel_steps: usize,
}

fn run(v: f64, y0: f64, psi0: f64, y_ref: f64, accel: f64, seconds: f64) -> Run {
    let cfg = ControllerConfig::default();
    let mut mpc = LateralMpc::new(cfg.mpc, cfg.vehicle).expect("default config is valid");
    let plant = BicycleParams::default();
    let mut s = BicycleState {
        x: 0.0,
        y: y0,
        psi: psi0,
        v,
    };
    let mut out = Run {
        y: vec![],
        psi: vec![],
        steering: vec![],
        statuses: vec![],
        clarabel_steps: 0,
    };
    for _ in 0..(seconds / 0.02).round() as usize {
        let o = mpc.step(&MpcInput {
            x: s.x,
            y: s.y,
            psi: s.psi,
            v: s.v,
            accel,
            y_ref,
        });
        assert!(o.steering.is_finite() && o.steering.abs() <= 0.25, "{o:?}");
        assert!(!o.stats.fallback, "{o:?}");
        if o.stats.clarabel_solves > 0 {
            out.clarabel_steps += 1;
        }
        s = plant.step(&s, o.steering, accel, 0.02);
        out.y.push(s.y);
        out.psi.push(s.psi);
        out.steering.push(o.steering);
        out.statuses.push(o.status);
    }
    out
}

#[test]
fn lane_change_converges_without_overshoot_at_20_and_29_mps() {
    for &v in &[20.0, 29.0] {
        let r = run(v, 0.0, 0.0, 3.7, 0.0, 6.0);
        let m = LateralMetrics::compute(&r.y, &r.steering, 0.02, 0.0, 3.7, 0.05);
        let overshoot =
            r.y.iter()
                .map(|y| y - 3.7)
                .fold(f64::NEG_INFINITY, f64::max);
        assert!(overshoot <= 0.3, "v = {v}: overshoot {overshoot}");
        assert!((m.max_overshoot - overshoot.max(0.0)).abs() < 1e-12);
        let last = r.y.len() - 1;
        assert!(
            (r.y[last] - 3.7).abs() < 1e-3,
            "v = {v}: final y {}",
            r.y[last]
        );
        assert!(r.psi[last].abs() < 1e-3);
        // settled within 3 s and stays within 5 cm afterwards
        let settle = m.settling_time.expect("settles");
        assert!(settle < 3.0, "v = {v}: settling {settle}");
        assert!(r.y[150..].iter().all(|y| (y - 3.7).abs() < 0.05));
        // the bound is active at the start (Clarabel), inactive in lane keeping (exact path)
        assert!(r.clarabel_steps > 0);
        assert!(
            r.statuses[200..]
                .iter()
                .all(|s| *s == MpcStatus::SolvedExact)
        );
    }
}

#[test]
fn lane_keeping_stays_on_the_exact_path() {
    let r = run(25.0, 0.3, 0.01, 0.0, 0.0, 4.0);
    assert_eq!(r.clarabel_steps, 0);
    assert!(r.y.last().is_some_and(|y| y.abs() < 1e-3));
    assert!(r.steering.iter().all(|d| d.abs() < 0.25));
}

#[test]
fn braking_to_standstill_keeps_finite_steering() {
    // Decelerating at 4 m/s² from 10 m/s: the vehicle stops after 2.5 s; at v = 0 steering has
    // no effect on y, and the controller must stay finite and within the bound.
    let r = run(10.0, 0.5, 0.0, 0.0, -4.0, 4.0);
    assert!(r.steering.iter().all(|d| d.is_finite() && d.abs() <= 0.25));
    assert!(r.y.iter().all(|y| y.is_finite()));
}

#[test]
fn non_finite_input_holds_previous_steering() {
    let cfg = ControllerConfig::default();
    let mut mpc = LateralMpc::new(cfg.mpc, cfg.vehicle).expect("valid");
    let good = MpcInput {
        x: 0.0,
        y: 0.0,
        psi: 0.0,
        v: 20.0,
        accel: 0.0,
        y_ref: 1.0,
    };
    let first = mpc.step(&good);
    let bad = mpc.step(&MpcInput {
        psi: f64::NAN,
        ..good
    });
    assert_eq!(bad.status, MpcStatus::InvalidInput);
    assert!(bad.stats.fallback);
    assert_eq!(bad.steering, first.steering);
    // next good step recovers, linearised cold (warm start dropped)
    let next = mpc.step(&good);
    assert!(!next.stats.warm_started && !next.stats.fallback);
    assert!(matches!(
        next.stats.final_path,
        QpPath::Exact | QpPath::Clarabel
    ));
}

#[test]
fn prediction_model_matches_the_plant() {
    // The MPC's closed-form step equals the dynamics crate's RK4 step (constant v and δ) up to
    // RK4's local error, O((ψ̇·dt)^5·v·dt): ~1e-9 m at 29 m/s and full lock.
    use riskmerge_control::mpc::model::AxleGeometry;
    let g = AxleGeometry { lf: 1.4, lr: 1.4 };
    let plant = BicycleParams::default();
    for &(v, delta, psi) in &[(29.0, 0.25, 0.4), (20.0, -0.1, -0.2), (5.0, 0.0, 0.1)] {
        let p = plant.step(
            &BicycleState {
                x: 1.0,
                y: 2.0,
                psi,
                v,
            },
            delta,
            0.0,
            0.02,
        );
        let m = g.step(1.0, 2.0, psi, v, delta, 0.02);
        assert!(
            (p.x - m.x_next).abs() < 1e-8 && (p.y - m.y_next).abs() < 1e-8,
            "{p:?} {m:?}"
        );
        assert!((p.psi - m.psi_next).abs() < 1e-12);
    }
}
