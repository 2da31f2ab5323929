//! `--help` of the node binaries: what a node needs and gives (its topics, their types and
//! QoS) and its parameters with their defaults, units, ranges and meaning — taken from the
//! same Rust defaults and validation as `config/*.param.yaml` and the READMEs' tables — printed
//! instead of starting the node (no DDS participant is created).

use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

use riskmerge_params::doc::NodeDoc;
use riskmerge_ros::QosProfile;

/// Whether a topic is read or written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Subscribed.
    In,
    /// Published.
    Out,
}

/// One topic of a node.
#[derive(Debug, Clone)]
pub struct TopicDoc {
    /// Read or written.
    pub direction: Direction,
    /// Default name (remappable).
    pub topic: String,
    /// ROS type, `pkg/msg/Type`.
    pub type_name: String,
    /// The QoS the node uses.
    pub qos: QosProfile,
    /// When the node uses it (e.g. `--perception sensors only`), if not always.
    pub when: Option<&'static str>,
}

impl TopicDoc {
    /// Topic `topic` of message type `M`, read (`In`) or written (`Out`) with `qos`.
    pub fn of<M: riskmerge_msgs::RosMessage>(
        direction: Direction,
        topic: &str,
        qos: QosProfile,
    ) -> Self {
        // As resolved in the root namespace (a relative name moves with `__ns`).
        let topic = if topic.starts_with('/') {
            topic.to_owned()
        } else {
            format!("/{topic}")
        };
        TopicDoc {
            direction,
            topic,
            type_name: M::TYPE_NAME.to_owned(),
            qos,
            when: None,
        }
    }

    /// The same topic, used only `when`.
    pub fn only(mut self, when: &'static str) -> Self {
        self.when = Some(when);
        self
    }
}

/// Everything `--help` prints for one node.
#[derive(Debug, Clone)]
pub struct NodeHelp {
    /// Binary and default node name.
    pub name: &'static str,
    /// One line: what the node does.
    pub summary: &'static str,
    /// Every topic.
    pub topics: Vec<TopicDoc>,
    /// Every parameter group the node reads (its own section, `/**` groups).
    pub params: Vec<NodeDoc>,
    /// Anything else a user must know to start it (files it needs, exit codes).
    pub notes: Vec<&'static str>,
}

/// Whether `argv` (without the program name) asks for help: `--help` or `-h` before any
/// `--ros-args` (after it, arguments are ROS's).
pub fn asked<I, S>(argv: I) -> bool
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    for a in argv {
        match a.as_ref() {
            "--ros-args" => return false,
            "--help" | "-h" => return true,
            _ => {}
        }
    }
    false
}

fn wrap(out: &mut String, indent: usize, text: &str, width: usize) {
    riskmerge_params::doc::wrap_into(out, &" ".repeat(indent), text, width);
}

/// The help text.
pub fn render(h: &NodeHelp) -> String {
    const WIDTH: usize = 96;
    let mut out = String::new();
    let _ = writeln!(out, "{}: {}\n", h.name, h.summary);
    let _ = writeln!(
        out,
        "Built for ROS 2 {} (cargo feature; `--no-default-features --features humble` for Humble).\n",
        riskmerge_ros::ros_distro()
    );
    let _ = writeln!(
        out,
        "Usage: {} [--help] [--ros-args [-p KEY:=VALUE]... [--params-file FILE]... \
         [-r FROM:=TO]... [-r __node:=NAME] [-r __ns:=NS] [--log-level LEVEL]]\n",
        h.name
    );
    wrap(
        &mut out,
        2,
        "Parameters: the shipped defaults below, then every --params-file (entries /**, the \
         node's name and its fully qualified name), then -p; an unknown key, a wrong type or \
         a value out of its range is an error naming the key and where it was set (exit 2). \
         rclcpp's `qos_overrides./TOPIC.publisher|subscription.reliability|durability|history|depth` \
         set the QoS of any topic below (its resolved name, after remapping). \
         At run time `ros2 param list|get|describe NODE` show the values loaded (the \
         rcl_interfaces parameter services, rmw_cyclonedds_cpp's request/reply mapping); \
         every parameter is read-only: `ros2 param set` is refused with the reason (restart \
         with -p KEY:=VALUE). \
         Exit status: 0 after a normal stop (SIGINT/SIGTERM or the end of the run), 1 on a \
         run-time failure, 2 on bad arguments, parameters or environment.",
        WIDTH,
    );
    for n in &h.notes {
        wrap(&mut out, 2, n, WIDTH);
    }
    let _ = writeln!(
        out,
        "\nTopics (remap any with -r FROM:=TO; shown in the root namespace: `-r __ns:=/av1` moves \
         all but /clock, /diagnostics and /rosout to /av1/...):"
    );
    let tw = h.topics.iter().map(|t| t.topic.len()).max().unwrap_or(0);
    let yw = h
        .topics
        .iter()
        .map(|t| t.type_name.len())
        .max()
        .unwrap_or(0);
    for t in &h.topics {
        let dir = match t.direction {
            Direction::In => "in ",
            Direction::Out => "out",
        };
        let when = t.when.map(|w| format!(" ({w})")).unwrap_or_default();
        let _ = writeln!(
            out,
            "  {dir}  {:tw$}  {:yw$}  {}{when}",
            t.topic,
            t.type_name,
            riskmerge_ros::qos::describe(&t.qos),
        );
    }
    for d in &h.params {
        let _ = writeln!(out, "\nParameters under `{}` ({}):", d.entry, d.type_name);
        for p in &d.params {
            // `key = value  (unit)  [allowed]`: two blanks end the value's YAML text.
            let unit = p
                .unit
                .as_deref()
                .map(|u| format!("  ({u})"))
                .unwrap_or_default();
            let allowed = p.allowed_text();
            let allowed = if allowed.is_empty() {
                String::new()
            } else {
                format!("  [{allowed}]")
            };
            let _ = writeln!(out, "  {} = {}{unit}{allowed}", p.key, p.value);
            wrap(&mut out, 6, &p.description, WIDTH);
        }
    }
    out
}

