//! **Temporary** controller stage: `Surroundings` + `PlannerState` + `now` →
//! `AckermannDriveStamped`, on `riskmerge_control`'s IDM and lateral MPC. It moves to the
//! control node's library once that crate has its own stage; the runner only sees
//! [`ControllerStage::step`].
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
//!   (`Surroundings.merging`, `riskmerge_control::cut_in`, **\[choice\]**): the smallest
//!   acceleration wins.
//!
//! Lateral (METHOD §6): the MPC with `y = lane·w + cross_track_error`, `y_ref = target·w`
//! (w = lane width), `ψ = heading_error`; an unknown lane keeps the current lane centre.
//!
//! The command carries the signed acceleration (m/s²) in `drive.acceleration`, the
//! steering angle in `drive.steering_angle` and the speed one step ahead in `drive.speed`.

use riskmerge_control::{
    ControllerConfig, CutInConfig, IdmController, IdmInput, LateralMpc, Leader, MpcInput,
};
use riskmerge_msgs::ackermann_msgs::msg::{AckermannDrive, AckermannDriveStamped};
use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, PlannerState, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;

use crate::error::RunError;

/// The controller stage (IDM + MPC).
#[derive(Debug)]
pub struct ControllerStage {
    idm: IdmController,
    mpc: LateralMpc,
    cut_in: CutInConfig,
    lane_width_m: f64,
    dt: f64,
}

fn leader(p: &PerceivedVehicle) -> Option<Leader> {
    p.present.then_some(Leader {
        gap: p.gap_m,
        speed: p.speed_mps,
    })
}

impl ControllerStage {
    /// A controller for roads of lane width `lane_width_m`.
    pub fn new(cfg: &ControllerConfig, lane_width_m: f64) -> Result<Self, RunError> {
        cfg.cut_in.validate(cfg.idm.max_decel)?;
        Ok(ControllerStage {
            idm: IdmController::new(cfg.idm)?,
            mpc: LateralMpc::new(cfg.mpc, cfg.vehicle)?,
            cut_in: cfg.cut_in,
            lane_width_m,
            dt: cfg.mpc.dt,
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

    /// One control step at `now`.
    pub fn step(
        &mut self,
        s: &Surroundings,
        p: &PlannerState,
        now: &Time,
    ) -> AckermannDriveStamped {
        let accel = if p.has_accel_override && p.accel_override_mps2.is_finite() {
            p.accel_override_mps2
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
        let steer = self
            .mpc
            .step(&MpcInput {
                x: 0.0,
                y,
                psi: s.heading_error_rad,
                v: s.ego_speed_mps.max(0.0),
                accel,
                y_ref,
            })
            .steering;
        AckermannDriveStamped {
            header: Header {
                stamp: now.clone(),
                frame_id: "base_link".to_string(),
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
