//! Property tests of the planners on small random tasks: every policy AO* returns validates;
//! the planners are deterministic; AO*'s depth equals that of an exhaustive AND-OR search
//! (the oracle), and breadth-first search's length that of an exhaustive sequential search.

use del_core::action_type::{ActionKind, ActionType, Observer, ObserverRule, Visibility};
use del_core::{
    AgentId, AtomId, Event, EventModel, Formula, Group, KripkeModel, ModelBuilder, Vocabulary,
    WorldId,
};
use del_plan::ground_task::GroundTask;
use del_plan::search::{
    goal_holds, step, strict_dead_end, Outcome, Planner, PlannerConfig, Semantics, StepResult,
};
use del_plan::validate::{validate_policy, validate_sequence, Step};
use proptest::prelude::*;
use std::sync::{Arc, OnceLock};

const AGENTS: usize = 2;
const ATOMS: usize = 3;
const MAX_DEPTH: u32 = 4;

fn vocab() -> Arc<Vocabulary> {
    static VOCAB: OnceLock<Arc<Vocabulary>> = OnceLock::new();
    VOCAB
        .get_or_init(|| Arc::new(Vocabulary::with_names(["a", "b"], ["p", "q", "r"]).unwrap()))
        .clone()
}

fn atom(k: usize) -> Formula {
    Formula::atom(AtomId::new(k))
}

/// Small formulas: literals, and knowledge (individual or distributed) of literals.
fn arb_formula() -> impl Strategy<Value = Formula> {
    let literal =
        (0..ATOMS, any::<bool>())
            .prop_map(|(k, pos)| if pos { atom(k) } else { Formula::not(atom(k)) });
    prop_oneof![
        3 => literal.clone(),
        2 => (0..AGENTS, literal.clone()).prop_map(|(a, l)| Formula::knows(AgentId::new(a), l)),
        1 => literal.clone().prop_map(|l| Formula::distributed(Group::All, l)),
        1 => (literal.clone(), literal).prop_map(|(x, y)| Formula::and([x, y])),
        3 => Just(Formula::True),
    ]
}

/// A random initial S5 state over 1 to 4 worlds; in one case out of four, agent 0 considers
/// no world possible at the actual world (as agent B in Selective-Communication), so that
/// strict dead ends are met.
fn arb_initial() -> impl Strategy<Value = KripkeModel> {
    (1usize..=4).prop_flat_map(|n| {
        (
            prop::collection::vec(prop::collection::vec(any::<bool>(), ATOMS), n),
            prop::collection::vec(prop::collection::vec(0..2usize, n), AGENTS),
            0..n,
            prop::bool::weighted(0.25),
        )
            .prop_map(move |(vals, labels, actual, silent)| {
                let mut b = ModelBuilder::new(vocab());
                for val in &vals {
                    b.add_world((0..ATOMS).filter(|&k| val[k]).map(AtomId::new));
                }
                for (a, label) in labels.iter().enumerate() {
                    for x in 0..n {
                        if silent && a == 0 && x == actual {
                            continue;
                        }
                        for y in 0..n {
                            if label[x] == label[y] {
                                b.add_edge(AgentId::new(a), WorldId::new(x), WorldId::new(y));
                            }
                        }
                    }
                }
                b.designate(WorldId::new(actual));
                b.build().unwrap()
            })
    })
}

