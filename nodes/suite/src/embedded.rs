//! The loading of another node's entries that only sim_bridge still does (the simulated
//! sensors' `/sensors` entries inside sim_bridge's process). The node binaries read only
//! their own entries (`riskmerge_node::params`).

use riskmerge_node::params::{MAP_GROUP, SUITE_GROUP, merged, take_group};
use riskmerge_params::{NodeConfig, ParamError, ParamSource, RosArgs, from_params};

/// Loads a second config `C` inside another node's process (e.g. the sensors in
/// sim_bridge): entries for `/<C::NODE_NAME>` of every `--params-file`, and only the `-p`
/// overrides prefixed with `<C::NODE_NAME>:`.
pub fn load_embedded<C: NodeConfig>(
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<C, ParamError> {
    let mut only = ros_args.clone();
    only.params.retain(|s| match s {
        ParamSource::File(_) => true,
        ParamSource::Override(o) => o.node.as_deref() == Some(C::NODE_NAME),
    });
    let fqn = format!("/{}", C::NODE_NAME);
    let mut set = merged(
        &only,
        &fqn,
        C::NODE_NAME,
        C::NODE_NAME,
        defaults,
        C::TAG_KEY,
    )?;
    // The shared keys may reach this node through `/**`.
    let _ = take_group(&mut set, SUITE_GROUP);
    let _ = take_group(&mut set, MAP_GROUP);
    // QoS overrides are the host node's (it creates the endpoints), not the embedded one's.
    set.remove_group(riskmerge_ros::qos_overrides::GROUP);
    set.remove("use_sim_time");
    from_params::<C>(&set)
}
