//! CDR bytes of hand-built values against layouts derived by hand from the XCDR1 rules:
//! little endian, each primitive aligned to its size relative to the start of the body
//! (after the 4-byte encapsulation header), strings as u32 length (with NUL) + bytes + NUL,
//! sequences as u32 count + elements, fixed arrays without a count, no padding at the end.

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::diagnostic_msgs::msg::{DiagnosticStatus, KeyValue};
use riskmerge_msgs::geometry_msgs::msg::{Point, Quaternion};
use riskmerge_msgs::radar_msgs::msg::RadarTrack;
use riskmerge_msgs::riskmerge_msgs::msg::{
    LaneChangeRisk, PerceivedVehicle, SideRisk, TrafficState, VehicleState,
};
use riskmerge_msgs::sensor_msgs::msg::NavSatStatus;
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_msgs::{RosMessage, from_cdr, to_cdr};

fn body<T: RosMessage>(value: &T) -> Vec<u8> {
    let bytes = to_cdr(value);
    assert_eq!(
        bytes[..4],
        [0x00, 0x01, 0x00, 0x00],
        "CDR_LE encapsulation header"
    );
    let back: T = from_cdr(&bytes).expect("decodes");
    assert_eq!(&back, value, "round trip of {}", T::TYPE_NAME);
    bytes[4..].to_vec()
}

fn f64le(v: f64) -> [u8; 8] {
    v.to_le_bytes()
}

#[test]
fn time_is_two_little_endian_words() {
    let t = Time {
        sec: -2,
        nanosec: 300_000_000, // 0x11E1A300
    };
    assert_eq!(body(&t), [0xfe, 0xff, 0xff, 0xff, 0x00, 0xa3, 0xe1, 0x11]);
}

#[test]
fn header_string_has_length_with_nul() {
    let h = Header {
        stamp: Time { sec: 1, nanosec: 2 },
        frame_id: "map".into(),
    };
    assert_eq!(
        body(&h),
        [1, 0, 0, 0, 2, 0, 0, 0, 4, 0, 0, 0, b'm', b'a', b'p', 0]
    );
}

#[test]
fn int8_then_uint16_pads_one_byte() {
    let s = NavSatStatus {
        status: NavSatStatus::STATUS_NO_FIX,
        service: NavSatStatus::SERVICE_GLONASS,
    };
    assert_eq!(body(&s), [0xff, 0x00, 0x02, 0x00]);
}

#[test]
fn bool_then_u32_then_f64_alignment() {
    let v = PerceivedVehicle {
        present: true,
        track_id: 7,
        gap_m: 1.5,
        speed_mps: 2.0,
        accel_mps2: -0.5,
        relative_position: Point {
            x: 3.0,
            y: -1.0,
            z: 0.0,
        },
        length_m: 4.5,
    };
    let mut expected = vec![1, 0, 0, 0, 7, 0, 0, 0];
    for x in [1.5, 2.0, -0.5, 3.0, -1.0, 0.0, 4.5] {
        expected.extend_from_slice(&f64le(x));
    }
    assert_eq!(body(&v), expected);
    assert_eq!(expected.len(), 64);
}

#[test]
fn strings_and_nested_sequence_realign() {
    let s = DiagnosticStatus {
        level: DiagnosticStatus::ERROR,
        name: "a".into(),
        message: String::new(),
        hardware_id: "hw".into(),
        values: vec![KeyValue {
            key: "k".into(),
            value: "v".into(),
        }],
    };
    let expected: Vec<u8> = [
        &[2, 0, 0, 0][..],               // level, pad to 4
        &[2, 0, 0, 0, b'a', 0, 0, 0],    // "a": len 2, 'a', NUL, pad to 12
        &[1, 0, 0, 0, 0, 0, 0, 0],       // "": len 1, NUL, pad to 20
        &[3, 0, 0, 0, b'h', b'w', 0, 0], // "hw", pad to 28
        &[1, 0, 0, 0],                   // one KeyValue
        &[2, 0, 0, 0, b'k', 0, 0, 0],    // key "k", pad to 40
        &[2, 0, 0, 0, b'v', 0],          // value "v", no padding at the end
    ]
    .concat();
    assert_eq!(body(&s), expected);
}

