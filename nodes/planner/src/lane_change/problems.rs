//! The three optimisation problems of METHOD.md §8 (dissertation Eq. 3-23 to 3-25), built
//! as [`BilinearProblem`]s and solved exactly.
//!
//! Every position is predicted with constant acceleration, `Δx = v·t + ½·a·t²`, so the
//! gap between a follower F and a leader L at the end of the horizon is
//! `D + (v_L − v_F)·t + ½·(a_L − a_F)·t²`, linear in the AV's acceleration `a` for a fixed
//! `t`. Each gap must be ≥ `D_min` at the end of the horizon — only there, as in Eq. 3-23 to
//! 3-25 (a gap may dip below `D_min` within the horizon and recover by its end).
//!
//! | stage | horizon | linear predictor | constraints |
//! |---|---|---|---|
//! | 1a downstream gap | `t ∈ [0, 3]` | t1 model, `X_adj = [1, v_AV + a·t, v4 + a4·t, v3 + a3·t]` | lag (veh 1), front (veh 4), lead (veh 3) |
//! | 1b upstream gap | `t ∈ [0, 3]` | t1 model, `X_back = [1, v_AV + a·t, v4 + a4·t, v1 + a1·t]` | front (veh 4), behind veh 1, ahead of veh 2 |
//! | 2 maneuvering | `t ∈ [0, 1.5]` | t2 model, `X_LC = [1, v3 + a3·t, a1, D_AV,1(t)]` | front, lag, lead |
//!
//! **\[choice\] stage 1b geometry.** The AV must end with its *front* bumper `D_min` behind
//! vehicle 1's *rear* bumper, so the gap it must open is `D_AV,1 + L_AV + L_1` (AV length
//! plus vehicle 1's length) plus `D_min`: the starting "gap" to vehicle 1 as a new leader is
//! `−(D_AV,1 + L_AV + L_1)`. The dissertation's Eq. 3-24 as printed subtracts a single `L`,
//! which would measure to the AV's rear bumper and let the two vehicles overlap by
//! `L − D_min`; we follow the stated geometry (METHOD.md: "the AV's front bumper at least
//! D_min behind vehicle 1's rear bumper"). The gap from vehicle 2's front to the AV's rear
//! is `D_2,1 + L_1 + D_AV,1`, as in Eq. 3-24; it is also what perception measures (every
//! [`Neighbour::gap_m`] is a gap to the AV).
//!
//! **\[choice\] missing vehicles.** A vehicle that is not seen has no constraint. In the
//! regressors a missing lead (veh 3) or front (veh 4) vehicle is replaced by a vehicle at
//! the free-flow speed (the speed limit) with zero acceleration: an empty lane ahead is
//! driven at the free-flow speed, which is also what the lane's next vehicle will do. A
//! missing lag vehicle in stage 2 is replaced by `Gap_lag = absent_lag_gap_m` (the radar
//! range: nothing is closer than that) with `Acce_lag = 0`; the stage-2 objective then no
//! longer depends on `a`, so the result is `accel_free` and the FSM keeps IDM. Stage 1b
//! needs vehicle 1 (it *is* the upstream gap's leader); without it there is no upstream gap.
//!
//! **\[choice\] no reversing.** With `forbid_reversing` (default on) the AV's speed at the end
//! of the horizon must stay ≥ 0 (`v_AV + a·t ≥ 0`), because the constant-acceleration
//! prediction is wrong once the vehicle stops. It is one more bound on `a`, linear for a
//! fixed `t`. Other vehicles' predictions follow the plain formula of METHOD.md §8.
//!
//! **Ties.** When the optimum has `t = 0` the objective does not depend on `a`: the AV's
//! current acceleration is reported and the outcome says `accel_free`.

use crate::bilinear::{BilinearProblem, LinearConstraint};
use crate::inputs::Neighbour;
use crate::poly::Poly;
use crate::risk::{LaneChangeT1, LaneChangeT2};

use super::types::{Kinematics, ProblemParams, Scene, StageOutcome};

