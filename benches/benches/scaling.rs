//! The scaled pass-through family (n bays, s scouts, c carriers) under AO* and breadth-first
//! search, with the search's pruning techniques all on (the default), each alone, and all off:
//! the all-off search of the same case, measured in the same run, is each row's baseline, and
//! a table of ratios (and of expansions) is printed beside criterion's figures.
//!
//! Commutation prunes breadth-first search, where the family's sequential problems are
//! decided in a handful of expansions, so its on/off case there is breadth-first search on
//! corpus problems whose actions commute in many pairs (Blocks-World,
//! Collaboration-through-Communication); in AO* it looks successors up instead of computing
//! them (the same expansions, less time), and the depth bound saves AO* expansions.
//!
//! `cargo bench -p delkit-benches --bench scaling -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Planner, PlannerConfig, Stats};
use delkit_benches::{corpus, load_epddl, median_seconds};
use pass_through::domain::{Exchange, PassThrough, Shape};
use std::hint::black_box;

/// (bays, scouts, carriers): two unsolvable cases (two bays no scout covers) and two solved.
const CASES: &[(usize, usize, usize)] = &[(4, 2, 1), (5, 3, 1), (3, 2, 1), (4, 3, 1)];

fn task(bays: usize, scouts: usize, carriers: usize) -> GroundTask {
    let domain = PassThrough::with_shape(
        Exchange::SemiPrivate,
        &Shape::scaled(bays, scouts, carriers),
    );
    domain.task(format!("b{bays}-s{scouts}-c{carriers}"))
}

/// The configurations measured: the baseline (every technique off) first.
fn configs() -> Vec<(&'static str, PlannerConfig)> {
    let off = PlannerConfig::new().with_techniques(false);
    vec![
        ("all_off", off),
        ("symmetry", off.with_symmetry(true)),
        ("relaxation", off.with_relaxation(true)),
        ("unsolvable_memo", off.with_unsolvable_memo(true)),
        ("size_bounds", off.with_size_bounds(true)),
        ("commutation", off.with_commutation(true)),
        ("depth_bound", off.with_depth_bound(true)),
        ("all_on", PlannerConfig::new()),
    ]
}

/// Corpus problems for commutation pruning in breadth-first search (domain, problem, under
/// `domains/`).
const COMMUTING: &[(&str, &str)] = &[
    (
        "Blocks-World/bw.epddl",
        "Blocks-World/instances/problem_1.epddl",
    ),
    (
        "Collaboration-through-Communication/cc.epddl",
        "Collaboration-through-Communication/instances/cc_2_2_3/problem_2.epddl",
    ),
];

fn corpus_task(domain: &str, problem: &str) -> GroundTask {
    let root = corpus();
    load_epddl(
        &root.join("domains").join(domain),
        &root.join("domains").join(problem),
        Some(&root.join("libraries/intermediate.epddl")),
    )
}

fn aostar(task: &GroundTask, config: PlannerConfig) -> Stats {
    Planner::new(task, config).aostar().expect("well formed").1
}

fn bfs(task: &GroundTask, config: PlannerConfig) -> Stats {
    Planner::new(task, config).bfs().expect("well formed").1
}

type Search = fn(&GroundTask, PlannerConfig) -> Stats;

fn family(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    group.sample_size(10);
    for &(bays, scouts, carriers) in CASES {
        let task = task(bays, scouts, carriers);
        for (strategy, search) in [("aostar", aostar as Search), ("bfs", bfs as Search)] {
            for (name, config) in configs() {
                group.bench_function(
                    format!("{bays}-{scouts}-{carriers}/{strategy}/{name}"),
                    |b| b.iter(|| black_box(search(&task, config))),
                );
            }
        }
    }
    for (domain, problem) in COMMUTING {
        let task = corpus_task(domain, problem);
        for (name, on) in [("commutation_off", false), ("commutation_on", true)] {
            let config = PlannerConfig::new().with_commutation(on);
            group.bench_function(format!("{problem}/bfs/{name}"), |b| {
                b.iter(|| black_box(bfs(&task, config)))
            });
        }
    }
    group.finish();
    report_ratios();
}

/// Each configuration's median time as a fraction of the all-off search of the same case and
/// strategy, with its expansions.
fn report_ratios() {
    println!(
        "\ncase\tstrategy\ttechniques\texpansions\tgenerations\tstates\tmedian ms\tratio to all off"
    );
    for &(bays, scouts, carriers) in CASES {
        let task = task(bays, scouts, carriers);
        for (strategy, search) in [("aostar", aostar as Search), ("bfs", bfs as Search)] {
            let mut baseline = None;
            for (name, config) in configs() {
                let stats = search(&task, config);
                let seconds = median_seconds(5, || search(&task, config));
                let base = *baseline.get_or_insert(seconds);
                println!(
                    "({bays},{scouts},{carriers})\t{strategy}\t{name}\t{}\t{}\t{}\t{:.2}\t{:.3}",
                    stats.expansions,
                    stats.generations,
                    stats.states,
                    seconds * 1e3,
                    seconds / base
                );
            }
        }
    }
    for (domain, problem) in COMMUTING {
        let task = corpus_task(domain, problem);
        let mut baseline = None;
        for (name, on) in [("commutation_off", false), ("commutation_on", true)] {
            let config = PlannerConfig::new().with_commutation(on);
            let stats = bfs(&task, config);
            let seconds = median_seconds(5, || bfs(&task, config));
            let base = *baseline.get_or_insert(seconds);
            println!(
                "{problem}\tbfs\t{name}\t{}\t{}\t{}\t{:.2}\t{:.3}",
                stats.expansions,
                stats.generations,
                stats.states,
                seconds * 1e3,
                seconds / base
            );
        }
    }
}

criterion_group!(benches, family);
criterion_main!(benches);
