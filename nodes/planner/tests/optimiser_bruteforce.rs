//! The exact lane-change optimisers against a dense brute-force grid over (a, t) on 10,000
//! seeded random instances per stage (30,000 in all).
//!
//! Everything the grid uses is computed here from the scene, independently of the
//! optimiser's polynomial representation: positions by `Δx = v·t + ½·a·t²`, the gaps of
//! METHOD.md §8, the risk models' own `linear` functions.
//!
//! Checks per instance:
//! 1. the exact solution is feasible (every gap ≥ D_min − 1e-7 m, speed ≥ −1e-9);
//! 2. its reported linear predictor equals the independently evaluated one (1e-9);
//! 3. no feasible grid point beats it: `z_exact ≤ z_grid + 1e-9`. The grid's points are
//!    feasible points, so for an exact optimiser this holds up to rounding (1e-9 is ~10⁶×
//!    the rounding of these sums and far below any meaningful risk difference);
//! 4. `Infeasible` only when no grid point is feasible.
//!
//! Power of the test (it can fail): with spacing `h_t = T/120` and `h_a = 8.6/86 = 0.1`,
//! any feasible point lies within half a cell of a grid point. The objective's Lipschitz
//! constants over the sampled instances are `|∂z/∂a| ≤ β_v·T = 0.23483·3 = 0.70` and
//! `|∂z/∂t| ≤ β_v·4.6 + (|β_f| + |β_l|)·3 = 2.04` for stage 1, and `|∂z/∂a| ≤ ½|β_g|T² =
//! 0.069`, `|∂z/∂t| ≤ |β_s|·3 + |β_g|(35 + 8.6·1.5) = 2.93` for stage 2. So when the
//! feasible set contains the grid cell around an optimiser's answer, the grid is within
//! `L_a·h_a + L_t·h_t` (stage 1: 0.12, stage 2: 0.044) of the true minimum, and an
//! optimiser that is worse than that by more is caught by check 3. The test asserts this
//! bound holds for at least 99 % of the instances (where it fails, the feasible set is thin
//! around the optimum and the grid has no point there), and that a deliberately weaker
//! optimiser — the same problem with only t ∈ {0, T} — is caught on many instances.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riskmerge_planner::SurroundingsView;
use riskmerge_planner::inputs::Neighbour;
use riskmerge_planner::lane_change::{
    Kinematics, ProblemParams, Scene, StageOutcome, downstream_gap, maneuver, upstream_gap,
};
use riskmerge_risk_assessment::{LaneChangeT1, LaneChangeT2};

const N: usize = 10_000;
const NT: usize = 120;
const NA: usize = 86;

fn dx(v: f64, a: f64, t: f64) -> f64 {
    v * t + 0.5 * a * t * t
}

#[derive(Clone, Copy, Debug)]
enum Stage {
    Down,
    Up,
    Man,
}

/// Every gap at the end of `t` for AV acceleration `a` (at most four; no allocation, the
/// grid calls this ~10⁸ times).
fn gaps(stage: Stage, s: &Scene, a: f64, t: f64) -> ([f64; 4], usize) {
    let e = &s.ego;
    let ego = dx(e.speed_mps, a, t);
    let (mut out, mut n) = ([0.0; 4], 0);
    let mut push = |g: f64| {
        out[n] = g;
        n += 1;
    };
    let ahead = |n: &Neighbour, g0: f64| g0 + dx(n.speed_mps, n.accel_mps2, t) - ego;
    let behind = |n: &Neighbour, g0: f64| g0 + ego - dx(n.speed_mps, n.accel_mps2, t);
    if let Some(f) = &s.around.front {
        push(ahead(f, f.gap_m));
    }
    match stage {
        Stage::Down | Stage::Man => {
            if let Some(l) = &s.around.lead {
                push(ahead(l, l.gap_m));
            }
            if let Some(g) = &s.around.lag {
                push(behind(g, g.gap_m));
            }
        }
        Stage::Up => {
            let v1 = s.around.lag.expect("stage 1b needs vehicle 1");
            push(ahead(&v1, -(v1.gap_m + e.length_m + v1.length_m)));
            if let Some(v2) = &s.around.lag2 {
                // lag2's gap is to the AV: D_2,1 + L_1 + D_AV,1.
                push(behind(v2, v2.gap_m));
            }
        }
    }
    (out, n)
}

