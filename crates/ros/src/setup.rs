//! The start of every node binary in one call: parse `--ros-args`, install the logger (with
//! `--log-level`), install the SIGINT/SIGTERM handler, create the node (environment,
//! `-r` remaps including `__node`/`__ns`) and attach `/rosout`.

use riskmerge_params::{ParamError, RosArgs};
use thiserror::Error;

use crate::error::RosError;
use crate::logging::{filter_for_log_level, init_logging_with};
use crate::names::remap_rules;
use crate::node::NodeHandle;
use crate::rosout::{RosoutGuard, attach_rosout};
use crate::shutdown::{Shutdown, SignalError};

/// Why a node could not start.
#[derive(Debug, Error)]
pub enum SetupError {
    /// Bad `--ros-args`.
    #[error(transparent)]
    Args(#[from] ParamError),
    /// Bad environment or names, or DDS refused.
    #[error(transparent)]
    Ros(#[from] RosError),
    /// The signal handler could not be installed.
    #[error(transparent)]
    Signal(#[from] SignalError),
}

impl SetupError {
    /// Process exit status: 2 for configuration errors (arguments, environment, names),
    /// 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Args(_) => 2,
            Self::Ros(e) if e.is_config_error() => 2,
            Self::Ros(_) | Self::Signal(_) => 1,
        }
    }
}

/// A started node and what came with it. Fields drop in declaration order: `/rosout`
/// forwarding stops before the node and its participant go away.
pub struct NodeSetup {
    /// Keeps `/rosout` forwarding on.
    pub rosout: RosoutGuard,
    /// The node.
    pub node: NodeHandle,
    /// The parsed ROS arguments (parameters: [`RosArgs::params_for`]).
    pub ros_args: RosArgs,
    /// The arguments outside `--ros-args` sections, program name excluded.
    pub args: Vec<String>,
    /// Set by SIGINT/SIGTERM.
    pub shutdown: Shutdown,
}

/// Starts node `default_name` in `default_namespace` from `argv` (program name excluded,
/// e.g. `std::env::args().skip(1)`).
pub fn setup_node<I, S>(
    default_name: &str,
    default_namespace: &str,
    argv: I,
) -> Result<NodeSetup, SetupError>
where
    I: IntoIterator<Item = S>,
    S: Into<String>,
{
    let (ros_args, args) = RosArgs::parse(argv)?;
    init_logging_with(&filter_for_log_level(&ros_args));
    let shutdown = Shutdown::install()?;
    let mut node = NodeHandle::new(default_name, default_namespace, &remap_rules(&ros_args))?;
    let rosout = attach_rosout(&mut node)?;
    Ok(NodeSetup {
        rosout,
        node,
        ros_args,
        args,
        shutdown,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes() {
        let args_err = RosArgs::parse(["--ros-args", "-r"]).unwrap_err();
        assert_eq!(SetupError::from(args_err).exit_code(), 2);
        let env_err = crate::env::RosEnv::from_lookup(|k| {
            (k == crate::env::ROS_DOMAIN_ID).then(|| "x".to_owned())
        })
        .unwrap_err();
        assert_eq!(SetupError::from(RosError::from(env_err)).exit_code(), 2);
        let run_err = RosError::Publish {
            topic: "/t".to_owned(),
            reason: "r".to_owned(),
        };
        assert_eq!(SetupError::from(run_err).exit_code(), 1);
    }
}
