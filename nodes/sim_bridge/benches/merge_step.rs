//! One simulated second (50 steps of 0.02 s) of the merge scenario per condition, after the
//! 120 s warm-up, with the AV on the ramp holding its speed (no MPC here: the control crate
//! benches that part).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioConfig, ScenarioKind, Sim};

fn one_second(c: &mut Criterion) {
    let mut group = c.benchmark_group("merge_1s");
    for condition in Condition::ALL {
        let cfg = ScenarioConfig::new(ScenarioKind::Merge, condition);
        let Ok(sim) = Sim::new(&cfg, &cfg.kind.map(), 1) else {
            panic!("default merge config must be valid");
        };
        let steps = (1.0 / cfg.dt).round() as usize;
        let cmd = EgoCommand::default();
        group.bench_function(condition.name(), |b| {
            b.iter_batched(
                || sim.clone(),
                |mut s| {
                    for _ in 0..steps {
                        s.step(&cmd);
                    }
                    s
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, one_second);
criterion_main!(benches);
