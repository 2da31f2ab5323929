//! [`RosContext`] (one DDS participant per process) and [`NodeHandle`] (a named node whose
//! every publisher and subscription goes through its remapping rules).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use riskmerge_msgs::RosMessage;
use ros2_client::{Context, MessageTypeName, Name, NodeName, NodeOptions, QosProfile};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::env::RosEnv;
use crate::error::RosError;
use crate::names::{RemapRule, Remapper, dds_topic_name};
use crate::param_services::{ParameterServices, ParameterTable};
use crate::participant::create_context;
use crate::pubsub::{RosPublisher, RosSubscription};
use crate::qos_overrides::{Endpoint, QosOverrides};
use crate::shutdown::Shutdown;

/// The process's DDS participant and the topic types used on it.
///
/// Cloning shares the participant; it is dropped (and peers see it leave) when the last
/// clone and the last node made from it are dropped.
#[derive(Clone)]
pub struct RosContext {
    context: Context,
    env: RosEnv,
    topic_types: Arc<Mutex<HashMap<String, String>>>,
}

impl RosContext {
    /// A participant for the process environment (`ROS_DOMAIN_ID`, discovery range, peers).
    pub fn from_env() -> Result<Self, RosError> {
        Self::new(RosEnv::from_env()?)
    }

    /// A participant for `env`.
    pub fn new(env: RosEnv) -> Result<Self, RosError> {
        let context = create_context(&env)?;
        Ok(Self {
            context,
            env,
            topic_types: Arc::default(),
        })
    }

    /// The environment the participant was made for.
    pub fn env(&self) -> &RosEnv {
        &self.env
    }

    /// The `ros2-client` context.
    pub fn inner(&self) -> &Context {
        &self.context
    }

    /// Records that `topic` carries `dds_type`; an error if it already carries another type.
    pub(crate) fn claim_topic(&self, topic: &str, dds_type: &str) -> Result<(), RosError> {
        let mut types = self.topic_types.lock().unwrap_or_else(|p| p.into_inner());
        match types.get(topic) {
            Some(existing) if existing != dds_type => Err(RosError::TypeConflict {
                topic: topic.to_owned(),
                existing: existing.clone(),
                requested: dds_type.to_owned(),
            }),
            Some(_) => Ok(()),
            None => {
                types.insert(topic.to_owned(), dds_type.to_owned());
                Ok(())
            }
        }
    }

    /// Creates a node on this participant.
    pub fn node(
        &self,
        name: &str,
        namespace: &str,
        remaps: &[RemapRule],
    ) -> Result<NodeHandle, RosError> {
        NodeHandle::with_context(self, name, namespace, remaps)
    }
}

/// A ROS 2 node: name, namespace, remapping, and typed publishers/subscriptions.
///
/// `ros2-client`'s background `Spinner` is not run: it would subscribe `/clock` with the
/// wrong type. Consequently `ros2-client`'s own `rcl_interfaces` parameter services (which
/// live in the `Spinner`) are not started; the node serves its loaded parameters itself,
/// read-only, once given them ([`NodeHandle::serve_parameters`], see
/// [`crate::param_services`] for why). `/rosout` is written by [`crate::rosout`] instead of
/// `ros2-client`'s depth-1 writer.
pub struct NodeHandle {
    // Field order is drop order: the parameter services (their thread and servers) before
    // the node, the node before the participant it belongs to.
    parameter_services: Option<ParameterServices>,
    node: ros2_client::Node,
    remapper: Remapper,
    qos_overrides: QosOverrides,
    context: RosContext,
}

impl NodeHandle {
    /// A node with its own participant made from the process environment.
    pub fn new(name: &str, namespace: &str, remaps: &[RemapRule]) -> Result<Self, RosError> {
        Self::with_context(&RosContext::from_env()?, name, namespace, remaps)
    }

