//! The controller node's per-cycle stage on wire messages: `Surroundings` + the latest
//! `PlannerState` + the node's `now` → `AckermannDriveStamped`, on the IDM ([`crate::idm`]),
//! the defensive cut-in limit ([`crate::cut_in`]) and the lateral MPC ([`crate::mpc`]).
//! The DDS `controller` node and the in-process experiment runner both call
//! [`ControllerStage::step`] (and, in real time, [`ControllerStage::silence`]), so both
//! behave the same on good, bad and stale input.
//!
//! Longitudinal (METHOD §5, §7, §8):
//! - the planner's acceleration override when it has one (lane-change stages 1 and 2);
//! - otherwise IDM against the leader in the planner's target lane: `front` when the AV is
//!   already in that lane, else `lead`; while the AV is still in another lane (a maneuver
//!   under way) the front vehicle of its current lane is respected too (the smaller
//!   acceleration wins) **\[choice\]**, so the AV never drives into a slower vehicle it has
//!   not left yet;
//! - in a lane that ends (`remaining_distance_valid`) and while the target lane is the
//!   current lane (merge States 1–2), IDM also follows the virtual standstill vehicle at
//!   the lane end;
//! - beside a merge lane, the defensive speed limit for the vehicle ahead in it
//!   (`Surroundings.merging`, [`crate::cut_in`], **\[choice\]**): the smallest
//!   acceleration wins.
//!
//! Lateral (METHOD §6): the MPC with `y = lane·w + cross_track_error`, `y_ref = target·w`
//! (w = lane width), `ψ = heading_error`; an unknown lane keeps the current lane centre.
//!
//! The command carries the signed acceleration (m/s²) in `drive.acceleration`, the
//! steering angle in `drive.steering_angle` and the speed one step ahead in `drive.speed`;
//! it is stamped with the `Surroundings` it answers.
//!
//! **Fail-safe** ([`FailSafeConfig`], parameters `fail_safe.*`), in this order:
//! 1. no planner state, or one older than `planner_timeout_s` at the caller's `now` (the
//!    node's clock, never the input's own stamp): the *safe state* (keep the current lane,
//!    decelerate at `safe_decel_mps2`, or harder where IDM in the current lane asks for it:
//!    a front vehicle, the lane's end), [`ControlStep::planner_silent`];
//! 2. a `Surroundings` failing [`riskmerge_msgs::checks::check_surroundings`]: the *hold*
//!    command (straight wheels, −`safe_decel_mps2`), [`Fallback::Implausible`]; a plausible
//!    one older than `surroundings_timeout_s` at `now` (real time, a late perception):
//!    straight wheels, −`stale_decel_mps2`, [`Fallback::StaleSurroundings`];
//! 3. a non-finite command: replaced by the command of the safe state
//!    ([`Fallback::NonFiniteCommand`]), and when that is not finite either by hold
//!    ([`Fallback::NonFiniteSafeCommand`]);
//! 4. real time, no `Surroundings` for more than `planner_timeout_s` (perception gone):
//!    [`ControllerStage::silence`] gives the hold command stamped `now`.
//!
//! What it takes from the planner is bounded, whoever published it: a state whose target
//! lane is not a lane of the map is not followed (the safe state instead,
//! [`PlannerFault::LaneOffMap`]); an acceleration override is clamped into
//! `planner_limits.*` (METHOD §8's −4.6 ≤ a_AV ≤ 4 m/s², [`PlannerFault::OverrideClamped`]).

use std::collections::VecDeque;

use riskmerge_msgs::ackermann_msgs::msg::{AckermannDrive, AckermannDriveStamped};
use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::checks::{Implausible, check_surroundings};
use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, PlannerState, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;

use crate::config::{ConfigError, ControllerConfig};
use crate::cut_in::CutInConfig;
use crate::idm::{IdmController, IdmInput};
use crate::mpc::{LateralMpc, MpcInput};
use riskmerge_dynamics::idm::Leader;
use riskmerge_map::MapConfig;

/// The frame of the commands the stage builds itself (the AV's body frame).
pub const COMMAND_FRAME_ID: &str = "base_link";

/// `reason` of the safe planner state the stage uses while the planner is silent.
pub const SAFE_STATE_REASON: &str = "controller fail-safe: planner silent";

const NANOS_PER_S: f64 = 1e9;

/// Nanoseconds of a ROS time (as the node runtime counts them).
fn nanos(t: &Time) -> i64 {
    i64::from(t.sec) * 1_000_000_000 + i64::from(t.nanosec)
}

