//! Breadth-first search on several threads meets the same states in the same order as on one:
//! corpus searches long enough for the thread pool to start give the same outcome and the
//! same statistics with 1, 2 and 4 threads.

mod common;

use common::ground_corpus;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics, Sequence};

/// The outcome and the statistics of BFS on a corpus problem with 1, 2 and 4 threads.
fn with_1_2_4_threads(
    domain: &str,
    problem: &str,
    config: PlannerConfig,
) -> Vec<(Outcome<Sequence>, (usize, usize, usize))> {
    let task = ground_corpus(domain, problem);
    [1, 2, 4]
        .into_iter()
        .map(|threads| {
            let (outcome, stats) = Planner::new(&task, config.with_threads(threads))
                .bfs()
                .unwrap();
            (outcome, (stats.expansions, stats.generations, stats.states))
        })
        .collect()
}

#[test]
fn collaboration_strict_exhausts_the_same_states_on_any_number_of_threads() {
    // Strictly unsolvable: B's knowledge of the goal is vacuous in the plans plank finds.
    let runs = with_1_2_4_threads(
        "Collaboration-through-Communication/cc.epddl",
        "Collaboration-through-Communication/instances/cc_2_2_3/problem_1.epddl",
        PlannerConfig::new(),
    );
    assert_eq!(runs[0].0, Outcome::Unsolvable);
    // Long enough that the queue outgrew what one thread takes (the pool started).
    assert!(runs[0].1 .0 > 1_000, "{:?}", runs[0].1);
    assert_eq!(runs[1], runs[0]);
    assert_eq!(runs[2], runs[0]);
}

#[test]
fn a_node_limit_stops_at_the_same_state_on_any_number_of_threads() {
    let runs = with_1_2_4_threads(
        "Selective-Communication/sc.epddl",
        "Selective-Communication/instances/problem_1.epddl",
        PlannerConfig::new()
            .with_semantics(Semantics::Lenient)
            .with_node_limit(3_000),
    );
    assert!(matches!(runs[0].0, Outcome::Stopped(_)), "{:?}", runs[0].0);
    assert_eq!(runs[1], runs[0]);
    assert_eq!(runs[2], runs[0]);
}
