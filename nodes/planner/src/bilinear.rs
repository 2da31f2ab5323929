//! Exact global minimum of a two-variable problem that is linear in `a` for every fixed `t`.
//!
//! # Problem
//!
//! ```text
//! minimise   z(a, t) = P(t) + Q(t)·a
//! over       t ∈ [0, T],  a ∈ [a_min, a_max]
//! subject to c_i(t) + d_i(t)·a ≥ 0        (i = 1..m)
//! ```
//!
//! with `P, Q, c_i, d_i` polynomials in `t`. Every lane-change problem of METHOD.md §8 has
//! this shape: the gap at the end of the horizon is `D + Δv·t + ½Δa·t² ± ½t²·a_AV`, so
//! `d_i = ±½t²`, and the logistic models' linear predictors give `Q = β·t` (stage 1) or
//! `Q = ½β·t²` (stage 2). Minimising the linear predictor minimises the risk because the
//! logistic function is strictly increasing.
//!
//! Preconditions (guaranteed by the builders in [`crate::lane_change`]): each `d_i` and `Q`
//! has a constant sign on `(0, T]` (`Q` may be identically zero); at `t = 0` every `d_i`
//! and `Q` vanish.
//!
//! # Method
//!
//! For a fixed `t > 0` each constraint is a bound on `a`: a lower bound `a ≥ −c_i/d_i`
//! when `d_i > 0`, an upper bound when `d_i < 0`. With the box bounds written the same way
//! (`c = −a_min, d = 1` and `c = a_max, d = −1`) every bound is a *curve*
//! `b_k(t) = −c_k(t)/d_k(t)`. The feasible accelerations form the interval
//! `[lo(t), hi(t)]`, `lo` the upper envelope of the lower curves and `hi` the lower
//! envelope of the upper curves. Because `z` is linear in `a`, the best `a` is `lo(t)` when
//! `Q > 0`, `hi(t)` when `Q < 0`, and any feasible `a` when `Q(t) = 0`. So the problem
//! reduces to minimising the one-variable function `φ(t) = P(t) + Q(t)·a*(t)` over the
//! feasible set `F = {t : lo(t) ≤ hi(t)}`.
//!
//! `F` is a finite union of closed intervals whose ends are `0`, `T`, or points where a
//! lower curve meets an upper curve. On each interval `a*(t)` follows one curve at a time
//! and switches only where two curves of the same side cross. Between such points `φ` is a
//! smooth rational function `φ_k = (P·d_k − Q·c_k)/d_k`, whose minimum over a closed piece
//! is at a piece end or at a stationary point, a root of
//! `N_k = (P·d_k − Q·c_k)'·d_k − (P·d_k − Q·c_k)·d_k'`. Hence the global minimum is at one
//! of these candidate horizons:
//!
//! 1. `t = 0` and `t = T`;
//! 2. every crossing of two curves, a root of `c_i·d_j − c_j·d_i` (covers both the
//!    switches of the active bound and the ends of the intervals of `F`);
//! 3. every root of `N_k` for the curves `k` on the side that `a*` follows (if `Q ≡ 0`,
//!    every root of `P'`).
//!
//! All of these are roots of polynomials of degree ≤ 5 (for the quadratic `P, Q, c, d` of
//! the lane-change problems), isolated exactly by
//! [`crate::poly::Poly::real_roots_in`]. Each candidate is then evaluated *directly*
//! (interval `[lo, hi]` from the constraints at that `t`, `a*`, `z`): an extra candidate
//! can never produce a wrong answer, only a missing one could, and the list above is
//! complete. The smallest `z` wins; ties go to the smaller `t`. Feasibility at a candidate
//! allows `lo − hi ≤ 1e-9` m/s² so that a crossing located to rounding precision still
//! counts; the resulting constraint violation is below 1e-8 m.
//!
//! When `Q(t*) = 0` (at `t* = 0`, or `Q ≡ 0`) the objective does not depend on `a`; the
//! solution then reports `a_free = true` with `a` the tie-break value `a_tie` clamped into
//! the feasible interval.

use crate::poly::Poly;

/// One constraint `c(t) + d(t)·a ≥ 0`.
#[derive(Debug, Clone)]
pub struct LinearConstraint {
    /// What the constraint protects (for reports), e.g. `"lag gap"`.
    pub name: &'static str,
    /// The part that does not depend on `a`.
    pub c: Poly,
    /// The coefficient of `a`.
    pub d: Poly,
}