/// What the stage did instead of following the planner through the normal path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fallback {
    /// The `Surroundings` failed the plausibility check: hold.
    #[error("rejected: {0}")]
    Implausible(Implausible),
    /// The command was not finite: replaced by the command of the safe state.
    #[error("non-finite command replaced by the safe command")]
    NonFiniteCommand,
    /// The command of the safe state was not finite either: hold.
    #[error("non-finite command and safe command replaced by the hold command")]
    NonFiniteSafeCommand,
    /// The `Surroundings` was older than `fail_safe.surroundings_timeout_s` at the node's
    /// clock: straight wheels, braking at `fail_safe.stale_decel_mps2`.
    #[error("surroundings {age_s:.3} s old (> {max_age_s:.3} s): straight wheels, braking")]
    StaleSurroundings {
        /// Its age at the node's clock (s).
        age_s: f64,
        /// `fail_safe.surroundings_timeout_s`.
        max_age_s: f64,
    },
}

/// What the stage refused or bounded in the planner state it was given.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PlannerFault {
    /// The target lane is not a lane of the map: the safe state was used instead.
    #[error("target_lane {lane} is not a lane of the map ({lowest}..={highest}): not followed")]
    LaneOffMap {
        /// The planner state's `target_lane`.
        lane: i32,
        /// The map's lowest lane.
        lowest: i32,
        /// The map's highest lane.
        highest: i32,
    },
    /// The acceleration override was outside `planner_limits.*`: clamped.
    #[error("accel_override_mps2 {asked} outside [{min}, {max}] m/s²: clamped")]
    OverrideClamped {
        /// What the planner asked.
        asked: f64,
        /// `planner_limits.accel_min_mps2`.
        min: f64,
        /// `planner_limits.accel_max_mps2`.
        max: f64,
    },
}

/// One control cycle's result.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlStep {
    /// The command to publish.
    pub command: AckermannDriveStamped,
    /// No planner state, or one older than `fail_safe.planner_timeout_s`: the safe state
    /// (keep the lane, decelerate) was used in place of the planner's.
    pub planner_silent: bool,
    /// Set when the command is not the normal one.
    pub fallback: Option<Fallback>,
    /// Set when the planner state was refused or bounded.
    pub planner_fault: Option<PlannerFault>,
}

/// The controller stage (IDM + cut-in limit + MPC, with its fail-safe policies).
#[derive(Debug)]
pub struct ControllerStage {
    idm: IdmController,
    mpc: LateralMpc,
    cut_in: CutInConfig,
    planner_timeout_ns: i64,
    safe_decel_mps2: f64,
    surroundings_timeout_ns: i64,
    stale_decel_mps2: f64,
    limits: crate::config::PlannerLimits,
    lane_width_m: f64,
    lanes: (i32, i32),
    dt: f64,
    last_input_ns: Option<i64>,
    /// Input-delay compensation: steps, and the last commands sent (steering, acceleration),
    /// oldest first, at most that many.
    delay_steps: usize,
    sent: VecDeque<(f64, f64)>,
}

fn leader(p: &PerceivedVehicle) -> Option<Leader> {
    p.present.then_some(Leader {
        gap: p.gap_m,
        speed: p.speed_mps,
    })
}

fn finite(c: &AckermannDriveStamped) -> bool {
    let d = &c.drive;
    d.acceleration.is_finite() && d.steering_angle.is_finite() && d.speed.is_finite()
}

impl ControllerStage {
    /// A controller for the road of `map` (its lane width and lanes).
    pub fn new(cfg: &ControllerConfig, map: &MapConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let lane_width_m = map.lane_width_m;
        crate::config::check(
            "map.lane_width_m",
            lane_width_m,
            lane_width_m > 0.0,
            "> 0 m",
        )?;
        Ok(ControllerStage {
            idm: IdmController::new(cfg.idm)?,
            mpc: LateralMpc::new(cfg.mpc, cfg.vehicle)?,
            cut_in: cfg.cut_in,
            planner_timeout_ns: (cfg.fail_safe.planner_timeout_s * NANOS_PER_S) as i64,
            safe_decel_mps2: cfg.fail_safe.safe_decel_mps2,
            surroundings_timeout_ns: (cfg.fail_safe.surroundings_timeout_s * NANOS_PER_S) as i64,
            stale_decel_mps2: cfg.fail_safe.stale_decel_mps2,
            limits: cfg.planner_limits,
            lane_width_m,
            lanes: (i32::from(map.lowest_lane), i32::from(map.highest_lane)),
            dt: cfg.mpc.dt,
            last_input_ns: None,
            delay_steps: cfg.mpc.input_delay_steps as usize,
            sent: VecDeque::new(),
        })
    }

