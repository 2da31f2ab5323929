//! Untyped (raw CDR) publishers and subscriptions for tools that handle any type by name:
//! the recorder keeps the bytes exactly as received, `bag play` writes recorded bytes back.
//!
//! A [`RawCdr`] is the serialized payload with its 4-byte encapsulation header
//! (`00 01 00 00` = XCDR1 little endian), i.e. what MCAP `cdr` channels store. Raw endpoints
//! are plain DDS readers/writers on the node's participant; they are not listed in the
//! node's `ros_discovery_info` entry (`ros2 node info`), but are visible in the DDS graph.

use ros2_client::{MessageInfo, QosProfile};
use rustdds::no_key::{
    DataWriter, Decode, DefaultDecoder, DeserializerAdapter, SerializerAdapter, SimpleDataReader,
};
use rustdds::{QosPolicies, RepresentationIdentifier};
use thiserror::Error;

use crate::error::RosError;
use crate::graph::{dds_type_name, ros_type_name};
use crate::names::dds_topic_name;
use crate::node::NodeHandle;

/// Payload with its encapsulation header.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawCdr(pub Vec<u8>);

/// A raw payload could not be written (only XCDR1 little endian goes out).
#[derive(Debug, Error)]
#[error("{0}")]
pub struct RawError(String);

/// RustDDS adapter that keeps or writes the bytes as they are.
#[derive(Debug, Clone, Copy)]
pub struct RawAdapter;

/// Decoder of [`RawAdapter`].
#[derive(Debug, Clone, Copy)]
pub struct RawDecoder;

const ACCEPTED: [RepresentationIdentifier; 4] = [
    RepresentationIdentifier::CDR_LE,
    RepresentationIdentifier::CDR_BE,
    RepresentationIdentifier::PL_CDR_LE,
    RepresentationIdentifier::PL_CDR_BE,
];

impl DeserializerAdapter<RawCdr> for RawAdapter {
    type Error = RawError;
    type Decoded = RawCdr;

    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &ACCEPTED
    }

    fn transform_decoded(decoded: RawCdr) -> RawCdr {
        decoded
    }
}

impl DefaultDecoder<RawCdr> for RawAdapter {
    type Decoder = RawDecoder;
    const DECODER: RawDecoder = RawDecoder;
}

impl<'de> Decode<'de, RawCdr> for RawDecoder {
    type Error = RawError;

    fn decode_bytes(
        self,
        input_bytes: &'de [u8],
        encoding: RepresentationIdentifier,
    ) -> Result<RawCdr, RawError> {
        let mut v = Vec::with_capacity(input_bytes.len() + 4);
        v.extend_from_slice(&encoding.to_bytes());
        v.extend_from_slice(&[0, 0]);
        v.extend_from_slice(input_bytes);
        Ok(RawCdr(v))
    }
}

impl SerializerAdapter<RawCdr> for RawAdapter {
    type Error = RawError;

    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }

    fn to_bytes(value: &RawCdr) -> Result<rustdds::bytes::Bytes, RawError> {
        match value.0.split_at_checked(4) {
            Some(([0x00, 0x01, _, _], body)) => Ok(rustdds::bytes::Bytes::copy_from_slice(body)),
            Some((h, _)) => Err(RawError(format!(
                "only XCDR1 little endian (header 00 01 ..) can be written, got {h:02x?}"
            ))),
            None => Err(RawError(format!(
                "{} bytes: shorter than the 4-byte encapsulation header",
                value.0.len()
            ))),
        }
    }
}

/// A subscription that yields the bytes of every sample.
pub struct RawSubscription {
    pub(crate) reader: SimpleDataReader<RawCdr, RawAdapter>,
    pub(crate) topic: String,
    pub(crate) type_name: String,
}

impl RawSubscription {
    /// Takes the oldest unread sample, if any.
    pub fn take(&self) -> Result<Option<(RawCdr, MessageInfo)>, RosError> {
        self.reader.drain_read_notifications();
        match self.reader.try_take_one() {
            Ok(Some(dcc)) => {
                let info = MessageInfo::from(&dcc);
                Ok(Some((dcc.sample, info)))
            }
            Ok(None) => Ok(None),
            Err(e) => Err(RosError::Receive {
                topic: self.topic.clone(),
                reason: e.to_string(),
            }),
        }
    }

    /// Fully qualified topic name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// ROS type name (`pkg/msg/Type`).
    pub fn type_name(&self) -> &str {
        &self.type_name
    }

    /// The RustDDS reader (async streams, mio registration).
    pub fn reader(&self) -> &SimpleDataReader<RawCdr, RawAdapter> {
        &self.reader
    }
}

/// A publisher of pre-serialized samples.
pub struct RawPublisher {
    pub(crate) writer: DataWriter<RawCdr, RawAdapter>,
    pub(crate) topic: String,
    pub(crate) type_name: String,
}

