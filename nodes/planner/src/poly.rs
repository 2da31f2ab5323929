//! Real polynomials in one variable and their real roots on an interval.
//!
//! The lane-change optimiser ([`crate::bilinear`]) writes every objective, constraint and
//! bound curve as a ratio of low-degree polynomials in the horizon `t`; its candidate set is
//! made of roots of such polynomials. Roots are isolated exactly by recursion on the
//! derivative: between two consecutive real roots of `p'` the polynomial `p` is monotone, so
//! it has at most one root there, found by bisection to machine precision. No iteration can
//! miss a root and nothing depends on a starting guess.

/// A polynomial `c[0] + c[1]·t + c[2]·t² + …` (coefficients in ascending powers).
#[derive(Debug, Clone, PartialEq)]
pub struct Poly(pub Vec<f64>);

/// Number of bisection steps: halves an interval of length ≤ 10 below 1e-17.
const BISECTION_STEPS: usize = 64;

impl Poly {
    /// The constant polynomial `c`.
    pub fn constant(c: f64) -> Self {
        Poly(vec![c])
    }

    /// Value at `t` (Horner).
    pub fn eval(&self, t: f64) -> f64 {
        self.0.iter().rev().fold(0.0, |acc, &c| acc * t + c)
    }

    /// Sum of two polynomials.
    pub fn add(&self, other: &Poly) -> Poly {
        let n = self.0.len().max(other.0.len());
        Poly(
            (0..n)
                .map(|k| self.coef(k) + other.coef(k))
                .collect::<Vec<_>>(),
        )
    }

    /// Difference `self − other`.
    pub fn sub(&self, other: &Poly) -> Poly {
        self.add(&other.scale(-1.0))
    }

    /// Product of two polynomials.
    pub fn mul(&self, other: &Poly) -> Poly {
        if self.0.is_empty() || other.0.is_empty() {
            return Poly(Vec::new());
        }
        let mut out = vec![0.0; self.0.len() + other.0.len() - 1];
        for (i, &a) in self.0.iter().enumerate() {
            for (j, &b) in other.0.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly(out)
    }

    /// `k · self`.
    pub fn scale(&self, k: f64) -> Poly {
        Poly(self.0.iter().map(|c| c * k).collect())
    }

    /// First derivative.
    pub fn deriv(&self) -> Poly {
        Poly(
            self.0
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, &c)| c * k as f64)
                .collect(),
        )
    }

    /// Coefficient of `t^k` (0 beyond the stored degree).
    pub fn coef(&self, k: usize) -> f64 {
        self.0.get(k).copied().unwrap_or(0.0)
    }

    /// True when every coefficient is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|&c| c == 0.0)
    }

    /// Drops leading terms that are negligible on `|t| ≤ t_max`: a term `c_k·t^k` is dropped
    /// while `|c_k|·t_max^k ≤ 1e-14 · max_j |c_j|·t_max^j`. Such a term moves no root inside
    /// the interval by more than rounding would, and keeping it could create huge spurious
    /// roots that slow the recursion down.
    fn trimmed(&self, t_max: f64) -> Poly {
        let scale = t_max.max(1.0);
        let mags: Vec<f64> = self
            .0
            .iter()
            .enumerate()
            .map(|(k, c)| c.abs() * scale.powi(k as i32))
            .collect();
        let big = mags.iter().cloned().fold(0.0, f64::max);
        let mut n = self.0.len();
        while n > 0 && mags[n - 1] <= 1e-14 * big {
            n -= 1;
        }
        Poly(self.0[..n].to_vec())
    }

    /// Every real root in `[lo, hi]` (sorted, with duplicates possible at the piece ends),
    /// plus every point of the interval where `|p|` has a local minimum that is zero up to
    /// rounding (double roots, which have no sign change). An identically zero polynomial
    /// returns no roots: the caller treats "equal everywhere" as "no crossing".
    pub fn real_roots_in(&self, lo: f64, hi: f64) -> Vec<f64> {
        let mut roots = Vec::new();
        if lo.is_nan() || hi.is_nan() || lo > hi || !lo.is_finite() || !hi.is_finite() {
            return roots;
        }
        let p = self.trimmed(lo.abs().max(hi.abs()));
        roots_rec(&p, lo, hi, &mut roots);
        roots.sort_by(f64::total_cmp);
        roots
    }
}

