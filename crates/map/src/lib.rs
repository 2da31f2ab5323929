//! The road as every node knows it: a straight freeway along +x, lanes numbered from the
//! right, lane k's centreline at `y = k · lane_width_m`.
//!
//! One source of the road geometry for the simulator (sim_bridge), perception and the
//! controller: the `map.*` parameter group, shipped as `config/map/merge.param.yaml` and
//! `config/map/lane_change.param.yaml` under `/**` (so every node that reads a map sees the
//! same entries). Those files are generated from [`MapConfig::merge`] and
//! [`MapConfig::lane_change`] by `riskmerge params gen` (the drift test
//! `tests/params_generated.rs` fails when they differ).
//!
//! Loading: a node's merged parameter set holds `map.*` keys beside its own; the loader
//! takes them out with [`MapConfig::take_from`] before deserialising the node's config
//! (as it does for `suite.*`). [`MapConfig::read`] reads a map file on its own (the
//! in-process runner given a map file).
#![warn(missing_docs)]

use std::path::Path;

use riskmerge_params::{Checker, NodeConfig, ParamError, ParamFile, ParamSet, Range, from_params};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The name of the parameter group (`map.lane_width_m`, ...).
pub const GROUP: &str = "map";

/// Shipped map of the merge scenario (`config/map/merge.param.yaml`).
pub const MERGE_PARAM_FILE: &str = include_str!("../../../config/map/merge.param.yaml");
/// Shipped map of the lane-change scenario (`config/map/lane_change.param.yaml`).
pub const LANE_CHANGE_PARAM_FILE: &str = include_str!("../../../config/map/lane_change.param.yaml");

/// The road: lanes `lowest_lane..=highest_lane`, each `lane_width_m` wide, over
/// `x ∈ [0, length_m]`; with a merge lane (lane 0), lane 0 exists only for
/// `x ∈ [ramp_start_x_m, merge_end_x_m]` and vehicles may leave it for lane 1 from
/// `merge_start_x_m` on; `merge_end_x_m` is a hard end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapConfig {
    /// Lane width (m).
    pub lane_width_m: f64,
    /// Lowest (rightmost) lane index: 0 with a merge lane, 1 without.
    pub lowest_lane: u8,
    /// Highest (leftmost) lane index.
    pub highest_lane: u8,
    /// Freeway length (m); vehicles leave the road beyond it.
    pub length_m: f64,
    /// Where the on-ramp (lane 0, separated from lane 1 by the gore) begins (m); absent
    /// without a merge lane.
    pub ramp_start_x_m: Option<f64>,
    /// Where the merge (acceleration) lane begins: lane changes 0 → 1 allowed from here
    /// (m); absent without a merge lane.
    pub merge_start_x_m: Option<f64>,
    /// The merge lane's hard end (m); absent without a merge lane.
    pub merge_end_x_m: Option<f64>,
    /// Speed limit (m/s).
    pub speed_limit_mps: f64,
}

/// The merge area of a map with a merge lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergeArea {
    /// Where the ramp begins (m).
    pub ramp_start_x_m: f64,
    /// Where merging into lane 1 becomes allowed (m).
    pub merge_start_x_m: f64,
    /// The merge lane's hard end (m).
    pub merge_end_x_m: f64,
}

/// 105 km/h, the speed limit of both shipped maps (m/s).
const SPEED_LIMIT_MPS: f64 = 105.0 / 3.6;
/// Lane width of both shipped maps (m).
const LANE_WIDTH_M: f64 = 3.7;
/// The leftmost lane of both shipped maps.
const HIGHEST_LANE: u8 = 3;

impl MapConfig {
    /// The merge scenario's road: merge lane 0 (ramp from 450 m, merge lane 600–725 m)
    /// and freeway lanes 1–3 over 1400 m.
    pub fn merge() -> Self {
        let merge_start = 600.0;
        let merge_length = 125.0;
        MapConfig {
            lane_width_m: LANE_WIDTH_M,
            lowest_lane: 0,
            highest_lane: HIGHEST_LANE,
            length_m: 1400.0,
            ramp_start_x_m: Some(450.0),
            merge_start_x_m: Some(merge_start),
            merge_end_x_m: Some(merge_start + merge_length),
            speed_limit_mps: SPEED_LIMIT_MPS,
        }
    }

