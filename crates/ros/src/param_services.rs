//! The `rcl_interfaces` parameter services of a node (`ros2 param list|get|describe|set`),
//! serving the node's loaded, validated parameters read-only.
//!
//! The services are the six rclcpp offers, under the node's fully qualified name (after
//! `__ns` / `__node` remapping): `<node>/list_parameters`, `get_parameters`,
//! `get_parameter_types`, `describe_parameters`, `set_parameters` and
//! `set_parameters_atomically` (DDS topics `rq/<node>/<service>Request` and
//! `rr/<node>/<service>Reply`, types `rcl_interfaces::srv::dds_::<Srv>_Request_` /
//! `_Response_`).
//!
//! **Why not `ros2-client`'s own parameter servers.** `ros2-client` 0.12 runs them only
//! inside its `Spinner`, which (1) subscribes `/clock` as `builtin_interfaces/Time`, the
//! wrong type (rosgraph_msgs/Clock is what `/clock` carries; [`crate::clock`] reads it),
//! (2) creates its servers with the *Enhanced* request/reply mapping (sample identity in
//! inline QoS, no header in the payload — what Fast DDS's RMW speaks), which
//! `rmw_cyclonedds_cpp` clients cannot read, and (3) answers `describe_parameters` with
//! the placeholder description "(description missing, not implemented)" and
//! `read_only: false` for every parameter, with no way to supply the descriptions, ranges
//! or read-only flags. So this module serves the same services itself over `ros2-client`'s
//! [`Server`] API and its `rcl_interfaces` message types, with the Cyclone mapping. The
//! node's `ros2-client` parameter store is not used (its `use_sim_time` stays at its
//! default `false` and is never offered); what `use_sim_time` reports here is the value
//! the node's [`crate::Clock`] was made from.
//!
//! **Wire format, RMWs.** Requests and replies use [`ServiceMapping::Cyclone`]: the
//! 16-byte header `rmw_cyclonedds_cpp` puts before the request/reply (the client's 8-byte
//! writer id and the 64-bit sequence number, echoed in the reply). A ROS 2 stack on
//! `RMW_IMPLEMENTATION=rmw_cyclonedds_cpp` (the Humble/Jazzy setting this suite is tested
//! against) can therefore `ros2 param list|get|describe|set` these nodes. Fast DDS
//! (`rmw_fastrtps_cpp`) and Connext clients use another mapping and are not expected to
//! get answers (topics and services between different RMWs are not interoperable anyway).
//!
//! **Read-only.** Every parameter is read-only: no riskmerge node applies a parameter
//! while it runs (each stage is built once from its config; changing one in flight would
//! also break lockstep's equality with the in-process runner). `set_parameters` and
//! `set_parameters_atomically` therefore refuse every request with a reason naming the
//! parameter and the restart that would change it (`-p name:=value`), and the served
//! value never changes.
//!
//! **Serving.** One thread per node polls the six servers every [`POLL_PERIOD`] and
//! answers from an immutable [`ParameterTable`]; it shares nothing with the node's
//! cycle. A request that cannot be decoded is logged (rate-limited) and dropped; a
//! request naming more than [`MAX_NAMES`] parameters is answered with an empty reply.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use riskmerge_params::doc::ParamDoc;
use riskmerge_params::{Allowed, ParamValue};
use ros2_client::parameters::raw;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::rcl_interfaces::{
    DescribeParametersRequest, DescribeParametersResponse, GetParameterTypesRequest,
    GetParameterTypesResponse, GetParametersRequest, GetParametersResponse, ListParametersRequest,
    ListParametersResponse, ListParametersResult, SetParametersAtomicallyResponse,
    SetParametersRequest, SetParametersResponse,
};
use ros2_client::{Message, Name, QosProfile, Server, ServiceMapping, ServiceTypeName};

use crate::error::RosError;
use crate::node::NodeHandle;
use crate::throttle::Throttle;

/// The most names (or parameters) one request may carry; a larger request gets an empty
/// reply. A node has a few hundred parameters at most.
pub const MAX_NAMES: usize = 4096;

