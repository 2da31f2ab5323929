//! Typed configuration of the controller node (`config/controller.param.yaml`,
//! `controller: ros__parameters: {vehicle, idm, mpc, cut_in, fail_safe}`), with METHOD §5/§6
//! defaults.

use riskmerge_dynamics::bicycle::BicycleParams;
use riskmerge_dynamics::idm::IdmParams;
use riskmerge_params::{Checker, NodeConfig};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::cut_in::CutInConfig;
use thiserror::Error;

/// A configuration value outside its allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// `field` = `value` violates `expected`.
    #[error("controller config: {field} = {value} is invalid (expected {expected})")]
    OutOfRange {
        /// Dotted parameter name, e.g. `mpc.dt`.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        expected: &'static str,
    },
}

pub(crate) fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), ConfigError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            field,
            value,
            expected,
        })
    }
}

/// The controlled vehicle's geometry: the dynamics crate's [`BicycleParams`] (METHOD §6
/// **\[choice\]** defaults l_f = l_r = 1.4 m, 5 m × 2 m).
pub type VehicleConfig = BicycleParams;

/// IDM controller parameters (METHOD §5) and output limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct IdmConfig {
    /// Desired speed v0 (m/s): the 105 km/h limit.
    pub v0: f64,
    /// Minimum gap s0 (m).
    pub s0: f64,
    /// Time headway T (s).
    pub time_headway: f64,
    /// Maximum acceleration a (m/s²); also the upper output clamp.
    pub a_max: f64,
    /// Comfortable deceleration b (m/s², positive).
    pub b_comf: f64,
    /// Acceleration exponent δ.
    pub delta: f64,
    /// Physical braking limit (m/s², positive): the lower output clamp.
    pub max_decel: f64,
    /// Deceleration commanded when an input is non-finite (m/s², positive).
    pub invalid_input_decel: f64,
    /// Where the AV stops before the end of a lane that ends (m): the virtual standstill
    /// vehicle is placed so that IDM's standstill gap s0 ends this far before the lane end.
    pub lane_end_stop_margin: f64,
}

impl Default for IdmConfig {
    fn default() -> Self {
        let p = IdmParams::default();
        Self {
            v0: p.v0,
            s0: p.s0,
            time_headway: p.time_headway,
            a_max: p.a_max,
            b_comf: p.b_comf,
            delta: p.delta,
            max_decel: 8.0,
            invalid_input_decel: p.b_comf,
            lane_end_stop_margin: 12.0,
        }
    }
}

impl IdmConfig {
    /// The IDM model parameters.
    pub fn params(&self) -> IdmParams {
        IdmParams {
            v0: self.v0,
            s0: self.s0,
            time_headway: self.time_headway,
            a_max: self.a_max,
            b_comf: self.b_comf,
            delta: self.delta,
        }
    }
}

/// Lateral MPC parameters (METHOD §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct MpcConfig {
    /// Horizon length N (steps).
    pub horizon_steps: usize,
    /// Step length (s).
    pub dt: f64,
    /// w1, cross-track error weight.
    pub w_cross_track: f64,
    /// w2, heading change weight.
    pub w_heading_rate: f64,
    /// w3, steering change weight.
    pub w_steering_rate: f64,
    /// Steering bound |δ| ≤ max_steering (rad).
    pub max_steering: f64,
    /// SQP iterations (re-linearisations) per control step, at least 1.
    pub max_sqp_iterations: u32,
    /// SQP convergence: max |Δu| between iterations (rad).
    pub sqp_tolerance: f64,
    /// Clarabel gap and feasibility tolerance (absolute and relative).
    pub solver_tolerance: f64,
    /// Clarabel iteration limit.
    pub solver_max_iterations: u32,
    /// Linearise about the previous solution shifted by one step (true) or about holding the
    /// previous steering (false).
    pub warm_start: bool,
    /// Input-delay compensation (**[choice]**, not in METHOD §6): a command acts this many
    /// steps after the stamp of the `Surroundings` it was computed from, so the MPC starts
    /// from the state predicted that far ahead with the commands already sent (the model of
    /// the MPC). 0: none, as in-process and in lockstep, where the simulator applies each
    /// command from its own step. The controller node in real time adds one step (the clock's
    /// zero-order hold: a command computed from the Surroundings of t acts from the next step
    /// on); a vehicle's actuator delay goes here.
    pub input_delay_steps: u32,
}

