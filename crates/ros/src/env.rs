//! The ROS 2 environment variables that select the DDS domain and how far discovery reaches.
//!
//! `ros2-client` reads none of them, so [`RosEnv`] maps them here:
//!
//! | variable | values | default here |
//! |---|---|---|
//! | `ROS_DOMAIN_ID` | integer `0..=232` | `0` |
//! | `ROS_AUTOMATIC_DISCOVERY_RANGE` | `SUBNET`, `LOCALHOST`, `OFF`, `SYSTEM_DEFAULT` | `LOCALHOST` |
//! | `ROS_LOCALHOST_ONLY` (deprecated) | `0` or `1` | unset |
//! | `ROS_STATIC_PEERS` | `;`-separated IP addresses or host names | empty |
//!
//! **\[choice\]** The default range is `LOCALHOST`, not ROS 2 Jazzy's `SUBNET`: the node suite
//! runs on one machine and must not talk to whatever else is on the LAN unless asked to.
//! An empty variable counts as unset (as in `rcl`). `ROS_LOCALHOST_ONLY=1` means
//! `LOCALHOST` and wins over the range variable (as in `rmw_dds_common`, which warns about it).
//! The largest domain id is 232 because RTPS port numbers (`7400 + 250 * id + ...`) must stay
//! below 65536.

use std::fmt;

use thiserror::Error;

/// Name of the domain id variable.
pub const ROS_DOMAIN_ID: &str = "ROS_DOMAIN_ID";
/// Name of the discovery range variable (ROS 2 Iron and later).
pub const ROS_AUTOMATIC_DISCOVERY_RANGE: &str = "ROS_AUTOMATIC_DISCOVERY_RANGE";
/// Name of the deprecated localhost-only switch (ROS 2 Humble and earlier).
pub const ROS_LOCALHOST_ONLY: &str = "ROS_LOCALHOST_ONLY";
/// Name of the static peer list variable.
pub const ROS_STATIC_PEERS: &str = "ROS_STATIC_PEERS";

/// Largest domain id whose RTPS ports fit in 16 bits.
pub const MAX_DOMAIN_ID: u16 = 232;

/// An environment variable with a value this crate cannot use.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("environment variable {variable}={value:?} is invalid: {reason}")]
pub struct EnvError {
    /// The variable's name, e.g. `ROS_DOMAIN_ID`.
    pub variable: &'static str,
    /// The value found.
    pub value: String,
    /// What is allowed instead.
    pub reason: String,
}

/// How far automatic discovery reaches (`ROS_AUTOMATIC_DISCOVERY_RANGE`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiscoveryRange {
    /// No automatic discovery; only the static peers (if any) are reachable.
    Off,
    /// Only processes on this host (DDS restricted to the loopback interface).
    Localhost,
    /// Every host reachable by multicast on the local subnets.
    Subnet,
    /// Whatever the middleware does by default (RustDDS: every interface, like `Subnet`).
    SystemDefault,
}

impl DiscoveryRange {
    /// The spelling used in the environment variable.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Off => "OFF",
            Self::Localhost => "LOCALHOST",
            Self::Subnet => "SUBNET",
            Self::SystemDefault => "SYSTEM_DEFAULT",
        }
    }
}

impl fmt::Display for DiscoveryRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The resolved ROS 2 networking environment of one process.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosEnv {
    /// DDS domain id (`ROS_DOMAIN_ID`).
    pub domain_id: u16,
    /// Discovery range after applying `ROS_LOCALHOST_ONLY`.
    pub discovery_range: DiscoveryRange,
    /// Static peers (IP addresses or host names), in the order given.
    pub static_peers: Vec<String>,
    /// True when the deprecated `ROS_LOCALHOST_ONLY=1` decided the range.
    pub localhost_only_legacy: bool,
}

impl Default for RosEnv {
    fn default() -> Self {
        Self {
            domain_id: 0,
            discovery_range: DiscoveryRange::Localhost,
            static_peers: Vec::new(),
            localhost_only_legacy: false,
        }
    }
}

impl RosEnv {
    /// Reads the process environment.
    pub fn from_env() -> Result<Self, EnvError> {
        Self::from_lookup(|name| std::env::var(name).ok())
    }

