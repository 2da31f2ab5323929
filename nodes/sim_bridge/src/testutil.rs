//! Builders shared by the unit tests.

use riskmerge_dynamics::idm::IdmParams;

use crate::config::{Condition, ScenarioConfig, ScenarioKind};
use crate::driver::Driver;
use crate::index::LaneIndex;
use crate::road::Road;
use crate::vehicle::{Control, EGO_ID, Origin, Vehicle};
use crate::world::World;

/// A 5 m × 2 m human centred in `lane` (IDM: s0 2, T 1, a 1.5, b 2, δ 4; politeness 0.3).
pub(crate) fn human(id: u32, lane: u8, x: f64, v: f64, v0: f64) -> Vehicle {
    let d = Driver {
        idm: IdmParams {
            v0,
            s0: 2.0,
            time_headway: 1.0,
            a_max: 1.5,
            b_comf: 2.0,
            delta: 4.0,
        },
        politeness: 0.3,
        lane_change_duration: 3.5,
        critical_lead_time: 0.5,
        critical_lag_time: 0.8,
        yields: false,
        keeps_lane: false,
        length: 5.0,
        width: 2.0,
    };
    Vehicle {
        id,
        control: Control::Human(d),
        origin: Origin::Freeway,
        x,
        y: 3.7 * f64::from(lane),
        heading: 0.0,
        v,
        a: 0.0,
        length: 5.0,
        width: 2.0,
        lane,
        lane_change: None,
        last_lane_change_end: f64::NEG_INFINITY,
        zone_entry: None,
    }
}

/// The AV at (`x`, `y`), 5 m × 2 m, heading 0.
pub(crate) fn ego(x: f64, y: f64, v: f64) -> Vehicle {
    let mut e = human(EGO_ID, 1, x, v, 30.0);
    e.control = Control::Ego;
    e.origin = Origin::Placed;
    e.y = y;
    e.lane = (y / 3.7).round() as u8;
    e
}

/// Run `f` on a lane-change-scenario world made of `vs`.
pub(crate) fn world_for<T>(vs: &[Vehicle], f: impl FnOnce(&World) -> T) -> T {
    let cfg = ScenarioConfig::new(ScenarioKind::LaneChange, Condition::NearCongested);
    let road = Road::shipped(cfg.kind);
    let mut index = LaneIndex::default();
    index.rebuild(vs, &road, cfg.drivers.lane_overlap_min);
    let w = World {
        vehicles: vs,
        index: &index,
        road: &road,
        cfg: &cfg,
        ego_slot: vs.iter().position(Vehicle::is_ego),
    };
    f(&w)
}