/// `other` drives ahead of the AV, starting `gap` m ahead of its front bumper.
fn ahead(
    name: &'static str,
    gap: f64,
    v: f64,
    acc: f64,
    ego: &Kinematics,
    d_min: f64,
) -> LinearConstraint {
    LinearConstraint {
        name,
        c: Poly(vec![gap - d_min, v - ego.speed_mps, 0.5 * acc]),
        d: Poly(vec![0.0, 0.0, -0.5]),
    }
}

/// `other` drives behind the AV, its front `gap` m behind the AV's rear bumper.
fn behind(
    name: &'static str,
    gap: f64,
    v: f64,
    acc: f64,
    ego: &Kinematics,
    d_min: f64,
) -> LinearConstraint {
    LinearConstraint {
        name,
        c: Poly(vec![gap - d_min, ego.speed_mps - v, -0.5 * acc]),
        d: Poly(vec![0.0, 0.0, 0.5]),
    }
}

fn base(ego: &Kinematics, params: &ProblemParams, horizon: f64) -> BilinearProblem {
    let mut constraints = Vec::new();
    if params.forbid_reversing {
        constraints.push(LinearConstraint {
            name: "speed ≥ 0",
            c: Poly::constant(ego.speed_mps.max(0.0)),
            d: Poly(vec![0.0, 1.0]),
        });
    }
    BilinearProblem {
        horizon,
        a_min: params.accel_min_mps2,
        a_max: params.accel_max_mps2,
        p: Poly::constant(0.0),
        q: Poly::constant(0.0),
        constraints,
        a_tie: ego.accel_mps2,
    }
}

/// Speed and acceleration of a vehicle in the regressors, with the free-flow substitute.
fn speed_accel(n: Option<Neighbour>, params: &ProblemParams) -> (f64, f64) {
    n.map_or((params.free_flow_speed_mps, 0.0), |n| {
        (n.speed_mps, n.accel_mps2)
    })
}

/// t1-model objective `β0 + β_v(v_AV + a·t) + β_f(v4 + a4·t) + β_l(v_l + a_l·t)`.
fn t1_objective(
    p: &mut BilinearProblem,
    t1: &LaneChangeT1,
    ego: &Kinematics,
    front: (f64, f64),
    lead: (f64, f64),
) {
    p.p = Poly(vec![
        t1.intercept
            + t1.speed_lc_veh * ego.speed_mps
            + t1.speed_front * front.0
            + t1.speed_lead * lead.0,
        t1.speed_front * front.1 + t1.speed_lead * lead.1,
    ]);
    p.q = Poly(vec![0.0, t1.speed_lc_veh]);
}

/// Stage 1a (Eq. 3-23) as a problem.
pub fn downstream_problem(
    scene: &Scene,
    params: &ProblemParams,
    t1: &LaneChangeT1,
) -> BilinearProblem {
    let (ego, s, dm) = (&scene.ego, &scene.around, params.d_min_m);
    let mut p = base(ego, params, params.gap_horizon_s);
    t1_objective(
        &mut p,
        t1,
        ego,
        speed_accel(s.front, params),
        speed_accel(s.lead, params),
    );
    if let Some(v1) = s.lag {
        p.constraints.push(behind(
            "lag gap",
            v1.gap_m,
            v1.speed_mps,
            v1.accel_mps2,
            ego,
            dm,
        ));
    }
    if let Some(v4) = s.front {
        p.constraints.push(ahead(
            "front gap",
            v4.gap_m,
            v4.speed_mps,
            v4.accel_mps2,
            ego,
            dm,
        ));
    }
    if let Some(v3) = s.lead {
        p.constraints.push(ahead(
            "lead gap",
            v3.gap_m,
            v3.speed_mps,
            v3.accel_mps2,
            ego,
            dm,
        ));
    }
    p
}

