//! One interface over the traffic backends: the built-in [`Sim`] and SUMO ([`SumoSim`]).
//! The experiment runner and the sim_bridge node drive a `dyn TrafficBackend` opened by
//! [`open_backend`]; which one is a [`BackendKind`] (parameter `backend`).

use riskmerge_map::MapConfig;
use thiserror::Error;

pub use crate::config::BackendKind;
use crate::config::ScenarioConfig;
use crate::detector::DetectorReading;
use crate::ego::{EgoMission, EgoState};
use crate::error::ConfigError;
use crate::merging::AcceptedGap;
use crate::outcome::{EgoCommand, StepOutcome};
use crate::queries::{LeaderLink, Neighbour};
use crate::road::Road;
use crate::sim::Sim;
use crate::sumo::{SumoConfig, SumoError, SumoSim};
use crate::vehicle::{VehicleId, VehicleSnapshot};

/// Why a backend could not start or step.
#[derive(Debug, Error)]
pub enum BackendError {
    /// Invalid scenario configuration.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// SUMO failed (not found, connection, protocol).
    #[error(transparent)]
    Sumo(#[from] SumoError),
}

/// What the runner and the bridge need from a traffic simulator. Queries describe the
/// state after the last step; conventions are those of [`crate::road`].
pub trait TrafficBackend {
    /// Which backend this is.
    fn kind(&self) -> BackendKind;
    /// Advance one step (`dt`) with the AV's command. `Ok` carries the run outcome
    /// (terminal outcomes repeat); `Err` only when the backend itself failed.
    fn step(&mut self, cmd: &EgoCommand) -> Result<StepOutcome, BackendError>;
    /// The terminal outcome, once the run has ended.
    fn terminal_outcome(&self) -> Option<StepOutcome>;
    /// Current simulation time (s).
    fn time(&self) -> f64;
    /// Time the AV was inserted (s).
    fn run_start_time(&self) -> f64;
    /// The scenario configuration.
    fn config(&self) -> &ScenarioConfig;
    /// Road geometry.
    fn road(&self) -> &Road;
    /// The AV's state.
    fn ego(&self) -> Option<EgoState>;
    /// The AV's start and target lanes.
    fn mission(&self) -> EgoMission;
    /// Ground truth of every vehicle.
    fn vehicles(&self) -> Vec<VehicleSnapshot>;
    /// Ground truth of one vehicle.
    fn vehicle(&self, id: VehicleId) -> Option<VehicleSnapshot>;
    /// Nearest vehicle in `lane` ahead of `id`.
    fn leader(&self, id: VehicleId, lane: u8) -> Option<Neighbour>;
    /// Nearest vehicle in `lane` behind `id`.
    fn follower(&self, id: VehicleId, lane: u8) -> Option<Neighbour>;
    /// Every vehicle with its own leader.
    fn leaders(&self) -> Vec<LeaderLink>;
    /// Gaps accepted by human merging vehicles.
    fn accepted_gaps(&self) -> &[AcceptedGap];
    /// Detector counts since the last reset.
    fn detector_counts(&self) -> Vec<DetectorReading>;
    /// Restart the detectors' counts now.
    fn reset_detectors(&mut self);
    /// The process id of the external simulator, if one runs (SUMO's `sumo`).
    fn process_id(&self) -> Option<u32> {
        None
    }
}

macro_rules! delegate_queries {
    ($t:ty) => {
        fn terminal_outcome(&self) -> Option<StepOutcome> {
            <$t>::terminal_outcome(self)
        }
        fn time(&self) -> f64 {
            <$t>::time(self)
        }
        fn run_start_time(&self) -> f64 {
            <$t>::run_start_time(self)
        }
        fn config(&self) -> &ScenarioConfig {
            <$t>::config(self)
        }
        fn road(&self) -> &Road {
            <$t>::road(self)
        }
        fn ego(&self) -> Option<EgoState> {
            <$t>::ego(self)
        }
        fn mission(&self) -> EgoMission {
            <$t>::mission(self)
        }
        fn vehicles(&self) -> Vec<VehicleSnapshot> {
            <$t>::vehicles(self)
        }
        fn vehicle(&self, id: VehicleId) -> Option<VehicleSnapshot> {
            <$t>::vehicle(self, id)
        }
        fn leader(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
            <$t>::leader(self, id, lane)
        }
        fn follower(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
            <$t>::follower(self, id, lane)
        }
        fn leaders(&self) -> Vec<LeaderLink> {
            <$t>::leaders(self)
        }
        fn accepted_gaps(&self) -> &[AcceptedGap] {
            <$t>::accepted_gaps(self)
        }
        fn detector_counts(&self) -> Vec<DetectorReading> {
            <$t>::detector_counts(self)
        }
        fn reset_detectors(&mut self) {
            <$t>::reset_detectors(self)
        }
    };
}

impl TrafficBackend for Sim {
    fn kind(&self) -> BackendKind {
        BackendKind::Builtin
    }
    fn step(&mut self, cmd: &EgoCommand) -> Result<StepOutcome, BackendError> {
        Ok(Sim::step(self, cmd))
    }
    delegate_queries!(Sim);
}

impl TrafficBackend for SumoSim {
    fn kind(&self) -> BackendKind {
        BackendKind::Sumo
    }
    fn step(&mut self, cmd: &EgoCommand) -> Result<StepOutcome, BackendError> {
        Ok(SumoSim::step(self, cmd)?)
    }
    fn process_id(&self) -> Option<u32> {
        Some(self.sumo_pid())
    }
    delegate_queries!(SumoSim);
}

/// Open the scenario on `kind` and `map` (the built-in simulator ignores `sumo`).
pub fn open_backend(
    kind: BackendKind,
    cfg: &ScenarioConfig,
    map: &MapConfig,
    seed: u64,
    sumo: &SumoConfig,
) -> Result<Box<dyn TrafficBackend + Send>, BackendError> {
    Ok(match kind {
        BackendKind::Builtin => Box::new(Sim::new(cfg, map, seed)?),
        BackendKind::Sumo => Box::new(SumoSim::new(cfg, map, seed, sumo)?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_params::{default_param_text, from_param_text};

    #[test]
    fn backend_parameter_parses_and_builtin_delegates() {
        assert_eq!(BackendKind::parse("sumo"), Some(BackendKind::Sumo));
        assert_eq!(BackendKind::parse("builtin"), Some(BackendKind::Builtin));
        assert_eq!(BackendKind::parse("vissim"), None);
        let defaults = default_param_text::<ScenarioConfig>().unwrap();
        let text = defaults.replace("backend: \"builtin\"", "backend: \"sumo\"");
        let c =
            from_param_text::<ScenarioConfig>(&text, "d.yaml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.backend, BackendKind::Sumo);
        let bad = defaults.replace("backend: \"builtin\"", "backend: \"vissim\"");
        let e = from_param_text::<ScenarioConfig>(&bad, "b.yaml").expect_err("unknown backend");
        assert!(e.to_string().contains("backend"), "{e}");
        // The trait object gives the built-in simulator's own answers.
        let cfg = ScenarioConfig {
            warm_up_s: 2.0,
            ..ScenarioConfig::default()
        };
        let map = cfg.kind.map();
        let mut direct = Sim::new(&cfg, &map, 4).unwrap_or_else(|e| panic!("{e}"));
        let mut dynb = open_backend(BackendKind::Builtin, &cfg, &map, 4, &cfg.sumo)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(dynb.kind(), BackendKind::Builtin);
        assert_eq!(dynb.process_id(), None);
        let cmd = EgoCommand {
            accel: 0.5,
            steer: 0.01,
        };
        for _ in 0..20 {
            let a = direct.step(&cmd);
            let b = dynb.step(&cmd).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(a, b);
        }
        assert_eq!(direct.ego(), dynb.ego());
        assert_eq!(direct.vehicles(), dynb.vehicles());
        assert_eq!(direct.leader(0, 1), dynb.leader(0, 1));
        assert_eq!(direct.detector_counts(), dynb.detector_counts());
    }
}