    /// Reads the variables through `lookup` (the process environment, or a map in tests).
    pub fn from_lookup(lookup: impl Fn(&str) -> Option<String>) -> Result<Self, EnvError> {
        let get = |name: &str| lookup(name).filter(|v| !v.trim().is_empty());
        let domain_id = match get(ROS_DOMAIN_ID) {
            None => 0,
            Some(v) => parse_domain_id(&v)?,
        };
        let range = match get(ROS_AUTOMATIC_DISCOVERY_RANGE) {
            None => None,
            Some(v) => Some(parse_range(&v)?),
        };
        let localhost_only = match get(ROS_LOCALHOST_ONLY) {
            None => false,
            Some(v) => parse_localhost_only(&v)?,
        };
        let static_peers = match get(ROS_STATIC_PEERS) {
            None => Vec::new(),
            Some(v) => parse_static_peers(&v)?,
        };
        let discovery_range = if localhost_only {
            DiscoveryRange::Localhost
        } else {
            range.unwrap_or(DiscoveryRange::Localhost)
        };
        Ok(Self {
            domain_id,
            discovery_range,
            static_peers,
            localhost_only_legacy: localhost_only,
        })
    }
}

fn parse_domain_id(value: &str) -> Result<u16, EnvError> {
    let err = |reason: String| EnvError {
        variable: ROS_DOMAIN_ID,
        value: value.to_owned(),
        reason,
    };
    let id: u64 = value
        .trim()
        .parse()
        .map_err(|_| err(format!("expected an integer in 0..={MAX_DOMAIN_ID}")))?;
    if id > u64::from(MAX_DOMAIN_ID) {
        return Err(err(format!(
            "domain id must be in 0..={MAX_DOMAIN_ID} (RTPS ports must fit in 16 bits)"
        )));
    }
    // Checked just above: id <= 232.
    Ok(id as u16)
}

fn parse_range(value: &str) -> Result<DiscoveryRange, EnvError> {
    match value.trim().to_ascii_uppercase().as_str() {
        "OFF" => Ok(DiscoveryRange::Off),
        "LOCALHOST" => Ok(DiscoveryRange::Localhost),
        "SUBNET" => Ok(DiscoveryRange::Subnet),
        "SYSTEM_DEFAULT" => Ok(DiscoveryRange::SystemDefault),
        _ => Err(EnvError {
            variable: ROS_AUTOMATIC_DISCOVERY_RANGE,
            value: value.to_owned(),
            reason: "expected one of SUBNET, LOCALHOST, OFF, SYSTEM_DEFAULT".to_owned(),
        }),
    }
}

fn parse_localhost_only(value: &str) -> Result<bool, EnvError> {
    match value.trim() {
        "1" => Ok(true),
        "0" => Ok(false),
        _ => Err(EnvError {
            variable: ROS_LOCALHOST_ONLY,
            value: value.to_owned(),
            reason: "expected 0 or 1".to_owned(),
        }),
    }
}

/// Splits `ROS_STATIC_PEERS` at `;`, trims, skips empty entries and checks each is an IP
/// address or a syntactically valid host name.
fn parse_static_peers(value: &str) -> Result<Vec<String>, EnvError> {
    let mut peers = Vec::new();
    for raw in value.split(';') {
        let peer = raw.trim();
        if peer.is_empty() {
            continue;
        }
        if peer.parse::<std::net::IpAddr>().is_err() && !is_host_name(peer) {
            return Err(EnvError {
                variable: ROS_STATIC_PEERS,
                value: value.to_owned(),
                reason: format!(
                    "entry {peer:?} is neither an IP address nor a host name \
                     (letters, digits, '-' and '.', labels of 1..=63 characters)"
                ),
            });
        }
        peers.push(peer.to_owned());
    }
    Ok(peers)
}