    /// Adds `steps` to the input delay the MPC compensates (`mpc.input_delay_steps`): the
    /// controller node in real time adds the one step of the clock's zero-order hold.
    pub fn add_input_delay_steps(&mut self, steps: usize) {
        self.delay_steps = (self.delay_steps + steps).min(self.mpc.config().horizon_steps);
    }

    /// The input delay the MPC compensates (steps).
    pub fn input_delay_steps(&self) -> usize {
        self.delay_steps
    }

    /// The planner state the stage uses when the planner is silent: keep the lane of `s`,
    /// decelerate at `fail_safe.safe_decel_mps2`.
    pub fn safe_state(&self, s: &Surroundings) -> PlannerState {
        PlannerState {
            header: s.header.clone(),
            target_lane: s.lane_index,
            current_lane: s.lane_index,
            has_accel_override: true,
            accel_override_mps2: -self.safe_decel_mps2,
            reason: SAFE_STATE_REASON.to_owned(),
            ..PlannerState::default()
        }
    }

    /// The last-resort command: straight wheels, braking at `fail_safe.safe_decel_mps2`,
    /// stamped `header`.
    pub fn hold(&self, header: Header) -> AckermannDriveStamped {
        Self::braking(header, self.safe_decel_mps2)
    }

    /// Straight wheels, braking at `decel_mps2`, stamped `header`.
    fn braking(header: Header, decel_mps2: f64) -> AckermannDriveStamped {
        let mut c = AckermannDriveStamped {
            header,
            ..AckermannDriveStamped::default()
        };
        c.drive.acceleration = -decel_mps2 as f32;
        c
    }

    /// Whether planner state `p` is usable at `now`: present and at most
    /// `fail_safe.planner_timeout_s` older than `now`.
    pub fn planner_fresh(&self, p: Option<&PlannerState>, now: &Time) -> bool {
        p.is_some_and(|p| nanos(now) - nanos(&p.header.stamp) <= self.planner_timeout_ns)
    }

    /// One control cycle on `s` with the latest planner state `p` (`None`: none yet), at
    /// the caller's clock `now` (judges the planner state's age only; the command is
    /// stamped with `s`).
    pub fn step(&mut self, s: &Surroundings, p: Option<&PlannerState>, now: &Time) -> ControlStep {
        let out = self.cycle(s, p, now);
        if self.delay_steps > 0 {
            let d = &out.command.drive;
            self.sent
                .push_back((f64::from(d.steering_angle), f64::from(d.acceleration)));
            while self.sent.len() > self.delay_steps {
                self.sent.pop_front();
            }
        }
        out
    }

    fn cycle(&mut self, s: &Surroundings, p: Option<&PlannerState>, now: &Time) -> ControlStep {
        self.last_input_ns = Some(nanos(&s.header.stamp));
        let planner_silent = !self.planner_fresh(p, now);
        let (lo, hi) = self.lanes;
        let mut planner_fault = p
            .filter(|p| !planner_silent && !(lo..=hi).contains(&p.target_lane))
            .map(|p| PlannerFault::LaneOffMap {
                lane: p.target_lane,
                lowest: lo,
                highest: hi,
            });
        let using_safe = planner_silent || planner_fault.is_some();
        let safe;
        let state = match p {
            Some(p) if !using_safe => p,
            _ => {
                safe = self.safe_state(s);
                &safe
            }
        };
        if let Err(e) = check_surroundings(s) {
            // Nothing of it can be trusted: straight wheels, comfortable braking.
            return ControlStep {
                command: self.hold(s.header.clone()),
                planner_silent,
                fallback: Some(Fallback::Implausible(e)),
                planner_fault,
            };
        }
        let age_ns = nanos(now) - nanos(&s.header.stamp);
        if age_ns > self.surroundings_timeout_ns {
            // Real time, a late perception: steering on it would chase where the AV was.
            return ControlStep {
                command: Self::braking(s.header.clone(), self.stale_decel_mps2),
                planner_silent,
                fallback: Some(Fallback::StaleSurroundings {
                    age_s: age_ns as f64 / NANOS_PER_S,
                    max_age_s: self.surroundings_timeout_ns as f64 / NANOS_PER_S,
                }),
                planner_fault,
            };
        }
        let lim = self.limits;
        let asked = state.accel_override_mps2;
        if state.has_accel_override
            && asked.is_finite()
            && !(lim.accel_min_mps2..=lim.accel_max_mps2).contains(&asked)
        {
            planner_fault = Some(PlannerFault::OverrideClamped {
                asked,
                min: lim.accel_min_mps2,
                max: lim.accel_max_mps2,
            });
        }
        let c = self.command(s, state, using_safe);
        if finite(&c) {
            return ControlStep {
                command: c,
                planner_silent,
                fallback: None,
                planner_fault,
            };
        }
        let c = self.command(s, &self.safe_state(s), true);
        let (command, fallback) = if finite(&c) {
            (c, Fallback::NonFiniteCommand)
        } else {
            (self.hold(s.header.clone()), Fallback::NonFiniteSafeCommand)
        };
        ControlStep {
            command,
            planner_silent,
            fallback: Some(fallback),
            planner_fault,
        }
    }

