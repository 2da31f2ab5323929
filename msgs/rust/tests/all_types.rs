//! Every generated type: samples round-trip through CDR and JSON, the decoder rejects
//! malformed input without panicking, and the registry lists exactly the `.msg` files.

use std::path::{Path, PathBuf};

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{
    CdrError, RosMessage, TypeVisitor, all_types, find_type, from_cdr, to_cdr, visit_all_types,
};

struct RoundTrip {
    checked: Vec<&'static str>,
}

impl TypeVisitor for RoundTrip {
    fn visit<T: RosMessage + Sample>(&mut self) {
        let default_bytes = to_cdr(&T::default());
        assert_eq!(from_cdr::<T>(&default_bytes).unwrap(), T::default());
        for k in [0, 1, 2, 5, 1000] {
            let value = T::sample(k);
            assert_ne!(
                value,
                T::default(),
                "{} sample {k} is the default",
                T::TYPE_NAME
            );
            let bytes = to_cdr(&value);
            let back: T = from_cdr(&bytes).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(back, value, "{} CDR round trip", T::TYPE_NAME);
            let json = serde_json::to_string(&value).unwrap();
            let back: T = serde_json::from_str(&json).unwrap();
            assert_eq!(back, value, "{} JSON round trip", T::TYPE_NAME);
            let info = find_type(T::TYPE_NAME)
                .or_else(|| {
                    riskmerge_msgs::test_types::all_types()
                        .iter()
                        .find(|t| t.type_name == T::TYPE_NAME)
                })
                .unwrap();
            let via_registry = info.cdr_to_json(&bytes).unwrap();
            assert_eq!(via_registry, json, "{} registry JSON", T::TYPE_NAME);
            assert!(info.cdr_to_json(&bytes[..bytes.len() - 1]).is_err());
            truncations_fail::<T>(&bytes);
            corruption_does_not_panic::<T>(&bytes, k);
            // Up to 3 bytes of alignment padding after the body are accepted, 4 are not.
            let mut padded = bytes.clone();
            padded.extend_from_slice(&[0, 0, 0]);
            assert_eq!(from_cdr::<T>(&padded).unwrap(), value);
            padded.push(0);
            assert!(matches!(
                from_cdr::<T>(&padded),
                Err(CdrError::TrailingBytes { extra: 4, .. })
            ));
        }
        self.checked.push(T::TYPE_NAME);
    }
}

fn truncations_fail<T: RosMessage>(bytes: &[u8]) {
    for len in 0..bytes.len() {
        // A prefix lacks at least one byte of some field (the body has no end padding);
        // prefixes within 3 bytes of the end could only pass as "padding" if the body
        // itself were shorter, which it is not.
        assert!(
            from_cdr::<T>(&bytes[..len]).is_err(),
            "{}: prefix of {len}/{} bytes accepted",
            T::TYPE_NAME,
            bytes.len()
        );
    }
}

fn corruption_does_not_panic<T: RosMessage>(bytes: &[u8], seed: u32) {
    let mut state = u64::from(seed).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    for _ in 0..64 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let mut copy = bytes.to_vec();
        let at = 4 + (state as usize) % (copy.len() - 4);
        copy[at] = (state >> 32) as u8;
        // Huge lengths where a u32 count/length could be.
        if copy.len() >= 12 {
            let at4 = 4 + ((state >> 40) as usize % ((copy.len() - 4) / 4)) * 4;
            if at4 + 4 <= copy.len() {
                copy[at4..at4 + 4].copy_from_slice(&[0xff, 0xff, 0xff, 0xff]);
            }
        }
        let _ = from_cdr::<T>(&copy);
    }
}

#[test]
fn every_type_round_trips_and_rejects_malformed_input() {
    let mut v = RoundTrip { checked: vec![] };
    visit_all_types(&mut v);
    let registry: Vec<&str> = all_types().iter().map(|t| t.type_name).collect();
    assert_eq!(v.checked, registry);
    let mut v = RoundTrip { checked: vec![] };
    riskmerge_msgs::test_types::visit_all_types(&mut v);
    assert!(v.checked.contains(&"riskmerge_test_msgs/msg/Uses"));
}