/// How often the serving thread looks for requests.
pub const POLL_PERIOD: Duration = Duration::from_millis(10);

/// A numeric range of a parameter as `rcl_interfaces` can state it (inclusive ends).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NumericRange {
    /// `FloatingPointRange` `[from, to]`.
    Float(f64, f64),
    /// `IntegerRange` `[from, to]`.
    Integer(i64, i64),
}

/// One served parameter: its value and what `describe_parameters` says of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Served {
    /// The value the node runs with.
    pub value: ParamValue,
    /// The field's doc comment.
    pub description: String,
    /// What is allowed, in words (ranges, rules, choices), as the parameter file states.
    pub additional_constraints: String,
    /// The range, when it is one closed interval with finite ends (an open or infinite
    /// end cannot be stated as an inclusive `rcl_interfaces` range and stays in words).
    pub range: Option<NumericRange>,
}

impl Served {
    /// A served parameter documented by `doc` (its value and description; the allowed
    /// ranges and choices as constraints).
    pub fn from_doc(doc: &ParamDoc) -> Self {
        Served {
            value: doc.value.clone(),
            description: doc.description.clone(),
            additional_constraints: doc.allowed_text(),
            range: range_of(&doc.value, &doc.allowed),
        }
    }
}

/// The single closed, finite range of `allowed`, typed like `value`.
fn range_of(value: &ParamValue, allowed: &[Allowed]) -> Option<NumericRange> {
    let ranges: Vec<_> = allowed
        .iter()
        .filter_map(|a| match a {
            Allowed::Range(r) => Some(*r),
            Allowed::Rule(_) => None,
        })
        .collect();
    let [r] = ranges.as_slice() else {
        return None;
    };
    if !(r.lo.is_finite() && r.hi.is_finite()) {
        return None;
    }
    match value {
        ParamValue::Double(_) | ParamValue::DoubleArray(_) if r.lo_closed && r.hi_closed => {
            Some(NumericRange::Float(r.lo, r.hi))
        }
        ParamValue::Integer(_) | ParamValue::IntegerArray(_) => {
            // The integers inside the interval, ends open or closed.
            let lo = if r.lo_closed {
                r.lo.ceil()
            } else {
                r.lo.floor() + 1.0
            };
            let hi = if r.hi_closed {
                r.hi.floor()
            } else {
                r.hi.ceil() - 1.0
            };
            let fits = |x: f64| x.abs() < 9.0e15;
            (lo <= hi && fits(lo) && fits(hi))
                .then_some(NumericRange::Integer(lo as i64, hi as i64))
        }
        _ => None,
    }
}

/// The parameters of one node as its services serve them: immutable once the node runs.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterTable {
    node: String,
    params: BTreeMap<String, Served>,
}

impl ParameterTable {
    /// An empty table of node `node` (its fully qualified name, used in the replies'
    /// reasons).
    pub fn new(node: &str) -> Self {
        ParameterTable {
            node: node.to_owned(),
            params: BTreeMap::new(),
        }
    }

    /// Adds (or replaces) parameter `name`.
    pub fn insert(&mut self, name: impl Into<String>, served: Served) {
        self.params.insert(name.into(), served);
    }