    /// The lane-change scenario's road: freeway lanes 1–3 over 2000 m, no merge lane.
    pub fn lane_change() -> Self {
        MapConfig {
            lane_width_m: LANE_WIDTH_M,
            lowest_lane: 1,
            highest_lane: HIGHEST_LANE,
            length_m: 2000.0,
            ramp_start_x_m: None,
            merge_start_x_m: None,
            merge_end_x_m: None,
            speed_limit_mps: SPEED_LIMIT_MPS,
        }
    }

    /// The merge area, if the map has a merge lane (all three x set; validation
    /// guarantees all or none).
    pub fn merge_area(&self) -> Option<MergeArea> {
        Some(MergeArea {
            ramp_start_x_m: self.ramp_start_x_m?,
            merge_start_x_m: self.merge_start_x_m?,
            merge_end_x_m: self.merge_end_x_m?,
        })
    }

    /// Whether lane `k` is on the map (somewhere along the road).
    pub fn has_lane(&self, k: u8) -> bool {
        k >= self.lowest_lane && k <= self.highest_lane
    }

    /// Centreline y of lane `k` (m), whether or not the lane is on the map.
    pub fn center_y(&self, k: u8) -> f64 {
        f64::from(k) * self.lane_width_m
    }

    /// The lane beyond `target` on its far side from `lane` (the lane a vehicle moving
    /// from `lane` into `target` could meet a vehicle coming from), if the map has it;
    /// `None` when `lane == target`.
    pub fn beyond(&self, lane: u8, target: u8) -> Option<u8> {
        let k = match lane.cmp(&target) {
            std::cmp::Ordering::Less => target.checked_add(1)?,
            std::cmp::Ordering::Greater => target.checked_sub(1)?,
            std::cmp::Ordering::Equal => return None,
        };
        self.has_lane(k).then_some(k)
    }

    /// Takes the `map.*` entries out of a node's merged parameter set and turns them into
    /// a map; `Ok(None)` when the set has none (a node given no map file). Errors name the
    /// full key (`map.lane_width_m`), where it was set and `node`.
    pub fn take_from(set: &mut ParamSet, node: &str) -> Result<Option<Self>, ParamError> {
        let prefix = format!("{GROUP}.");
        let keys: Vec<String> = set
            .iter()
            .filter(|(k, _)| k.starts_with(&prefix))
            .map(|(k, _)| k.to_owned())
            .collect();
        if keys.is_empty() {
            return Ok(None);
        }
        let mut group = ParamSet::new();
        for k in keys {
            if let Some(p) = set.remove(&k) {
                group.insert(k, p.value, p.origin);
            }
        }
        Self::from_group(&group, node).map(Some)
    }

    /// The map from a parameter set holding `map.*` keys (and nothing else); errors name
    /// `node`.
    pub fn from_group(group: &ParamSet, node: &str) -> Result<Self, ParamError> {
        from_params::<MapParams>(group)
            .map(|p| p.map)
            .map_err(|e| renamed(e, node))
    }

