//! The planner on the report's domain: AO* returns the policy of Figure 1 (9 nodes, depth 5,
//! 3 leaves) whose third leaf is the trace of Table 2; on the private variant plain DEL admits
//! the depth-4 policy of Section 5, whose second leaf is Table 3 and which strict validation
//! refuses, naming the carrier; strict search returns a policy that relies on no vacuous
//! knowledge.

use del_core::{Formula, Group};
use del_plan::ground_task::GroundTask;
use del_plan::policy::Policy;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use del_plan::validate::validate_policy;
use pass_through::domain::{Exchange, PassThrough};
use pass_through::tables::{TABLE_2_STEPS, TABLE_3_STEPS};

fn task(exchange: Exchange) -> GroundTask {
    let d = PassThrough::new(exchange);
    d.task("open-unknown")
}

fn plan(task: &GroundTask, semantics: Semantics) -> Policy {
    let (outcome, stats) = Planner::new(task, PlannerConfig::new().with_semantics(semantics))
        .aostar()
        .unwrap();
    assert!(stats.expansions > 0 && stats.generations >= stats.expansions);
    match outcome {
        Outcome::Solved(policy) => policy,
        other => panic!("no policy: {other:?}"),
    }
}

fn leaf(policy: &Policy, index: usize) -> Vec<(String, Option<String>)> {
    policy.leaves_paths()[index]
        .iter()
        .map(|s| (s.action.clone(), s.event.clone()))
        .collect()
}

fn steps(list: &[(&str, Option<&str>)]) -> Vec<(String, Option<String>)> {
    list.iter()
        .map(|(a, e)| ((*a).to_owned(), e.map(str::to_owned)))
        .collect()
}

#[test]
fn aostar_returns_figure_1() {
    let task = task(Exchange::SemiPrivate);
    let policy = plan(&task, Semantics::Strict);
    assert_eq!(
        (policy.num_nodes(), policy.depth(), policy.num_leaves()),
        (9, 5, 3)
    );
    let root = &policy.nodes[policy.root.unwrap()];
    assert_eq!(root.action, "survey_east_t3");
    assert!(root.sensing);
    assert_eq!(
        leaf(&policy, 0),
        steps(&[
            ("survey_east_t3", Some("e-open")),
            ("share-open_east_carrier_t3", None),
            ("cross_carrier_t3", None),
        ])
    );
    assert_eq!(
        leaf(&policy, 1),
        steps(&[
            ("survey_east_t3", Some("e-shut")),
            ("share-shut_east_carrier_t3", None),
            ("survey_west_t1", Some("e-open")),
            ("share-open_west_carrier_t1", None),
            ("cross_carrier_t1", None),
        ])
    );
    // The third leaf is the sequence Table 2 traces.
    assert_eq!(leaf(&policy, 2), steps(&TABLE_2_STEPS));
    let verdict = validate_policy(&task, &policy, Semantics::Strict).unwrap();
    assert!(verdict.valid, "{}", verdict.reason);
    assert!(verdict.vacuous.is_empty() && verdict.false_beliefs.is_empty());
    // Sensing nodes are marked in the drawing.
    let dot = policy.to_dot();
    assert_eq!(dot.matches("color=red").count(), 2);
}

#[test]
fn private_variant_is_exploited_in_plain_del_and_refused_in_strict() {
    let task = task(Exchange::Private);
    let lenient = plan(&task, Semantics::Lenient);
    assert_eq!((lenient.depth(), lenient.num_leaves()), (4, 2));
    assert_eq!(leaf(&lenient, 1), steps(&TABLE_3_STEPS));

    // Plain DEL accepts it; strict validation refuses it and names the carrier.
    let plain = validate_policy(&task, &lenient, Semantics::Lenient).unwrap();
    assert!(plain.valid, "{}", plain.reason);
    assert_eq!(
        plain.vacuous.len(),
        1,
        "lenient validation still reports the vacuity"
    );
    let strict = validate_policy(&task, &lenient, Semantics::Strict).unwrap();
    assert!(!strict.valid);
    assert!(strict.reason.contains("carrier"), "{}", strict.reason);
    assert_eq!(strict.vacuous.len(), 1);
    let v = &strict.vacuous[0];
    assert_eq!(
        (v.step, v.action.as_str(), v.agent.as_str()),
        (4, "cross_carrier_t1", "carrier")
    );
    assert_eq!(v.worlds.len(), 2, "both designated worlds");

    // The strict planner finds another policy, and nothing in it is vacuous or false.
    let strict_policy = plan(&task, Semantics::Strict);
    assert_ne!(strict_policy, lenient);
    let verdict = validate_policy(&task, &strict_policy, Semantics::Strict).unwrap();
    assert!(verdict.valid, "{}", verdict.reason);
    assert!(verdict.vacuous.is_empty() && verdict.false_beliefs.is_empty());
    let lenient_check = validate_policy(&task, &strict_policy, Semantics::Lenient).unwrap();
    assert!(lenient_check.vacuous.is_empty());
}

#[test]
fn no_sequential_plan_exists_without_observing_outcomes() {
    // Which bay is open can only be learnt by branching on a survey.
    let task = task(Exchange::SemiPrivate);
    let (outcome, _) = Planner::new(&task, PlannerConfig::new()).bfs().unwrap();
    assert!(matches!(outcome, Outcome::Unsolvable));
}

#[test]
fn the_scouts_learn_together_which_bay_is_open() {
    // The point of Table 2's fourth row, as a goal: for every bay, the scouts' distributed
    // knowledge settles whether it is open. Planning with distributed knowledge keeps the
    // joint relation through contraction.
    let d = PassThrough::new(Exchange::SemiPrivate);
    let vocab = d.vocab();
    let scouts = Group::of([vocab.agent("west").unwrap(), vocab.agent("east").unwrap()]);
    let settled: Vec<Formula> = ["t1", "t2", "t3"]
        .iter()
        .map(|t| {
            let open = Formula::atom(vocab.atom("open", &[t]).unwrap());
            Formula::or([
                Formula::distributed(scouts.clone(), open.clone()),
                Formula::distributed(scouts.clone(), Formula::not(open)),
            ])
        })
        .collect();
    let goal = Formula::and(settled);
    let task = GroundTask::new(
        "pass-through",
        "scouts-know",
        d.initial().clone(),
        d.actions().to_vec(),
        goal,
    );
    // Neither scout alone knows, and D{west,east} does not yet either.
    assert!(!task.initial.satisfies(&task.goal).unwrap());
    let policy = plan(&task, Semantics::Strict);
    // One survey each: the first sighting of an open bay ends the branch.
    assert_eq!(
        (policy.num_nodes(), policy.depth(), policy.num_leaves()),
        (2, 2, 3)
    );
    for leaf_path in policy.leaves_paths() {
        assert!(leaf_path.iter().all(|s| s.action.starts_with("survey_")));
    }
    // Checked on the uncontracted models, step by step.
    let verdict = validate_policy(&task, &policy, Semantics::Strict).unwrap();
    assert!(verdict.valid, "{}", verdict.reason);
}
