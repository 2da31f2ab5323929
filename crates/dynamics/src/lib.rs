//! Vehicle models shared by the traffic simulator and the AV's controllers.
//!
//! - [`idm`]: the Intelligent Driver Model (METHOD.md §5, Eq. 3-12/3-13) and a ballistic
//!   integrator that never drives a speed below zero.
//! - [`bicycle`]: the kinematic bicycle model (METHOD.md §6, Kong et al. 2015) with RK4
//!   integration.
//! - [`footprint`]: vehicle footprints as oriented rectangles and their overlap test
//!   (collision detection, METHOD.md §9).
//!
//! Everything here is pure and deterministic: no clocks, no randomness, no I/O.
#![warn(missing_docs)]

pub mod bicycle;
pub mod footprint;
pub mod idm;

/// METHOD.md §8: the AV's lowest acceleration, −4.6 ≤ a_AV ≤ 4 m/s² (m/s²). The default of
/// the planner's lane-change optimisation bound and of the controller's override clamp.
pub const AV_ACCEL_MIN_MPS2: f64 = -4.6;
/// METHOD.md §8: the AV's highest acceleration (m/s²); see [`AV_ACCEL_MIN_MPS2`].
pub const AV_ACCEL_MAX_MPS2: f64 = 4.0;