    /// A node on an existing participant (several nodes in one process share it).
    pub fn with_context(
        context: &RosContext,
        name: &str,
        namespace: &str,
        remaps: &[RemapRule],
    ) -> Result<Self, RosError> {
        let remapper = Remapper::new(remaps, name, namespace)?;
        let fq = remapper.fully_qualified_node_name();
        let node_err = |reason: String| RosError::Node {
            node: fq.clone(),
            reason,
        };
        let node_name = NodeName::new(remapper.namespace(), remapper.node_name())
            .map_err(|e| node_err(e.to_string()))?;
        let options = NodeOptions::new()
            .enable_rosout(false)
            .start_parameter_services(false);
        let node = context
            .context
            .new_node(node_name, options)
            .map_err(|e| node_err(e.to_string()))?;
        Ok(Self {
            parameter_services: None,
            node,
            remapper,
            qos_overrides: QosOverrides::none(),
            context: context.clone(),
        })
    }

    /// Base name after remapping.
    pub fn name(&self) -> &str {
        self.remapper.node_name()
    }

    /// Namespace after remapping.
    pub fn namespace(&self) -> &str {
        self.remapper.namespace()
    }

    /// `/namespace/name`.
    pub fn fully_qualified_name(&self) -> String {
        self.remapper.fully_qualified_node_name()
    }

    /// The node as its `/diagnostics` statuses name it (`"<this>: <check>"`): the base name
    /// in the root namespace (`planner`), the namespace without its leading `/` before it
    /// otherwise (`av1/planner`), so that suites in different namespaces sharing
    /// `/diagnostics` tell their nodes apart.
    pub fn status_name(&self) -> String {
        self.fully_qualified_name()
            .trim_start_matches('/')
            .to_owned()
    }

    /// Logger name as `rcl` forms it: namespace and name joined by dots, no leading dot.
    pub fn logger_name(&self) -> String {
        self.fully_qualified_name()
            .trim_start_matches('/')
            .replace('/', ".")
    }

    /// The participant this node lives on.
    pub fn context(&self) -> &RosContext {
        &self.context
    }

    /// The `ros2-client` node.
    pub fn inner(&self) -> &ros2_client::Node {
        &self.node
    }

    /// The `ros2-client` node, to create entities on it.
    pub(crate) fn inner_mut(&mut self) -> &mut ros2_client::Node {
        &mut self.node
    }

    /// Starts the node's `rcl_interfaces` parameter services (`ros2 param list|get|describe`;
    /// every set refused), serving `table` until the node is dropped. A second call
    /// replaces the table (the services of the first are stopped first).
    pub fn serve_parameters(&mut self, table: ParameterTable) -> Result<(), RosError> {
        self.parameter_services = None;
        self.parameter_services = Some(ParameterServices::start(self, table)?);
        Ok(())
    }

    /// Whether the parameter services run.
    pub fn serves_parameters(&self) -> bool {
        self.parameter_services.is_some()
    }

    /// Sets the node's QoS override parameters (see [`crate::qos_overrides`]): every
    /// publisher and subscription created from now on gets them for its resolved topic.
    pub fn set_qos_overrides(&mut self, overrides: QosOverrides) {
        self.qos_overrides = overrides;
    }

    /// The QoS overrides no publisher or subscription of this node has used (a warning:
    /// they name a topic the node does not have, or have not created yet).
    pub fn unused_qos_overrides(&self) -> Vec<String> {
        self.qos_overrides.unused()
    }

    /// `qos` with the node's overrides for `endpoint` of `topic` (expanded and remapped).
    pub(crate) fn qos_for(
        &self,
        topic: &str,
        endpoint: Endpoint,
        qos: QosProfile,
    ) -> Result<QosProfile, RosError> {
        let resolved = self.resolve_topic(topic)?;
        Ok(self.qos_overrides.apply(&resolved, endpoint, qos))
    }

    /// Expands and remaps a topic name.
    pub fn resolve_topic(&self, topic: &str) -> Result<String, RosError> {
        Ok(self.remapper.resolve(topic)?)
    }

