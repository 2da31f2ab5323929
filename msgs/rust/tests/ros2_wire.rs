//! Our CDR bytes equal what ros2-client's DDS backend (rustdds' `CDRSerializerAdapter`, used
//! by `Publisher<M>`) produces, for samples of every type; with the `ros2` feature
//! (`cargo test -p riskmerge_msgs --features ros2`) the generated types also implement
//! `ros2_client::Message`.

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, TypeVisitor, to_cdr, visit_all_types};
use ros2_client::dds::rustdds::no_key::SerializerAdapter;
use ros2_client::dds::rustdds::{CDRSerializerAdapter, RepresentationIdentifier};

struct Wire(usize);

impl TypeVisitor for Wire {
    fn visit<T: RosMessage + Sample>(&mut self) {
        assert_eq!(
            <CDRSerializerAdapter<T> as SerializerAdapter<T>>::output_encoding(),
            RepresentationIdentifier::CDR_LE
        );
        for k in [1, 2, 7] {
            let v = T::sample(k);
            let theirs = <CDRSerializerAdapter<T> as SerializerAdapter<T>>::to_bytes(&v)
                .unwrap_or_else(|e| panic!("{}: {e}", T::TYPE_NAME));
            let ours = to_cdr(&v);
            assert_eq!(ours[..4], [0, 1, 0, 0]);
            assert_eq!(&ours[4..], &theirs[..], "{}", T::TYPE_NAME);
        }
        self.0 += 1;
    }
}

#[test]
fn bytes_equal_ros2_client_publisher_encoding() {
    let mut w = Wire(0);
    visit_all_types(&mut w);
    assert_eq!(w.0, riskmerge_msgs::all_types().len());
    let mut w = Wire(0);
    riskmerge_msgs::test_types::visit_all_types(&mut w);
    assert_eq!(w.0, riskmerge_msgs::test_types::all_types().len());
}

#[cfg(feature = "ros2")]
fn is_message<T: ros2_client::Message>() {}

#[cfg(feature = "ros2")]
#[test]
fn generated_types_implement_ros2_client_message() {
    is_message::<riskmerge_msgs::riskmerge_msgs::msg::MergeRisk>();
    is_message::<riskmerge_msgs::rosgraph_msgs::msg::Clock>();
    is_message::<riskmerge_msgs::radar_msgs::msg::RadarTracks>();
}
