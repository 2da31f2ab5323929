//! Creating the DDS participant (a `ros2-client` [`Context`]) that the environment asks for.
//!
//! RustDDS 0.15 has two relevant knobs: `with_only_networks` (which local interfaces are used
//! for multicast and advertised as locators) and `same_host_loopback` (unicast SPDP to the
//! well-known ports on 127.0.0.1, so participants on one host find each other without loopback
//! multicast). It has no unicast "initial peers" list, so `ROS_STATIC_PEERS` is mapped to the
//! local interfaces that route to each peer: those interfaces are added to the allowed set and
//! discovery reaches the peer by multicast over that link. [`NetworkPlan::for_env`] is the pure
//! mapping; [`create_context`] applies it.
//!
//! Exposure: neither knob binds a socket. RustDDS 0.15 binds all four listeners (SPDP and
//! user traffic, unicast and multicast) to `0.0.0.0` with no option to do otherwise, so
//! `LOCALHOST` limits what is discovered and advertised, not who can send to the ports.
//! Measured (`tests/python/test_multihost.py`): a standard peer on another host (static peer
//! = discovery by multicast on its link) is not discovered by a `LOCALHOST` participant and
//! gets none of its samples delivered, but the sockets are bound to `0.0.0.0`, open to a
//! hand-crafted RTPS packet. The working isolation is a network namespace with only `lo`
//! (README, "Network exposure").

use std::net::{IpAddr, Ipv4Addr, SocketAddr, ToSocketAddrs, UdpSocket};

use ros2_client::Context;
use rustdds::DomainParticipantBuilder;
use thiserror::Error;

use crate::env::{DiscoveryRange, RosEnv};

/// The participant could not be created.
#[derive(Debug, Error)]
pub enum ParticipantError {
    /// A static peer did not resolve or no local interface routes to it.
    #[error("ROS_STATIC_PEERS entry {peer:?}: {reason}")]
    StaticPeer {
        /// The entry as written.
        peer: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// RustDDS refused to create the participant (e.g. no free ports in the domain).
    #[error("cannot create the DDS participant on domain {domain_id}: {reason}")]
    Create {
        /// The domain asked for.
        domain_id: u16,
        /// RustDDS's message.
        reason: String,
    },
}

/// Which interfaces the participant may use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NetworkPlan {
    /// `None`: every interface. `Some(list)`: only these local addresses.
    pub only_networks: Option<Vec<IpAddr>>,
    /// Announce to the localhost SPDP ports and prefer loopback for same-host peers.
    pub same_host_loopback: bool,
}

impl NetworkPlan {
    /// Maps the environment to interface restrictions. `route_to(peer)` gives the local
    /// address the kernel would use to reach a static peer.
    pub fn for_env(
        env: &RosEnv,
        mut route_to: impl FnMut(&str) -> Result<IpAddr, ParticipantError>,
    ) -> Result<Self, ParticipantError> {
        let mut peer_ifaces = Vec::new();
        for peer in &env.static_peers {
            let local = route_to(peer)?;
            if !peer_ifaces.contains(&local) {
                peer_ifaces.push(local);
            }
        }
        let loopback = IpAddr::V4(Ipv4Addr::LOCALHOST);
        Ok(match env.discovery_range {
            DiscoveryRange::Subnet | DiscoveryRange::SystemDefault => Self {
                only_networks: None,
                same_host_loopback: true,
            },
            DiscoveryRange::Localhost => {
                let mut nets = vec![loopback];
                nets.extend(peer_ifaces.into_iter().filter(|ip| *ip != loopback));
                Self {
                    only_networks: Some(nets),
                    same_host_loopback: true,
                }
            }
            DiscoveryRange::Off => Self {
                only_networks: Some(peer_ifaces),
                same_host_loopback: false,
            },
        })
    }
}

/// Local address the kernel routes to `peer` through (no packet is sent: a UDP `connect`
/// only selects the route).
pub fn local_route_to(peer: &str) -> Result<IpAddr, ParticipantError> {
    let err = |reason: String| ParticipantError::StaticPeer {
        peer: peer.to_owned(),
        reason,
    };
    let target: SocketAddr = (peer, 7400)
        .to_socket_addrs()
        .map_err(|e| err(format!("cannot resolve: {e}")))?
        .next()
        .ok_or_else(|| err("resolves to no address".to_owned()))?;
    let bind: SocketAddr = if target.is_ipv4() {
        (Ipv4Addr::UNSPECIFIED, 0).into()
    } else {
        (std::net::Ipv6Addr::UNSPECIFIED, 0).into()
    };
    let socket = UdpSocket::bind(bind).map_err(|e| err(format!("cannot open a socket: {e}")))?;
    socket
        .connect(target)
        .map_err(|e| err(format!("no route: {e}")))?;
    socket
        .local_addr()
        .map(|a| a.ip())
        .map_err(|e| err(format!("no local address: {e}")))
}