impl Default for MpcConfig {
    fn default() -> Self {
        Self {
            horizon_steps: 50,
            dt: 0.02,
            w_cross_track: 1.0,
            w_heading_rate: 10.0,
            w_steering_rate: 10.0,
            max_steering: 0.25,
            max_sqp_iterations: 2,
            sqp_tolerance: 1e-4,
            solver_tolerance: 1e-6,
            solver_max_iterations: 50,
            warm_start: true,
            input_delay_steps: 0,
        }
    }
}

/// What the controller does on missing or stale input ([`crate::stage`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FailSafeConfig {
    /// A planner state older than this at the node's clock is stale, and so are the
    /// surroundings in real time when none came for this long (s, node clock).
    pub planner_timeout_s: f64,
    /// Deceleration of the safe state and of the hold command (m/s², positive;
    /// comfortable braking).
    pub safe_decel_mps2: f64,
    /// Real time: a `Surroundings` older than this at the node's clock when the controller
    /// acts (s; a late perception) is not steered by: the stale hold instead.
    pub surroundings_timeout_s: f64,
    /// The stale hold's deceleration (m/s², positive; firmer than `safe_decel_mps2`: the
    /// AV is blind, straight wheels).
    pub stale_decel_mps2: f64,
}

impl Default for FailSafeConfig {
    fn default() -> Self {
        FailSafeConfig {
            planner_timeout_s: 0.1,
            safe_decel_mps2: 1.7,
            surroundings_timeout_s: 0.3,
            stale_decel_mps2: 3.0,
        }
    }
}

impl FailSafeConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let t = self.planner_timeout_s;
        check("fail_safe.planner_timeout_s", t, t > 0.0, "> 0 s")?;
        let d = self.safe_decel_mps2;
        check(
            "fail_safe.safe_decel_mps2",
            d,
            (0.1..=9.0).contains(&d),
            "in [0.1, 9] m/s²",
        )?;
        let t = self.surroundings_timeout_s;
        check("fail_safe.surroundings_timeout_s", t, t > 0.0, "> 0 s")?;
        let d = self.stale_decel_mps2;
        check(
            "fail_safe.stale_decel_mps2",
            d,
            (0.1..=9.0).contains(&d),
            "in [0.1, 9] m/s²",
        )
    }
}

/// Bounds on what the controller takes from `/planner/state` ([`crate::stage`]): the
/// acceleration override is clamped into `[accel_min_mps2, accel_max_mps2]` (METHOD §8's
/// AV acceleration bounds, −4.6 ≤ a_AV ≤ 4 m/s²), whoever published it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerLimits {
    /// Lowest acceleration override applied (m/s², negative: braking).
    pub accel_min_mps2: f64,
    /// Highest acceleration override applied (m/s²).
    pub accel_max_mps2: f64,
}

impl Default for PlannerLimits {
    fn default() -> Self {
        PlannerLimits {
            accel_min_mps2: riskmerge_dynamics::AV_ACCEL_MIN_MPS2,
            accel_max_mps2: riskmerge_dynamics::AV_ACCEL_MAX_MPS2,
        }
    }
}

impl PlannerLimits {
    /// Checks every field (the safe state's braking `safe_decel_mps2` must lie inside).
    pub fn validate(&self, safe_decel_mps2: f64) -> Result<(), ConfigError> {
        let (lo, hi) = (self.accel_min_mps2, self.accel_max_mps2);
        check(
            "planner_limits.accel_min_mps2",
            lo,
            (-20.0..=-safe_decel_mps2).contains(&lo),
            "in [-20, -fail_safe.safe_decel_mps2] m/s²",
        )?;
        check(
            "planner_limits.accel_max_mps2",
            hi,
            (0.0..=20.0).contains(&hi),
            "in [0, 20] m/s²",
        )
    }
}

/// The whole controller configuration.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// Vehicle geometry.
    pub vehicle: VehicleConfig,
    /// Longitudinal controller.
    pub idm: IdmConfig,
    /// Lateral controller.
    pub mpc: MpcConfig,
    /// Defensive speed next to a merge lane ([`crate::cut_in`]).
    pub cut_in: CutInConfig,
    /// Missing or stale input ([`crate::stage`]).
    pub fail_safe: FailSafeConfig,
    /// Bounds on the planner's acceleration override ([`crate::stage`]).
    pub planner_limits: PlannerLimits,
}

