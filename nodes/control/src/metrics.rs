//! Tracking and smoothness figures of a closed-loop lateral manoeuvre (cross-track error,
//! settling, overshoot, steering increments).

use serde::Serialize;

/// Figures of one lateral manoeuvre towards a constant target `y_ref`, from samples at a fixed
/// step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LateralMetrics {
    /// First time after which |y − y_ref| stays within the settling band (s); None if never.
    pub settling_time: Option<f64>,
    /// The settling band (m).
    pub settling_band: f64,
    /// Largest excursion beyond the target in the direction of travel (m, ≥ 0).
    pub max_overshoot: f64,
    /// RMS cross-track error |y − y_ref| over the whole run (m).
    pub rms_cross_track: f64,
    /// RMS cross-track error after settling (m); None if never settled.
    pub rms_cross_track_settled: Option<f64>,
    /// Largest |δ_k − δ_{k−1}| (rad per step), δ_{−1} = 0.
    pub max_steering_step: f64,
    /// RMS of δ_k − δ_{k−1} (rad per step).
    pub rms_steering_step: f64,
    /// Largest |δ| (rad).
    pub max_steering: f64,
}

impl LateralMetrics {
    /// Computes the figures from lateral positions `y` (after each step), steering commands
    /// `steering` (one per step), the step `dt`, the start `y0` and the target `y_ref`.
    /// Empty input gives zeros and no settling time.
    pub fn compute(y: &[f64], steering: &[f64], dt: f64, y0: f64, y_ref: f64, band: f64) -> Self {
        let dir = (y_ref - y0).signum();
        let err: Vec<f64> = y.iter().map(|v| v - y_ref).collect();
        let last_out = err.iter().rposition(|e| e.abs() > band);
        let settled_from = match last_out {
            None => Some(0),
            Some(i) if i + 1 < err.len() => Some(i + 1),
            Some(_) => None,
        };
        let rms = |xs: &[f64]| {
            if xs.is_empty() {
                0.0
            } else {
                (xs.iter().map(|e| e * e).sum::<f64>() / xs.len() as f64).sqrt()
            }
        };
        let mut prev = 0.0;
        let steps: Vec<f64> = steering
            .iter()
            .map(|&d| {
                let s = d - prev;
                prev = d;
                s
            })
            .collect();
        Self {
            settling_time: settled_from.map(|i| (i + 1) as f64 * dt),
            settling_band: band,
            max_overshoot: err.iter().map(|e| (e * dir).max(0.0)).fold(0.0, f64::max),
            rms_cross_track: rms(&err),
            rms_cross_track_settled: settled_from.map(|i| rms(&err[i..])),
            max_steering_step: steps.iter().map(|s| s.abs()).fold(0.0, f64::max),
            rms_steering_step: rms(&steps),
            max_steering: steering.iter().map(|s| s.abs()).fold(0.0, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_example() {
        // target 1 from 0; samples after each 0.1 s step
        let y = [0.5, 1.2, 1.05, 1.0, 1.0];
        let d = [0.1, -0.1, 0.0, 0.0, 0.0];
        let m = LateralMetrics::compute(&y, &d, 0.1, 0.0, 1.0, 0.1);
        // last sample outside ±0.1 is index 1 (1.2) → settled from index 2 → t = 0.3 s
        assert!((m.settling_time.unwrap_or(f64::NAN) - 0.3).abs() < 1e-12);
        assert!((m.max_overshoot - 0.2).abs() < 1e-12);
        let rms = ((0.25 + 0.04 + 0.0025) / 5.0f64).sqrt();
        assert!((m.rms_cross_track - rms).abs() < 1e-12);
        // steps: 0.1, −0.2, 0.1, 0, 0
        assert!((m.max_steering_step - 0.2).abs() < 1e-12);
        assert!((m.rms_steering_step - (0.06f64 / 5.0).sqrt()).abs() < 1e-12);
    }
}