    /// Reads a map parameter file (its `map.*` entries for every node, `/**`); errors name
    /// the file and line.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ParamError> {
        let file = ParamFile::read(path)?;
        Self::from_file(&file)
    }

    /// Parses map parameter-file text (`name` for error messages).
    pub fn parse(text: &str, name: &str) -> Result<Self, ParamError> {
        Self::from_file(&ParamFile::parse(text, name)?)
    }

    fn from_file(file: &ParamFile) -> Result<Self, ParamError> {
        let mut set = file.params_for(&format!("/{GROUP}"));
        match Self::take_from(&mut set, GROUP)? {
            None => Err(ParamError::Missing {
                key: format!("{GROUP}.lane_width_m"),
                node: GROUP.to_owned(),
                near: " (the file has no `map.*` entries)".to_owned(),
            }),
            Some(map) => match set.iter().next() {
                None => Ok(map),
                Some((key, p)) => Err(ParamError::Unknown {
                    key: key.to_owned(),
                    origin: p.origin.clone(),
                    node: GROUP.to_owned(),
                    hint: ": a map file holds only `map.*`".to_owned(),
                }),
            },
        }
    }

    /// The shipped map parameter-file text of this map (`/**: ros__parameters: map: …`),
    /// without a header.
    pub fn to_param_yaml(&self) -> Result<String, ParamError> {
        riskmerge_params::to_param_yaml("/**", &MapParamsRef { map: self })
    }

    /// Check value ranges and the consistency of the merge lane, recording violations
    /// under `map.*` keys when called inside `check.group("map", …)`.
    pub fn validate(&self, c: &mut Checker) {
        c.range("lane_width_m", self.lane_width_m, Range::closed(2.0, 6.0));
        c.rule(
            "lowest_lane",
            self.lowest_lane,
            self.lowest_lane <= 1,
            "0 (with a merge lane) or 1",
        );
        c.rule(
            "highest_lane",
            self.highest_lane,
            self.highest_lane > self.lowest_lane && self.highest_lane <= 15,
            "above lowest_lane (at least two lanes), at most 15",
        );
        c.range("length_m", self.length_m, Range::closed(100.0, 100_000.0));
        c.range(
            "speed_limit_mps",
            self.speed_limit_mps,
            Range::closed(1.0, 70.0),
        );
        let merge = [
            self.ramp_start_x_m,
            self.merge_start_x_m,
            self.merge_end_x_m,
        ];
        let set = merge.iter().filter(|x| x.is_some()).count();
        c.rule(
            "merge_end_x_m",
            format!("{set} of ramp_start_x_m, merge_start_x_m, merge_end_x_m set"),
            set == 0 || set == 3,
            "all three merge-lane positions set, or none",
        );
        let has_merge = set == 3;
        c.rule(
            "lowest_lane",
            self.lowest_lane,
            has_merge == (self.lowest_lane == 0),
            "0 exactly when the merge-lane positions are set (lane 0 is the merge lane)",
        );
        if let Some(m) = self.merge_area() {
            let within = Range::closed(0.0, self.length_m);
            c.range("ramp_start_x_m", m.ramp_start_x_m, within);
            c.range("merge_start_x_m", m.merge_start_x_m, within);
            c.range("merge_end_x_m", m.merge_end_x_m, within);
            c.rule(
                "merge_start_x_m",
                m.merge_start_x_m,
                m.merge_start_x_m >= m.ramp_start_x_m,
                "at or after ramp_start_x_m",
            );
            c.rule(
                "merge_end_x_m",
                m.merge_end_x_m,
                m.merge_end_x_m > m.merge_start_x_m,
                "after merge_start_x_m",
            );
        }
    }
}

/// The `map` group as a parameter set sees it (keys `map.*`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapParams {
    map: MapConfig,
}

#[derive(Serialize)]
struct MapParamsRef<'a> {
    map: &'a MapConfig,
}

impl NodeConfig for MapParams {
    const NODE_NAME: &'static str = GROUP;

    fn validate(&self, c: &mut Checker) {
        c.group(GROUP, |c| self.map.validate(c));
    }
}

/// `e` with its node replaced by `node` (the map group is read inside that node).
fn renamed(e: ParamError, node: &str) -> ParamError {
    let node = node.to_owned();
    match e {
        ParamError::Unknown {
            key, origin, hint, ..
        } => ParamError::Unknown {
            key,
            origin,
            node,
            hint,
        },
        ParamError::Missing { key, near, .. } => ParamError::Missing { key, node, near },
        ParamError::Invalid {
            key, origin, msg, ..
        } => ParamError::Invalid {
            key,
            origin,
            node,
            msg,
        },
        ParamError::OutOfRange {
            key,
            origin,
            value,
            allowed,
            ..
        } => ParamError::OutOfRange {
            key,
            origin,
            node,
            value,
            allowed,
        },
        other => other,
    }
}

/// The map as `riskmerge params gen` documents it: the group `map.*` of the `/**` entry.
impl NodeConfig for MapConfig {
    const NODE_NAME: &'static str = GROUP;

    fn validate(&self, c: &mut Checker) {
        MapConfig::validate(self, c);
    }
}