    /// Adds every parameter `docs` documents, with its documented value.
    pub fn extend_docs<'a>(&mut self, docs: impl IntoIterator<Item = &'a ParamDoc>) {
        for d in docs {
            self.insert(d.key.clone(), Served::from_doc(d));
        }
    }

    /// The node the table belongs to.
    pub fn node(&self) -> &str {
        &self.node
    }

    /// Parameter `name`.
    pub fn get(&self, name: &str) -> Option<&Served> {
        self.params.get(name)
    }

    /// Every name, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.params.keys().map(String::as_str)
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// `list_parameters`, as rclcpp answers it: with no prefixes, the names with fewer
    /// than `depth` dots (`depth` 0: all); otherwise the names equal to a prefix or below
    /// `prefix.` with fewer than `depth` dots after the prefix. `prefixes` of the result:
    /// the distinct namespaces (up to the last dot) of the names listed.
    pub fn list(&self, prefixes: &[String], depth: u64) -> ListParametersResult {
        let dots = |s: &str| s.matches('.').count() as u64;
        let within = |s: &str| depth == 0 || dots(s) < depth;
        let mut result = ListParametersResult {
            names: Vec::new(),
            prefixes: Vec::new(),
        };
        for name in self.params.keys() {
            let all = prefixes.is_empty() && within(name);
            let under = prefixes.iter().any(|p| {
                name == p
                    || name
                        .strip_prefix(p.as_str())
                        .is_some_and(|rest| rest.starts_with('.') && within(rest))
            });
            if all || under {
                result.names.push(name.clone());
                if let Some((ns, _)) = name.rsplit_once('.')
                    && !result.prefixes.iter().any(|p| p == ns)
                {
                    result.prefixes.push(ns.to_owned());
                }
            }
        }
        result
    }

    /// `get_parameters`: each value, `NOT_SET` for a name the node does not have.
    pub fn values(&self, names: &[String]) -> Vec<raw::ParameterValue> {
        names
            .iter()
            .map(|n| match self.params.get(n) {
                Some(p) => to_raw(&p.value),
                None => not_set(),
            })
            .collect()
    }

    /// `get_parameter_types`: each `ParameterType` code, `NOT_SET` (0) for an unknown name.
    pub fn types(&self, names: &[String]) -> Vec<u8> {
        names
            .iter()
            .map(|n| self.params.get(n).map_or(0, |p| type_code(&p.value)))
            .collect()
    }

    /// `describe_parameters`: each descriptor (read-only, not dynamically typed); an unknown
    /// name gets a descriptor of type `NOT_SET` that says so.
    pub fn describe(&self, names: &[String]) -> Vec<raw::ParameterDescriptor> {
        names
            .iter()
            .map(|n| match self.params.get(n) {
                Some(p) => {
                    let (floating_point_range, integer_range) = match p.range {
                        Some(NumericRange::Float(from_value, to_value)) => (
                            vec![raw::FloatingPointRange {
                                from_value,
                                to_value,
                                step: 0.0,
                            }],
                            Vec::new(),
                        ),
                        Some(NumericRange::Integer(from_value, to_value)) => (
                            Vec::new(),
                            vec![raw::IntegerRange {
                                from_value,
                                to_value,
                                step: 0,
                            }],
                        ),
                        None => (Vec::new(), Vec::new()),
                    };
                    raw::ParameterDescriptor {
                        name: n.clone(),
                        r#type: type_code(&p.value),
                        description: p.description.clone(),
                        additional_constraints: p.additional_constraints.clone(),
                        read_only: true,
                        dynamic_typing: false,
                        floating_point_range,
                        integer_range,
                    }
                }
                None => raw::ParameterDescriptor {
                    name: n.clone(),
                    r#type: 0,
                    description: format!("{} has no parameter {n}", self.node),
                    additional_constraints: String::new(),
                    read_only: true,
                    dynamic_typing: false,
                    floating_point_range: Vec::new(),
                    integer_range: Vec::new(),
                },
            })
            .collect()
    }

    /// Why setting `p` is refused (every set is: no parameter is dynamic).
    pub fn refusal(&self, p: &raw::Parameter) -> String {
        let name = &p.name;
        if !self.params.contains_key(name) {
            return format!(
                "{} has no parameter {name} (undeclared parameters are not allowed)",
                self.node
            );
        }
        match value_text(&p.value) {
            Some(v) => format!(
                "parameter {name} is read-only (riskmerge nodes apply no parameter while they run): restart {} with -p {name}:={v}",
                self.node
            ),
            None => format!(
                "parameter {name} is read-only (riskmerge nodes apply no parameter while they run) and cannot be unset"
            ),
        }
    }

    /// `set_parameters`: one refusal per parameter.
    pub fn set(&self, params: &[raw::Parameter]) -> Vec<raw::SetParametersResult> {
        params
            .iter()
            .map(|p| raw::SetParametersResult {
                successful: false,
                reason: self.refusal(p),
            })
            .collect()
    }

    /// `set_parameters_atomically`: refused as a whole, naming the first parameter.
    pub fn set_atomically(&self, params: &[raw::Parameter]) -> raw::SetParametersResult {
        raw::SetParametersResult {
            successful: false,
            reason: match params.first() {
                Some(p) => self.refusal(p),
                None => "no parameters given".to_owned(),
            },
        }
    }
}

