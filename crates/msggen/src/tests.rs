//! Parser, resolver, schema, hash and codegen tests.

use std::path::Path;

use crate::ast::{ArrayKind, BaseType, Literal, Primitive, TypeRef};
use crate::{MessageSet, generate_rust, parse_message, rihs01, ros2msg_text};

fn parse(text: &str) -> Result<crate::MessageSpec, crate::ParseError> {
    parse_message("pkg", "Sample", text, Path::new("pkg/msg/Sample.msg"))
}

fn parse_err(text: &str) -> String {
    match parse(text) {
        Ok(spec) => panic!("expected an error, parsed {spec:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn primitives_strings_and_arrays() {
    let spec = parse(
        "# doc of the message\n\n\
         bool flag\nbyte b\nchar c\nint8 i8\nuint64 big\nfloat32 f\nfloat64 d\n\
         string s\nstring<=5 bs\nwstring ws\n\
         float64[3] fixed\nint32[<=4] bounded\nuint8[] bytes\nstring<=3[2] names\n",
    )
    .unwrap();
    assert_eq!(spec.doc, "doc of the message");
    let types: Vec<(std::string::String, BaseType, ArrayKind)> = spec
        .fields
        .iter()
        .map(|f| (f.name.clone(), f.ty.base.clone(), f.ty.array))
        .collect();
    use ArrayKind::{Bounded, Fixed, Scalar, Unbounded};
    use Primitive::{
        Bool, Byte, Char, Float32, Float64, Int8, Int32, String as Str, Uint8, Uint64, WString,
    };
    let expect = [
        ("flag", Bool, Scalar),
        ("b", Byte, Scalar),
        ("c", Char, Scalar),
        ("i8", Int8, Scalar),
        ("big", Uint64, Scalar),
        ("f", Float32, Scalar),
        ("d", Float64, Scalar),
        ("s", Str(None), Scalar),
        ("bs", Str(Some(5)), Scalar),
        ("ws", WString(None), Scalar),
        ("fixed", Float64, Fixed(3)),
        ("bounded", Int32, Bounded(4)),
        ("bytes", Uint8, Unbounded),
        ("names", Str(Some(3)), Fixed(2)),
    ];
    assert_eq!(types.len(), expect.len());
    for ((name, base, array), (en, ep, ea)) in types.iter().zip(expect) {
        assert_eq!(name, en);
        assert_eq!(base, &BaseType::Primitive(ep), "{name}");
        assert_eq!(*array, ea, "{name}");
    }
    assert_eq!(spec.fields[3].line, 6, "int8 i8 is on line 6");
}

#[test]
fn nested_types_same_package_and_header_shorthand() {
    let spec = parse("Header header\ngeometry_msgs/Point[] points\nOther other\n").unwrap();
    let nested: Vec<(TypeRef, String)> = spec
        .fields
        .iter()
        .map(|f| match &f.ty.base {
            BaseType::Nested { target, spelled } => (target.clone(), spelled.clone()),
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(
        nested[0],
        (TypeRef::new("std_msgs", "Header"), "std_msgs/Header".into())
    );
    assert_eq!(
        nested[1],
        (
            TypeRef::new("geometry_msgs", "Point"),
            "geometry_msgs/Point".into()
        )
    );
    assert_eq!(
        nested[2],
        (TypeRef::new("pkg", "Other"), "pkg/Other".into())
    );
    assert_eq!(spec.fields[1].ty.array, ArrayKind::Unbounded);
}

#[test]
fn constants_defaults_and_comments() {
    let spec = parse(
        "uint8 SIDE_LEFT=0   # left\n\
         int8 NEG = -2\n\
         string NAME=\"a # not a comment\"\n\
         string BARE=hello world\n\
         float64 PI=3.25\n\
         bool YES=true\n\
         # speed [m/s]\n\
         float64 speed 1.5  # trailing\n\
         int32[3] xs [1, 2, 3]\n\
         string label 'x=y'\n",
    )
    .unwrap();
    let c: Vec<(&str, &Literal)> = spec
        .constants
        .iter()
        .map(|c| (c.name.as_str(), &c.value))
        .collect();
    assert_eq!(c[0], ("SIDE_LEFT", &Literal::Int(0)));
    assert_eq!(spec.constants[0].doc, "left");
    assert_eq!(c[1], ("NEG", &Literal::Int(-2)));
    assert_eq!(c[2], ("NAME", &Literal::Str("a # not a comment".into())));
    assert_eq!(c[3], ("BARE", &Literal::Str("hello world".into())));
    assert_eq!(c[4], ("PI", &Literal::Float(3.25)));
    assert_eq!(c[5], ("YES", &Literal::Bool(true)));
    assert_eq!(spec.fields[0].default, Some(Literal::Float(1.5)));
    assert_eq!(spec.fields[0].doc, "speed [m/s]\ntrailing");
    assert_eq!(
        spec.fields[1].default,
        Some(Literal::Array(vec![
            Literal::Int(1),
            Literal::Int(2),
            Literal::Int(3)
        ]))
    );
    assert_eq!(spec.fields[2].default, Some(Literal::Str("x=y".into())));
}

#[test]
fn errors_name_file_and_line() {
    let e = parse_err("float64 ok\nfloat65 bad\n");
    assert!(e.starts_with("pkg/msg/Sample.msg:2: "), "{e}");
    assert!(e.contains("float65"), "{e}");
    assert!(parse_err("uint8 X=256\n").contains(":1: constant `X`: value 256 is out of range"));
    assert!(parse_err("float64 Speed\n").contains("invalid field name `Speed`"));
    assert!(parse_err("float64 a\nfloat64 a\n").contains(":2: `a` is declared twice"));
    assert!(parse_err("float64\n").contains("has a type but no name"));
    assert!(parse_err("float64[0] a\n").contains("invalid array size"));
    assert!(parse_err("float64[x] a\n").contains("invalid array size"));
    assert!(parse_err("float64] a\n").contains("unbalanced"));
    assert!(parse_err("string<=0 a\n").contains("invalid bound"));
    assert!(parse_err("float64[2] a [1.0]\n").contains("array default has 1 elements"));
    assert!(parse_err("geometry_msgs/Point p 1\n").contains("cannot have a default"));
    assert!(parse_err("float64[2] A=1\n").contains("primitive non-array"));
    assert!(parse_err("uint8 lower=1\n").contains("invalid constant name"));
    assert!(parse_err("uint8 X=\n").contains("has no value"));
    assert!(parse_err("bad/Type/Name x\n").contains("invalid type"));
    assert!(parse_err("lowercase x\n").contains("unknown type `lowercase`"));
    let e = parse_message("pkg", "lower", "", Path::new("x.msg")).unwrap_err();
    assert!(e.to_string().contains("invalid message name"));
}

fn set_of(files: &[(&str, &str, &str)]) -> MessageSet {
    let mut set = MessageSet::new();
    for (pkg, name, text) in files {
        let path = format!("{pkg}/msg/{name}.msg");
        set.add_text(pkg, name, text, Path::new(&path)).unwrap();
    }
    set.resolve().unwrap();
    set
}

const TIME: &str = "int32 sec\nuint32 nanosec\n";
const HEADER: &str = "# comment\nbuiltin_interfaces/Time stamp\nstring frame_id\n";

#[test]
fn resolve_reports_unknown_types_duplicates_and_cycles() {
    let mut set = MessageSet::new();
    set.add_text(
        "pkg",
        "A",
        "float64 x\nMissing m\n",
        Path::new("pkg/msg/A.msg"),
    )
    .unwrap();
    let e = set.resolve().unwrap_err().to_string();
    assert_eq!(
        e,
        "pkg/msg/A.msg:2: field `m`: unknown type pkg/msg/Missing"
    );
    let e = set
        .add_text("pkg", "A", "float64 y\n", Path::new("other/A.msg"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("pkg/msg/A is defined twice"), "{e}");

    let mut set = MessageSet::new();
    set.add_text("pkg", "A", "B b\n", Path::new("A.msg"))
        .unwrap();
    set.add_text("pkg", "B", "A[] a\n", Path::new("B.msg"))
        .unwrap();
    let e = set.resolve().unwrap_err().to_string();
    assert!(
        e.starts_with("recursive type definition: pkg/msg/A -> pkg/msg/B -> pkg/msg/A"),
        "{e}"
    );
}

#[test]
fn hashes_of_standard_types_match_ros2_jazzy() {
    // Reference values: what ROS 2 Jazzy advertises (`ros2 topic info -v`), also in rosbags.
    let set = set_of(&[
        ("builtin_interfaces", "Time", TIME),
        ("std_msgs", "Header", HEADER),
        ("rosgraph_msgs", "Clock", "builtin_interfaces/Time clock\n"),
        ("std_msgs", "Empty", "# nothing\n"),
    ]);
    let h = |p: &str, n: &str| rihs01(&set, &TypeRef::new(p, n)).unwrap();
    assert_eq!(
        h("std_msgs", "Header"),
        "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"
    );
    assert_eq!(
        h("builtin_interfaces", "Time"),
        "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197"
    );
    assert_eq!(
        h("rosgraph_msgs", "Clock"),
        "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564"
    );
    assert_eq!(
        h("std_msgs", "Empty"),
        "RIHS01_20b625256f32d5dbc0d04fee44f43c41e51c70d3502f84b4a08e7a9c26a96312"
    );
}

#[test]
fn type_description_json_form() {
    let set = set_of(&[
        ("builtin_interfaces", "Time", TIME),
        ("std_msgs", "Header", HEADER),
    ]);
    let json = crate::type_description_json(&set, &TypeRef::new("std_msgs", "Header")).unwrap();
    let expected = concat!(
        r#"{"type_description": {"type_name": "std_msgs/msg/Header", "fields": ["#,
        r#"{"name": "stamp", "type": {"type_id": 1, "capacity": 0, "string_capacity": 0, "#,
        r#""nested_type_name": "builtin_interfaces/msg/Time"}}, "#,
        r#"{"name": "frame_id", "type": {"type_id": 17, "capacity": 0, "string_capacity": 0, "#,
        r#""nested_type_name": ""}}]}, "referenced_type_descriptions": ["#,
        r#"{"type_name": "builtin_interfaces/msg/Time", "fields": ["#,
        r#"{"name": "sec", "type": {"type_id": 6, "capacity": 0, "string_capacity": 0, "#,
        r#""nested_type_name": ""}}, "#,
        r#"{"name": "nanosec", "type": {"type_id": 7, "capacity": 0, "string_capacity": 0, "#,
        r#""nested_type_name": ""}}]}]}"#
    );
    assert_eq!(json, expected);
}

#[test]
fn field_type_ids_follow_type_description_interfaces() {
    use crate::hash::field_type_description as d;
    let t = |text: &str| crate::parser::parse_type("pkg", text).unwrap();
    assert_eq!(d(&t("char")).0, 3, "char is IDL uint8");
    assert_eq!(d(&t("byte")).0, 16);
    assert_eq!(d(&t("bool")).0, 15);
    assert_eq!(d(&t("string<=7")), (21, 0, 7, String::new()));
    assert_eq!(d(&t("string<=7[3]")), (21 + 48, 3, 7, String::new()));
    assert_eq!(d(&t("float32[<=5]")), (10 + 96, 5, 0, String::new()));
    assert_eq!(d(&t("wstring[]")), (18 + 144, 0, 0, String::new()));
    assert_eq!(d(&t("Foo[2]")), (1 + 48, 2, 0, "pkg/msg/Foo".to_string()));
}

#[test]
fn schema_text_matches_rosbag2() {
    // The case of rosbag2's test_local_message_definition_source (can_find_msg_deps).
    let set = set_of(&[
        ("rosbag2_test_msgdefs", "BasicMsg", "float32 c\n"),
        (
            "rosbag2_test_msgdefs",
            "ComplexMsg",
            "rosbag2_test_msgdefs/BasicMsg b\n",
        ),
    ]);
    let text = ros2msg_text(&set, &TypeRef::new("rosbag2_test_msgdefs", "ComplexMsg")).unwrap();
    assert_eq!(
        text,
        "rosbag2_test_msgdefs/BasicMsg b\n\n\
         ================================================================================\n\
         MSG: rosbag2_test_msgdefs/BasicMsg\nfloat32 c\n"
    );
}

#[test]
fn schema_text_writes_each_dependency_once_depth_first_sorted() {
    let set = set_of(&[
        ("builtin_interfaces", "Time", TIME),
        ("std_msgs", "Header", HEADER),
        ("p", "Leaf", "float64 x\n"),
        ("p", "Mid", "std_msgs/Header h\nLeaf l\n"),
        ("p", "Top", "Mid m\nLeaf[] leaves\nHeader header\n"),
    ]);
    let text = ros2msg_text(&set, &TypeRef::new("p", "Top")).unwrap();
    let names: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("MSG: "))
        .collect();
    // Top's deps sorted by spelling: p/Leaf, p/Mid, std_msgs/Header; Mid's deps after Mid
    // (p/Leaf already written, std_msgs/Header first reached there, with its Time).
    assert_eq!(
        names,
        [
            "p/Leaf",
            "p/Mid",
            "std_msgs/Header",
            "builtin_interfaces/Time"
        ]
    );
    assert!(text.starts_with("Mid m\nLeaf[] leaves\nHeader header\n\n===="));
}

#[test]
fn codegen_emits_types_constants_defaults() {
    let set = set_of(&[
        ("builtin_interfaces", "Time", TIME),
        ("std_msgs", "Header", HEADER),
        (
            "p",
            "Thing",
            "uint8 MODE_A=1\nstring NAME=\"x\"\nfloat32 GAIN=0.5\n\
             std_msgs/Header header\nstring type\nfloat64 w 1\nint32[40] big\nstring<=4[<=2] tags\n",
        ),
        ("p", "Nothing", ""),
    ]);
    let code = generate_rust(&set).unwrap();
    for needle in [
        "pub mod p {",
        "pub struct Thing {",
        "pub header: crate::std_msgs::msg::Header,",
        "pub r#type: ::std::string::String,",
        "pub big: [i32; 40],",
        "pub tags: ::std::vec::Vec<::std::string::String>,",
        "pub const MODE_A: u8 = 1u8;",
        "pub const NAME: &'static str = \"x\";",
        "pub const GAIN: f32 = 0.5;",
        "w: 1.0f64,",
        "const TYPE_NAME: &'static str = \"p/msg/Thing\";",
        "const DDS_TYPE_NAME: &'static str = \"p::msg::dds_::Thing_\";",
        "pub structure_needs_at_least_one_member: u8,",
        "crate::TypeInfo::of::<crate::p::msg::Thing>(),",
        "visitor.visit::<crate::std_msgs::msg::Header>();",
        "impl ::ros2_client::Message for Thing {}",
    ] {
        assert!(code.contains(needle), "missing `{needle}`");
    }
}

#[test]
fn codegen_rejects_wstring_with_location() {
    let set = set_of(&[("p", "W", "float64 a\nwstring w\n")]);
    let e = generate_rust(&set).unwrap_err().to_string();
    assert!(
        e.starts_with("p/msg/W.msg:2: field `w`: wstring is not supported"),
        "{e}"
    );
}

#[test]
fn load_tree_reads_package_directories() {
    let root = std::env::temp_dir().join(format!("msggen-tree-{}", std::process::id()));
    let dir = root.join("demo_msgs").join("msg");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("A.msg"), "float64 x\n").unwrap();
    std::fs::write(dir.join("B.msg"), "A a\nfloat64 y x\n").unwrap();
    std::fs::write(dir.join("notes.txt"), "ignored").unwrap();
    let mut set = MessageSet::new();
    let err = set.load_tree(&root).unwrap_err().to_string();
    assert!(
        err.ends_with("B.msg:2: default of `y`: invalid float64 value `x`"),
        "{err}"
    );
    std::fs::write(dir.join("B.msg"), "A a\n").unwrap();
    let mut set = MessageSet::new();
    let files = set.load_tree(&root).unwrap();
    assert_eq!(files.len(), 2);
    set.resolve().unwrap();
    assert_eq!(set.len(), 2);
    std::fs::remove_dir_all(&root).unwrap();
}
