//! The shipped map files load as the constructors; loading, errors and the lane helpers.

use riskmerge_map::{LANE_CHANGE_PARAM_FILE, MERGE_PARAM_FILE, MapConfig};
use riskmerge_params::{ParamError, ParamFile, RosArgs};

#[test]
fn shipped_files_load_as_the_constructors() {
    // The files are generated (`riskmerge params gen`, checked by tests/params_generated.rs);
    // here: what the nodes read from them is the constructors' road.
    assert_eq!(
        MapConfig::parse(MERGE_PARAM_FILE, "merge.param.yaml").unwrap(),
        MapConfig::merge()
    );
    assert_eq!(
        MapConfig::parse(LANE_CHANGE_PARAM_FILE, "lane_change.param.yaml").unwrap(),
        MapConfig::lane_change()
    );
}

#[test]
fn shipped_values_are_the_documented_road() {
    // Independent oracle: the numbers of docs/architecture (3.7 m lanes, merge lane
    // 600 + 125 m, ramp from 450 m, 105 km/h).
    let m = MapConfig::merge();
    assert_eq!(m.lane_width_m, 3.7);
    assert_eq!((m.lowest_lane, m.highest_lane), (0, 3));
    assert_eq!(m.length_m, 1400.0);
    assert_eq!(m.ramp_start_x_m, Some(450.0));
    assert_eq!(m.merge_start_x_m, Some(600.0));
    assert_eq!(m.merge_end_x_m, Some(725.0));
    assert_eq!(m.speed_limit_mps.to_bits(), 29.166666666666664f64.to_bits());
    let l = MapConfig::lane_change();
    assert_eq!((l.lowest_lane, l.highest_lane, l.length_m), (1, 3, 2000.0));
    assert!(l.merge_area().is_none());
}

/// A node's set: the merge map file for `/perception`, then `-p` overrides.
fn node_set(extra: &[&str]) -> riskmerge_params::ParamSet {
    let mut set = ParamFile::parse(MERGE_PARAM_FILE, "merge.param.yaml")
        .unwrap()
        .params_for("/perception");
    let mut a = vec!["--ros-args"];
    a.extend_from_slice(extra);
    let args = RosArgs::parse(a).unwrap().0;
    set.merge(
        args.params_for("/perception", "perception", "family")
            .unwrap(),
    );
    set
}

#[test]
fn take_from_splits_the_group_off_a_node_set() {
    let mut set = node_set(&["-p", "map.lane_width_m:=3.5", "-p", "other:=1"]);
    let map = MapConfig::take_from(&mut set, "perception")
        .unwrap()
        .unwrap();
    assert_eq!(map.lane_width_m, 3.5);
    assert_eq!(map.merge_end_x_m, Some(725.0));
    let left: Vec<&str> = set.iter().map(|(k, _)| k).collect();
    assert_eq!(left, ["other"]);
    let mut none = riskmerge_params::ParamSet::new();
    assert!(
        MapConfig::take_from(&mut none, "perception")
            .unwrap()
            .is_none()
    );
}

#[test]
fn errors_name_the_key_the_node_and_where() {
    let mut set = node_set(&["-p", "map.lane_width_m:=-1.0"]);
    let e = MapConfig::take_from(&mut set, "perception").unwrap_err();
    let ParamError::OutOfRange {
        key, node, origin, ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!(
        (key.as_str(), node.as_str()),
        ("map.lane_width_m", "perception")
    );
    assert!(origin.contains("map.lane_width_m:=-1.0"), "{origin}");

    let mut set = node_set(&["-p", "map.lane_widht_m:=3.0"]);
    let e = MapConfig::take_from(&mut set, "perception").unwrap_err();
    assert!(
        matches!(&e, ParamError::Unknown { key, .. } if key == "map.lane_widht_m"),
        "{e}"
    );

    // A merge lane needs all three positions, and lane 0 exactly with them.
    let text = LANE_CHANGE_PARAM_FILE.replace(
        "length_m: 2000.0",
        "length_m: 2000.0\n      merge_end_x_m: 725.0",
    );
    let e = MapConfig::parse(&text, "bad.yaml").unwrap_err();
    assert!(
        matches!(&e, ParamError::OutOfRange { key, origin, .. }
            if key == "map.merge_end_x_m" && origin.starts_with("bad.yaml:")),
        "{e}"
    );
    let text = MERGE_PARAM_FILE.replace("lowest_lane: 0", "lowest_lane: 1");
    let e = MapConfig::parse(&text, "bad.yaml").unwrap_err();
    assert!(
        matches!(&e, ParamError::OutOfRange { key, .. } if key == "map.lowest_lane"),
        "{e}"
    );
    let text = MERGE_PARAM_FILE.replace("merge_end_x_m: 725.0", "merge_end_x_m: 500.0");
    let e = MapConfig::parse(&text, "bad.yaml").unwrap_err();
    assert!(
        matches!(&e, ParamError::OutOfRange { key, .. } if key == "map.merge_end_x_m"),
        "{e}"
    );
    let text = MERGE_PARAM_FILE.replace("    map:\n", "    speed: 1.0\n    map:\n");
    let e = MapConfig::parse(&text, "bad.yaml").unwrap_err();
    assert!(
        matches!(&e, ParamError::Unknown { key, .. } if key == "speed"),
        "{e}"
    );
    let e = MapConfig::parse("/**:\n  ros__parameters:\n    x: 1\n", "empty.yaml").unwrap_err();
    assert!(matches!(&e, ParamError::Missing { .. }), "{e}");
}

#[test]
fn beyond_is_the_far_side_lane_on_the_map() {
    let m = MapConfig::merge();
    assert_eq!(m.beyond(0, 1), Some(2));
    assert_eq!(m.beyond(1, 2), Some(3));
    assert_eq!(m.beyond(2, 3), None); // no lane 4
    assert_eq!(m.beyond(3, 2), Some(1));
    assert_eq!(m.beyond(2, 1), Some(0));
    assert_eq!(m.beyond(1, 1), None);
    let l = MapConfig::lane_change();
    assert_eq!(l.beyond(2, 1), None); // no lane 0 without a merge lane
    assert_eq!(l.beyond(3, 2), Some(1));
    assert_eq!(l.center_y(2), 7.4);
}