fn roots_rec(p: &Poly, lo: f64, hi: f64, out: &mut Vec<f64>) {
    let deg = p.0.len().saturating_sub(1);
    if p.0.is_empty() || deg == 0 {
        return;
    }
    if deg == 1 {
        let r = -p.0[0] / p.0[1];
        if r >= lo && r <= hi {
            out.push(r);
        }
        return;
    }
    // Monotone pieces between the critical points.
    let mut crit = Vec::new();
    roots_rec(&p.deriv(), lo, hi, &mut crit);
    crit.sort_by(f64::total_cmp);
    let scale = p.0.iter().map(|c| c.abs()).fold(0.0, f64::max);
    let mut knots = Vec::with_capacity(crit.len() + 2);
    knots.push(lo);
    knots.extend(crit.iter().copied());
    knots.push(hi);
    for w in knots.windows(2) {
        if let Some(r) = bisect(p, w[0], w[1]) {
            out.push(r);
        }
    }
    // Double roots: critical points where the value vanishes up to rounding.
    for &c in &crit {
        if p.eval(c).abs() <= 1e-12 * scale.max(1e-300) {
            out.push(c);
        }
    }
}

/// The root of a polynomial that is monotone on `[a, b]`, if its sign changes there
/// (a zero at an end counts).
fn bisect(p: &Poly, mut a: f64, mut b: f64) -> Option<f64> {
    let mut fa = p.eval(a);
    let fb = p.eval(b);
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if fa.signum() == fb.signum() {
        return None;
    }
    for _ in 0..BISECTION_STEPS {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = p.eval(m);
        if fm == 0.0 {
            return Some(m);
        }
        if fm.signum() == fa.signum() {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_roots(roots: &[f64]) -> Poly {
        roots
            .iter()
            .fold(Poly::constant(1.0), |acc, &r| acc.mul(&Poly(vec![-r, 1.0])))
    }

    #[test]
    fn arithmetic_matches_hand_expansion() {
        // (1 + 2t)(3 − t) = 3 + 5t − 2t²
        let p = Poly(vec![1.0, 2.0]).mul(&Poly(vec![3.0, -1.0]));
        assert_eq!(p, Poly(vec![3.0, 5.0, -2.0]));
        assert_eq!(p.deriv(), Poly(vec![5.0, -4.0]));
        assert_eq!(p.eval(2.0), 3.0 + 10.0 - 8.0);
        assert_eq!(p.sub(&p), Poly(vec![0.0, 0.0, 0.0]));
    }

    #[test]
    fn finds_every_root_of_a_sextic() {
        let want = [0.1, 0.35, 0.9, 1.2, 2.0, 2.9];
        let got = from_roots(&want).real_roots_in(0.0, 3.0);
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-9, "{g} vs {w}");
        }
    }

    #[test]
    fn double_root_and_interval_ends() {
        // (t − 1)² (t − 3): double root at 1, simple root at the upper end.
        let got = from_roots(&[1.0, 1.0, 3.0]).real_roots_in(0.0, 3.0);
        assert!(got.iter().any(|r| (r - 1.0).abs() < 1e-6), "{got:?}");
        assert!(got.iter().any(|r| (r - 3.0).abs() < 1e-12), "{got:?}");
        // t² + 1 has no real root.
        assert!(
            Poly(vec![1.0, 0.0, 1.0])
                .real_roots_in(-5.0, 5.0)
                .is_empty()
        );
        // A root outside the interval is not reported.
        assert!(Poly(vec![-4.0, 1.0]).real_roots_in(0.0, 3.0).is_empty());
        assert!(Poly(vec![0.0, 0.0]).real_roots_in(0.0, 3.0).is_empty());
    }
}