fn not_set() -> raw::ParameterValue {
    raw::ParameterValue {
        ptype: 0,
        boolean_value: false,
        int_value: 0,
        double_value: 0.0,
        string_value: String::new(),
        byte_array: Vec::new(),
        bool_array: Vec::new(),
        int_array: Vec::new(),
        double_array: Vec::new(),
        string_array: Vec::new(),
    }
}

/// The `rcl_interfaces/msg/ParameterType` code of `v`.
pub fn type_code(v: &ParamValue) -> u8 {
    use raw::ParameterType as T;
    match v {
        ParamValue::Bool(_) => T::BOOL,
        ParamValue::Integer(_) => T::INTEGER,
        ParamValue::Double(_) => T::DOUBLE,
        ParamValue::String(_) => T::STRING,
        ParamValue::BoolArray(_) => T::BOOL_ARRAY,
        ParamValue::IntegerArray(_) => T::INTEGER_ARRAY,
        ParamValue::DoubleArray(_) => T::DOUBLE_ARRAY,
        ParamValue::StringArray(_) => T::STRING_ARRAY,
    }
}

/// `v` as an `rcl_interfaces/msg/ParameterValue`.
pub fn to_raw(v: &ParamValue) -> raw::ParameterValue {
    let mut r = not_set();
    r.ptype = type_code(v);
    match v {
        ParamValue::Bool(b) => r.boolean_value = *b,
        ParamValue::Integer(i) => r.int_value = *i,
        ParamValue::Double(x) => r.double_value = *x,
        ParamValue::String(s) => r.string_value = s.clone(),
        ParamValue::BoolArray(a) => r.bool_array = a.clone(),
        ParamValue::IntegerArray(a) => r.int_array = a.clone(),
        ParamValue::DoubleArray(a) => r.double_array = a.clone(),
        ParamValue::StringArray(a) => r.string_array = a.clone(),
    }
    r
}

/// A double as `-p` reads it back as a double (`1.0`, not `1`).
fn double_text(x: f64) -> String {
    if x.is_nan() {
        ".nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { ".inf" } else { "-.inf" }.to_owned()
    } else {
        format!("{x:?}")
    }
}

/// A requested value as `-p name:=value` writes it; `None` for `NOT_SET` (or an unknown
/// type code).
fn value_text(v: &raw::ParameterValue) -> Option<String> {
    use raw::ParameterType as T;
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    Some(match v.ptype {
        T::BOOL => v.boolean_value.to_string(),
        T::INTEGER => v.int_value.to_string(),
        T::DOUBLE => double_text(v.double_value),
        T::STRING => v.string_value.clone(),
        T::BYTE_ARRAY => list(v.byte_array.iter().map(u8::to_string).collect()),
        T::BOOL_ARRAY => list(v.bool_array.iter().map(bool::to_string).collect()),
        T::INTEGER_ARRAY => list(v.int_array.iter().map(i64::to_string).collect()),
        T::DOUBLE_ARRAY => list(v.double_array.iter().map(|x| double_text(*x)).collect()),
        T::STRING_ARRAY => list(v.string_array.clone()),
        _ => return None,
    })
}

/// QoS of the service endpoints: ROS 2's `rmw_qos_profile_services_default` (reliable,
/// volatile, keep last 10).
fn service_qos() -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::DEFAULT,
        })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

struct Servers {
    list: Server<ListParametersRequest, ListParametersResponse>,
    get: Server<GetParametersRequest, GetParametersResponse>,
    types: Server<GetParameterTypesRequest, GetParameterTypesResponse>,
    describe: Server<DescribeParametersRequest, DescribeParametersResponse>,
    set: Server<SetParametersRequest, SetParametersResponse>,
    set_atomically: Server<SetParametersRequest, SetParametersAtomicallyResponse>,
}