impl RawPublisher {
    /// Writes one sample given with its encapsulation header (XCDR1 little endian).
    pub fn publish(&self, cdr: &[u8]) -> Result<(), RosError> {
        self.writer
            .write(RawCdr(cdr.to_vec()), Some(rustdds::Timestamp::now()))
            .map_err(|e| RosError::Publish {
                topic: self.topic.clone(),
                reason: e.to_string(),
            })
    }

    /// Fully qualified topic name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// ROS type name (`pkg/msg/Type`).
    pub fn type_name(&self) -> &str {
        &self.type_name
    }
}

impl NodeHandle {
    fn raw_topic(
        &mut self,
        topic: &str,
        ros_type: &str,
        qos: &QosProfile,
    ) -> Result<(String, String, rustdds::Topic), RosError> {
        let dds_type = dds_type_name(ros_type)?;
        let resolved = self.resolve_topic(topic)?;
        self.context().claim_topic(&resolved, &dds_type)?;
        let dds_topic = self
            .context()
            .inner()
            .domain_participant()
            .create_topic(
                dds_topic_name(&resolved),
                dds_type,
                &QosPolicies::from(qos),
                rustdds::TopicKind::NoKey,
            )
            .map_err(|e| RosError::Create {
                what: "topic",
                topic: resolved.clone(),
                reason: e.to_string(),
            })?;
        let type_name = ros_type_name(&dds_topic_type(&dds_topic)).unwrap_or_default();
        Ok((resolved, type_name, dds_topic))
    }

    /// A raw subscription to `topic` carrying ROS type `ros_type` (`pkg/msg/Type`).
    pub fn raw_subscription(
        &mut self,
        topic: &str,
        ros_type: &str,
        qos: QosProfile,
    ) -> Result<RawSubscription, RosError> {
        let qos = self.qos_for(topic, crate::qos_overrides::Endpoint::Subscription, qos)?;
        let (resolved, type_name, dds_topic) = self.raw_topic(topic, ros_type, &qos)?;
        let err = |e: rustdds::dds::CreateError| RosError::Create {
            what: "subscription",
            topic: resolved.clone(),
            reason: e.to_string(),
        };
        let dds_qos = QosPolicies::from(&qos);
        let subscriber = self
            .context()
            .inner()
            .domain_participant()
            .create_subscriber(&dds_qos)
            .map_err(err)?;
        let reader = subscriber
            .create_simple_datareader_no_key::<RawCdr, RawAdapter>(&dds_topic, Some(dds_qos))
            .map_err(err)?;
        Ok(RawSubscription {
            reader,
            topic: resolved,
            type_name,
        })
    }

    /// A raw publisher on `topic` carrying ROS type `ros_type` (`pkg/msg/Type`).
    pub fn raw_publisher(
        &mut self,
        topic: &str,
        ros_type: &str,
        qos: QosProfile,
    ) -> Result<RawPublisher, RosError> {
        let qos = self.qos_for(topic, crate::qos_overrides::Endpoint::Publisher, qos)?;
        let (resolved, type_name, dds_topic) = self.raw_topic(topic, ros_type, &qos)?;
        let err = |e: rustdds::dds::CreateError| RosError::Create {
            what: "publisher",
            topic: resolved.clone(),
            reason: e.to_string(),
        };
        let dds_qos = QosPolicies::from(&qos);
        let publisher = self
            .context()
            .inner()
            .domain_participant()
            .create_publisher(&dds_qos)
            .map_err(err)?;
        let writer = publisher
            .create_datawriter_no_key::<RawCdr, RawAdapter>(&dds_topic, Some(dds_qos))
            .map_err(err)?;
        Ok(RawPublisher {
            writer,
            topic: resolved,
            type_name,
        })
    }
}

fn dds_topic_type(topic: &rustdds::Topic) -> String {
    use rustdds::TopicDescription;
    topic.get_type().name().to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decode_prepends_the_header_and_encode_strips_it() {
        let raw = RawDecoder
            .decode_bytes(&[1, 2, 3], RepresentationIdentifier::CDR_LE)
            .unwrap();
        assert_eq!(raw.0, [0, 1, 0, 0, 1, 2, 3]);
        let out = RawAdapter::to_bytes(&raw).unwrap();
        assert_eq!(&out[..], &[1, 2, 3]);
        assert!(RawAdapter::to_bytes(&RawCdr(vec![0, 0, 0, 0, 9])).is_err());
        assert!(RawAdapter::to_bytes(&RawCdr(vec![0])).is_err());
        assert!(RawAdapter::to_bytes(&RawCdr(vec![0, 1, 0])).is_err());
        assert!(
            RawAdapter::to_bytes(&RawCdr(vec![0, 1, 0, 0]))
                .unwrap()
                .is_empty()
        );
    }
}
