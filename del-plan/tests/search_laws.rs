//! Property tests of the planners on small random tasks: every policy AO* returns validates;
//! the planners are deterministic; AO*'s depth equals that of an exhaustive AND-OR search
//! (the oracle), and breadth-first search's length that of an exhaustive sequential search.

use del_core::KripkeModel;
use del_plan::ground_task::GroundTask;
use del_plan::search::{
    goal_holds, step, strict_dead_end, Outcome, Planner, PlannerConfig, Semantics, StepResult,
};
use del_plan::validate::{validate_policy, validate_sequence, Step};
use proptest::prelude::*;

mod common;
use common::random_task::{arb_task, MAX_DEPTH};

/// The least depth of a policy from `model`, by exhaustive AND-OR search on raw (not
/// contracted) models, or `None` beyond `bound`.
fn oracle_depth(
    task: &GroundTask,
    model: &KripkeModel,
    bound: u32,
    semantics: Semantics,
) -> Option<u32> {
    if goal_holds(model, &task.goal, semantics).unwrap() {
        return Some(0);
    }
    if bound == 0 {
        return None;
    }
    let mut best: Option<u32> = None;
    for action in &task.actions {
        let StepResult::Applied(update) = step(model, action, semantics, task.update).unwrap()
        else {
            continue;
        };
        let mut worst = Some(0);
        for outcome in update.outcomes() {
            match (
                worst,
                oracle_depth(task, &outcome.model, bound - 1, semantics),
            ) {
                (Some(w), Some(d)) => worst = Some(w.max(d)),
                _ => worst = None,
            }
        }
        if let Some(w) = worst {
            best = Some(best.map_or(w + 1, |b| b.min(w + 1)));
        }
    }
    best
}

/// The length of a shortest sequence, by exhaustive search on raw models.
fn oracle_length(
    task: &GroundTask,
    model: &KripkeModel,
    bound: u32,
    semantics: Semantics,
) -> Option<u32> {
    if goal_holds(model, &task.goal, semantics).unwrap() {
        return Some(0);
    }
    if bound == 0 {
        return None;
    }
    task.actions
        .iter()
        .filter_map(
            |action| match step(model, action, semantics, task.update).unwrap() {
                StepResult::Applied(update) => {
                    oracle_length(task, &update.model, bound - 1, semantics).map(|d| d + 1)
                }
                _ => None,
            },
        )
        .min()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn aostar_is_optimal_valid_and_deterministic(task in arb_task(), lenient in any::<bool>()) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let config = PlannerConfig::new().with_semantics(semantics).with_node_limit(20_000);
        let (outcome, _) = Planner::new(&task, config).aostar().unwrap();
        let expected = oracle_depth(&task, &task.initial, MAX_DEPTH, semantics);
        match outcome {
            Outcome::Solved(policy) => {
                let depth = policy.depth() as u32;
                if depth <= MAX_DEPTH {
                    prop_assert_eq!(Some(depth), expected);
                } else {
                    prop_assert_eq!(expected, None);
                }
                let verdict = validate_policy(&task, &policy, semantics).unwrap();
                prop_assert!(verdict.valid, "{}", verdict.reason);
                let (again, _) = Planner::new(&task, config).aostar().unwrap();
                prop_assert_eq!(again.solved(), Some(policy));
            }
            Outcome::Unsolvable => prop_assert_eq!(expected, None),
            Outcome::Stopped(reason) => prop_assert!(false, "stopped: {}", reason),
        }
        if !lenient && strict_dead_end(&task).is_some() {
            prop_assert_eq!(expected, None, "a dead end with a policy");
        }
    }

    #[test]
    fn bfs_is_optimal_valid_and_deterministic(task in arb_task(), lenient in any::<bool>()) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let config = PlannerConfig::new().with_semantics(semantics).with_node_limit(20_000);
        let (outcome, stats) = Planner::new(&task, config.with_threads(1)).bfs().unwrap();
        // Expanding on several threads meets the same states in the same order.
        let (parallel, parallel_stats) = Planner::new(&task, config.with_threads(3)).bfs().unwrap();
        prop_assert_eq!(&parallel, &outcome);
        prop_assert_eq!(
            (parallel_stats.expansions, parallel_stats.generations, parallel_stats.states),
            (stats.expansions, stats.generations, stats.states)
        );
        let expected = oracle_length(&task, &task.initial, MAX_DEPTH, semantics);
        match outcome {
            Outcome::Solved(plan) => {
                let length = plan.actions.len() as u32;
                if length <= MAX_DEPTH {
                    prop_assert_eq!(Some(length), expected);
                } else {
                    prop_assert_eq!(expected, None);
                }
                let steps: Vec<Step> = plan.names.iter().map(|n| Step::parse(n)).collect();
                let verdict = validate_sequence(&task, &steps, semantics).unwrap();
                prop_assert!(verdict.valid, "{}", verdict.reason);
                let (astar, _) = Planner::new(&task, config).astar().unwrap();
                prop_assert_eq!(astar.solved().map(|p| p.actions.len()), Some(plan.actions.len()));
                let (again, _) = Planner::new(&task, config).bfs().unwrap();
                prop_assert_eq!(again.solved(), Some(plan));
            }
            Outcome::Unsolvable => prop_assert_eq!(expected, None),
            Outcome::Stopped(reason) => prop_assert!(false, "stopped: {}", reason),
        }
        if !lenient && strict_dead_end(&task).is_some() {
            prop_assert_eq!(expected, None, "a dead end with a plan");
        }
    }
}