/// Stage 1b (Eq. 3-24) as a problem; `None` without vehicle 1 (no upstream gap).
pub fn upstream_problem(
    scene: &Scene,
    params: &ProblemParams,
    t1: &LaneChangeT1,
) -> Option<BilinearProblem> {
    let (ego, s, dm) = (&scene.ego, &scene.around, params.d_min_m);
    let v1 = s.lag?;
    let mut p = base(ego, params, params.gap_horizon_s);
    t1_objective(
        &mut p,
        t1,
        ego,
        speed_accel(s.front, params),
        (v1.speed_mps, v1.accel_mps2),
    );
    if let Some(v4) = s.front {
        p.constraints.push(ahead(
            "front gap",
            v4.gap_m,
            v4.speed_mps,
            v4.accel_mps2,
            ego,
            dm,
        ));
    }
    let to_v1 = -(v1.gap_m + ego.length_m + v1.length_m);
    p.constraints.push(ahead(
        "behind vehicle 1",
        to_v1,
        v1.speed_mps,
        v1.accel_mps2,
        ego,
        dm,
    ));
    if let Some(v2) = s.lag2 {
        p.constraints.push(behind(
            "ahead of vehicle 2",
            v2.gap_m,
            v2.speed_mps,
            v2.accel_mps2,
            ego,
            dm,
        ));
    }
    Some(p)
}

/// Stage 2 (Eq. 3-25) as a problem.
pub fn maneuver_problem(
    scene: &Scene,
    params: &ProblemParams,
    t2: &LaneChangeT2,
) -> BilinearProblem {
    let (ego, s, dm) = (&scene.ego, &scene.around, params.d_min_m);
    let mut p = base(ego, params, params.maneuver_horizon_s);
    let (v3, a3) = speed_accel(s.lead, params);
    match s.lag {
        Some(v1) => {
            let (d, a1) = (v1.gap_m, v1.accel_mps2);
            p.p = Poly(vec![
                t2.intercept + t2.speed_lead * v3 + t2.acce_lag * a1 + t2.gap_lag * d,
                t2.speed_lead * a3 + t2.gap_lag * (ego.speed_mps - v1.speed_mps),
                -0.5 * t2.gap_lag * a1,
            ]);
            p.q = Poly(vec![0.0, 0.0, 0.5 * t2.gap_lag]);
            p.constraints
                .push(behind("lag gap", d, v1.speed_mps, a1, ego, dm));
        }
        None => {
            p.p = Poly(vec![
                t2.intercept + t2.speed_lead * v3 + t2.gap_lag * params.absent_lag_gap_m,
                t2.speed_lead * a3,
            ]);
            p.q = Poly::constant(0.0);
        }
    }
    if let Some(v4) = s.front {
        p.constraints.push(ahead(
            "front gap",
            v4.gap_m,
            v4.speed_mps,
            v4.accel_mps2,
            ego,
            dm,
        ));
    }
    if let Some(l) = s.lead {
        p.constraints.push(ahead(
            "lead gap",
            l.gap_m,
            l.speed_mps,
            l.accel_mps2,
            ego,
            dm,
        ));
    }
    p
}

/// Stage 1a: minimum t1 risk for the downstream gap (between vehicles 1 and 3).
pub fn downstream_gap(scene: &Scene, params: &ProblemParams, t1: &LaneChangeT1) -> StageOutcome {
    StageOutcome::from_outcome(downstream_problem(scene, params, t1).solve())
}

/// Stage 1b: minimum t1 risk for the upstream gap (between vehicles 2 and 1); `None` when
/// vehicle 1 is missing (no upstream gap exists).
pub fn upstream_gap(
    scene: &Scene,
    params: &ProblemParams,
    t1: &LaneChangeT1,
) -> Option<StageOutcome> {
    upstream_problem(scene, params, t1).map(|p| StageOutcome::from_outcome(p.solve()))
}

/// Stage 2: minimum t2 risk of the maneuver (AV between its current lane and the gap).
pub fn maneuver(scene: &Scene, params: &ProblemParams, t2: &LaneChangeT2) -> StageOutcome {
    StageOutcome::from_outcome(maneuver_problem(scene, params, t2).solve())
}
