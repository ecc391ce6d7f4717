//! The random small tasks of the search laws: two agents, three atoms, four actions of the
//! standard types, and goals read off the end of a random walk, so that tasks of every depth
//! are common. Shared by every property test that compares planners or techniques.

use del_core::action_type::{ActionKind, ActionType, Observer, ObserverRule, Visibility};
use del_core::{
    AgentId, AtomId, Event, EventModel, Formula, Group, KripkeModel, ModelBuilder, Vocabulary,
    WorldId,
};
use del_plan::ground_task::GroundTask;
use del_plan::search::{step, Semantics, StepResult};
use proptest::prelude::*;
use std::sync::{Arc, OnceLock};

pub const AGENTS: usize = 2;
pub const ATOMS: usize = 3;
pub const MAX_DEPTH: u32 = 4;

pub fn vocab() -> Arc<Vocabulary> {
    static VOCAB: OnceLock<Arc<Vocabulary>> = OnceLock::new();
    VOCAB
        .get_or_init(|| Arc::new(Vocabulary::with_names(["a", "b"], ["p", "q", "r"]).unwrap()))
        .clone()
}

pub fn atom(k: usize) -> Formula {
    Formula::atom(AtomId::new(k))
}

/// Small formulas: literals, and knowledge (individual or distributed) of literals.
pub fn arb_formula() -> impl Strategy<Value = Formula> {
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
///
/// With `multi_pointed`, every world is designated with probability one half (the actual
/// world always): states that branch on what an executor observes, as the pass-through's.
pub fn arb_initial(multi_pointed: bool) -> impl Strategy<Value = KripkeModel> {
    (1usize..=4).prop_flat_map(move |n| {
        (
            prop::collection::vec(prop::collection::vec(any::<bool>(), ATOMS), n),
            prop::collection::vec(prop::collection::vec(0..2usize, n), AGENTS),
            0..n,
            prop::bool::weighted(0.25),
            prop::collection::vec(any::<bool>(), n),
        )
            .prop_map(move |(vals, labels, actual, silent, also)| {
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
                if multi_pointed {
                    for (x, _) in also.iter().enumerate().filter(|(_, d)| **d) {
                        b.designate(WorldId::new(x));
                    }
                }
                b.build().unwrap()
            })
    })
}

/// A random action of a random standard type.
pub fn arb_action(index: usize) -> impl Strategy<Value = EventModel> {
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
            let events = events_of(kind, pre, AtomId::new(target), value);
            let other = bystander(kind);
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

/// The events of an action of `kind` with precondition `pre` on atom `target`: an ontic
/// action sets it to `value`, a sensing action tells it, an announcement announces `pre`.
pub fn events_of(kind: ActionType, pre: Formula, target: AtomId, value: bool) -> Vec<Event> {
    match kind.kind {
        ActionKind::Ontic => vec![Event::new(
            "e",
            pre,
            vec![(target, if value { Formula::True } else { Formula::False })],
        )],
        ActionKind::Sensing => vec![
            Event::epistemic("pos", Formula::and([pre.clone(), Formula::atom(target)])),
            Event::epistemic(
                "neg",
                Formula::and([pre, Formula::not(Formula::atom(target))]),
            ),
        ],
        ActionKind::Announcement if kind.num_events() == 1 => {
            vec![Event::epistemic("pos", pre)]
        }
        ActionKind::Announcement => vec![
            Event::epistemic("pos", pre.clone()),
            Event::epistemic("neg", Formula::not(pre)),
        ],
    }
}

/// How the agent that does not perform an action of `kind` observes it.
pub fn bystander(kind: ActionType) -> Observer {
    match kind.visibility {
        Visibility::Public => Observer::Fully,
        Visibility::SemiPrivate => Observer::Partially,
        _ => Observer::Oblivious,
    }
}

/// Goals an agent can come to know: a literal, a known literal, or two of them.
pub fn arb_goal() -> impl Strategy<Value = Formula> {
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
pub fn arb_task() -> impl Strategy<Value = GroundTask> {
    arb_task_with(false)
}

/// [`arb_task`], with several designated worlds if `multi_pointed` ([`arb_initial`]).
pub fn arb_task_with(multi_pointed: bool) -> impl Strategy<Value = GroundTask> {
    (
        arb_initial(multi_pointed),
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
