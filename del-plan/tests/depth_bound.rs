//! Oracle tests of AO*'s depth bound (`search::depth_bound`): at every state of a task's
//! policy the bound is at most the depth the policy still needs there (so never above the
//! least depth AO* finds without it), a bound of ∞ only where AO* without it proves the task
//! unsolvable, and on the report's pass-through instance it is above AO*'s default of 1.

mod common;

use common::random_task::arb_task_with;
use del_core::{KripkeModel, UpdateConfig};
use del_plan::ground_task::GroundTask;
use del_plan::policy::Policy;
use del_plan::search::depth_bound::DepthBound;
use del_plan::search::{goal_holds, step, Outcome, Planner, PlannerConfig, Semantics, StepResult};
use del_plan::validate::validate_policy;
use proptest::prelude::*;

fn bound_of(task: &GroundTask) -> DepthBound {
    DepthBound::of(task.actions.iter().map(|a| &**a), &task.goal)
}

/// The bound at `model` (0 at a goal state).
fn bound_at(
    bound: &DepthBound,
    task: &GroundTask,
    model: &KripkeModel,
    semantics: Semantics,
) -> u32 {
    if goal_holds(model, &task.goal, semantics).unwrap() {
        0
    } else {
        bound.at_model(model).unwrap()
    }
}

/// Walks `policy` from `node` at `model`, checking at every node that the bound is at most
/// the depth of the subtree below it; returns that depth.
fn check_walk(
    task: &GroundTask,
    bound: &DepthBound,
    policy: &Policy,
    node: Option<usize>,
    model: &KripkeModel,
    semantics: Semantics,
) -> Result<u32, String> {
    let Some(id) = node else {
        return Ok(0);
    };
    let at = &policy.nodes[id];
    let action = task
        .actions
        .iter()
        .find(|a| a.name() == at.action)
        .expect("a task action");
    let StepResult::Applied(update) =
        step(model, action, semantics, UpdateConfig::default()).unwrap()
    else {
        return Err(format!("{} not applicable", at.action));
    };
    let mut depth = 0;
    for outcome in update.outcomes() {
        let branch = at
            .branches
            .iter()
            .find(|b| {
                b.event.is_none() || b.event.as_deref() == Some(action.event(outcome.event).name())
            })
            .expect("a branch per outcome");
        depth = depth.max(check_walk(
            task,
            bound,
            policy,
            branch.next,
            &outcome.model,
            semantics,
        )?);
    }
    let depth = depth + 1;
    let estimate = bound_at(bound, task, model, semantics);
    if estimate > depth {
        return Err(format!(
            "bound {estimate} above the depth {depth} left at {}",
            at.action
        ));
    }
    Ok(depth)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn the_bound_never_exceeds_the_depth_a_policy_needs(
        task in prop_oneof![arb_task_with(false), arb_task_with(true)],
        lenient in any::<bool>(),
    ) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let config = PlannerConfig::new()
            .with_semantics(semantics)
            .with_depth_bound(false)
            .with_node_limit(20_000);
        let bound = bound_of(&task);
        let initial = bound_at(&bound, &task, &task.initial, semantics);
        match Planner::new(&task, config).aostar().unwrap().0 {
            Outcome::Solved(policy) => {
                prop_assert!(validate_policy(&task, &policy, semantics).unwrap().valid);
                let depth = check_walk(&task, &bound, &policy, policy.root, &task.initial, semantics);
                prop_assert!(depth.is_ok(), "{}", depth.unwrap_err());
                prop_assert!(initial <= depth.unwrap());
            }
            Outcome::Unsolvable => {}
            Outcome::Stopped(_) => {}
        }
        if initial == u32::MAX {
            let outcome = Planner::new(&task, config).aostar().unwrap().0;
            prop_assert!(!matches!(outcome, Outcome::Solved(_)), "bound ∞ but solved");
        }
    }
}

#[test]
fn the_report_instance_starts_above_one() {
    let task = del_plan::load(
        common::pass_through("domain.epddl"),
        common::pass_through("problem.epddl"),
        &[],
    )
    .unwrap();
    let bound = bound_of(&task);
    // Nobody knows which bay is open: the carrier must be told (or a scout look) before it
    // can cross, so at least two layers act, and AO* finds depth five.
    assert_eq!(bound_at(&bound, &task, &task.initial, Semantics::Strict), 2);
}
