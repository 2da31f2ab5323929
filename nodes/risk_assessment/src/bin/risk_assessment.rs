//! `risk_assessment`: `/perception/surroundings` -> `/risk/merge` (`MergeRisk`, both sides'
//! inputs, prior, likelihoods, posterior, threshold, vehicle-seen flags) every cycle, with
//! [`riskmerge_risk_assessment::stage::RiskStage`] (the in-process runner's code).
//!
//! Parameters: only its own section (`risk_assessment: ros__parameters:`), `suite.*` and
//! `use_sim_time`. (The lane-change risk `/risk/lane_change` is the planner's: it computes
//! it anyway.)
//!
//! Every `Surroundings` is processed once, in stamp order; a resent stamp is answered with
//! the cached message; an older one is ignored (the shared loop,
//! `riskmerge_node::cycles`). A sample with a non-finite value is rejected (WARN, counted
//! on `/diagnostics`) and nothing is published for it, as in the in-process runner (the
//! planner then sees no risk for that cycle).

use std::process::ExitCode;
use std::time::Duration;

use riskmerge_msgs::riskmerge_msgs::msg::{MergeRisk, Surroundings};
use riskmerge_node::NodeError;
use riskmerge_node::cycles::{Inputs, NoSecondary, Node, Pairing, spin};
use riskmerge_node::help::{self, Direction, NodeHelp, TopicDoc};
use riskmerge_node::params::{load, shipped_defaults};
use riskmerge_node::runtime::Runtime;
use riskmerge_node::topics;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::stage::RiskStage;
use riskmerge_ros::{NodeSetup, RosPublisher};

const NAME: &str = "risk_assessment";

struct RiskNode {
    stage: RiskStage,
    input_topic: String,
    output: RosPublisher<MergeRisk>,
}

impl Node for RiskNode {
    type Primary = Surroundings;
    type Secondary = NoSecondary;
    type Output = Option<MergeRisk>;

    fn cycle(
        &mut self,
        rt: &mut Runtime,
        _ns: i64,
        s: Surroundings,
        _: Option<NoSecondary>,
    ) -> Result<Option<MergeRisk>, NodeError> {
        // The stage checks its input itself (plausibility, finiteness).
        match self.stage.step(&s) {
            Ok(m) => {
                self.output.publish(m.clone())?;
                Ok(Some(m))
            }
            Err(e) => {
                rt.counters.rejected += 1;
                rt.warn("input", &format!("{}: rejected: {e}", self.input_topic));
                Ok(None)
            }
        }
    }

    fn republish(&mut self, m: &Option<MergeRisk>) -> Result<(), NodeError> {
        if let Some(m) = m {
            self.output.publish(m.clone())?;
        }
        Ok(())
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let (text, text_name) = shipped_defaults::<RiskConfig>()?;
    let loaded = load::<RiskConfig>(&ns.node, &ns.ros_args, (&text, &text_name))?;
    ns.node.set_qos_overrides(loaded.qos_overrides.clone());
    let served = loaded.parameter_table(&ns.node.fully_qualified_name())?;
    ns.node.serve_parameters(served)?;
    let stage = RiskStage::new(loaded.config).map_err(|e| NodeError::stage_config(NAME, e))?;
    let node = &mut ns.node;
    let input = node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let output = node.publisher::<MergeRisk>(topics::MERGE_RISK, topics::pipeline())?;
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    log::info!(
        "{} ready: {} -> {}",
        node.fully_qualified_name(),
        input.topic(),
        output.topic()
    );
    let mut me = RiskNode {
        stage,
        input_topic: input.topic().to_owned(),
        output,
    };
    let inputs = Inputs {
        primary: &input,
        secondary: None,
        pairing: Pairing::Single,
        tick: Duration::from_millis(100),
        max_future_ns: (loaded.suite.max_future_s * 1e9) as i64,
    };
    let cycles = spin(&mut me, &mut rt, inputs, &ns.shutdown)?;
    log::info!("stopping after {cycles} cycles");
    Ok(())
}

fn help() -> Result<NodeHelp, String> {
    let q = topics::pipeline;
    let mut topics = vec![
        TopicDoc::of::<Surroundings>(Direction::In, topics::SURROUNDINGS, q()),
        TopicDoc::of::<MergeRisk>(Direction::Out, topics::MERGE_RISK, q()),
    ];
    topics.extend(help::standard_topics(true));
    Ok(NodeHelp {
        name: NAME,
        summary: "the merge risk (METHOD §6: priors, likelihoods, posteriors of the lead and \
                  lag gaps) of every Surroundings, as /risk/merge",
        topics,
        params: vec![help::params_of::<RiskConfig>()?, help::suite_params()?],
        notes: vec!["Shipped files: config/suite.param.yaml, config/risk_assessment.param.yaml."],
    })
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    riskmerge_node::error::main(NAME, run)
}