/// The linear predictor at (a, t), from the risk models' own functions.
fn objective(stage: Stage, s: &Scene, p: &ProblemParams, a: f64, t: f64) -> f64 {
    let (t1, t2) = (LaneChangeT1::default(), LaneChangeT2::default());
    let sub = |n: Option<Neighbour>| {
        n.map_or((p.free_flow_speed_mps, 0.0), |n| {
            (n.speed_mps, n.accel_mps2)
        })
    };
    let v_av = s.ego.speed_mps + a * t;
    let (v4, a4) = sub(s.around.front);
    let (v3, a3) = sub(s.around.lead);
    match stage {
        Stage::Down => t1.linear(v_av, v4 + a4 * t, v3 + a3 * t),
        Stage::Up => {
            let v1 = s.around.lag.expect("vehicle 1");
            t1.linear(v_av, v4 + a4 * t, v1.speed_mps + v1.accel_mps2 * t)
        }
        Stage::Man => match s.around.lag {
            Some(g) => {
                let d = g.gap_m + dx(s.ego.speed_mps, a, t) - dx(g.speed_mps, g.accel_mps2, t);
                t2.linear(v3 + a3 * t, g.accel_mps2, d)
            }
            None => t2.linear(v3 + a3 * t, 0.0, p.absent_lag_gap_m),
        },
    }
}

fn feasible(stage: Stage, s: &Scene, p: &ProblemParams, a: f64, t: f64, tol: f64) -> bool {
    let speed_ok = !p.forbid_reversing || s.ego.speed_mps + a * t >= -tol;
    let (g, n) = gaps(stage, s, a, t);
    speed_ok && g[..n].iter().all(|g| *g >= p.d_min_m - tol)
}

fn horizon(stage: Stage, p: &ProblemParams) -> f64 {
    match stage {
        Stage::Man => p.maneuver_horizon_s,
        _ => p.gap_horizon_s,
    }
}

/// Best feasible grid point's objective, if any. Gaps, speed and objective are affine in
/// `a` for a fixed `t` (a property of the formulas, not of the optimiser), so each is
/// evaluated at `a = 0` and `a = 1` per `t` and interpolated along the `a` grid.
fn grid_best(stage: Stage, s: &Scene, p: &ProblemParams, t_values: &[f64]) -> Option<f64> {
    let mut best: Option<f64> = None;
    let da = (p.accel_max_mps2 - p.accel_min_mps2) / NA as f64;
    for &t in t_values {
        let ((g0, n), (g1, _)) = (gaps(stage, s, 0.0, t), gaps(stage, s, 1.0, t));
        let (z0, z1) = (
            objective(stage, s, p, 0.0, t),
            objective(stage, s, p, 1.0, t),
        );
        for j in 0..=NA {
            let a = p.accel_min_mps2 + da * j as f64;
            let speed_ok = !p.forbid_reversing || s.ego.speed_mps + a * t >= 0.0;
            let gaps_ok = (0..n).all(|i| g0[i] + (g1[i] - g0[i]) * a >= p.d_min_m);
            if speed_ok && gaps_ok {
                let z = z0 + (z1 - z0) * a;
                best = Some(best.map_or(z, |b: f64| b.min(z)));
            }
        }
    }
    best
}

fn neighbour(rng: &mut ChaCha8Rng, v_ref: f64) -> Option<Neighbour> {
    if rng.random_bool(0.15) {
        return None;
    }
    let gap_m = if rng.random_bool(0.7) {
        rng.random_range(-2.0..25.0)
    } else {
        rng.random_range(-8.0..60.0)
    };
    Some(Neighbour {
        gap_m,
        speed_mps: (v_ref + rng.random_range(-10.0..10.0)).clamp(0.0, 35.0),
        accel_mps2: rng.random_range(-3.0..3.0),
        length_m: rng.random_range(4.0..6.0),
    })
}

fn scene(rng: &mut ChaCha8Rng, stage: Stage) -> Scene {
    let v = rng.random_range(0.0..35.0);
    let ego = Kinematics {
        speed_mps: v,
        accel_mps2: rng.random_range(-3.0..3.0),
        length_m: rng.random_range(4.0..6.0),
    };
    let mut lag = neighbour(rng, v);
    if let (Stage::Up, Some(l)) = (stage, lag.as_mut()) {
        // Stage 1b is only interesting when the AV is near vehicle 1 (beside or just ahead).
        l.gap_m = rng.random_range(-12.0..6.0);
    }
    // Vehicle 2 is behind vehicle 1: its gap to the AV is D_AV,1 + L_1 + D_2,1.
    let lag2 = neighbour(rng, v).map(|mut v2| {
        if let Some(v1) = lag {
            v2.gap_m += v1.gap_m + v1.length_m;
        }
        v2
    });
    let around = SurroundingsView {
        lead: neighbour(rng, v),
        lag,
        lag2,
        front: neighbour(rng, v),
        stale_sensors: 0,
        hazards: Default::default(),
    };
    Scene { ego, around }
}

