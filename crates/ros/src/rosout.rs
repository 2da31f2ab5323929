//! `/rosout` (`rcl_interfaces/msg/Log`): connects the [`crate::logging`] backend to a node.
//!
//! Every `log` record that passes the filter is published with the node's logger name
//! (`ns.node`), with the `/rosout` QoS of `rcl` ([`qos::rosout`]: reliable, transient local,
//! depth 1000, 10 s lifespan), so `ros2 topic echo /rosout` and late joiners see it.

use std::sync::Arc;

use riskmerge_msgs::rcl_interfaces::msg::Log;

use crate::clock::to_msg_time;
use crate::error::RosError;
use crate::logging::{RosoutRecord, init_logging, set_rosout_sink};
use crate::node::NodeHandle;
use crate::pubsub::RosPublisher;
use crate::qos;

/// The `/rosout` topic.
pub const ROSOUT_TOPIC: &str = "/rosout";

/// Keeps `/rosout` forwarding on; dropping it stops forwarding (and releases the writer, so
/// drop it before the node).
#[must_use = "forwarding stops when this is dropped"]
pub struct RosoutGuard {
    publisher: Arc<RosPublisher<Log>>,
}

impl RosoutGuard {
    /// Records published so far.
    pub fn published_count(&self) -> u64 {
        self.publisher.published_count()
    }
}

impl Drop for RosoutGuard {
    fn drop(&mut self) {
        set_rosout_sink(None);
    }
}

/// The `Log` message for a record of logger `name`.
pub fn log_message(name: &str, r: RosoutRecord) -> Log {
    Log {
        stamp: to_msg_time(r.stamp),
        level: r.level,
        name: name.to_owned(),
        msg: r.msg,
        file: r.file,
        function: r.function,
        line: r.line,
    }
}

/// Installs the logger (if not yet) and forwards records to `/rosout` of `node`.
/// One node per process forwards; a later call replaces the earlier sink.
pub fn attach_rosout(node: &mut NodeHandle) -> Result<RosoutGuard, RosError> {
    init_logging();
    let publisher = Arc::new(node.publisher::<Log>(ROSOUT_TOPIC, qos::rosout())?);
    let name = node.logger_name();
    let sink_pub = Arc::clone(&publisher);
    set_rosout_sink(Some(Arc::new(move |r: RosoutRecord| {
        // A failed /rosout write must not log again (that would loop); stderr has the text.
        let _ = sink_pub.publish(log_message(&name, r));
    })));
    Ok(RosoutGuard { publisher })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::RosTime;

    #[test]
    fn log_message_copies_the_record() {
        let m = log_message(
            "av.planner",
            RosoutRecord {
                stamp: RosTime::from_sec_nanosec(7, 8),
                level: 30,
                msg: "stale posterior".to_owned(),
                file: "src/x.rs".to_owned(),
                function: "planner::x".to_owned(),
                line: 42,
            },
        );
        assert_eq!(m.name, "av.planner");
        assert_eq!(m.level, Log::WARN);
        assert_eq!((m.stamp.sec, m.stamp.nanosec), (7, 8));
        assert_eq!(m.msg, "stale posterior");
        assert_eq!(m.line, 42);
    }
}
