//! QoS presets, chosen per kind of data (not the `ros2-client` default of best-effort depth 1).
//!
//! | preset | reliability | durability | history | use |
//! |---|---|---|---|---|
//! | [`sensor_data`] | best effort | volatile | keep last 5 | raw sensors (`rmw_qos_profile_sensor_data`) |
//! | [`state`] | reliable | volatile | keep last 10 | perception, risk, planner state, commands (ROS default profile) |
//! | [`reliable`]`(n)` | reliable | volatile | keep last n | lockstep handshakes, anything that must not drop |
//! | [`best_effort`]`(n)` | best effort | volatile | keep last n | real-time inputs that must match any writer (perception's sensors and `/clock`) |
//! | [`latched`] | reliable | transient local | keep last 1 | static data a late joiner needs (map, config) |
//! | [`clock_publisher`] | reliable | volatile | keep last 1 | `/clock` writer: matches best-effort and reliable readers |
//! | [`clock_subscription`] | best effort | volatile | keep last 1 | `/clock` reader (`rclcpp::ClockQoS`) |
//! | [`diagnostics`] | reliable | volatile | keep last 10 | `/diagnostics` |
//! | [`rosout`] | reliable | transient local | keep last 1000, lifespan 10 s | `/rosout` (`rmw_qos_profile_rosout_default`) |
//!
//! DDS matching rule to keep in mind: a reader matches a writer only if the writer offers at
//! least what the reader requests (reliable >= best effort, transient local >= volatile). So
//! a `sensor_data` reader takes a `state` writer, but a `state` reader ignores a
//! `sensor_data` writer. [`compatible`] states the rule.

use std::time::Duration;

use ros2_client::QosProfile;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};

/// Depth of [`state`] (the ROS 2 default profile's depth).
pub const STATE_DEPTH: usize = 10;
/// Depth of [`sensor_data`].
pub const SENSOR_DEPTH: usize = 5;
/// Depth of [`rosout`].
pub const ROSOUT_DEPTH: usize = 1000;
/// Lifespan of [`rosout`] samples kept for late joiners.
pub const ROSOUT_LIFESPAN: Duration = Duration::from_secs(10);

fn base(reliability: Reliability, durability: Durability, depth: usize) -> QosProfile {
    QosProfile::subscription_default()
        .reliability(reliability)
        .durability(durability)
        .history(History::KeepLast { depth })
}

const RELIABLE: Reliability = Reliability::Reliable {
    when_full: WhenFull::DEFAULT,
};

/// The profile in words, as the presets' table has it (`reliable, volatile, keep last 64`).
pub fn describe(q: &QosProfile) -> String {
    let reliability = match q.reliability {
        Reliability::BestEffort => "best effort",
        Reliability::Reliable { .. } => "reliable",
    };
    let durability = match q.durability {
        Durability::Volatile => "volatile",
        Durability::TransientLocal => "transient local",
    };
    let history = match q.history {
        History::KeepLast { depth } => format!("keep last {depth}"),
        History::KeepAll => "keep all".to_owned(),
    };
    format!("{reliability}, {durability}, {history}")
}

/// Raw sensor streams: best effort, volatile, keep last 5.
pub fn sensor_data() -> QosProfile {
    base(Reliability::BestEffort, Durability::Volatile, SENSOR_DEPTH)
}

/// State and decision topics: reliable, volatile, keep last 10.
pub fn state() -> QosProfile {
    reliable(STATE_DEPTH)
}

/// Best effort, volatile, keep last `depth` (at least 1): a reader that matches every writer.
pub fn best_effort(depth: usize) -> QosProfile {
    base(Reliability::BestEffort, Durability::Volatile, depth.max(1))
}

/// Reliable, volatile, keep last `depth` (at least 1).
pub fn reliable(depth: usize) -> QosProfile {
    base(RELIABLE, Durability::Volatile, depth.max(1))
}

/// Static / latched data: reliable, transient local, keep last 1.
pub fn latched() -> QosProfile {
    base(RELIABLE, Durability::TransientLocal, 1)
}

/// `/clock` writer: reliable, volatile, keep last 1.
pub fn clock_publisher() -> QosProfile {
    base(RELIABLE, Durability::Volatile, 1)
}

/// `/clock` reader as ROS 2 makes it: best effort, volatile, keep last 1.
pub fn clock_subscription() -> QosProfile {
    base(Reliability::BestEffort, Durability::Volatile, 1)
}

/// `/diagnostics`: reliable, volatile, keep last 10.
pub fn diagnostics() -> QosProfile {
    reliable(STATE_DEPTH)
}

/// `/rosout`: reliable, transient local, keep last 1000, lifespan 10 s.
pub fn rosout() -> QosProfile {
    base(RELIABLE, Durability::TransientLocal, ROSOUT_DEPTH).lifespan(Some(ROSOUT_LIFESPAN))
}

/// Whether a reader asking for `requested` matches a writer offering `offered`
/// (reliability and durability, the two policies the presets vary).
pub fn compatible(offered: &QosProfile, requested: &QosProfile) -> bool {
    let rel_ok = !matches!(
        (offered.reliability, requested.reliability),
        (Reliability::BestEffort, Reliability::Reliable { .. })
    );
    let dur_ok = !matches!(
        (offered.durability, requested.durability),
        (Durability::Volatile, Durability::TransientLocal)
    );
    rel_ok && dur_ok
}

#[cfg(test)]
mod tests {
    use super::*;

    fn depth(q: &QosProfile) -> usize {
        match q.history {
            History::KeepLast { depth } => depth,
            History::KeepAll => usize::MAX,
        }
    }

    #[test]
    fn profiles_read_as_the_table_says() {
        assert_eq!(
            describe(&sensor_data()),
            "best effort, volatile, keep last 5"
        );
        assert_eq!(describe(&reliable(64)), "reliable, volatile, keep last 64");
        assert_eq!(
            describe(&latched()),
            "reliable, transient local, keep last 1"
        );
    }

    #[test]
    fn presets_have_the_documented_policies() {
        let s = sensor_data();
        assert_eq!(s.reliability, Reliability::BestEffort);
        assert_eq!(s.durability, Durability::Volatile);
        assert_eq!(depth(&s), 5);

        let st = state();
        assert!(matches!(st.reliability, Reliability::Reliable { .. }));
        assert_eq!(st.durability, Durability::Volatile);
        assert_eq!(depth(&st), 10);

        let l = latched();
        assert_eq!(l.durability, Durability::TransientLocal);
        assert_eq!(depth(&l), 1);

        let r = rosout();
        assert_eq!(r.durability, Durability::TransientLocal);
        assert_eq!(depth(&r), 1000);
        assert_eq!(r.lifespan, Some(Duration::from_secs(10)));

        assert_eq!(clock_subscription().reliability, Reliability::BestEffort);
        assert_eq!(depth(&clock_subscription()), 1);
        assert_eq!(depth(&reliable(0)), 1);
        assert_eq!(depth(&reliable(64)), 64);
    }

    #[test]
    fn matching_rule() {
        // Stronger offers satisfy weaker requests, not the other way round.
        assert!(compatible(&state(), &sensor_data()));
        assert!(!compatible(&sensor_data(), &state()));
        assert!(compatible(&latched(), &state()));
        assert!(!compatible(&state(), &latched()));
        assert!(compatible(&clock_publisher(), &clock_subscription()));
        assert!(compatible(&clock_publisher(), &reliable(1)));
        assert!(compatible(&rosout(), &rosout()));
    }
}
