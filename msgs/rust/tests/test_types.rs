//! The test-only types of `msgs/rust/testdata`: `.msg` defaults, bounded strings and
//! sequences, an empty message, long arrays and keyword field names, by hand-derived bytes.

use riskmerge_msgs::test_types::riskmerge_test_msgs::msg::{Bounded, Empty, Uses};
use riskmerge_msgs::{RosMessage, from_cdr, to_cdr};

#[test]
fn msg_defaults_and_constants() {
    let b = Bounded::default();
    assert_eq!(b.name, "abc");
    assert_eq!(b.values, vec![1, -2]);
    assert_eq!(b.tags, [String::new(), String::new()]);
    assert!(b.words.is_empty() && b.data.is_empty());
    assert_eq!(b.b, 7);
    assert_eq!(b.f, [1.0, 2.0, 3.5]);
    assert!(b.flag);
    assert_eq!(Bounded::BIG, u64::MAX);
    let u = Uses::default();
    assert_eq!(u.big, [0.0; 40]);
    assert_eq!((u.r#type.as_str(), u.r#match, u.r#loop), ("", 0, 0));
    assert_eq!(u.e, Empty::default());
}

#[test]
fn empty_message_is_one_placeholder_byte() {
    assert_eq!(to_cdr(&Empty::default()), [0, 1, 0, 0, 0]);
    assert!(from_cdr::<Empty>(&[0, 1, 0, 0]).is_err());
}

#[test]
fn bounded_layout() {
    let v = Bounded {
        name: "ab".into(),
        values: vec![-1],
        tags: ["x".into(), String::new()],
        words: vec![],
        b: 0x80,
        data: vec![1, 2, 3],
        f: [0.5, 0.0, 0.0],
        flag: false,
    };
    let bytes = to_cdr(&v);
    let expected: Vec<u8> = [
        &[0, 1, 0, 0][..],
        &[3, 0, 0, 0, b'a', b'b', 0, 0], // name, pad to 8
        &[1, 0, 0, 0, 0xff, 0xff, 0, 0], // values: count 1, -1i16, pad to 16
        &[2, 0, 0, 0, b'x', 0, 0, 0],    // tags[0] (fixed array: no count), pad to 24
        &[1, 0, 0, 0, 0],                // tags[1] = "" at 24..29
        &[0, 0, 0, 0, 0, 0, 0],          // pad 29..32, words: count 0 at 32..36
        &[0x80, 0, 0, 0],                // b at 36, pad to 40
        &[3, 0, 0, 0, 1, 2, 3, 0],       // data, pad to 48
        &0.5f32.to_le_bytes(),           // f at 48
        &[0; 8],
        &[0], // flag at 60
    ]
    .concat();
    assert_eq!(bytes, expected);
    assert_eq!(from_cdr::<Bounded>(&bytes).unwrap(), v);
}

#[test]
fn registry_of_test_types_is_separate() {
    let names: Vec<&str> = riskmerge_msgs::test_types::all_types()
        .iter()
        .map(|t| t.type_name)
        .collect();
    assert!(names.contains(&Uses::TYPE_NAME));
    assert!(riskmerge_msgs::find_type(Uses::TYPE_NAME).is_none());
}