/// Prints `help()` on stdout; the exit status of `--help` (1 when it cannot be printed).
pub fn print(help: impl FnOnce() -> Result<NodeHelp, String>) -> ExitCode {
    let text = match help() {
        Ok(h) => render(&h),
        Err(e) => {
            eprintln!("cannot describe the node's parameters: {e}");
            return ExitCode::from(1);
        }
    };
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => ExitCode::SUCCESS,
        // A closed pipe (`--help | head`) is not an error of the node.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cannot write the help: {e}");
            ExitCode::from(1)
        }
    }
}

/// The topics every suite node has besides its own: `/clock` in (with `use_sim_time`, the
/// default; `clock: false` when the node lists its own `/clock` reader), `/diagnostics` and
/// `/rosout` out.
pub fn standard_topics(clock: bool) -> Vec<TopicDoc> {
    use riskmerge_msgs::diagnostic_msgs::msg::DiagnosticArray;
    use riskmerge_msgs::rcl_interfaces::msg::Log;
    use riskmerge_msgs::rosgraph_msgs::msg::Clock;
    use riskmerge_ros::qos;
    let mut t = Vec::new();
    if clock {
        t.push(
            TopicDoc::of::<Clock>(Direction::In, "/clock", qos::clock_subscription())
                .only("use_sim_time: true"),
        );
    }
    t.push(TopicDoc::of::<DiagnosticArray>(
        Direction::Out,
        "/diagnostics",
        qos::diagnostics(),
    ));
    t.push(TopicDoc::of::<Log>(
        Direction::Out,
        "/rosout",
        qos::rosout(),
    ));
    t
}

/// The documentation of the road (`map.*` under `/**`, `config/map/<scenario>.param.yaml`),
/// shown with the merge map's values.
pub fn map_params() -> Result<NodeDoc, String> {
    let mut d = riskmerge_params::doc::describe_shared(
        &riskmerge_map::MapConfig::merge(),
        riskmerge_map::GROUP,
    )
    .map_err(|e| e.to_string())?;
    d.type_name = "riskmerge_map::MapConfig; values of config/map/merge.param.yaml, required                    as a --params-file"
        .to_owned();
    Ok(d)
}

/// The documentation of `C`'s defaults (its section of the node's parameter file).
pub fn params_of<C>() -> Result<NodeDoc, String>
where
    C: riskmerge_params::NodeConfig + schemars::JsonSchema + Default,
{
    riskmerge_params::doc::describe(&C::default()).map_err(|e| e.to_string())
}

/// The documentation of the suite-wide `/**` parameters every suite node reads
/// (`config/suite.param.yaml`: `use_sim_time`, `suite.*`).
pub fn suite_params() -> Result<NodeDoc, String> {
    crate::params::SuiteParams::doc().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_msgs::riskmerge_msgs::msg::MergeRisk;

    #[test]
    fn help_is_asked_only_before_the_ros_arguments() {
        assert!(asked(["--help"]));
        assert!(asked(["-h", "--ros-args", "-p", "a:=1"]));
        assert!(!asked(["--ros-args", "-p", "x:=--help"]));
        assert!(!asked(["--ros-args", "--help"]));
        assert!(!asked(Vec::<String>::new()));
    }

    #[test]
    fn the_text_lists_topics_and_parameters() {
        let h = NodeHelp {
            name: "demo",
            summary: "a demo",
            topics: vec![
                TopicDoc::of::<MergeRisk>(
                    Direction::Out,
                    "/risk/merge",
                    riskmerge_ros::qos::reliable(64),
                )
                .only("merge only"),
            ],
            params: vec![suite_params().unwrap()],
            notes: vec!["needs a map"],
        };
        let t = render(&h);
        assert!(t.starts_with("demo: a demo\n"), "{t}");
        assert!(
            t.contains(
                "  out  /risk/merge  riskmerge_msgs/msg/MergeRisk  reliable, volatile, keep last 64 (merge only)"
            ),
            "{t}"
        );
        assert!(t.contains("suite.max_future_s = 0.5  (s)"), "{t}");
        assert!(t.contains("needs a map"), "{t}");
    }
}