/// Creates the `ros2-client` context for `env`: domain id and interface restrictions.
pub fn create_context(env: &RosEnv) -> Result<Context, ParticipantError> {
    let plan = NetworkPlan::for_env(env, local_route_to)?;
    if env.localhost_only_legacy {
        log::warn!("ROS_LOCALHOST_ONLY is deprecated; use ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST");
    }
    log::debug!(
        "DDS participant: domain {}, range {}, interfaces {:?}, same-host loopback {}",
        env.domain_id,
        env.discovery_range,
        plan.only_networks,
        plan.same_host_loopback
    );
    let mut builder =
        DomainParticipantBuilder::new(env.domain_id).same_host_loopback(plan.same_host_loopback);
    if let Some(nets) = plan.only_networks {
        builder = builder.with_only_networks(nets);
    }
    let create_err = |reason: String| ParticipantError::Create {
        domain_id: env.domain_id,
        reason,
    };
    let participant = builder.build().map_err(|e| create_err(e.to_string()))?;
    Context::from_domain_participant(participant).map_err(|e| create_err(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(range: DiscoveryRange, peers: &[&str]) -> RosEnv {
        RosEnv {
            discovery_range: range,
            static_peers: peers.iter().map(|p| (*p).to_owned()).collect(),
            ..RosEnv::default()
        }
    }

    /// Pretends peers in 10.1.0.0/16 route via 10.1.0.1 and others via 192.168.5.9.
    fn fake_route(peer: &str) -> Result<IpAddr, ParticipantError> {
        if peer.starts_with("10.1.") {
            Ok("10.1.0.1".parse().unwrap())
        } else if peer == "unknown.invalid" {
            Err(ParticipantError::StaticPeer {
                peer: peer.to_owned(),
                reason: "cannot resolve".to_owned(),
            })
        } else {
            Ok("192.168.5.9".parse().unwrap())
        }
    }

    #[test]
    fn localhost_is_loopback_only() {
        let plan = NetworkPlan::for_env(&env(DiscoveryRange::Localhost, &[]), fake_route).unwrap();
        assert_eq!(
            plan.only_networks,
            Some(vec![IpAddr::V4(Ipv4Addr::LOCALHOST)])
        );
        assert!(plan.same_host_loopback);
    }

    #[test]
    fn subnet_and_system_default_are_unrestricted() {
        for range in [DiscoveryRange::Subnet, DiscoveryRange::SystemDefault] {
            let plan = NetworkPlan::for_env(&env(range, &["10.1.2.3"]), fake_route).unwrap();
            assert_eq!(plan.only_networks, None);
            assert!(plan.same_host_loopback);
        }
    }

    #[test]
    fn static_peers_add_their_interfaces_once() {
        let plan = NetworkPlan::for_env(
            &env(
                DiscoveryRange::Localhost,
                &["10.1.2.3", "10.1.9.9", "robot"],
            ),
            fake_route,
        )
        .unwrap();
        let want: Vec<IpAddr> = ["127.0.0.1", "10.1.0.1", "192.168.5.9"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(plan.only_networks, Some(want));
    }

    #[test]
    fn off_uses_only_static_peer_interfaces() {
        let plan = NetworkPlan::for_env(&env(DiscoveryRange::Off, &[]), fake_route).unwrap();
        assert_eq!(plan.only_networks, Some(vec![]));
        assert!(!plan.same_host_loopback);
        let plan =
            NetworkPlan::for_env(&env(DiscoveryRange::Off, &["10.1.2.3"]), fake_route).unwrap();
        assert_eq!(plan.only_networks, Some(vec!["10.1.0.1".parse().unwrap()]));
    }

    #[test]
    fn unresolvable_peer_is_an_error_naming_it() {
        let err = NetworkPlan::for_env(
            &env(DiscoveryRange::Localhost, &["unknown.invalid"]),
            fake_route,
        )
        .unwrap_err();
        assert!(err.to_string().contains("unknown.invalid"), "{err}");
    }

    #[test]
    fn route_to_loopback_peer_is_loopback() {
        assert_eq!(
            local_route_to("127.0.0.1").unwrap(),
            IpAddr::V4(Ipv4Addr::LOCALHOST)
        );
    }
}
