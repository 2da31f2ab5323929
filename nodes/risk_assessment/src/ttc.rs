//! Time to collision with relative acceleration (METHOD §1, Eq. 3-2 to 3-4, Table 3.1),
//! the conflict indicator, risk status and the lane-change event risk.

/// Relative accelerations with |a| below this (m/s²) are treated as zero.
pub const ACCEL_EPSILON: f64 = 1e-9;

/// Which case of Table 3.1 (plus the overlap and zero-acceleration cases) gave the TTC.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TtcCase {
    /// `D <= 0`: the vehicles overlap; TTC = 0.
    Overlap,
    /// `a ≈ 0`, `V > 0`: TTC = D / V.
    ConstantClosing,
    /// `a ≈ 0`, `V <= 0`: never; TTC = ∞.
    ConstantOpening,
    /// `V² + 2aD < 0`: no real root; TTC = ∞.
    NoRealRoot,
    /// `t1 <= 0` and `t2 <= 0`: TTC = ∞.
    BothRootsNonPositive,
    /// only `t1 > 0`: TTC = t1 (unreachable for D > 0, kept as in the table).
    OnlyT1,
    /// only `t2 > 0`: TTC = t2.
    OnlyT2,
    /// both roots positive: TTC = min(t1, t2).
    BothPositive,
}

/// The TTC of a follower and its leader: the smallest positive root of
/// `½·a·t² + V·t − D = 0` with `gap` = D (bumper to bumper, m), `closing_speed` =
/// `v_follower − v_leader` (m/s) and `closing_accel` = `a_follower − a_leader` (m/s²).
/// Returns `f64::INFINITY` when they never meet and 0 for an overlap (`D <= 0`).
/// NaN input gives NaN.
pub fn ttc(gap: f64, closing_speed: f64, closing_accel: f64) -> f64 {
    ttc_case(gap, closing_speed, closing_accel, ACCEL_EPSILON).0
}

/// [`ttc`] with an explicit acceleration epsilon, also returning the case that applied.
pub fn ttc_case(gap: f64, v: f64, a: f64, accel_epsilon: f64) -> (f64, TtcCase) {
    if gap.is_nan() || v.is_nan() || a.is_nan() {
        return (f64::NAN, TtcCase::NoRealRoot);
    }
    if gap <= 0.0 {
        return (0.0, TtcCase::Overlap);
    }
    if gap == f64::INFINITY {
        // No leader at all: they never meet, whatever the motion.
        return (f64::INFINITY, TtcCase::NoRealRoot);
    }
    if a.abs() < accel_epsilon {
        return if v > 0.0 {
            (gap / v, TtcCase::ConstantClosing)
        } else {
            (f64::INFINITY, TtcCase::ConstantOpening)
        };
    }
    let disc = v * v + 2.0 * a * gap;
    if disc < 0.0 {
        return (f64::INFINITY, TtcCase::NoRealRoot);
    }
    let (t1, t2) = roots(gap, v, a, disc.sqrt());
    select_root(t1, t2)
}

/// `t1 = (−V − √disc)/a`, `t2 = (−V + √disc)/a`, computed without cancellation (one
/// root directly, the other from the product `t1·t2 = −2D/a`).
fn roots(gap: f64, v: f64, a: f64, sq: f64) -> (f64, f64) {
    if v >= 0.0 {
        // −V − √ does not cancel; V + √ > 0 since D > 0 and a ≠ 0.
        let t1 = (-v - sq) / a;
        let t2 = 2.0 * gap / (v + sq);
        (t1, t2)
    } else {
        let t2 = (-v + sq) / a;
        let t1 = -2.0 * gap / (-v + sq);
        (t1, t2)
    }
}

/// Table 3.1's choice among the two roots.
pub fn select_root(t1: f64, t2: f64) -> (f64, TtcCase) {
    match (t1 > 0.0, t2 > 0.0) {
        (false, false) => (f64::INFINITY, TtcCase::BothRootsNonPositive),
        (true, false) => (t1, TtcCase::OnlyT1),
        (false, true) => (t2, TtcCase::OnlyT2),
        (true, true) => (t1.min(t2), TtcCase::BothPositive),
    }
}

/// Conflict indicator (Eq. 3-1, 3-18): `true` (1) unless TTC > τ. A NaN TTC counts as a
/// conflict (the cautious reading).
pub fn conflict(ttc: f64, tau: f64) -> bool {
    // NaN compares as neither greater nor smaller: it is a conflict.
    ttc.partial_cmp(&tau) != Some(std::cmp::Ordering::Greater)
}

/// Risk status (Eq. 3-5, 3-19): risky (1) if any of the conflicts is 1.
pub fn risk_status(conflicts: impl IntoIterator<Item = bool>) -> bool {
    conflicts.into_iter().any(|c| c)
}