/// A problem of the form described in the module docs.
#[derive(Debug, Clone)]
pub struct BilinearProblem {
    /// Upper end `T` of the horizon (s, ≥ 0).
    pub horizon: f64,
    /// Lower bound on `a`.
    pub a_min: f64,
    /// Upper bound on `a`.
    pub a_max: f64,
    /// `P(t)`, the part of the objective that does not depend on `a`.
    pub p: Poly,
    /// `Q(t)`, the coefficient of `a` in the objective.
    pub q: Poly,
    /// The constraints.
    pub constraints: Vec<LinearConstraint>,
    /// Reported `a` when the objective does not depend on `a` at the optimum (0 is used
    /// if it is not finite).
    pub a_tie: f64,
}

/// The exact optimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Optimal `a`.
    pub a: f64,
    /// Optimal `t`.
    pub t: f64,
    /// Objective value `z(a, t)`.
    pub z: f64,
    /// True when every feasible `a` at `t` gives the same `z` (then `a` is the tie value).
    pub a_free: bool,
}

/// Outcome of a solve: "no feasible point" is an outcome, not an error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The global minimum.
    Optimal(Solution),
    /// No `(a, t)` satisfies every constraint.
    Infeasible,
}

/// Slack allowed between the envelopes at a candidate (m/s²).
const ENVELOPE_SLACK: f64 = 1e-9;
/// Slack allowed on an `a`-independent constraint (at `t = 0`), in its own units.
const VALUE_SLACK: f64 = 1e-12;

struct Curve {
    c: Poly,
    d: Poly,
    lower: bool,
}

impl BilinearProblem {
    /// True when every number of the problem is finite (`a_tie` aside).
    fn is_finite(&self) -> bool {
        let polys = [&self.p, &self.q]
            .into_iter()
            .chain(self.constraints.iter().flat_map(|k| [&k.c, &k.d]));
        [self.horizon, self.a_min, self.a_max]
            .iter()
            .all(|v| v.is_finite())
            && polys.flat_map(|p| p.0.iter()).all(|v| v.is_finite())
    }

    /// Solves the problem exactly (see the module docs). A problem with a non-finite
    /// number, or with `a_min > a_max`, has no point that can be certified feasible and
    /// is reported [`Outcome::Infeasible`].
    pub fn solve(&self) -> Outcome {
        if !self.is_finite() || self.a_min > self.a_max {
            return Outcome::Infeasible;
        }
        let t_hi = self.horizon.max(0.0);
        let mut cands = vec![0.0, t_hi];
        if t_hi > 0.0 {
            let curves = self.curves(t_hi);
            for (i, ci) in curves.iter().enumerate() {
                for cj in &curves[i + 1..] {
                    let cross = ci.c.mul(&cj.d).sub(&cj.c.mul(&ci.d));
                    cands.extend(cross.real_roots_in(0.0, t_hi));
                }
            }
            let q_sign = self.q.eval(t_hi);
            if self.q.is_zero() || q_sign == 0.0 {
                cands.extend(self.p.deriv().real_roots_in(0.0, t_hi));
            } else {
                let want_lower = q_sign > 0.0;
                for k in curves.iter().filter(|k| k.lower == want_lower) {
                    let num = self.p.mul(&k.d).sub(&self.q.mul(&k.c));
                    let n = num.deriv().mul(&k.d).sub(&num.mul(&k.d.deriv()));
                    cands.extend(n.real_roots_in(0.0, t_hi));
                }
            }
        }
        let mut best: Option<Solution> = None;
        for &t in &cands {
            let Some(s) = self.evaluate(t) else { continue };
            let better = match best {
                None => true,
                Some(b) => s.z < b.z - 1e-12 || (s.z <= b.z + 1e-12 && s.t < b.t),
            };
            if better {
                best = Some(s);
            }
        }
        best.map_or(Outcome::Infeasible, Outcome::Optimal)
    }

    /// The bound curves, including the box bounds, with their side.
    fn curves(&self, t_ref: f64) -> Vec<Curve> {
        let mut out = vec![
            Curve {
                c: Poly::constant(-self.a_min),
                d: Poly::constant(1.0),
                lower: true,
            },
            Curve {
                c: Poly::constant(self.a_max),
                d: Poly::constant(-1.0),
                lower: false,
            },
        ];
        for k in &self.constraints {
            let s = k.d.eval(t_ref);
            if s != 0.0 {
                out.push(Curve {
                    c: k.c.clone(),
                    d: k.d.clone(),
                    lower: s > 0.0,
                });
            }
        }
        out
    }

    /// The feasible interval of `a` at `t`, if not empty.
    pub fn interval_at(&self, t: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (self.a_min, self.a_max);
        for k in &self.constraints {
            let (c, d) = (k.c.eval(t), k.d.eval(t));
            if d == 0.0 {
                if c < -VALUE_SLACK {
                    return None;
                }
            } else if d > 0.0 {
                lo = lo.max(-c / d);
            } else {
                hi = hi.min(-c / d);
            }
        }
        (lo <= hi + ENVELOPE_SLACK).then_some((lo, hi))
    }

