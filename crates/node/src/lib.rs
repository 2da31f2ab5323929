//! The shared runtime of the riskmerge node binaries over DDS (perception,
//! risk_assessment, planner, controller, and sim_bridge / fault_injector in
//! `riskmerge_suite`): what every node does the same way, so that each binary is only the
//! wiring of its topics to its stage.
//!
//! Clock modes:
//!
//! - **lockstep**: step k advances only when the controller has answered it. `sim_bridge`
//!   publishes the messages of step k (all stamped t_k), then waits for the
//!   `/control/command` and `/planner/state` stamped t_k; every other node is driven by
//!   message arrival and processes exactly the inputs stamped t_k, publishing outputs
//!   stamped t_k. Each stage therefore runs once per step on the same inputs as in the
//!   in-process runner, so a run is deterministic and identical to it. A node that
//!   receives an input stamp it has already processed re-publishes its cached outputs
//!   (sim_bridge resends an unanswered step), which heals lost samples at start-up; no
//!   stage ever runs twice for one stamp.
//! - **realtime**: `sim_bridge` steps at `suite.rate_hz` on the wall clock and applies the
//!   newest command; the other nodes process each new input with the newest of their
//!   other inputs.
//!
//! Modules: [`params`] (parameter loading: the node's own entries, `/**`, the shared
//! `suite.*` and `map.*` groups), [`cycles`] (the one receive loop: [`cycles::Cycles`]
//! bookkeeping, [`cycles::spin`] over DDS), [`runtime`] (clock, `/diagnostics`, counters,
//! warnings), [`error`] ([`NodeError`], exit status, [`error::main`]), [`lockstep`] (stamp
//! bookkeeping primitives), [`wait`] (blocking waits on subscriptions with a tick),
//! [`topics`] (names and QoS), [`watchdog`] (node liveness from `/diagnostics`).
#![warn(missing_docs)]

pub mod cycles;
pub mod error;
pub mod help;
pub mod lockstep;
pub mod params;
pub mod runtime;
pub mod topics;
pub mod wait;
pub mod watchdog;

pub use error::{NodeError, exit_with};
