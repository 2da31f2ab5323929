//! The evaluation metrics of METHOD.md §9 as pure functions on samples.
//!
//! - Gipps margin: `measured lead gap − S`, `S = v_AV·τ + v_AV²/(2·b_AV) − v_lead²/(2·b_lead)`
//!   (τ = 0.9 s, b_AV = 4.6, b_lead = 4.2 m/s²; [`riskmerge_risk_assessment::Gipps`]).
//! - TET/TIT: `Σ_k Σ_n 1[0 ≤ TTC ≤ τ]·Δk` and `Σ_k Σ_n (1/TTC − 1/τ)·Δk` over the same
//!   indicator ([`riskmerge_risk_assessment::SurrogateSafety`]; a TTC of exactly 0, an overlap, counts
//!   in TET and not in TIT, where 1/TTC is infinite — collisions are reported on their own).
//! - Lag acceleration: mean and the share of samples below −4.2 m/s².
//! - Target-lane speed change: `(mean after − mean before) / mean before · 100` (%).
//! - Percentiles by linear interpolation between order statistics (Hyndman–Fan type 7,
//!   numpy's default), for the critical gaps.

use riskmerge_risk_assessment::{SurrogateSafety, ttc};

/// Deceleration threshold of the lag-vehicle metric (m/s², as a negative acceleration).
pub const HARD_BRAKE_MPS2: f64 = -4.2;

/// TTC of a follower behind its leader (METHOD §1): closing speed and acceleration are
/// follower minus leader.
pub fn follower_ttc(
    gap: f64,
    v_follower: f64,
    a_follower: f64,
    v_leader: f64,
    a_leader: f64,
) -> f64 {
    ttc(gap, v_follower - v_leader, a_follower - a_leader)
}

/// TET and TIT of one run: τ and Δk of the scenario, and one [`SurrogateSafety::add_step`]
/// per evaluation instant k.
pub fn surrogate(tau: f64, dk: f64, steps: &[Vec<f64>]) -> (f64, f64) {
    let mut s = SurrogateSafety::new(tau, dk);
    for k in steps {
        s.add_step(k.iter().copied());
    }
    (s.tet, s.tit)
}