fn server<Req, Resp>(
    node: &mut NodeHandle,
    service: &str,
    srv_type: &str,
) -> Result<Server<Req, Resp>, RosError>
where
    Req: Message + Clone + 'static,
    Resp: Message + 'static,
{
    let full = format!(
        "{}/{service}",
        node.fully_qualified_name().trim_end_matches('/')
    );
    let err = |reason: String| RosError::Create {
        what: "service",
        topic: full.clone(),
        reason,
    };
    let name = Name::parse(&full).map_err(|e| err(e.to_string()))?;
    node.inner_mut()
        .create_server::<Req, Resp>(
            ServiceMapping::Cyclone,
            &name,
            &ServiceTypeName::new("rcl_interfaces", srv_type),
            service_qos(),
            service_qos(),
        )
        .map_err(|e| err(e.to_string()))
}

/// Answers one pending request of `server` with `answer`; whether there was one.
fn answer_one<Req, Resp>(
    server: &Server<Req, Resp>,
    what: &str,
    warn: &mut dyn FnMut(&str, String),
    answer: impl FnOnce(Req, &mut dyn FnMut(&str, String)) -> Resp,
) -> bool
where
    Req: Message + 'static,
    Resp: Message + 'static,
{
    match server.receive_request() {
        Ok(None) => false,
        Ok(Some((id, req))) => {
            let resp = answer(req, warn);
            if let Err(e) = server.send_response(id, resp) {
                warn(what, format!("{what}: cannot send the reply: {e:?}"));
            }
            true
        }
        Err(e) => {
            warn(what, format!("{what}: request dropped: {e:?}"));
            true
        }
    }
}

/// `names` if within [`MAX_NAMES`], else `None` (warned).
fn bounded<'a, T>(
    items: &'a [T],
    what: &str,
    warn: &mut dyn FnMut(&str, String),
) -> Option<&'a [T]> {
    if items.len() > MAX_NAMES {
        warn(
            what,
            format!(
                "{what}: request of {} names refused (at most {MAX_NAMES}); empty reply",
                items.len()
            ),
        );
        None
    } else {
        Some(items)
    }
}

impl Servers {
    /// Answers every pending request; whether there was any.
    fn poll(&self, t: &ParameterTable, warn: &mut dyn FnMut(&str, String)) -> bool {
        let mut any = false;
        any |= answer_one(&self.list, "list_parameters", warn, |r, warn| {
            ListParametersResponse {
                result: match bounded(&r.prefixes, "list_parameters", warn) {
                    Some(p) => t.list(p, r.depth),
                    None => ListParametersResult {
                        names: Vec::new(),
                        prefixes: Vec::new(),
                    },
                },
            }
        });
        any |= answer_one(&self.get, "get_parameters", warn, |r, warn| {
            GetParametersResponse {
                values: bounded(&r.names, "get_parameters", warn)
                    .map(|n| t.values(n))
                    .unwrap_or_default(),
            }
        });
        any |= answer_one(&self.types, "get_parameter_types", warn, |r, warn| {
            GetParameterTypesResponse {
                values: bounded(&r.names, "get_parameter_types", warn)
                    .map(|n| t.types(n))
                    .unwrap_or_default(),
            }
        });
        any |= answer_one(&self.describe, "describe_parameters", warn, |r, warn| {
            DescribeParametersResponse {
                values: bounded(&r.names, "describe_parameters", warn)
                    .map(|n| t.describe(n))
                    .unwrap_or_default(),
            }
        });
        any |= answer_one(&self.set, "set_parameters", warn, |r, warn| {
            SetParametersResponse {
                results: bounded(&r.parameter, "set_parameters", warn)
                    .map(|p| t.set(p))
                    .unwrap_or_default(),
            }
        });
        any |= answer_one(
            &self.set_atomically,
            "set_parameters_atomically",
            warn,
            |r, warn| SetParametersAtomicallyResponse {
                result: match bounded(&r.parameter, "set_parameters_atomically", warn) {
                    Some(p) => t.set_atomically(p),
                    None => raw::SetParametersResult {
                        successful: false,
                        reason: format!("more than {MAX_NAMES} parameters in one request"),
                    },
                },
            },
        );
        any
    }
}

