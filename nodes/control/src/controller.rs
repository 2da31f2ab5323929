//! Both controllers together: one `step` from the AV's state and surroundings to its
//! acceleration and steering command (what the simulator and the controller node call).

use riskmerge_dynamics::bicycle::BicycleState;
use riskmerge_dynamics::idm::Leader;
use serde::Serialize;

use crate::config::{ConfigError, ControllerConfig};
use crate::idm::{IdmController, IdmInput, IdmOutput};
use crate::mpc::{LateralMpc, MpcInput, MpcOutput};

/// Inputs of one control step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// The AV's state (road frame).
    pub state: BicycleState,
    /// The vehicle ahead that IDM follows (in the target lane during a merge or lane change).
    pub front: Option<Leader>,
    /// Distance from the AV's front bumper to the end of its lane, if that lane ends.
    pub lane_end_distance: Option<f64>,
    /// Lateral target: own lane centerline (lane keeping) or target lane centerline (m).
    pub y_ref: f64,
}

/// Result of one control step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ControlOutput {
    /// Acceleration command (m/s²).
    pub accel: f64,
    /// Steering command (rad).
    pub steering: f64,
    /// The longitudinal controller's outcome.
    pub idm: IdmOutput,
    /// The lateral controller's outcome.
    pub mpc: MpcOutput,
}

/// IDM + MPC with the MPC's warm-start state.
#[derive(Debug)]
pub struct Controller {
    idm: IdmController,
    mpc: LateralMpc,
}

impl Controller {
    /// Both controllers from one configuration (validated).
    pub fn new(cfg: &ControllerConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            idm: IdmController::new(cfg.idm)?,
            mpc: LateralMpc::new(cfg.mpc, cfg.vehicle)?,
        })
    }

    /// The lateral controller (for its planned steering and prediction).
    pub fn mpc(&self) -> &LateralMpc {
        &self.mpc
    }

    /// Forgets the MPC's warm start; `steering` is the steering now applied.
    pub fn reset(&mut self, steering: f64) {
        self.mpc.reset(steering);
    }

    /// One step: IDM first, then the MPC with the IDM acceleration over its horizon.
    pub fn step(&mut self, input: &ControlInput) -> ControlOutput {
        let s = input.state;
        let idm = self.idm.step(&IdmInput {
            speed: s.v,
            front: input.front,
            lane_end_distance: input.lane_end_distance,
        });
        let mpc = self.mpc.step(&MpcInput {
            x: s.x,
            y: s.y,
            psi: s.psi,
            v: s.v,
            accel: idm.accel,
            y_ref: input.y_ref,
        });
        ControlOutput {
            accel: idm.accel,
            steering: mpc.steering,
            idm,
            mpc,
        }
    }
}