/// Arithmetic mean; `None` for no samples.
pub fn mean(xs: &[f64]) -> Option<f64> {
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

/// Smallest sample; `None` for none.
pub fn min(xs: &[f64]) -> Option<f64> {
    xs.iter().copied().reduce(f64::min)
}

/// Share of samples strictly below `threshold`; `None` for no samples.
pub fn share_below(xs: &[f64], threshold: f64) -> Option<f64> {
    (!xs.is_empty()).then(|| xs.iter().filter(|&&x| x < threshold).count() as f64 / xs.len() as f64)
}

/// Percent change of the mean from `before` to `after`; `None` when either is empty or
/// the mean before is 0.
pub fn change_pct(before: &[f64], after: &[f64]) -> Option<f64> {
    let (b, a) = (mean(before)?, mean(after)?);
    (b != 0.0).then(|| (a - b) / b * 100.0)
}

/// The `q`-quantile (0 ≤ q ≤ 1) of the samples by linear interpolation (type 7);
/// `None` for no samples. Non-finite samples are ignored.
pub fn percentile(samples: &[f64], q: f64) -> Option<f64> {
    let mut xs: Vec<f64> = samples.iter().copied().filter(|x| x.is_finite()).collect();
    if xs.is_empty() || !(0.0..=1.0).contains(&q) {
        return None;
    }
    xs.sort_by(f64::total_cmp);
    let h = (xs.len() - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    Some(xs[lo] + (h - lo as f64) * (xs[hi] - xs[lo]))
}

/// The empirical CDF as points `(x_i, i/n)` of the sorted samples.
pub fn ecdf(samples: &[f64]) -> Vec<(f64, f64)> {
    let mut xs: Vec<f64> = samples.iter().copied().filter(|x| x.is_finite()).collect();
    xs.sort_by(f64::total_cmp);
    let n = xs.len() as f64;
    xs.iter()
        .enumerate()
        .map(|(i, &x)| (x, (i + 1) as f64 / n))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_risk_assessment::Gipps;

    #[test]
    fn tet_tit_on_a_constructed_ttc_series() {
        // Merge settings τ = 2 s, Δk = 0.2 s; two vehicles over four instants.
        // k0: 1.0, 3.0   → TET 0.2, TIT (1 − 0.5)·0.2 = 0.1
        // k1: 0.5, ∞     → TET 0.2, TIT (2 − 0.5)·0.2 = 0.3
        // k2: 2.0, 0.25  → TET 0.4, TIT 0 + (4 − 0.5)·0.2 = 0.7
        // k3: 0.0, 4.0   → TET 0.2 (overlap counted), TIT 0
        let steps = vec![
            vec![1.0, 3.0],
            vec![0.5, f64::INFINITY],
            vec![2.0, 0.25],
            vec![0.0, 4.0],
        ];
        let (tet, tit) = surrogate(2.0, 0.2, &steps);
        assert!((tet - 1.0).abs() < 1e-12, "{tet}");
        assert!((tit - 1.1).abs() < 1e-12, "{tit}");
        // Lane-change settings τ = 3 s, Δk = 0.02 s: TTC 1.5 s for 50 instants:
        // TET = 50·0.02 = 1.0, TIT = 50·(1/1.5 − 1/3)·0.02 = 1/3.
        let steps = vec![vec![1.5]; 50];
        let (tet, tit) = surrogate(3.0, 0.02, &steps);
        assert!((tet - 1.0).abs() < 1e-12);
        assert!((tit - 1.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn follower_ttc_signs() {
        // Follower 25 m/s behind a 20 m/s leader, 10 m gap, no acceleration: 2 s.
        assert!((follower_ttc(10.0, 25.0, 0.0, 20.0, 0.0) - 2.0).abs() < 1e-12);
        // Opening: never.
        assert!(follower_ttc(10.0, 20.0, 0.0, 25.0, 0.0).is_infinite());
        // Leader braking at 2 m/s², same speed: t² = 10 → √10.
        assert!((follower_ttc(10.0, 20.0, 0.0, 20.0, -2.0) - 10f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn gipps_margin_by_hand() {
        let g = Gipps {
            tau: 0.9,
            b_av: 4.6,
            b_lead: 4.2,
        };
        // v_AV = 25, v_lead = 20: S = 22.5 + 625/9.2 − 400/8.4 = 22.5 + 67.934783 − 47.619048
        let s: f64 = 22.5 + 625.0 / 9.2 - 400.0 / 8.4;
        assert!((s - 42.815735).abs() < 1e-6);
        assert!((g.margin(30.0, 25.0, 20.0) - (30.0 - s)).abs() < 1e-12);
    }

    #[test]
    fn summaries_by_hand() {
        let xs = [-5.0, -4.2, -4.3, 1.0];
        assert_eq!(share_below(&xs, HARD_BRAKE_MPS2), Some(0.5));
        assert_eq!(mean(&xs), Some(-12.5 / 4.0));
        assert_eq!(min(&xs), Some(-5.0));
        assert_eq!(mean(&[]), None);
        assert_eq!(change_pct(&[20.0, 30.0], &[24.0]), Some(-4.0));
        assert_eq!(change_pct(&[], &[1.0]), None);
        // numpy.percentile([1, 2, 3, 4, 10], [50, 85]) = 3.0, 6.4
        let v = [4.0, 1.0, 10.0, 3.0, 2.0];
        assert_eq!(percentile(&v, 0.5), Some(3.0));
        assert!((percentile(&v, 0.85).unwrap() - 6.4).abs() < 1e-12);
        assert_eq!(percentile(&[7.0], 0.85), Some(7.0));
        assert_eq!(percentile(&[], 0.5), None);
        assert_eq!(ecdf(&[3.0, 1.0]), vec![(1.0, 0.5), (3.0, 1.0)]);
    }
}