    /// Best `a` and its objective at a fixed `t`, if `t` is feasible.
    fn evaluate(&self, t: f64) -> Option<Solution> {
        let (lo, hi) = self.interval_at(t)?;
        let (p, q) = (self.p.eval(t), self.q.eval(t));
        let (a, a_free) = if q > 0.0 {
            (lo, false)
        } else if q < 0.0 {
            (hi, false)
        } else {
            let tie = if self.a_tie.is_finite() {
                self.a_tie
            } else {
                0.0
            };
            (tie.clamp(lo.min(hi), hi.max(lo)), true)
        };
        let a = a.clamp(self.a_min, self.a_max);
        let z = p + q * a;
        z.is_finite().then_some(Solution { a, t, z, a_free })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gap_ahead(d0: f64, closing: f64) -> LinearConstraint {
        // AV follows a vehicle at gap d0 closing at `closing` m/s: d0 − closing·t − ½t²a ≥ 2.
        LinearConstraint {
            name: "lead",
            c: Poly(vec![d0 - 2.0, -closing, 0.0]),
            d: Poly(vec![0.0, 0.0, -0.5]),
        }
    }

    #[test]
    fn unconstrained_linear_objective_goes_to_the_corner() {
        // z = 1 + t·a, minimised at a = −4.6, t = 3: z = 1 − 13.8.
        let p = BilinearProblem {
            horizon: 3.0,
            a_min: -4.6,
            a_max: 4.0,
            p: Poly::constant(1.0),
            q: Poly(vec![0.0, 1.0]),
            constraints: vec![],
            a_tie: 0.0,
        };
        let Outcome::Optimal(s) = p.solve() else {
            panic!("infeasible")
        };
        assert_eq!((s.a, s.t), (-4.6, 3.0));
        assert!((s.z - (1.0 - 13.8)).abs() < 1e-12);
    }

    #[test]
    fn maximising_a_against_a_lead_gap_hits_the_stationary_point() {
        // z = −t·a (maximise t·a) with 10 − ½t²a ≥ 2 (lead gap 10 m, no closing):
        // a ≤ 16/t², so t·a ≤ 16/t — decreasing in t — until the box a ≤ 4 binds at t = 2:
        // t·a = 8 at t = 2, and for t < 2 a = 4 gives 4t < 8. Optimum t = 2, a = 4, z = −8.
        let p = BilinearProblem {
            horizon: 3.0,
            a_min: -4.6,
            a_max: 4.0,
            p: Poly::constant(0.0),
            q: Poly(vec![0.0, -1.0]),
            constraints: vec![gap_ahead(10.0, 0.0)],
            a_tie: 0.0,
        };
        let Outcome::Optimal(s) = p.solve() else {
            panic!("infeasible")
        };
        assert!(
            (s.t - 2.0).abs() < 1e-9 && (s.a - 4.0).abs() < 1e-9,
            "{s:?}"
        );
        assert!((s.z + 8.0).abs() < 1e-9);
    }

    #[test]
    fn infeasible_now_and_later() {
        // Lead gap 0 m closing at 20 m/s: even full braking cannot open it to 2 m.
        let p = BilinearProblem {
            horizon: 3.0,
            a_min: -4.6,
            a_max: 4.0,
            p: Poly::constant(0.0),
            q: Poly(vec![0.0, 1.0]),
            constraints: vec![gap_ahead(0.0, 20.0)],
            a_tie: 0.0,
        };
        assert_eq!(p.solve(), Outcome::Infeasible);
    }

    #[test]
    fn non_finite_data_is_never_certified_feasible() {
        let mut p = BilinearProblem {
            horizon: 3.0,
            a_min: -4.6,
            a_max: 4.0,
            p: Poly::constant(0.0),
            q: Poly(vec![0.0, 1.0]),
            constraints: vec![gap_ahead(f64::NAN, 0.0)],
            a_tie: 0.0,
        };
        assert_eq!(p.solve(), Outcome::Infeasible);
        p.constraints = vec![gap_ahead(30.0, 0.0)];
        p.a_tie = f64::NAN;
        p.horizon = 0.0;
        let Outcome::Optimal(s) = p.solve() else {
            panic!("feasible at t = 0")
        };
        assert_eq!((s.a, s.a_free), (0.0, true));
    }

    #[test]
    fn zero_horizon_reports_the_tie_value() {
        let p = BilinearProblem {
            horizon: 0.0,
            a_min: -4.6,
            a_max: 4.0,
            p: Poly::constant(0.5),
            q: Poly(vec![0.0, 1.0]),
            constraints: vec![gap_ahead(30.0, 5.0)],
            a_tie: 7.0,
        };
        let Outcome::Optimal(s) = p.solve() else {
            panic!("infeasible")
        };
        assert_eq!((s.t, s.a, s.z, s.a_free), (0.0, 4.0, 0.5, true));
    }
}
