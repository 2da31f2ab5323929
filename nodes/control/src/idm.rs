//! Longitudinal controller: the Intelligent Driver Model (METHOD §5) against the front vehicle
//! and, in a lane that ends, against a virtual standstill vehicle at the lane end.
//!
//! The virtual vehicle stands `s0 − lane_end_stop_margin` beyond the lane end (before it when
//! the margin exceeds s0, as shipped), so IDM's
//! standstill gap s0 to it leaves the AV's front bumper `lane_end_stop_margin` before the end:
//! an AV that never merges decelerates and stops just before the end of the merge lane. With a
//! front vehicle as well, the smaller of the two accelerations is applied (the more restrictive
//! leader). The command is clamped to `[−max_decel, a_max]`; non-finite input gives the
//! `invalid_input_decel` braking and the [`IdmStatus::InvalidInput`] status.

use riskmerge_dynamics::idm::{IdmParams, Leader};
use serde::Serialize;

use crate::config::{ConfigError, IdmConfig};

/// Inputs of one IDM step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdmInput {
    /// Own speed (m/s); negative values are treated as 0.
    pub speed: f64,
    /// The vehicle ahead in the own lane (bumper-to-bumper gap, its speed), if any.
    pub front: Option<Leader>,
    /// Distance from the own front bumper to the end of the own lane (m), when the lane ends
    /// (the merge lane); None on a through lane.
    pub lane_end_distance: Option<f64>,
}

/// What limited the acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum IdmLimit {
    /// No leader: free-road acceleration.
    FreeRoad,
    /// The front vehicle.
    FrontVehicle,
    /// The virtual standstill vehicle at the lane end.
    LaneEnd,
}

/// Outcome of one IDM step (a status, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum IdmStatus {
    /// The IDM acceleration, within the limits.
    Nominal,
    /// The IDM acceleration was outside `[−max_decel, a_max]` and was clamped.
    Clamped,
    /// A non-finite input: `−invalid_input_decel` commanded.
    InvalidInput,
}

/// Result of one IDM step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IdmOutput {
    /// Commanded acceleration (m/s²), finite and within `[−max_decel, a_max]`.
    pub accel: f64,
    /// Outcome.
    pub status: IdmStatus,
    /// What limited it.
    pub limit: IdmLimit,
}

/// The IDM controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdmController {
    cfg: IdmConfig,
    params: IdmParams,
}

impl IdmController {
    /// A controller with `cfg` (validated).
    pub fn new(cfg: IdmConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg,
            params: cfg.params(),
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &IdmConfig {
        &self.cfg
    }

    /// The virtual standstill leader for a lane ending `distance` ahead of the front bumper.
    pub fn lane_end_leader(&self, distance: f64) -> Leader {
        Leader {
            gap: distance + self.cfg.s0 - self.cfg.lane_end_stop_margin,
            speed: 0.0,
        }
    }

    /// One step.
    pub fn step(&self, input: &IdmInput) -> IdmOutput {
        let front_ok = input
            .front
            .is_none_or(|l| l.gap.is_finite() && l.speed.is_finite());
        let end_ok = input.lane_end_distance.is_none_or(f64::is_finite);
        if !(input.speed.is_finite() && front_ok && end_ok) {
            return IdmOutput {
                accel: -self.cfg.invalid_input_decel,
                status: IdmStatus::InvalidInput,
                limit: IdmLimit::FreeRoad,
            };
        }
        let v = input.speed.max(0.0);
        let mut accel = self.params.accel(v, None);
        let mut limit = IdmLimit::FreeRoad;
        if let Some(front) = input.front {
            let a = self.params.accel(
                v,
                Some(Leader {
                    gap: front.gap,
                    speed: front.speed.max(0.0),
                }),
            );
            if a < accel {
                accel = a;
                limit = IdmLimit::FrontVehicle;
            }
        }
        if let Some(d) = input.lane_end_distance {
            let a = self.params.accel(v, Some(self.lane_end_leader(d)));
            if a < accel {
                accel = a;
                limit = IdmLimit::LaneEnd;
            }
        }
        // IdmParams::accel is finite for finite input; the guard keeps the promise regardless.
        if !accel.is_finite() {
            accel = -self.cfg.max_decel;
        }
        let clamped = accel.clamp(-self.cfg.max_decel, self.cfg.a_max);
        let status = if clamped == accel {
            IdmStatus::Nominal
        } else {
            IdmStatus::Clamped
        };
        IdmOutput {
            accel: clamped,
            status,
            limit,
        }
    }
}
