//! IDM and MPC (Clarabel) controllers: the pure logic of the controller node.
//!
//! The problem (METHOD §5, §6): command the AV's longitudinal acceleration and steering
//! angle on a straight freeway.
//!
//! - **Longitudinal**: the Intelligent Driver Model ([`idm`]) against the front vehicle and,
//!   in a lane that ends (the merge lane), against a virtual standstill vehicle at the lane
//!   end, so that an AV that never merges stops just before the end. The output is clamped to
//!   `[−max_decel, a_max]` and is finite for every input. Beside a merge lane, a defensive
//!   speed limit ([`cut_in`], **[choice]**) for a vehicle ahead there that may pull out.
//! - **Lateral**: a model predictive controller ([`mpc`]) on the kinematic bicycle model,
//!   horizon 50 × 0.02 s, cost Σ w1(y−y_ref)² + w2(Δψ)² + w3(Δδ)² (1/10/10), |δ| ≤ 0.25 rad.
//!   Each control step linearises the model about the predicted trajectory and solves the QP
//!   (SQP iterations if needed). The QP is solved exactly by a Riccati recursion when the
//!   steering bound turns out inactive (then that solution is the constrained optimum), and by
//!   Clarabel on the sparse formulation otherwise.
//!
//! **Lane keeping uses the same MPC at every step** (y_ref = own lane centerline), as METHOD §6
//! says: with the bound inactive in lane keeping the exact path costs microseconds, so a lighter
//! controller would save nothing, and one controller means no switching transient between
//! lane keeping and the start of a merge or lane change.
//!
//! - **The node's stage** ([`stage`]): `Surroundings` + `PlannerState` + `now` → the
//!   `AckermannDriveStamped` command, with the fail-safe policies (planner silent, implausible
//!   or non-finite input, perception silent); the DDS node and the in-process runner call it.
//!
//! Nothing here reads a clock: each controller is a struct with `step(&input) -> output`
//! (the stage is given `now`); solver outcomes are statuses, never errors.
#![warn(missing_docs)]

pub mod config;
pub mod cut_in;
pub mod idm;
pub mod metrics;
pub mod mpc;
pub mod stage;

pub use config::{
    ConfigError, ControllerConfig, FailSafeConfig, IdmConfig, MpcConfig, VehicleConfig,
};
pub use cut_in::CutInConfig;
pub use idm::{IdmController, IdmInput, IdmLimit, IdmOutput, IdmStatus};
pub use mpc::{LateralMpc, MpcInput, MpcOutput, MpcStats, MpcStatus};
pub use riskmerge_dynamics::idm::Leader;
pub use stage::{ControlStep, ControllerStage, Fallback};
