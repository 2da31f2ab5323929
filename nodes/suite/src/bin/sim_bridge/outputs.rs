//! The publishers of one simulation step and the messages they write.

use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::{
    LaneChangeRisk, LaneMarking, ManeuverEvent, MergeRisk, Surroundings, TrafficState, VehicleState,
};
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_msgs::tf2_msgs::msg::TFMessage;
use riskmerge_msgs::time::from_sec;
use riskmerge_msgs::visualization_msgs::msg::MarkerArray;
use riskmerge_node::NodeError;
use riskmerge_node::topics;
use riskmerge_ros::{ClockPublisher, NodeHandle, RosPublisher, RosTime};
use riskmerge_run::PerceptionKind;
use riskmerge_run::RunSpec;
use riskmerge_run::source::{GroundTruth, PerceptionSource};
use riskmerge_sim_bridge::scene::{RiskView, SceneInput, decimation, moving_markers, road_markers};
use riskmerge_sim_bridge::{EGO_ID, TrafficBackend};
use riskmerge_sim_bridge::{Localization, SensorSuite};

use crate::params::Setup;

/// Publishers of one step's messages.
pub struct Outputs {
    pub clock: ClockPublisher,
    pub truth: RosPublisher<TrafficState>,
    pub events: RosPublisher<ManeuverEvent>,
    pub surroundings: Option<RosPublisher<Surroundings>>,
    pub sensors: Option<SensorOutputs>,
    /// `/odom`: the wheel odometry's (sensors) or the exact one (ground truth).
    pub odometry: RosPublisher<Odometry>,
    pub tf: RosPublisher<TFMessage>,
    pub tf_static: RosPublisher<TFMessage>,
    pub localization: Localization,
    /// `/scene/road` (once, transient local) and `/scene/markers`.
    pub scene: SceneOutputs,
}

/// The scene markers (`riskmerge_sim_bridge::scene`): output only, nothing reads them back.
pub struct SceneOutputs {
    pub road: RosPublisher<MarkerArray>,
    pub markers: RosPublisher<MarkerArray>,
    /// `/scene/markers` every this many steps (`scene.rate_hz`).
    pub every: u64,
}

/// The AV's newest risk messages (by stamp), for the text above it in the scene.
#[derive(Default)]
pub struct LatestRisk {
    pub merge: Option<MergeRisk>,
    pub lane_change: Option<LaneChangeRisk>,
}

impl LatestRisk {
    /// Keeps `m` if it is newer (by stamp) than the one kept.
    pub fn merge(&mut self, m: MergeRisk) {
        if self.merge.as_ref().is_none_or(|k| {
            riskmerge_msgs::time::to_nanos(&k.header.stamp)
                <= riskmerge_msgs::time::to_nanos(&m.header.stamp)
        }) {
            self.merge = Some(m);
        }
    }

    /// Keeps `m` if it is newer (by stamp) than the one kept.
    pub fn lane_change(&mut self, m: LaneChangeRisk) {
        if self.lane_change.as_ref().is_none_or(|k| {
            riskmerge_msgs::time::to_nanos(&k.header.stamp)
                <= riskmerge_msgs::time::to_nanos(&m.header.stamp)
        }) {
            self.lane_change = Some(m);
        }
    }

    fn view(&self) -> RiskView<'_> {
        RiskView {
            merge: self.merge.as_ref(),
            lane_change: self.lane_change.as_ref(),
        }
    }
}

pub struct SensorOutputs {
    pub suite: SensorSuite,
    pub left: RosPublisher<LaneMarking>,
    pub right: RosPublisher<LaneMarking>,
    pub radars: Vec<(String, RosPublisher<RadarTracks>)>,
    pub gps: RosPublisher<NavSatFix>,
}