/// A random action of a random standard type.
fn arb_action(index: usize) -> impl Strategy<Value = EventModel> {
    let kinds = prop_oneof![
        Just(ActionType::new(Visibility::Public, ActionKind::Ontic)),
        Just(ActionType::new(Visibility::Public, ActionKind::Sensing)),
        Just(ActionType::new(
            Visibility::SemiPrivate,
            ActionKind::Sensing
        )),
        Just(ActionType::new(
            Visibility::Public,
            ActionKind::Announcement
        )),
        Just(ActionType::new(
            Visibility::Private,
            ActionKind::Announcement
        )),
        Just(ActionType::new(Visibility::Private, ActionKind::Ontic)),
    ];
    (kinds, arb_formula(), 0..ATOMS, any::<bool>(), any::<bool>()).prop_map(
        move |(kind, pre, target, value, first_fully)| {
            let events = match kind.kind {
                ActionKind::Ontic => vec![Event::new(
                    "e",
                    pre,
                    vec![(
                        AtomId::new(target),
                        if value { Formula::True } else { Formula::False },
                    )],
                )],
                ActionKind::Sensing => vec![
                    Event::epistemic("pos", Formula::and([pre.clone(), atom(target)])),
                    Event::epistemic("neg", Formula::and([pre, Formula::not(atom(target))])),
                ],
                ActionKind::Announcement if kind.num_events() == 1 => {
                    vec![Event::epistemic("pos", pre)]
                }
                ActionKind::Announcement => vec![
                    Event::epistemic("pos", pre.clone()),
                    Event::epistemic("neg", Formula::not(pre)),
                ],
            };
            let other = match kind.visibility {
                Visibility::Public => Observer::Fully,
                Visibility::SemiPrivate => Observer::Partially,
                _ => Observer::Oblivious,
            };
            let (first, second) = if first_fully {
                (Observer::Fully, other)
            } else {
                (other, Observer::Fully)
            };
            let observers: Vec<(AgentId, ObserverRule)> = vec![
                (AgentId::new(0), first.into()),
                (AgentId::new(1), second.into()),
            ];
            kind.build(&format!("act{index}"), vocab(), events, &observers, None)
                .unwrap()
        },
    )
}

/// Goals an agent can come to know: a literal, a known literal, or two of them.
fn arb_goal() -> impl Strategy<Value = Formula> {
    let literal =
        (0..ATOMS, any::<bool>())
            .prop_map(|(k, pos)| if pos { atom(k) } else { Formula::not(atom(k)) });
    prop_oneof![
        (0..AGENTS, literal.clone()).prop_map(|(a, l)| Formula::knows(AgentId::new(a), l)),
        (0..AGENTS, literal.clone(), literal.clone())
            .prop_map(|(a, l, m)| Formula::and([Formula::knows(AgentId::new(a), l), m])),
        literal,
    ]
}

/// Tasks whose goal does not hold initially, with four random actions. Most goals are read
/// off the end of a random walk (a formula true there and false initially), so that tasks
/// of every depth up to the walk's length are common; the rest are random.
fn arb_task() -> impl Strategy<Value = GroundTask> {
    (
        arb_initial(),
        (arb_action(0), arb_action(1), arb_action(2), arb_action(3)),
        prop::collection::vec((0..4usize, 0..2usize), 2..=4),
        0..64usize,
        arb_goal(),
    )
        .prop_map(|(initial, (a0, a1, a2, a3), walk, pick, random_goal)| {
            let actions = vec![Arc::new(a0), Arc::new(a1), Arc::new(a2), Arc::new(a3)];
            let mut model = initial.clone();
            for (action, outcome) in walk {
                if let StepResult::Applied(update) = step(
                    &model,
                    &actions[action],
                    Semantics::Lenient,
                    Default::default(),
                )
                .unwrap()
                {
                    let outcomes = update.outcomes();
                    model = outcomes[outcome % outcomes.len()].model.clone();
                }
            }
            let mut candidates = Vec::new();
            for k in 0..ATOMS {
                for literal in [atom(k), Formula::not(atom(k))] {
                    candidates.push(literal.clone());
                    for a in 0..AGENTS {
                        candidates.push(Formula::knows(AgentId::new(a), literal.clone()));
                    }
                    candidates.push(Formula::distributed(Group::All, literal.clone()));
                }
            }
            let shift = pick % candidates.len();
            candidates.rotate_left(shift);
            // Two facts that became true along the walk make for deeper tasks than one.
            let fresh: Vec<Formula> = candidates
                .into_iter()
                .filter(|g| model.satisfies(g).unwrap() && !initial.satisfies(g).unwrap())
                .take(2)
                .collect();
            let goal = if fresh.is_empty() {
                random_goal
            } else {
                Formula::and(fresh)
            };
            GroundTask::new("random", "random", initial, actions, goal)
        })
        .prop_filter("the goal must not hold initially", |task| {
            !task.initial.satisfies(&task.goal).unwrap()
        })
}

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
