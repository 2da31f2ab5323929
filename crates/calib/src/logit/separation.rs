//! Detection of complete and quasi-complete separation (Albert & Anderson 1984) by linear
//! programming, as Konis (2007) does in R's `safeBinaryRegression`/`detectseparation`.
//!
//! With ỹᵢ = 2yᵢ − 1, the data are separated when some b ≠ 0 has ỹᵢ·xᵢᵀb ≥ 0 for every i; then
//! the likelihood increases without bound along b and the MLE does not exist.
//! LP 1: maximise Σ ỹᵢ·xᵢᵀb subject to ỹᵢ·xᵢᵀb ≥ 0 and −1 ≤ bⱼ ≤ 1. Its optimum is 0 with b = 0
//! exactly when there is no separation (X of full rank); otherwise every optimal b has a
//! component at ±1. LP 2: maximise t subject to ỹᵢ·xᵢᵀb ≥ t, the same box and t ≤ 1; t > 0 means
//! complete separation (every point strictly on its side). Columns are scaled to a largest
//! absolute value of 1 first, so that the box means the same for every term.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// What the separation check found.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Separation {
    /// The classes overlap: a finite MLE exists.
    None,
    /// Some observations lie on the separating hyperplane, the rest strictly on their side.
    QuasiComplete {
        /// Direction b (in the original units, largest |bⱼ| = 1) along which the
        /// likelihood increases without bound.
        direction: Vec<f64>,
    },
    /// Every observation lies strictly on its side of a hyperplane.
    Complete {
        /// Separating direction (original units, largest |bⱼ| = 1).
        direction: Vec<f64>,
    },
    /// The LP solver did not reach a conclusion (reported, never guessed).
    Undetermined {
        /// The solver's status.
        solver_status: String,
    },
}

/// Checks `x` (full column rank) and binary `y` for separation.
pub fn detect(x: &DMatrix<f64>, y: &DVector<f64>) -> Separation {
    let (n, p) = x.shape();
    let scale: Vec<f64> = (0..p)
        .map(|j| x.column(j).iter().fold(0.0f64, |m, v| m.max(v.abs())))
        .map(|m| if m > 0.0 { m } else { 1.0 })
        .collect();
    // Rows of the margin constraint: ỹᵢ·xᵢⱼ / scaleⱼ.
    let m = DMatrix::from_fn(n, p, |i, j| (2.0 * y[i] - 1.0) * x[(i, j)] / scale[j]);
    let b1 = match solve_lp(&m, false) {
        Ok(sol) => sol,
        Err(status) => {
            return Separation::Undetermined {
                solver_status: status,
            };
        }
    };
    let largest = b1.iter().take(p).fold(0.0f64, |a, v| a.max(v.abs()));
    if largest < 0.5 {
        return Separation::None;
    }
    let direction = unscale(&b1[..p], &scale);
    match solve_lp(&m, true) {
        Ok(sol) if sol[p] > 1e-7 => Separation::Complete {
            direction: unscale(&sol[..p], &scale),
        },
        Ok(_) => Separation::QuasiComplete { direction },
        Err(status) => Separation::Undetermined {
            solver_status: status,
        },
    }
}

fn unscale(b: &[f64], scale: &[f64]) -> Vec<f64> {
    let raw: Vec<f64> = b.iter().zip(scale).map(|(v, s)| v / s).collect();
    let big = raw.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    raw.iter()
        .map(|v| {
            let r = v / big;
            if r.abs() < 1e-6 { 0.0 } else { r }
        })
        .collect()
}

/// LP 1 (`max_margin == false`) or LP 2 (`true`, with the extra variable t last). Returns the
/// primal solution or the solver status.
fn solve_lp(m: &DMatrix<f64>, max_margin: bool) -> Result<Vec<f64>, String> {
    let (n, p) = m.shape();
    let nv = p + usize::from(max_margin);
    // Constraint rows, as A·v + s = rhs with s ≥ 0:
    //   margins: −mᵢᵀb (+ t) ≤ 0     (n rows)
    //   box:      bⱼ ≤ 1, −bⱼ ≤ 1    (2p rows)
    //   t ≤ 1                         (1 row, LP 2 only)
    let rows = n + 2 * p + usize::from(max_margin);
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..p {
        for i in 0..n {
            if m[(i, j)] != 0.0 {
                rowval.push(i);
                nzval.push(-m[(i, j)]);
            }
        }
        rowval.push(n + j);
        nzval.push(1.0);
        rowval.push(n + p + j);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    if max_margin {
        for i in 0..n {
            rowval.push(i);
            nzval.push(1.0);
        }
        rowval.push(n + 2 * p);
        nzval.push(1.0);
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(rows, nv, colptr, rowval, nzval);
    let mut rhs = vec![0.0; rows];
    for r in rhs.iter_mut().skip(n) {
        *r = 1.0;
    }
    let q: Vec<f64> = if max_margin {
        let mut q = vec![0.0; nv];
        q[p] = -1.0;
        q
    } else {
        (0..p).map(|j| -m.column(j).sum()).collect()
    };
    let pmat = CscMatrix::<f64>::zeros((nv, nv));
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| format!("{e:?}"))?;
    let cones = [NonnegativeConeT(rows)];
    let mut solver =
        DefaultSolver::new(&pmat, &q, &a, &rhs, &cones, settings).map_err(|e| format!("{e:?}"))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver.solution.x.clone()),
        s => Err(format!("{s:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(xs: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(xs.len(), 2, |i, j| if j == 0 { 1.0 } else { xs[i] })
    }

    #[test]
    fn overlapping_classes_are_not_separated() {
        let x = design(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let y = DVector::from_vec(vec![0.0, 1.0, 0.0, 1.0, 0.0, 1.0]);
        assert_eq!(detect(&x, &y), Separation::None);
    }

    #[test]
    fn complete_separation_with_its_direction() {
        // y = 1 exactly when x > 3.5: the direction is along +x with a negative intercept.
        let x = design(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let y = DVector::from_vec(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        match detect(&x, &y) {
            Separation::Complete { direction } => {
                assert!(direction[1] > 0.0 && direction[0] < 0.0, "{direction:?}");
                // Every point strictly on its side.
                for i in 0..6 {
                    let s = direction[0] + direction[1] * x[(i, 1)];
                    assert!((2.0 * y[i] - 1.0) * s > 0.0);
                }
            }
            other => panic!("expected complete separation, got {other:?}"),
        }
    }

    #[test]
    fn quasi_complete_separation_when_points_tie_on_the_boundary() {
        // x = 3 holds both classes; below only 0s, above only 1s.
        let x = design(&[1.0, 2.0, 3.0, 3.0, 4.0, 5.0]);
        let y = DVector::from_vec(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert!(
            matches!(detect(&x, &y), Separation::QuasiComplete { .. }),
            "{:?}",
            detect(&x, &y)
        );
    }
}