/// What step k published (kept for resends).
#[derive(Default)]
pub struct StepMessages {
    pub truth: TrafficState,
    pub surroundings: Option<Surroundings>,
    pub cameras: Vec<(bool, LaneMarking)>,
    pub radars: Vec<RadarTracks>,
    pub gps: Option<NavSatFix>,
    pub odometry: Option<Odometry>,
    pub tf: Option<TFMessage>,
    /// `/scene/markers` of this step (every `scene.every` steps).
    pub scene: Option<MarkerArray>,
}

fn traffic_state(sim: &dyn TrafficBackend, step: u64, header: &Header) -> TrafficState {
    let vehicles = sim
        .vehicles()
        .iter()
        .map(|v| VehicleState {
            id: v.id,
            x_m: v.x,
            y_m: v.y,
            heading_rad: v.heading,
            speed_mps: v.speed,
            accel_mps2: v.accel,
            lane: v.lane.map_or(-1, i32::from),
            length_m: v.length,
            width_m: v.width,
            is_av: v.is_av,
        })
        .collect();
    TrafficState {
        header: header.clone(),
        step,
        vehicles,
    }
}

impl Outputs {
    pub fn new(node: &mut NodeHandle, setup: &Setup) -> Result<Self, NodeError> {
        let q = topics::pipeline;
        let sensors = match setup.run.perception {
            PerceptionKind::GroundTruth => None,
            PerceptionKind::Sensors => {
                let suite = SensorSuite::new(&setup.sensors, setup.run.sensor_seed)
                    .map_err(|e| NodeError::Config(format!("sensors configuration: {e}")))?;
                let mut radars = Vec::new();
                for (cfg, topic) in setup.sensors.radars.all().iter().zip(topics::RADARS) {
                    radars.push((cfg.frame_id.clone(), node.publisher(topic, q())?));
                }
                Some(SensorOutputs {
                    suite,
                    left: node.publisher(topics::CAMERA_LEFT, q())?,
                    right: node.publisher(topics::CAMERA_RIGHT, q())?,
                    radars,
                    gps: node.publisher(topics::GPS, q())?,
                })
            }
        };
        let surroundings = match setup.run.perception {
            PerceptionKind::GroundTruth => Some(node.publisher(topics::SURROUNDINGS, q())?),
            PerceptionKind::Sensors => None,
        };
        Ok(Outputs {
            clock: ClockPublisher::new(node)?,
            truth: node.publisher(topics::GROUND_TRUTH, q())?,
            events: node.publisher(topics::SIM_EVENTS, topics::events())?,
            surroundings,
            odometry: node.publisher(topics::ODOMETRY, q())?,
            tf: node.publisher(topics::TF, topics::tf())?,
            tf_static: node.publisher(topics::TF_STATIC, topics::tf_static())?,
            localization: Localization::new(&setup.sensors, sensors.is_none()),
            sensors,
            scene: SceneOutputs {
                road: node.publisher(topics::SCENE_ROAD, topics::scene_road())?,
                markers: node.publisher(topics::SCENE_MARKERS, topics::scene())?,
                every: decimation(setup.run.scene.rate_hz, setup.sim.dt)
                    .map_err(|e| NodeError::Config(e.to_string()))?,
            },
        })
    }

    /// Publishes `/tf_static` and `/scene/road` (transient local: once, late joiners get
    /// them), stamped `t`.
    pub fn publish_static(&self, sim: &dyn TrafficBackend, t: f64) -> Result<(), NodeError> {
        self.tf_static
            .publish(self.localization.static_transforms(t))?;
        let road =
            road_markers(sim.road(), &from_sec(t)).map_err(|e| NodeError::Config(e.to_string()))?;
        self.scene.road.publish(road)?;
        Ok(())
    }

    /// Publishes the step's `/scene/markers`, if it has them (once per step: resends of a
    /// step's pipeline messages do not repeat it).
    pub fn publish_scene(&self, m: &StepMessages) -> Result<(), NodeError> {
        if let Some(s) = &m.scene {
            self.scene.markers.publish(s.clone())?;
        }
        Ok(())
    }