    fn topic_for<T: RosMessage>(
        &mut self,
        topic: &str,
        qos: &QosProfile,
    ) -> Result<(String, rustdds::Topic), RosError> {
        let resolved = self.resolve_topic(topic)?;
        self.context.claim_topic(&resolved, T::DDS_TYPE_NAME)?;
        let name = Name::parse(&resolved).map_err(|e| RosError::Create {
            what: "topic",
            topic: resolved.clone(),
            reason: e.to_string(),
        })?;
        let type_name = MessageTypeName::new(T::package(), T::name());
        debug_assert_eq!(type_name.dds_msg_type(), T::DDS_TYPE_NAME);
        let dds_topic =
            self.node
                .create_topic(&name, type_name, qos)
                .map_err(|e| RosError::Create {
                    what: "topic",
                    topic: resolved.clone(),
                    reason: e.to_string(),
                })?;
        Ok((resolved, dds_topic))
    }

    /// A publisher of `T` on `topic` (expanded and remapped) with `qos` (see [`crate::qos`]),
    /// or its `qos_overrides` ([`NodeHandle::set_qos_overrides`]).
    pub fn publisher<T>(
        &mut self,
        topic: &str,
        qos: QosProfile,
    ) -> Result<RosPublisher<T>, RosError>
    where
        T: RosMessage + Serialize,
    {
        let qos = self.qos_for(topic, Endpoint::Publisher, qos)?;
        let (resolved, dds_topic) = self.topic_for::<T>(topic, &qos)?;
        let inner = self
            .node
            .create_publisher::<T>(&dds_topic, Some(qos))
            .map_err(|e| RosError::Create {
                what: "publisher",
                topic: resolved.clone(),
                reason: e.to_string(),
            })?;
        log::debug!(
            "{}: publishing {} on {resolved}",
            self.fully_qualified_name(),
            T::TYPE_NAME
        );
        Ok(RosPublisher::new(inner, resolved))
    }

    /// A subscription to `T` on `topic` (expanded and remapped) with `qos`, or its
    /// `qos_overrides`.
    pub fn subscription<T>(
        &mut self,
        topic: &str,
        qos: QosProfile,
    ) -> Result<RosSubscription<T>, RosError>
    where
        T: RosMessage + DeserializeOwned + 'static,
    {
        let qos = self.qos_for(topic, Endpoint::Subscription, qos)?;
        let (resolved, dds_topic) = self.topic_for::<T>(topic, &qos)?;
        let inner = self
            .node
            .create_subscription::<T>(&dds_topic, Some(qos))
            .map_err(|e| RosError::Create {
                what: "subscription",
                topic: resolved.clone(),
                reason: e.to_string(),
            })?;
        log::debug!(
            "{}: subscribed to {} on {resolved}",
            self.fully_qualified_name(),
            T::TYPE_NAME
        );
        Ok(RosSubscription::new(inner, resolved))
    }

    /// Readers of other participants (this process's other contexts included, this
    /// participant's own not) discovered on a resolved topic name.
    pub fn subscription_count(&self, resolved_topic: &str) -> usize {
        let dds = dds_topic_name(resolved_topic);
        self.context
            .context
            .domain_participant()
            .discovered_readers()
            .iter()
            .filter(|r| r.subscription_topic_data.topic_name == dds)
            .count()
    }

    /// Writers of other participants (this participant's own not counted, also when its
    /// own announcements come back over a second interface) discovered on a resolved topic
    /// name.
    pub fn publisher_count(&self, resolved_topic: &str) -> usize {
        use rustdds::RTPSEntity;
        let dds = dds_topic_name(resolved_topic);
        let dp = self.context.context.domain_participant();
        let own = dp.guid().prefix;
        dp.discovered_writers()
            .iter()
            .filter(|w| w.publication_topic_data.topic_name == dds)
            .filter(|w| w.writer_proxy.remote_writer_guid.prefix != own)
            .count()
    }

    /// Polls until `count(self) >= at_least`, the timeout passes or shutdown is requested.
    /// Returns whether the count was reached.
    pub fn wait_until(
        &self,
        count: impl Fn(&Self) -> usize,
        at_least: usize,
        timeout: Duration,
        shutdown: &Shutdown,
    ) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            if count(self) >= at_least {
                return true;
            }
            if Instant::now() >= deadline || shutdown.wait_timeout(Duration::from_millis(10)) {
                return false;
            }
        }
    }
}
