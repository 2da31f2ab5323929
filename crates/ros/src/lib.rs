//! Shared ROS 2 plumbing for the riskmerge node suite, over `ros2-client` / RustDDS.
//!
//! The problem: `ros2-client` gives DDS entities but none of what makes a process behave like
//! a ROS 2 node to the rest of a ROS 2 system. It reads no `ROS_*` variable, has no remapping,
//! subscribes `/clock` with the wrong type, defaults every reader to best-effort depth 1 and
//! has no diagnostics or `log` integration. This crate supplies those pieces so each node
//! binary is only its own logic:
//!
//! - [`env`](mod@env): `ROS_DOMAIN_ID`, `ROS_AUTOMATIC_DISCOVERY_RANGE` / `ROS_LOCALHOST_ONLY`,
//!   `ROS_STATIC_PEERS` -> [`RosEnv`]; [`participant`] turns it into a DDS participant
//!   restricted to loopback unless the range says otherwise.
//! - [`names`]: topic name expansion and `-r from:=to` remapping.
//! - [`qos`]: documented QoS presets; [`qos_overrides`]: rclcpp's `qos_overrides.<topic>.…`
//!   parameters, applied to every publisher and subscription of a node.
//! - [`shutdown`]: SIGINT/SIGTERM -> a flag and a future.
//! - [`logging`] and [`throttle`]: a `log` backend to stderr and `/rosout`, rate-limited WARN.
//! - [`time`]: [`RosTime`]; [`clock`]: `/clock` publisher, [`SimClock`], [`Clock`]
//!   (`use_sim_time`).
//! - [`node`]: [`RosContext`] and [`NodeHandle`] with typed, remapped publishers and
//!   subscriptions for any `riskmerge_msgs` type ([`pubsub`]).
//! - [`raw`]: untyped CDR publishers/subscriptions by type name; [`graph`]: discovered
//!   endpoints with types and QoS; [`rate`]: fixed-rate loops counting missed deadlines.
//! - [`setup`]: [`setup_node`] does the start of a node binary in one call.
//! - [`diagnostics`]: `/diagnostics` checks, rate-limited; [`rosout`]: `/rosout` forwarding.
//! - [`param_services`]: the `rcl_interfaces` parameter services (`ros2 param
//!   list|get|describe`, every set refused) serving a node's loaded parameters.
//!
//! # A node
//!
//! ```no_run
//! use std::time::Duration;
//!
//! use riskmerge_msgs::riskmerge_msgs::msg::MergeRisk;
//! use riskmerge_ros::{
//!     Check, Clock, Diagnostics, NodeHandle, Rate, Shutdown, Tick, attach_rosout, logging, qos,
//!     remap_rules,
//! };
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     logging::init_logging(); // stderr (RUST_LOG) + /rosout once attached
//!     let shutdown = Shutdown::install()?; // SIGINT/SIGTERM -> flag
//!     let (ros_args, _rest) = riskmerge_params::RosArgs::parse(std::env::args().skip(1))?;
//!     // ROS_DOMAIN_ID etc. from the environment; `-r from:=to` applied to every topic.
//!     let mut node = NodeHandle::new("risk_assessment", "/", &remap_rules(&ros_args))?;
//!     let _rosout = attach_rosout(&mut node)?;
//!     let clock = Clock::from_use_sim_time(&mut node, true)?;
//!     let risk = node.publisher::<MergeRisk>("/risk/merge", qos::state())?;
//!     let mut diagnostics = Diagnostics::new(&mut node)?;
//!     let mut rate = Rate::from_hz(50.0, std::time::Instant::now());
//!     loop {
//!         let now = clock.now();
//!         risk.publish(MergeRisk::default())?;
//!         diagnostics.update(Check::ok("inputs", "fresh"));
//!         diagnostics.publish_if_due(now)?;
//!         match rate.sleep(&shutdown) {
//!             Tick::Shutdown => break,
//!             Tick::Missed(n) => log::warn!("missed {n} cycles"),
//!             Tick::OnTime => {}
//!         }
//!     }
//!     Ok(()) // node, then participant, dropped here: peers see them leave
//! }
//! ```
//!
//! Event-driven loops use [`RosSubscription::stream`] / [`RosSubscription::recv`] with
//! `futures::select!` against [`Shutdown::requested`].