fn msgs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn msg_files() -> Vec<String> {
    let mut names = Vec::new();
    let own = msgs_dir().join("msg");
    for e in std::fs::read_dir(&own).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "msg") {
            let stem = p.file_stem().unwrap().to_str().unwrap();
            names.push(format!("riskmerge_msgs/msg/{stem}"));
        }
    }
    for pkg in std::fs::read_dir(msgs_dir().join("std")).unwrap() {
        let pkg = pkg.unwrap().path();
        let pkg_name = pkg.file_name().unwrap().to_str().unwrap().to_string();
        for e in std::fs::read_dir(pkg.join("msg")).unwrap() {
            let p = e.unwrap().path();
            let stem = p.file_stem().unwrap().to_str().unwrap();
            names.push(format!("{pkg_name}/msg/{stem}"));
        }
    }
    names.sort();
    names
}

#[test]
fn registry_lists_every_msg_file() {
    let names: Vec<&str> = all_types().iter().map(|t| t.type_name).collect();
    assert_eq!(names, msg_files());
    for t in all_types() {
        let hex = t.type_hash.strip_prefix("RIHS01_").unwrap();
        assert_eq!(hex.len(), 64);
        assert!(
            hex.bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        );
        assert_eq!(
            t.dds_type_name,
            format!("{}::msg::dds_::{}_", t.package(), t.name())
        );
    }
    let h = find_type("std_msgs/Header").unwrap();
    assert_eq!(h.type_name, "std_msgs/msg/Header");
    assert_eq!(find_type("std_msgs/msg/Header"), Some(h));
    assert!(find_type("std_msgs/msg/Nope").is_none());
}

#[test]
fn schema_text_is_rosbag2_concatenation() {
    use riskmerge_msgs::std_msgs::msg::Header;
    let read = |rel: &str| std::fs::read_to_string(msgs_dir().join(rel)).unwrap();
    let expected = format!(
        "{}\n{}\nMSG: builtin_interfaces/Time\n{}",
        read("std/std_msgs/msg/Header.msg"),
        "=".repeat(80),
        read("std/builtin_interfaces/msg/Time.msg")
    );
    assert_eq!(Header::SCHEMA_TEXT, expected);
    assert_eq!(Header::package(), "std_msgs");
    assert_eq!(Header::name(), "Header");
    assert_eq!(Header::DDS_TYPE_NAME, "std_msgs::msg::dds_::Header_");
}

#[test]
fn malformed_headers_and_values_are_errors() {
    use riskmerge_msgs::builtin_interfaces::msg::Time;
    use riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle;
    use riskmerge_msgs::std_msgs::msg::Header;
    assert!(matches!(
        from_cdr::<Time>(&[0, 1]),
        Err(CdrError::TooShort { len: 2, .. })
    ));
    assert!(matches!(
        from_cdr::<Time>(&[0, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]),
        Err(CdrError::UnsupportedRepresentation { id: [0, 7], .. })
    ));
    // bool 2
    let mut b = to_cdr(&PerceivedVehicle::default());
    b[4] = 2;
    let e = from_cdr::<PerceivedVehicle>(&b).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("riskmerge_msgs/msg/PerceivedVehicle: malformed")
    );
    // string length near u32::MAX
    let mut b = to_cdr(&Header::default());
    b[12..16].copy_from_slice(&0xffff_fff0u32.to_le_bytes());
    assert!(matches!(
        from_cdr::<Header>(&b),
        Err(CdrError::Malformed { .. })
    ));
    // invalid UTF-8
    let mut b = to_cdr(&Header {
        frame_id: "ab".into(),
        ..Header::default()
    });
    b[16] = 0xff;
    assert!(from_cdr::<Header>(&b).is_err());
}