    /// Real time, on the node's timer at `now`: the hold command (stamped `now`, frame
    /// [`COMMAND_FRAME_ID`]) when the last `Surroundings` the stage answered is more than
    /// `fail_safe.planner_timeout_s` older than `now`, or when `quiet_s` (seconds since the
    /// last cycle on the caller's monotonic clock) exceeds it (a `/clock` that stopped
    /// cannot hide the silence); `None` before the first one or while they come.
    pub fn silence(&self, now: &Time, quiet_s: Option<f64>) -> Option<AckermannDriveStamped> {
        let quiet = nanos(now) - self.last_input_ns?;
        let wall = quiet_s.map_or(i64::MIN, |q| (q * NANOS_PER_S) as i64);
        (quiet.max(wall) > self.planner_timeout_ns).then(|| {
            self.hold(Header {
                stamp: now.clone(),
                frame_id: COMMAND_FRAME_ID.to_owned(),
            })
        })
    }

    /// The IDM acceleration for this step (before any override).
    fn idm_accel(&self, s: &Surroundings, p: &PlannerState) -> f64 {
        let in_target = s.lane_index == p.target_lane;
        let target_leader = if in_target { &s.front } else { &s.lead };
        let lane_end = (in_target && s.remaining_distance_valid).then_some(s.remaining_distance_m);
        let base = IdmInput {
            speed: s.ego_speed_mps,
            front: leader(target_leader),
            lane_end_distance: lane_end,
        };
        let mut a = self.idm.step(&base).accel;
        if !in_target && s.front.present {
            let own = IdmInput {
                front: leader(&s.front),
                lane_end_distance: None,
                ..base
            };
            a = a.min(self.idm.step(&own).accel);
        }
        if let Some(c) = leader(&s.merging).and_then(|m| self.cut_in.accel(s.ego_speed_mps, &m)) {
            a = a.min(c);
        }
        // Within the IDM's output limits whatever the defensive limit asks.
        let lim = self.idm.config();
        a.clamp(-lim.max_decel, lim.a_max)
    }

    /// The command for `s` following planner state `p`; with `safe` (`p` is the safe
    /// state) the braking is at least IDM's in the current lane, so the AV still stops
    /// behind its front vehicle and before its lane's end.
    fn command(&mut self, s: &Surroundings, p: &PlannerState, safe: bool) -> AckermannDriveStamped {
        let accel = if p.has_accel_override && p.accel_override_mps2.is_finite() {
            let lim = self.limits;
            let a = p
                .accel_override_mps2
                .clamp(lim.accel_min_mps2, lim.accel_max_mps2);
            if safe { a.min(self.idm_accel(s, p)) } else { a }
        } else {
            self.idm_accel(s, p)
        };
        let w = self.lane_width_m;
        let (y, y_ref) = if s.lane_index >= 0 {
            let y = f64::from(s.lane_index) * w + s.cross_track_error_m;
            let target = if p.target_lane >= 0 {
                p.target_lane
            } else {
                s.lane_index
            };
            (y, f64::from(target) * w)
        } else {
            (s.cross_track_error_m, 0.0)
        };
        let mut input = MpcInput {
            x: 0.0,
            y,
            psi: s.heading_error_rad,
            v: s.ego_speed_mps.max(0.0),
            accel,
            y_ref,
        };
        if self.delay_steps > 0 {
            // Where the AV will be when this command acts: the commands sent before it act
            // until then (none sent yet: straight wheels, no acceleration).
            let missing = self.delay_steps.saturating_sub(self.sent.len());
            let sent = std::iter::repeat_n((0.0, 0.0), missing).chain(self.sent.iter().copied());
            input = self.mpc.predict_ahead(&input, sent);
        }
        let steer = self.mpc.step(&input).steering;
        AckermannDriveStamped {
            header: Header {
                stamp: s.header.stamp.clone(),
                frame_id: COMMAND_FRAME_ID.to_string(),
            },
            drive: AckermannDrive {
                steering_angle: steer as f32,
                steering_angle_velocity: 0.0,
                speed: (s.ego_speed_mps + accel * self.dt).max(0.0) as f32,
                acceleration: accel as f32,
                jerk: 0.0,
            },
        }
    }
}

#[cfg(test)]
#[path = "stage_tests.rs"]
mod tests;