/// Checks every field of the vehicle geometry.
pub fn validate_vehicle(v: &VehicleConfig) -> Result<(), ConfigError> {
    check("vehicle.lf", v.lf, v.lf > 0.0, "> 0 m")?;
    check("vehicle.lr", v.lr, v.lr > 0.0, "> 0 m")?;
    check("vehicle.length", v.length, v.length > 0.0, "> 0 m")?;
    check("vehicle.width", v.width, v.width > 0.0, "> 0 m")
}

impl IdmConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check("idm.v0", self.v0, self.v0 > 0.0, "> 0 m/s")?;
        check("idm.s0", self.s0, self.s0 >= 0.0, ">= 0 m")?;
        check(
            "idm.time_headway",
            self.time_headway,
            self.time_headway >= 0.0,
            ">= 0 s",
        )?;
        check("idm.a_max", self.a_max, self.a_max > 0.0, "> 0 m/s²")?;
        check("idm.b_comf", self.b_comf, self.b_comf > 0.0, "> 0 m/s²")?;
        check("idm.delta", self.delta, self.delta > 0.0, "> 0")?;
        check(
            "idm.max_decel",
            self.max_decel,
            self.max_decel >= self.b_comf,
            ">= idm.b_comf",
        )?;
        let d = self.invalid_input_decel;
        check(
            "idm.invalid_input_decel",
            d,
            d > 0.0 && d <= self.max_decel,
            "in (0, idm.max_decel]",
        )?;
        let m = self.lane_end_stop_margin;
        check("idm.lane_end_stop_margin", m, m >= 0.0, ">= 0")
    }
}

impl MpcConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let n = self.horizon_steps as f64;
        check(
            "mpc.horizon_steps",
            n,
            (1.0..=1000.0).contains(&n),
            "in [1, 1000]",
        )?;
        check(
            "mpc.dt",
            self.dt,
            self.dt > 0.0 && self.dt <= 1.0,
            "in (0, 1] s",
        )?;
        check(
            "mpc.w_cross_track",
            self.w_cross_track,
            self.w_cross_track >= 0.0,
            ">= 0",
        )?;
        check(
            "mpc.w_heading_rate",
            self.w_heading_rate,
            self.w_heading_rate >= 0.0,
            ">= 0",
        )?;
        check(
            "mpc.w_steering_rate",
            self.w_steering_rate,
            self.w_steering_rate > 0.0,
            "> 0",
        )?;
        let s = self.max_steering;
        check("mpc.max_steering", s, s > 0.0 && s < 1.5, "in (0, 1.5) rad")?;
        let it = f64::from(self.max_sqp_iterations);
        check("mpc.max_sqp_iterations", it, it >= 1.0, ">= 1")?;
        check(
            "mpc.sqp_tolerance",
            self.sqp_tolerance,
            self.sqp_tolerance > 0.0,
            "> 0 rad",
        )?;
        let t = self.solver_tolerance;
        check("mpc.solver_tolerance", t, t > 0.0 && t < 1.0, "in (0, 1)")?;
        let mi = f64::from(self.solver_max_iterations);
        check("mpc.solver_max_iterations", mi, mi >= 1.0, ">= 1")?;
        let d = f64::from(self.input_delay_steps);
        check(
            "mpc.input_delay_steps",
            d,
            d <= self.horizon_steps as f64,
            "<= mpc.horizon_steps",
        )
    }
}

impl ControllerConfig {
    /// Checks every section.
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate_vehicle(&self.vehicle)?;
        self.idm.validate()?;
        self.mpc.validate()?;
        self.cut_in.validate(self.idm.max_decel)?;
        self.fail_safe.validate()?;
        self.planner_limits.validate(self.fail_safe.safe_decel_mps2)
    }
}

impl NodeConfig for ControllerConfig {
    const NODE_NAME: &'static str = "controller";

    fn validate(&self, check: &mut Checker) {
        if let Err(ConfigError::OutOfRange {
            field,
            value,
            expected,
        }) = ControllerConfig::validate(self)
        {
            check.rule(field, value, false, expected);
        }
    }
}