#[test]
fn side_risk_offsets() {
    let s = SideRisk {
        side: SideRisk::SIDE_LAG,
        vehicle_seen: true,
        track_id: 3,
        gap_m: 10.0,
        posterior: 0.25,
        posterior_rule: SideRisk::POSTERIOR_BOTH_ZERO_PRIOR,
        ttc_s: f64::INFINITY,
        ttc_finite: false,
        ttc_threshold_s: 2.0,
        conflict: true,
        ..SideRisk::default()
    };
    let b = body(&s);
    assert_eq!(b.len(), 129);
    assert_eq!(b[..8], [1, 1, 0, 0, 3, 0, 0, 0]);
    assert_eq!(b[8..16], f64le(10.0)); // gap_m
    assert_eq!(b[88..96], f64le(0.25)); // posterior: 11th f64 after gap_m at 8
    assert_eq!(b[96], 2); // posterior_rule
    assert_eq!(b[97..104], [0; 7]); // padding to 8
    assert_eq!(b[104..112], f64le(f64::INFINITY)); // ttc_s
    assert_eq!(b[112], 0); // ttc_finite
    assert_eq!(b[120..128], f64le(2.0)); // ttc_threshold_s
    assert_eq!(b[128], 1); // conflict
}

#[test]
fn radar_track_fixed_arrays_have_no_count() {
    let mut t = RadarTrack {
        classification: RadarTrack::DYNAMIC,
        ..RadarTrack::default()
    };
    t.uuid.uuid = std::array::from_fn(|i| i as u8);
    t.position.x = 12.5;
    t.position_covariance = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    t.size_covariance[5] = -1.0;
    let b = body(&t);
    assert_eq!(b.len(), 212);
    assert_eq!(b[..16], std::array::from_fn::<u8, 16, _>(|i| i as u8));
    assert_eq!(b[16..24], f64le(12.5));
    assert_eq!(b[112..116], [2, 0, 0, 0]); // u16 classification, pad to 4
    assert_eq!(b[116..120], 1.0f32.to_le_bytes());
    assert_eq!(b[136..140], 6.0f32.to_le_bytes());
    assert_eq!(b[208..212], (-1.0f32).to_le_bytes());
}

#[test]
fn sequence_of_structs_after_u64() {
    let s = TrafficState {
        header: Header::default(),
        step: 5,
        vehicles: vec![VehicleState {
            id: 9,
            x_m: 1.0,
            lane: -1,
            width_m: 1.8,
            is_av: true,
            ..VehicleState::default()
        }],
    };
    let b = body(&s);
    assert_eq!(b.len(), 97);
    assert_eq!(b[..16], [0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(b[16..24], 5u64.to_le_bytes());
    assert_eq!(b[24..28], [1, 0, 0, 0]); // one vehicle
    assert_eq!(b[28..32], [9, 0, 0, 0]); // id; x_m is then 8-aligned at 32
    assert_eq!(b[32..40], f64le(1.0));
    assert_eq!(b[72..76], (-1i32).to_le_bytes()); // lane
    assert_eq!(b[88..96], f64le(1.8)); // width_m after pad 76..80 and length_m
    assert_eq!(b[96], 1);
}

#[test]
fn defaults_are_ros_defaults_and_constants_exist() {
    assert_eq!(
        Quaternion::default(),
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0
        }
    );
    let h = Header::default();
    assert_eq!(
        (h.stamp.sec, h.stamp.nanosec, h.frame_id.as_str()),
        (0, 0, "")
    );
    assert_eq!(SideRisk::SIDE_LEAD, 0);
    assert_eq!(SideRisk::SIDE_LAG, 1);
    assert_eq!(LaneChangeRisk::STAGE_IDLE, 0);
    assert_eq!(LaneChangeRisk::STAGE_GAP_SELECTION_DOWNSTREAM, 1);
    assert_eq!(LaneChangeRisk::STAGE_GAP_SELECTION_UPSTREAM, 2);
    assert_eq!(LaneChangeRisk::STAGE_MANEUVERING, 3);
    assert_eq!(NavSatStatus::STATUS_UNKNOWN, -2i8);
    assert_eq!(NavSatStatus::SERVICE_GALILEO, 8u16);
    assert_eq!(DiagnosticStatus::STALE, 3u8);
}

#[test]
fn big_endian_payloads_decode() {
    let bytes = [
        0x00, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xfe, 0x11, 0xe1, 0xa3, 0x00,
    ];
    let t: Time = from_cdr(&bytes).unwrap();
    assert_eq!((t.sec, t.nanosec), (-2, 300_000_000));
}