    /// Builds the messages of the current step.
    pub fn build(
        &mut self,
        sim: &dyn TrafficBackend,
        step: u64,
        source: &mut GroundTruth,
        risk: &LatestRisk,
    ) -> Result<StepMessages, NodeError> {
        let stamp = from_sec(sim.time());
        let header = Header {
            stamp: stamp.clone(),
            frame_id: "map".to_owned(),
        };
        let vehicles = sim.vehicles();
        let local = self.localization.step(&vehicles, sim.time());
        let mut m = StepMessages {
            truth: traffic_state(sim, step, &header),
            tf: local.tf,
            odometry: local.odometry,
            ..StepMessages::default()
        };
        if self.surroundings.is_some() {
            m.surroundings = Some(
                source
                    .surroundings(sim, &stamp)
                    .map_err(|e| NodeError::Run(format!("ground-truth surroundings: {e}")))?,
            );
        }
        if let Some(s) = &mut self.sensors {
            // The sensors at the time of the stamp, as the in-process runner gives them
            // (riskmerge_run's Sensors source): `to_sec` of the rounded stamp, not the
            // simulator's accumulated time, which can differ in the last bits.
            let frame = s
                .suite
                .step(&vehicles, sim.road(), riskmerge_msgs::time::to_sec(&stamp));
            m.cameras = frame
                .camera_left
                .map(|c| (true, c))
                .into_iter()
                .chain(frame.camera_right.map(|c| (false, c)))
                .collect();
            m.radars = frame.radars;
            m.gps = frame.gps;
            m.odometry = frame.odometry;
        }
        if step.is_multiple_of(self.scene.every) {
            // The AV's ground-truth lead and lag in its target lane.
            let target = sim.mission().target_lane;
            let (lead, lag) = match sim.ego() {
                Some(_) => (
                    sim.leader(EGO_ID, target).map(|n| n.id),
                    sim.follower(EGO_ID, target).map(|n| n.id),
                ),
                None => (None, None),
            };
            let input = SceneInput {
                stamp: &stamp,
                vehicles: &vehicles,
                lead,
                lag,
                risk: risk.view(),
            };
            m.scene = Some(
                moving_markers(&input).map_err(|e| NodeError::Run(format!("step {step}: {e}")))?,
            );
        }
        Ok(m)
    }

    /// Publishes a step's messages, `/odom` then `/clock` last (perception steps on
    /// `/clock`).
    pub fn publish(&self, m: &StepMessages, now: RosTime) -> Result<(), NodeError> {
        self.truth.publish(m.truth.clone())?;
        if let (Some(p), Some(s)) = (&self.surroundings, &m.surroundings) {
            p.publish(s.clone())?;
        }
        if let Some(s) = &self.sensors {
            for (left, c) in &m.cameras {
                let p = if *left { &s.left } else { &s.right };
                p.publish(c.clone())?;
            }
            for r in &m.radars {
                match s.radars.iter().find(|(f, _)| *f == r.header.frame_id) {
                    Some((_, p)) => p.publish(r.clone())?,
                    None => log::warn!("radar frame `{}` has no topic", r.header.frame_id),
                }
            }
            if let Some(g) = &m.gps {
                s.gps.publish(g.clone())?;
            }
        }
        if let Some(tf) = &m.tf {
            self.tf.publish(tf.clone())?;
        }
        // The odometry last before /clock, as the wheel odometry always was.
        if let Some(o) = &m.odometry {
            self.odometry.publish(o.clone())?;
        }
        self.clock.publish(now)?;
        Ok(())
    }

    pub fn event(
        &self,
        sim: &dyn TrafficBackend,
        spec: &RunSpec,
        event: u8,
        detail: String,
    ) -> Result<(), NodeError> {
        self.events.publish(ManeuverEvent {
            header: Header {
                stamp: from_sec(sim.time()),
                frame_id: String::new(),
            },
            event,
            scenario: spec.label(),
            strategy: spec.strategy.name().to_owned(),
            seed: spec.seed,
            other_vehicle_id: 0,
            detail,
        })?;
        Ok(())
    }
}