/// The running parameter services of one node; dropping it stops them (the serving
/// thread ends within [`POLL_PERIOD`]).
pub struct ParameterServices {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl ParameterServices {
    /// Starts the six services of `node`, serving `table`.
    pub fn start(node: &mut NodeHandle, table: ParameterTable) -> Result<Self, RosError> {
        let servers = Servers {
            list: server(node, "list_parameters", "ListParameters")?,
            get: server(node, "get_parameters", "GetParameters")?,
            types: server(node, "get_parameter_types", "GetParameterTypes")?,
            describe: server(node, "describe_parameters", "DescribeParameters")?,
            set: server(node, "set_parameters", "SetParameters")?,
            set_atomically: server(node, "set_parameters_atomically", "SetParametersAtomically")?,
        };
        let stop = Arc::new(AtomicBool::new(false));
        let stopped = Arc::clone(&stop);
        let target = node.name().to_owned();
        log::debug!(
            "{}: serving {} parameters (read-only)",
            table.node(),
            table.len()
        );
        let thread = std::thread::Builder::new()
            .name(format!("{target}-params"))
            .spawn(move || {
                let mut throttle = Throttle::new(Duration::from_secs(1));
                let mut warn = |key: &str, msg: String| {
                    throttle.warn(&target, key, Instant::now(), &msg);
                };
                while !stopped.load(Ordering::Relaxed) {
                    // Drain what is pending, then sleep.
                    while servers.poll(&table, &mut warn) && !stopped.load(Ordering::Relaxed) {}
                    std::thread::sleep(POLL_PERIOD);
                }
            })
            .map_err(|e| RosError::Create {
                what: "service",
                topic: "parameter services thread".to_owned(),
                reason: e.to_string(),
            })?;
        Ok(ParameterServices {
            stop,
            thread: Some(thread),
        })
    }
}

impl Drop for ParameterServices {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_params::Range;

    fn served(value: ParamValue, allowed: Vec<Allowed>) -> Served {
        Served::from_doc(&ParamDoc {
            key: String::new(),
            value,
            unit: None,
            allowed,
            choices: Vec::new(),
            description: "d".into(),
        })
    }

    fn table() -> ParameterTable {
        let mut t = ParameterTable::new("/ns/probe");
        for n in ["a", "a.b", "a.b.c", "ab", "x.y", "use_sim_time"] {
            t.insert(n, served(ParamValue::Integer(1), Vec::new()));
        }
        t
    }

