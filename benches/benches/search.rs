//! Planner benchmarks: AO* on the report's pass-through problem (and on a scaled one, with and
//! without a distributed-knowledge goal), and breadth-first search on the corpus problems it
//! solves quickly.
//!
//! The baseline, measured in the same run, is one expansion of the initial state (every
//! action applied, split into outcomes and put in canonical form): a planner's time divided
//! by it is the number of expansions' worth of work it did.

use criterion::{criterion_group, criterion_main, Criterion};
use del_core::{Formula, Group};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Planner, PlannerConfig, Semantics, StateSpace};
use delkit_benches::{corpus, load_epddl};
use pass_through::domain::{Exchange, PassThrough, Shape};
use std::hint::black_box;

/// One expansion of the initial state: the unit of work the planners' times are read in.
fn expand_initial(task: &GroundTask) -> usize {
    let mut space = StateSpace::new(task, PlannerConfig::new());
    let mut applied = 0;
    space
        .expand(0, true, |_, _| {
            applied += 1;
            Ok(false)
        })
        .expect("well-formed task");
    applied
}

fn pass_through(c: &mut Criterion) {
    let mut group = c.benchmark_group("search/pass-through");
    let domain = PassThrough::new(Exchange::SemiPrivate);
    let task = domain.task("report");
    group.bench_function("baseline_one_expansion", |b| {
        b.iter(|| black_box(expand_initial(&task)))
    });
    group.bench_function("aostar_strict", |b| {
        b.iter(|| black_box(Planner::new(&task, PlannerConfig::new()).aostar().unwrap()))
    });
    let private = PassThrough::new(Exchange::Private);
    let private = private.task("private");
    group.bench_function("aostar_private_lenient", |b| {
        let config = PlannerConfig::new().with_semantics(Semantics::Lenient);
        b.iter(|| black_box(Planner::new(&private, config).aostar().unwrap()))
    });
    group.finish();
}

/// The scaled pass-through problem with four bays and three scouts, with its goal and with the
/// goal also asking that the scouts' distributed knowledge settle every bay: what keeping
/// distributed knowledge through contraction costs, as a ratio in the same run.
fn distributed_goal(c: &mut Criterion) {
    let mut group = c.benchmark_group("search/pass-through-4-3-1");
    group.sample_size(10);
    let shape = Shape::scaled(4, 3, 1);
    let domain = PassThrough::with_shape(Exchange::SemiPrivate, &shape);
    let vocab = domain.vocab();
    let scouts = Group::of(
        vocab
            .agents()
            .filter(|&a| vocab.agent_name(a).starts_with('s')),
    );
    let mut settled = vec![domain.goal()];
    for bay in shape.bay_names() {
        let open = Formula::atom(vocab.atom("open", &[&bay]).expect("a bay"));
        settled.push(Formula::or([
            Formula::distributed(scouts.clone(), open.clone()),
            Formula::distributed(scouts.clone(), Formula::not(open)),
        ]));
    }
    let task = |goal: Formula| {
        GroundTask::new(
            "pass-through",
            "scaled",
            domain.initial().clone(),
            domain.actions().to_vec(),
            goal,
        )
    };
    let plain = task(domain.goal());
    let with_distributed = task(Formula::and(settled));
    group.bench_function("aostar_delivered", |b| {
        b.iter(|| black_box(Planner::new(&plain, PlannerConfig::new()).aostar().unwrap()))
    });
    group.bench_function("aostar_delivered_and_scouts_settle_every_bay", |b| {
        b.iter(|| {
            black_box(
                Planner::new(&with_distributed, PlannerConfig::new())
                    .aostar()
                    .unwrap(),
            )
        })
    });
    group.finish();
}

fn corpus_bfs(c: &mut Criterion) {
    let mut group = c.benchmark_group("search/corpus-bfs");
    group.sample_size(10);
    let library = corpus().join("libraries/intermediate.epddl");
    // Every corpus problem (Selective-Communication takes seconds per run: criterion's
    // minimum of ten samples makes this group long, so filter it out when iterating).
    let mut problems: Vec<(String, String)> = vec![
        (
            "Active-Muddy-Child/amc.epddl".into(),
            "Active-Muddy-Child/instances/problem_1.epddl".into(),
        ),
        (
            "Blocks-World/bw.epddl".into(),
            "Blocks-World/instances/problem_1.epddl".into(),
        ),
        (
            "Consecutive-Numbers/cn.epddl".into(),
            "Consecutive-Numbers/instances/cn5.epddl".into(),
        ),
        (
            "Gossip/gos.epddl".into(),
            "Gossip/instances/problem_1.epddl".into(),
        ),
        (
            "Grapevine/gra.epddl".into(),
            "Grapevine/instances/problem_1.epddl".into(),
        ),
        (
            "N-Consecutive-Numbers/ncn.epddl".into(),
            "N-Consecutive-Numbers/instances/ncn-1.epddl".into(),
        ),
        (
            "Selective-Communication/sc.epddl".into(),
            "Selective-Communication/instances/problem_1.epddl".into(),
        ),
        (
            "Tiger/tig.epddl".into(),
            "Tiger/instances/problem_1.epddl".into(),
        ),
    ];
    for k in 1..=5 {
        problems.push((
            "Coin-in-the-Box/cb.epddl".into(),
            format!("Coin-in-the-Box/instances/problem_{k}.epddl"),
        ));
    }
    for k in 1..=6 {
        problems.push((
            "Collaboration-through-Communication/cc.epddl".into(),
            format!("Collaboration-through-Communication/instances/cc_2_2_3/problem_{k}.epddl"),
        ));
    }
    for (domain, problem) in &problems {
        let dir = corpus().join("domains");
        let task = load_epddl(&dir.join(domain), &dir.join(problem), Some(&library));
        let name = problem.replace("/instances/", "/").replace(".epddl", "");
        let config = PlannerConfig::new().with_semantics(Semantics::Lenient);
        group.bench_function(format!("{name}/baseline_one_expansion"), |b| {
            b.iter(|| black_box(expand_initial(&task)))
        });
        group.bench_function(format!("{name}/bfs_lenient"), |b| {
            b.iter(|| black_box(Planner::new(&task, config).bfs().unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, pass_through, distributed_goal, corpus_bfs);
criterion_main!(benches);
