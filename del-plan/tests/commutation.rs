//! Oracle tests of commutation pruning: the static test (`search::commutation::commute`)
//! against product updates in both orders on random states; breadth-first search with move
//! pruning against the search without it (the same plan, the same states met in the same
//! order, never more generations), and AO* with its successor lookup against AO* without it
//! (the same policy and the same statistics), on random tasks and on the corpus.

mod common;

use common::random_task::{arb_action, arb_initial, arb_task_with, AGENTS};
use del_core::{DistributedGroups, EventId, EventModel, Formula, Group, KripkeModel, UpdateConfig};
use del_plan::ground_task::GroundTask;
use del_plan::search::commutation::{commute, Commutation};
use del_plan::search::{step, Outcome, Planner, PlannerConfig, Semantics, StepResult};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use std::collections::BTreeMap;

/// Bisimulation that also keeps distributed knowledge of every group (the random formulas use
/// D of all agents): what makes two results the same search state.
fn same_state(x: &KripkeModel, y: &KripkeModel) -> bool {
    let groups =
        DistributedGroups::of_formula(&Formula::distributed(Group::All, Formula::True), AGENTS);
    x.canonical_preserving(&groups) == y.canonical_preserving(&groups)
}

/// The state after `action` at `model`, its outcomes by designated event, or `None` if it is
/// not applicable under `semantics`.
fn outcomes(
    model: &KripkeModel,
    action: &EventModel,
    semantics: Semantics,
) -> Option<(KripkeModel, Vec<(EventId, KripkeModel)>)> {
    match step(model, action, semantics, UpdateConfig::default()).unwrap() {
        StepResult::Applied(update) => {
            let split = update
                .outcomes()
                .into_iter()
                .map(|o| (o.event, o.model))
                .collect();
            Some((update.model, split))
        }
        _ => None,
    }
}

/// `first` then `second` at `model`: whether the second is applicable at the whole result,
/// the whole result of both, and each outcome by pair of events (first's, second's).
type Both = (KripkeModel, BTreeMap<(usize, usize), KripkeModel>);

fn in_order(
    model: &KripkeModel,
    first: &EventModel,
    second: &EventModel,
    semantics: Semantics,
    swap: bool,
) -> Option<Both> {
    let (whole, split) = outcomes(model, first, semantics)?;
    let (whole, _) = outcomes(&whole, second, semantics)?;
    let mut by_pair = BTreeMap::new();
    for (e, outcome) in split {
        let (_, after) = outcomes(&outcome, second, semantics)
            .expect("applicable at the whole result, so at each outcome");
        for (f, model) in after {
            let key = if swap {
                (f.index(), e.index())
            } else {
                (e.index(), f.index())
            };
            by_pair.insert(key, model);
        }
    }
    Some((whole, by_pair))
}

/// For a pair the static test declares commuting, at `model`: each is applicable after the
/// other iff it is before, and both orders give the same state and the same outcomes. Returns
/// whether the pair was declared commuting and both were applicable (a case that checked
/// something).
fn check_pair(
    model: &KripkeModel,
    a: &EventModel,
    b: &EventModel,
    semantics: Semantics,
) -> Result<bool, String> {
    if !commute(a, b) {
        return Ok(false);
    }
    let a_here = outcomes(model, a, semantics).is_some();
    let b_here = outcomes(model, b, semantics).is_some();
    let ab = in_order(model, a, b, semantics, false);
    let ba = in_order(model, b, a, semantics, true);
    // Whenever a is applicable, b is applicable after it iff it is before it (and so
    // symmetrically).
    if a_here && ab.is_some() != b_here {
        return Err(format!(
            "b applicable before a: {b_here}, after: {}",
            ab.is_some()
        ));
    }
    if b_here && ba.is_some() != a_here {
        return Err(format!(
            "a applicable before b: {a_here}, after: {}",
            ba.is_some()
        ));
    }
    let (Some((ab_whole, ab_split)), Some((ba_whole, ba_split))) = (ab, ba) else {
        return Ok(false);
    };
    if !same_state(&ab_whole, &ba_whole) {
        return Err(format!("a·b:\n{ab_whole:?}\nb·a:\n{ba_whole:?}"));
    }
    if ab_split.keys().ne(ba_split.keys()) {
        return Err(format!(
            "outcomes of a·b {:?}, of b·a {:?}",
            ab_split.keys().collect::<Vec<_>>(),
            ba_split.keys().collect::<Vec<_>>()
        ));
    }
    for (pair, x) in &ab_split {
        if !same_state(x, &ba_split[pair]) {
            return Err(format!("outcome {pair:?} differs"));
        }
    }
    Ok(true)
}

/// A random state (single- or multi-pointed, sometimes with an agent that considers nothing
/// possible) after zero or one random update, and two random actions.
fn arb_case() -> impl Strategy<Value = (KripkeModel, EventModel, EventModel, bool)> {
    (
        prop_oneof![arb_initial(false), arb_initial(true)],
        arb_action(0),
        arb_action(1),
        arb_action(2),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(initial, a, b, before, walk, lenient)| {
            let mut model = initial;
            if walk {
                if let Some((whole, _)) = outcomes(&model, &before, Semantics::Lenient) {
                    model = whole;
                }
            }
            (model, a, b, lenient)
        })
}