    fn strings(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn list_follows_rclcpp() {
        let t = table();
        let all = t.list(&[], 0);
        assert_eq!(
            all.names,
            strings(&["a", "a.b", "a.b.c", "ab", "use_sim_time", "x.y"])
        );
        assert_eq!(all.prefixes, strings(&["a", "a.b", "x"]));
        assert_eq!(t.list(&[], 1).names, strings(&["a", "ab", "use_sim_time"]));
        assert_eq!(
            t.list(&strings(&["a"]), 0).names,
            strings(&["a", "a.b", "a.b.c"])
        );
        assert_eq!(t.list(&strings(&["a"]), 1).names, strings(&["a"]));
        assert_eq!(t.list(&strings(&["a"]), 2).names, strings(&["a", "a.b"]));
        assert!(t.list(&strings(&["nope"]), 0).names.is_empty());
    }

    #[test]
    fn values_types_and_unknown_names() {
        let mut t = ParameterTable::new("/probe");
        t.insert("d", served(ParamValue::Double(0.7), Vec::new()));
        t.insert(
            "s",
            served(ParamValue::StringArray(vec!["x".into()]), Vec::new()),
        );
        let names = strings(&["d", "missing", "s"]);
        let v = t.values(&names);
        assert_eq!((v[0].ptype, v[0].double_value), (3, 0.7));
        assert_eq!(v[1].ptype, 0);
        assert_eq!(
            (v[2].ptype, v[2].string_array.clone()),
            (9, strings(&["x"]))
        );
        assert_eq!(t.types(&names), vec![3, 0, 9]);
        let d = t.describe(&names);
        assert!(d[0].read_only && !d[0].dynamic_typing);
        assert_eq!(d[0].description, "d");
        assert_eq!(d[1].r#type, 0);
        assert!(d[1].description.contains("missing"), "{}", d[1].description);
    }

    #[test]
    fn ranges_are_stated_only_when_rcl_can_state_them() {
        let dbl = ParamValue::Double(0.5);
        let int = ParamValue::Integer(3);
        let r = |a: Range| vec![Allowed::Range(a)];
        assert_eq!(
            served(dbl.clone(), r(Range::unit())).range,
            Some(NumericRange::Float(0.0, 1.0))
        );
        // Open or infinite ends stay in words.
        let open = served(dbl.clone(), r(Range::open(0.0, 1.0)));
        assert_eq!(open.range, None);
        assert_eq!(open.additional_constraints, "(0, 1)");
        assert_eq!(served(dbl.clone(), r(Range::positive())).range, None);
        // Integers: the integers inside, ends open or closed.
        assert_eq!(
            served(int.clone(), r(Range::open(0.0, 10.0))).range,
            Some(NumericRange::Integer(1, 9))
        );
        assert_eq!(
            served(int.clone(), r(Range::closed(1.0, 8.0))).range,
            Some(NumericRange::Integer(1, 8))
        );
        assert_eq!(served(int, r(Range::non_negative())).range, None);
        // Two ranges: not one interval.
        let two = vec![
            Allowed::Range(Range::unit()),
            Allowed::Range(Range::closed(0.0, 0.5)),
        ];
        assert_eq!(served(dbl, two).range, None);
        let d = {
            let mut t = ParameterTable::new("/probe");
            t.insert("p", served(ParamValue::Double(0.5), r(Range::unit())));
            t.describe(&strings(&["p"]))
        };
        assert_eq!(d[0].floating_point_range.len(), 1);
        assert_eq!(
            (
                d[0].floating_point_range[0].from_value,
                d[0].floating_point_range[0].to_value
            ),
            (0.0, 1.0)
        );
    }

    #[test]
    fn every_set_is_refused_with_the_restart_that_would_do_it() {
        let mut t = ParameterTable::new("/ns/probe");
        t.insert(
            "merge.threshold",
            served(ParamValue::Double(0.5), Vec::new()),
        );
        let p = |name: &str, v: ParamValue| raw::Parameter {
            name: name.into(),
            value: to_raw(&v),
        };
        let r = t.set(&[
            p("merge.threshold", ParamValue::Double(1.0)),
            p("nope", ParamValue::Integer(1)),
        ]);
        assert!(r.iter().all(|r| !r.successful));
        assert!(
            r[0].reason.contains("merge.threshold is read-only")
                && r[0]
                    .reason
                    .contains("restart /ns/probe with -p merge.threshold:=1.0"),
            "{}",
            r[0].reason
        );
        assert!(r[1].reason.contains("no parameter nope"), "{}", r[1].reason);
        let unset = raw::Parameter {
            name: "merge.threshold".into(),
            value: not_set(),
        };
        assert!(t.set(&[unset])[0].reason.contains("cannot be unset"));
        let a = t.set_atomically(&[p(
            "merge.threshold",
            ParamValue::StringArray(strings(&["a", "b"])),
        )]);
        assert!(
            !a.successful && a.reason.contains(":=[a, b]"),
            "{}",
            a.reason
        );
        assert!(!t.set_atomically(&[]).successful);
        // Nothing changed.
        assert_eq!(
            t.get("merge.threshold").map(|s| &s.value),
            Some(&ParamValue::Double(0.5))
        );
    }
}