/// RFC 1123 host name syntax.
fn is_host_name(s: &str) -> bool {
    let s = s.strip_suffix('.').unwrap_or(s);
    !s.is_empty()
        && s.len() <= 253
        && s.split('.').all(|label| {
            !label.is_empty()
                && label.len() <= 63
                && !label.starts_with('-')
                && !label.ends_with('-')
                && label.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
        })
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;

    fn env(pairs: &[(&str, &str)]) -> Result<RosEnv, EnvError> {
        let map: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
        RosEnv::from_lookup(|k| map.get(k).cloned())
    }

    #[test]
    fn defaults_are_domain_zero_and_localhost() {
        let e = env(&[]).unwrap();
        assert_eq!(e, RosEnv::default());
        assert_eq!(e.domain_id, 0);
        assert_eq!(e.discovery_range, DiscoveryRange::Localhost);
        assert!(e.static_peers.is_empty());
    }

    #[test]
    fn empty_values_count_as_unset() {
        let e = env(&[
            (ROS_DOMAIN_ID, ""),
            (ROS_AUTOMATIC_DISCOVERY_RANGE, " "),
            (ROS_LOCALHOST_ONLY, ""),
            (ROS_STATIC_PEERS, ""),
        ])
        .unwrap();
        assert_eq!(e, RosEnv::default());
    }

    #[test]
    fn domain_id_range_is_checked() {
        assert_eq!(env(&[(ROS_DOMAIN_ID, "42")]).unwrap().domain_id, 42);
        assert_eq!(env(&[(ROS_DOMAIN_ID, " 232 ")]).unwrap().domain_id, 232);
        for bad in ["233", "-1", "abc", "1.5", "99999999999999999999"] {
            let e = env(&[(ROS_DOMAIN_ID, bad)]).unwrap_err();
            assert_eq!(e.variable, ROS_DOMAIN_ID);
            assert_eq!(e.value, bad);
            assert!(e.to_string().contains("ROS_DOMAIN_ID"), "{e}");
        }
    }

    #[test]
    fn discovery_range_values() {
        let cases = [
            ("SUBNET", DiscoveryRange::Subnet),
            ("localhost", DiscoveryRange::Localhost),
            ("OFF", DiscoveryRange::Off),
            ("SYSTEM_DEFAULT", DiscoveryRange::SystemDefault),
        ];
        for (text, want) in cases {
            let e = env(&[(ROS_AUTOMATIC_DISCOVERY_RANGE, text)]).unwrap();
            assert_eq!(e.discovery_range, want, "{text}");
        }
        let err = env(&[(ROS_AUTOMATIC_DISCOVERY_RANGE, "LAN")]).unwrap_err();
        assert_eq!(err.variable, ROS_AUTOMATIC_DISCOVERY_RANGE);
        assert!(
            err.to_string()
                .contains("SUBNET, LOCALHOST, OFF, SYSTEM_DEFAULT")
        );
    }

    #[test]
    fn legacy_localhost_only_overrides_range() {
        let e = env(&[
            (ROS_LOCALHOST_ONLY, "1"),
            (ROS_AUTOMATIC_DISCOVERY_RANGE, "SUBNET"),
        ])
        .unwrap();
        assert_eq!(e.discovery_range, DiscoveryRange::Localhost);
        assert!(e.localhost_only_legacy);
        let e = env(&[
            (ROS_LOCALHOST_ONLY, "0"),
            (ROS_AUTOMATIC_DISCOVERY_RANGE, "SUBNET"),
        ])
        .unwrap();
        assert_eq!(e.discovery_range, DiscoveryRange::Subnet);
        assert!(!e.localhost_only_legacy);
        let err = env(&[(ROS_LOCALHOST_ONLY, "yes")]).unwrap_err();
        assert_eq!(err.variable, ROS_LOCALHOST_ONLY);
    }

    #[test]
    fn static_peers_are_split_and_validated() {
        let e = env(&[(ROS_STATIC_PEERS, " 192.168.0.7; ;robot-2.local;fe80::1;")]).unwrap();
        assert_eq!(e.static_peers, ["192.168.0.7", "robot-2.local", "fe80::1"]);
        for bad in ["10.0.0.1;bad host", "-lead.example", "a..b", "under_score"] {
            let err = env(&[(ROS_STATIC_PEERS, bad)]).unwrap_err();
            assert_eq!(err.variable, ROS_STATIC_PEERS, "{bad}");
        }
    }
}
