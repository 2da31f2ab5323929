//! Errors of DDS entity creation and I/O, each naming the node or topic involved.

use thiserror::Error;

use crate::env::EnvError;
use crate::names::NameError;
use crate::participant::ParticipantError;

/// Something the DDS layer refused.
#[derive(Debug, Error)]
pub enum RosError {
    /// A `ROS_*` variable is invalid.
    #[error(transparent)]
    Env(#[from] EnvError),
    /// A node, namespace, topic or remap name is invalid.
    #[error(transparent)]
    Name(#[from] NameError),
    /// The DDS participant could not be created.
    #[error(transparent)]
    Participant(#[from] ParticipantError),
    /// `ros2-client` refused to create the node.
    #[error("cannot create node {node}: {reason}")]
    Node {
        /// Fully qualified node name.
        node: String,
        /// The library's message.
        reason: String,
    },
    /// A message type name is not `pkg/msg/Type`.
    #[error("message type {type_name:?} is not of the form pkg/msg/Type")]
    TypeName {
        /// The type name found.
        type_name: String,
    },
    /// One participant uses a topic with two different types.
    #[error("topic {topic} already has type {existing}; cannot use it with {requested}")]
    TypeConflict {
        /// Fully qualified topic name.
        topic: String,
        /// DDS type already registered.
        existing: String,
        /// DDS type asked for now.
        requested: String,
    },
    /// Creating a publisher or subscription failed.
    #[error("cannot create the {what} on {topic}: {reason}")]
    Create {
        /// `publisher` or `subscription`.
        what: &'static str,
        /// Fully qualified topic name.
        topic: String,
        /// The library's message.
        reason: String,
    },
    /// A ROS parameter this crate reads (`use_sim_time`) has the wrong type.
    #[error("parameter {name} ({origin}): {reason}")]
    Parameter {
        /// Parameter name.
        name: String,
        /// Where it was set (file:line or command line).
        origin: String,
        /// What is expected.
        reason: String,
    },
    /// Writing a sample failed.
    #[error("publishing on {topic} failed: {reason}")]
    Publish {
        /// Fully qualified topic name.
        topic: String,
        /// The library's message.
        reason: String,
    },
    /// A received sample could not be decoded (malformed CDR or wrong type); the sample is
    /// skipped and the subscription keeps working.
    #[error("malformed sample on {topic}: {reason}")]
    Malformed {
        /// Fully qualified topic name.
        topic: String,
        /// The decoder's message.
        reason: String,
    },
    /// Reading failed for another reason.
    #[error("receiving on {topic} failed: {reason}")]
    Receive {
        /// Fully qualified topic name.
        topic: String,
        /// The library's message.
        reason: String,
    },
}

impl RosError {
    /// True for errors in the configuration (environment variables, names, type names,
    /// static peers) rather than at run time; nodes exit with status 2 for these.
    pub fn is_config_error(&self) -> bool {
        matches!(
            self,
            Self::Env(_)
                | Self::Name(_)
                | Self::TypeName { .. }
                | Self::Parameter { .. }
                | Self::Participant(ParticipantError::StaticPeer { .. })
        )
    }
}
