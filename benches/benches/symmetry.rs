//! Symmetry reduction's effect, as ratios in the same run: breadth-first search on Active
//! Muddy Child (eight children, six muddy: interchangeable children) and AO* on the scaled
//! pass-through problem (four bays, three scouts: interchangeable scouts with their bays),
//! each with symmetry reduction off (the baseline) and on.

use criterion::{criterion_group, criterion_main, Criterion};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Planner, PlannerConfig};
use pass_through::domain::{Exchange, PassThrough, Shape};
use std::hint::black_box;
use std::path::Path;

/// Active Muddy Child with `n` children, the first `m` muddy.
fn muddy_child(n: usize, m: usize) -> GroundTask {
    let agents: Vec<String> = (1..=n).map(|i| format!("Child{i}")).collect();
    let muddy: String = (1..=n)
        .map(|i| {
            if i <= m {
                format!("(muddy Child{i}) ")
            } else {
                format!("(not (muddy Child{i})) ")
            }
        })
        .collect();
    let problem = format!(
        "(define (problem amc) (:domain active-muddy-child)
            (:requirements :equality :list-comprehensions :finitary-S5-theories :modal-goals)
            (:agents {})
            (:init (:and {muddy}
                ([C. All] (exists (?i - agent) (muddy ?i)))
                (:forall (?i ?j - agent | (/= ?i ?j)) ([C. All] ([Kw. ?i] (muddy ?j))))))
            (:goal ([Kw. Child1] (muddy Child1))))",
        agents.join(" ")
    );
    let domain = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/epddl/domains/Active-Muddy-Child/amc.epddl");
    del_plan::load(
        del_plan::Source::path(domain),
        del_plan::Source::text("amc.epddl", problem),
        &[],
    )
    .expect("the generated problem loads")
}

fn muddy(c: &mut Criterion) {
    let mut group = c.benchmark_group("symmetry/active-muddy-child-8-6-0");
    group.sample_size(10);
    let task = muddy_child(8, 6);
    for (name, on) in [("bfs_symmetry_off", false), ("bfs_symmetry_on", true)] {
        let config = PlannerConfig::new().with_symmetry(on);
        group.bench_function(name, |b| {
            b.iter(|| black_box(Planner::new(&task, config).bfs().unwrap()))
        });
    }
    group.finish();
}

fn pass_through(c: &mut Criterion) {
    let mut group = c.benchmark_group("symmetry/pass-through-4-3-1");
    group.sample_size(10);
    let domain = PassThrough::with_shape(Exchange::SemiPrivate, &Shape::scaled(4, 3, 1));
    let task = domain.task("scaled");
    for (name, on) in [("aostar_symmetry_off", false), ("aostar_symmetry_on", true)] {
        let config = PlannerConfig::new().with_symmetry(on);
        group.bench_function(name, |b| {
            b.iter(|| black_box(Planner::new(&task, config).aostar().unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, muddy, pass_through);
criterion_main!(benches);