fn solve(stage: Stage, s: &Scene, p: &ProblemParams) -> Option<StageOutcome> {
    let (t1, t2) = (LaneChangeT1::default(), LaneChangeT2::default());
    match stage {
        Stage::Down => Some(downstream_gap(s, p, &t1)),
        Stage::Up => upstream_gap(s, p, &t1),
        Stage::Man => Some(maneuver(s, p, &t2)),
    }
}

/// The weak optimiser: only the horizon ends, best grid-free `a` by checking the interval
/// ends at those two `t` (same independent formulas).
fn weak_best(stage: Stage, s: &Scene, p: &ProblemParams) -> Option<f64> {
    let t_end = horizon(stage, p);
    let mut best: Option<f64> = None;
    for t in [0.0, t_end] {
        for j in 0..=4000 {
            let a = p.accel_min_mps2 + (p.accel_max_mps2 - p.accel_min_mps2) * j as f64 / 4000.0;
            if feasible(stage, s, p, a, t, 0.0) {
                let z = objective(stage, s, p, a, t);
                best = Some(best.map_or(z, |b: f64| b.min(z)));
            }
        }
    }
    best
}

fn run(stage: Stage, seed: u64, lipschitz_bound: f64) {
    let p = ProblemParams::default();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let t_end = horizon(stage, &p);
    let t_values: Vec<f64> = (0..=NT).map(|i| t_end * i as f64 / NT as f64).collect();
    let (mut solved, mut infeasible, mut interior, mut within) = (0, 0, 0, 0);
    let (mut weak_checked, mut weak_caught) = (0, 0);
    let mut done = 0;
    while done < N {
        let s = scene(&mut rng, stage);
        let Some(out) = solve(stage, &s, &p) else {
            assert!(s.around.lag.is_none(), "1b must exist with vehicle 1");
            continue;
        };
        done += 1;
        let grid = grid_best(stage, &s, &p, &t_values);
        match out {
            StageOutcome::Infeasible => {
                infeasible += 1;
                assert!(
                    grid.is_none(),
                    "{stage:?}: exact infeasible, grid {grid:?}, {s:?}"
                );
            }
            StageOutcome::Optimal {
                accel_mps2: a,
                horizon_s: t,
                linear,
                risk,
                ..
            } => {
                solved += 1;
                assert!((0.0..=t_end).contains(&t), "{stage:?}: t = {t}");
                assert!(
                    a >= p.accel_min_mps2 && a <= p.accel_max_mps2,
                    "{stage:?}: a = {a}"
                );
                assert!(
                    feasible(stage, &s, &p, a, t, 1e-7),
                    "{stage:?}: infeasible answer a={a} t={t}: {:?} {s:?}",
                    gaps(stage, &s, a, t)
                );
                let z = objective(stage, &s, &p, a, t);
                assert!(
                    (z - linear).abs() <= 1e-9,
                    "{stage:?}: z {z} vs reported {linear}"
                );
                assert!((risk - 1.0 / (1.0 + (-z).exp())).abs() <= 1e-12);
                if t > 1e-6 && t < t_end - 1e-6 {
                    interior += 1;
                }
                if let Some(g) = grid {
                    assert!(
                        linear <= g + 1e-9,
                        "{stage:?}: exact {linear} > grid {g}: {s:?}"
                    );
                    if g - linear <= lipschitz_bound {
                        within += 1;
                    }
                    if done % 10 == 0 {
                        weak_checked += 1;
                        // The weak optimiser is caught when the grid beats it, or when it
                        // finds nothing although the grid has a feasible point.
                        if weak_best(stage, &s, &p).is_none_or(|w| g < w - 1e-6) {
                            weak_caught += 1;
                        }
                    }
                } else {
                    within += 1;
                }
            }
        }
    }
    eprintln!(
        "{stage:?}: {solved} optimal ({interior} with interior t), {infeasible} infeasible, \
         {within} within the Lipschitz bound, weak optimiser caught on {weak_caught} of \
         {weak_checked} checked"
    );
    assert!(
        within as f64 >= 0.99 * solved as f64,
        "grid too far from the optimum too often"
    );
    assert!(
        interior >= N / 20,
        "too few interior optima: instances too easy"
    );
    assert!(infeasible >= N / 100, "too few infeasible instances");
    assert!(
        weak_caught * 10 >= weak_checked,
        "the grid does not catch a weak optimiser: test has no power"
    );
}

#[test]
fn stage1a_matches_brute_force() {
    run(Stage::Down, 11, 0.7045 * 0.1 + 2.04 * 3.0 / NT as f64);
}

#[test]
fn stage1b_matches_brute_force() {
    run(Stage::Up, 12, 0.7045 * 0.1 + 2.04 * 3.0 / NT as f64);
}

#[test]
fn stage2_matches_brute_force() {
    run(Stage::Man, 13, 0.069 * 0.1 + 2.93 * 1.5 / NT as f64);
}