/// Lane-change event risk (Eq. 3-20): risky if the sum of the per-step risk statuses
/// over the maneuver window is > 0.
pub fn event_risk(statuses: impl IntoIterator<Item = bool>) -> bool {
    statuses.into_iter().any(|s| s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(d: f64, v: f64, a: f64) -> (f64, TtcCase) {
        ttc_case(d, v, a, ACCEL_EPSILON)
    }

    fn close(x: f64, y: f64) -> bool {
        (x - y).abs() <= 1e-12 * y.abs().max(1.0)
    }

    #[test]
    fn overlap() {
        assert_eq!(case(0.0, 5.0, 1.0), (0.0, TtcCase::Overlap));
        assert_eq!(case(-2.0, -5.0, 0.0), (0.0, TtcCase::Overlap));
    }

    #[test]
    fn constant_speed() {
        // 10 m closed at 5 m/s: 2 s.
        assert_eq!(case(10.0, 5.0, 0.0), (2.0, TtcCase::ConstantClosing));
        assert_eq!(case(10.0, 5.0, 1e-12), (2.0, TtcCase::ConstantClosing));
        assert_eq!(
            case(10.0, 0.0, 0.0),
            (f64::INFINITY, TtcCase::ConstantOpening)
        );
        assert_eq!(
            case(10.0, -1.0, 0.0),
            (f64::INFINITY, TtcCase::ConstantOpening)
        );
    }

    #[test]
    fn no_real_root() {
        // V = −1, a = −1, D = 10: V² + 2aD = 1 − 20 < 0.
        assert_eq!(case(10.0, -1.0, -1.0), (f64::INFINITY, TtcCase::NoRealRoot));
    }

    #[test]
    fn both_roots_non_positive() {
        // V = −10, a = −1, D = 10: roots (10 ∓ √80)/(−1) = −1.06, −18.9.
        assert_eq!(
            case(10.0, -10.0, -1.0),
            (f64::INFINITY, TtcCase::BothRootsNonPositive)
        );
    }

    #[test]
    fn only_t2_positive() {
        // V = 0, a = 2, D = 9: t² = 9 → 3 s.
        let (t, c) = case(9.0, 0.0, 2.0);
        assert_eq!(c, TtcCase::OnlyT2);
        assert!(close(t, 3.0), "{t}");
        // V = 5, a = 2, D = 12: t² + 5t − 12 = 0 → (√73 − 5)/2.
        let (t, c) = case(12.0, 5.0, 2.0);
        assert_eq!(c, TtcCase::OnlyT2);
        assert!(close(t, (73.0_f64.sqrt() - 5.0) / 2.0), "{t}");
        // Opening but accelerating towards: V = −2, a = 4, D = 6: 2t² − 2t − 6 = 0 →
        // t = (1 + √13)/2.
        let (t, c) = case(6.0, -2.0, 4.0);
        assert_eq!(c, TtcCase::OnlyT2);
        assert!(close(t, (1.0 + 13.0_f64.sqrt()) / 2.0), "{t}");
    }

    #[test]
    fn both_positive_takes_the_smaller() {
        // V = 5, a = −2, D = 4: −t² + 5t − 4 = 0 → t = 1, 4.
        let (t, c) = case(4.0, 5.0, -2.0);
        assert_eq!(c, TtcCase::BothPositive);
        assert!(close(t, 1.0), "{t}");
        // Double root: V = 4, a = −2, D = 4: −t² + 4t − 4 = 0 → t = 2.
        let (t, c) = case(4.0, 4.0, -2.0);
        assert_eq!(c, TtcCase::BothPositive);
        assert!(close(t, 2.0), "{t}");
    }

    #[test]
    fn root_selection_table() {
        assert_eq!(
            select_root(-1.0, -2.0),
            (f64::INFINITY, TtcCase::BothRootsNonPositive)
        );
        assert_eq!(
            select_root(0.0, 0.0),
            (f64::INFINITY, TtcCase::BothRootsNonPositive)
        );
        assert_eq!(select_root(1.5, -2.0), (1.5, TtcCase::OnlyT1));
        assert_eq!(select_root(1.5, 0.0), (1.5, TtcCase::OnlyT1));
        assert_eq!(select_root(-1.0, 2.5), (2.5, TtcCase::OnlyT2));
        assert_eq!(select_root(4.0, 1.0), (1.0, TtcCase::BothPositive));
    }

    #[test]
    fn small_acceleration_is_continuous_with_constant_speed() {
        // a tiny but above epsilon: the stable root formula gives ≈ D/V, not noise.
        let t = ttc(10.0, 5.0, 1e-8);
        assert!((t - 2.0).abs() < 1e-8, "{t}");
    }

    #[test]
    fn nan_and_infinite_gap() {
        assert!(ttc(f64::NAN, 1.0, 0.0).is_nan());
        assert_eq!(ttc(f64::INFINITY, 5.0, 0.0), f64::INFINITY);
        assert_eq!(ttc(f64::INFINITY, 5.0, 2.0), f64::INFINITY);
    }

    #[test]
    fn conflict_and_status() {
        assert!(conflict(1.9, 2.0));
        assert!(conflict(2.0, 2.0), "TTC > τ is needed for no conflict");
        assert!(!conflict(2.1, 2.0));
        assert!(!conflict(f64::INFINITY, 3.0));
        assert!(conflict(f64::NAN, 3.0));
        assert!(!risk_status([false, false]));
        assert!(risk_status([false, true, false, false]));
        assert!(!event_risk([false; 5]));
        assert!(event_risk([false, false, true]));
        assert!(!event_risk([]));
    }
}