#![warn(missing_docs)]

#[cfg(all(feature = "humble", feature = "jazzy"))]
compile_error!(
    "riskmerge_ros: the features `humble` and `jazzy` exclude each other (one ROS 2 \
     distribution per build): build for Humble with `--no-default-features --features humble`"
);
// ros2-client's distro features are additive (each enables the older ones, the newest wins):
// a crate of the build that turned on a newer one than the feature named here would make the
// build speak that one. Checked when compiling, so `cargo check` of a Humble build proves it.
#[cfg(feature = "humble")]
const _: () = assert!(
    matches!(
        ros2_client::COMPILED_ROS_DISTRO,
        ros2_client::RosDistro::Humble
    ),
    "feature `humble`, but ros2-client was built for a newer distribution (a crate of the build enables ros2-client's default features or a newer distro feature)"
);
#[cfg(feature = "jazzy")]
const _: () = assert!(
    matches!(
        ros2_client::COMPILED_ROS_DISTRO,
        ros2_client::RosDistro::Jazzy
    ),
    "feature `jazzy`, but ros2-client was built for another distribution"
);

/// The ROS 2 distribution this build speaks to (the `jazzy` or `humble` feature), as
/// ROS names it (`ROS_DISTRO`). A library built alone with neither (`default-features =
/// false`, nothing forwarded) gets ros2-client's oldest, "galactic".
pub fn ros_distro() -> &'static str {
    ros2_client::COMPILED_ROS_DISTRO.as_str()
}

pub mod clock;
pub mod diagnostics;
pub mod env;
pub mod error;
pub mod graph;
pub mod logging;
pub mod names;
pub mod node;
pub mod param_services;
pub mod participant;
pub mod pubsub;
pub mod qos;
pub mod qos_overrides;
pub mod rate;
pub mod raw;
pub mod rosout;
pub mod setup;
pub mod shutdown;
pub mod throttle;
pub mod time;

pub use clock::{Clock, ClockPublisher, SimClock};
pub use diagnostics::{Check, Diagnostics, Level};
pub use env::{DiscoveryRange, EnvError, RosEnv};
pub use error::RosError;
pub use names::{NameError, RemapRule, Remapper, remap_rules};
pub use node::{NodeHandle, RosContext};
pub use param_services::{ParameterServices, ParameterTable};
pub use participant::{ParticipantError, create_context};
pub use pubsub::{RosPublisher, RosSubscription};
pub use qos_overrides::QosOverrides;
pub use rate::{Rate, Tick};
pub use raw::{RawCdr, RawPublisher, RawSubscription};
pub use ros2_client::{MessageInfo, QosProfile};
pub use rosout::{RosoutGuard, attach_rosout};
pub use setup::{NodeSetup, SetupError, setup_node};
pub use shutdown::Shutdown;
pub use throttle::Throttle;
pub use time::RosTime;

#[cfg(test)]
mod distro {
    /// The distribution ros2-client was built for is the one the feature names (no other
    /// crate of the build turned on a newer one: ros2-client's distro features are additive).
    #[test]
    fn the_build_speaks_the_distribution_its_feature_names() {
        let want = if cfg!(feature = "humble") {
            "humble"
        } else {
            "jazzy"
        };
        assert_eq!(super::ros_distro(), want);
    }
}

#[cfg(test)]
mod thread_safety {
    use riskmerge_msgs::rcl_interfaces::msg::Log;

    fn send_sync<T: Send + Sync>() {}

    #[test]
    fn handles_can_move_between_threads() {
        send_sync::<crate::NodeHandle>();
        send_sync::<crate::RosContext>();
        send_sync::<crate::RosPublisher<Log>>();
        send_sync::<crate::RosSubscription<Log>>();
        send_sync::<crate::Clock>();
        send_sync::<crate::Shutdown>();
        send_sync::<crate::RawSubscription>();
        send_sync::<crate::RawPublisher>();
    }
}