fn semantics(lenient: bool) -> Semantics {
    if lenient {
        Semantics::Lenient
    } else {
        Semantics::Strict
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn commuting_pairs_give_one_state_in_either_order(case in arb_case()) {
        let (model, a, b, lenient) = case;
        if let Err(e) = check_pair(&model, &a, &b, semantics(lenient)) {
            prop_assert!(false, "{} and {}: {}", a.name(), b.name(), e);
        }
    }
}

/// The property above checks something: the random actions include enough pairs declared
/// commuting and applicable in both orders (and pairs not declared so).
#[test]
fn the_random_pairs_include_commuting_ones() {
    let mut runner = TestRunner::deterministic();
    let strategy = arb_case();
    let (mut checked, mut declared, mut refused) = (0, 0, 0);
    for _ in 0..400 {
        let (model, a, b, lenient) = strategy.new_tree(&mut runner).unwrap().current();
        if commute(&a, &b) {
            declared += 1;
        } else {
            refused += 1;
        }
        if check_pair(&model, &a, &b, semantics(lenient)).unwrap() {
            checked += 1;
        }
    }
    assert!(
        checked >= 20 && refused >= 100,
        "{checked} pairs checked, {declared} declared commuting, {refused} not"
    );
}

/// Breadth-first search with move pruning and without: the same outcome and plan, the same
/// expansions and states (the same states met in the same order), no more generations.
fn bfs_agrees(task: &GroundTask, base: PlannerConfig) -> Result<(), String> {
    let run = |on: bool| Planner::new(task, base.with_commutation(on)).bfs().unwrap();
    let (with, with_stats) = run(true);
    let (without, without_stats) = run(false);
    if matches!(with, Outcome::Stopped(_)) || matches!(without, Outcome::Stopped(_)) {
        return Ok(());
    }
    let plan = |o: &Outcome<del_plan::search::Sequence>| match o {
        Outcome::Solved(s) => Some(s.names.clone()),
        _ => None,
    };
    if plan(&with) != plan(&without)
        || with_stats.expansions != without_stats.expansions
        || with_stats.states != without_stats.states
        || with_stats.generations > without_stats.generations
    {
        return Err(format!(
            "with: {:?} {with_stats:?}; without: {:?} {without_stats:?}",
            plan(&with),
            plan(&without)
        ));
    }
    Ok(())
}

/// AO* with the successor lookup and without: the same outcome and policy, and the same
/// expansions, generations and states (a lookup hands the search what computing would).
fn aostar_agrees(task: &GroundTask, base: PlannerConfig) -> Result<(), String> {
    let run = |on: bool| {
        Planner::new(task, base.with_commutation(on))
            .aostar()
            .unwrap()
    };
    let (with, with_stats) = run(true);
    let (without, without_stats) = run(false);
    if matches!(with, Outcome::Stopped(_)) || matches!(without, Outcome::Stopped(_)) {
        return Ok(());
    }
    let counts = |s: &del_plan::search::Stats| (s.expansions, s.generations, s.states);
    if with != without || counts(&with_stats) != counts(&without_stats) {
        return Err(format!(
            "with: {with:?} {with_stats:?}; without: {without:?} {without_stats:?}"
        ));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn successor_lookup_changes_no_statistic(
        task in prop_oneof![arb_task_with(false), arb_task_with(true)],
        lenient in any::<bool>(),
        bound in any::<bool>(),
    ) {
        let base = PlannerConfig::new()
            .with_semantics(semantics(lenient))
            .with_depth_bound(bound)
            .with_node_limit(20_000);
        if let Err(e) = aostar_agrees(&task, base) {
            prop_assert!(false, "{}", e);
        }
    }

    #[test]
    fn move_pruning_meets_the_same_states(
        task in prop_oneof![arb_task_with(false), arb_task_with(true)],
        lenient in any::<bool>(),
        symmetry in any::<bool>(),
    ) {
        let base = PlannerConfig::new()
            .with_semantics(semantics(lenient))
            .with_symmetry(symmetry)
            .with_node_limit(20_000);
        if let Err(e) = bfs_agrees(&task, base) {
            prop_assert!(false, "{}", e);
        }
    }
}

#[test]
fn move_pruning_meets_the_same_states_on_the_corpus() {
    let problems = [
        (
            "Blocks-World/bw.epddl",
            "Blocks-World/instances/problem_1.epddl",
        ),
        (
            "Coin-in-the-Box/cb.epddl",
            "Coin-in-the-Box/instances/problem_2.epddl",
        ),
        ("Gossip/gos.epddl", "Gossip/instances/problem_1.epddl"),
        ("Grapevine/gra.epddl", "Grapevine/instances/problem_1.epddl"),
        (
            "Collaboration-through-Communication/cc.epddl",
            "Collaboration-through-Communication/instances/cc_2_2_3/problem_2.epddl",
        ),
    ];
    let mut commuting = 0;
    for (domain, problem) in problems {
        let task = common::ground_corpus(domain, problem);
        commuting += Commutation::of(task.actions.iter().map(|a| &**a)).map_or(0, |c| c.pairs());
        for lenient in [false, true] {
            for symmetry in [false, true] {
                let base = PlannerConfig::new()
                    .with_semantics(semantics(lenient))
                    .with_symmetry(symmetry)
                    .with_node_limit(50_000)
                    .with_relaxation(false);
                bfs_agrees(&task, base).unwrap_or_else(|e| panic!("{problem}: {e}"));
                if !symmetry {
                    aostar_agrees(&task, base).unwrap_or_else(|e| panic!("{problem}: {e}"));
                }
            }
        }
    }
    assert!(commuting > 0, "no corpus problem here has a commuting pair");
}
