//! Random models, formulas and actions over a fixed vocabulary of three agents and three
//! atoms, shared by the property tests.
#![allow(dead_code)]

use del_core::action_type::public_announcement;
use del_core::{
    ActionKind, ActionType, AgentId, AtomId, DistributedGroups, Event, EventModel, Formula, Group,
    KripkeModel, ModelBuilder, Observer, ObserverRule, Visibility, Vocabulary, WorldId,
};
use proptest::prelude::*;
use std::sync::{Arc, OnceLock};

pub fn vocab() -> Arc<Vocabulary> {
    static VOCAB: OnceLock<Arc<Vocabulary>> = OnceLock::new();
    VOCAB
        .get_or_init(|| Arc::new(Vocabulary::with_names(["a", "b", "c"], ["p", "q", "r"]).unwrap()))
        .clone()
}

pub const AGENTS: usize = 3;
pub const ATOMS: usize = 3;

/// A random model: valuations, arbitrary relations, a non-empty designated set.
pub fn arb_model(max_worlds: usize) -> impl Strategy<Value = KripkeModel> {
    arb_model_between(1, max_worlds)
}

/// A random model with between `min` and `max` worlds.
pub fn arb_model_between(min: usize, max: usize) -> impl Strategy<Value = KripkeModel> {
    arb_model_varying(min, max, ATOMS)
}

/// A random model with between `min` and `max` worlds in which only the first `atoms` atoms
/// vary (the others are false everywhere): with few, bisimilar worlds are common.
pub fn arb_model_varying(
    min: usize,
    max: usize,
    atoms: usize,
) -> impl Strategy<Value = KripkeModel> {
    (min..=max).prop_flat_map(move |n| {
        (
            prop::collection::vec(prop::collection::vec(any::<bool>(), atoms), n),
            prop::collection::vec(prop::collection::vec((0..n, 0..n), 0..3 * n), AGENTS),
            prop::collection::vec(any::<bool>(), n),
        )
            .prop_map(move |(vals, edges, designated)| {
                build(
                    n,
                    &vals,
                    |b| {
                        for (a, list) in edges.iter().enumerate() {
                            for &(x, y) in list {
                                b.add_edge(AgentId::new(a), WorldId::new(x), WorldId::new(y));
                            }
                        }
                    },
                    &designated,
                )
            })
    })
}

/// A random S5 model: each agent's relation is the equivalence of a random labelling.
pub fn arb_s5_model(max_worlds: usize) -> impl Strategy<Value = KripkeModel> {
    (1..=max_worlds).prop_flat_map(|n| {
        (
            prop::collection::vec(prop::collection::vec(any::<bool>(), ATOMS), n),
            prop::collection::vec(prop::collection::vec(0..4usize, n), AGENTS),
            prop::collection::vec(any::<bool>(), n),
        )
            .prop_map(move |(vals, labels, designated)| {
                build(
                    n,
                    &vals,
                    |b| {
                        for (a, label) in labels.iter().enumerate() {
                            // Agent a0 is stored by its classes, the others by their edges,
                            // so that the laws exercise both representations of a relation.
                            if a == 0 {
                                let classes: Vec<u32> = label.iter().map(|&c| c as u32).collect();
                                b.set_partition(AgentId::new(a), &classes);
                                continue;
                            }
                            for x in 0..n {
                                for y in 0..n {
                                    if label[x] == label[y] {
                                        b.add_edge(
                                            AgentId::new(a),
                                            WorldId::new(x),
                                            WorldId::new(y),
                                        );
                                    }
                                }
                            }
                        }
                    },
                    &designated,
                )
            })
    })
}

/// The same random S5 model twice: every relation stored by its classes, and every relation
/// given by its edges.
pub fn arb_s5_pair(
    max_worlds: usize,
    atoms_used: usize,
) -> impl Strategy<Value = (KripkeModel, KripkeModel)> {
    (1..=max_worlds).prop_flat_map(move |n| {
        (
            // Atoms past `atoms_used` are false everywhere: fewer valuations, more worlds
            // that are bisimilar without being related.
            prop::collection::vec(
                prop::collection::vec(any::<bool>(), ATOMS).prop_map(move |mut v| {
                    v.iter_mut().skip(atoms_used).for_each(|b| *b = false);
                    v
                }),
                n,
            ),
            prop::collection::vec(prop::collection::vec(0..4u32, n), AGENTS),
            prop::collection::vec(any::<bool>(), n),
        )
            .prop_map(move |(vals, labels, designated)| {
                let by_classes = build(
                    n,
                    &vals,
                    |b| {
                        for (a, label) in labels.iter().enumerate() {
                            b.set_partition(AgentId::new(a), label);
                        }
                    },
                    &designated,
                );
                let by_edges = build(
                    n,
                    &vals,
                    |b| {
                        for (a, label) in labels.iter().enumerate() {
                            for x in 0..n {
                                for y in (0..n).filter(|&y| label[x] == label[y]) {
                                    b.add_edge(AgentId::new(a), WorldId::new(x), WorldId::new(y));
                                }
                            }
                        }
                    },
                    &designated,
                );
                (by_classes, by_edges)
            })
    })
}

pub fn build(
    n: usize,
    vals: &[Vec<bool>],
    edges: impl FnOnce(&mut ModelBuilder),
    designated: &[bool],
) -> KripkeModel {
    let mut b = ModelBuilder::new(vocab());
    for val in vals {
        b.add_world(
            (0..ATOMS)
                .filter(|&p| val.get(p) == Some(&true))
                .map(AtomId::new),
        );
    }
    edges(&mut b);
    let mut any = false;
    for (w, &d) in designated.iter().enumerate() {
        if d {
            b.designate(WorldId::new(w));
            any = true;
        }
    }
    if !any {
        b.designate(WorldId::new(n - 1));
    }
    b.build().unwrap()
}

pub fn arb_group() -> impl Strategy<Value = Group> {
    prop_oneof![
        Just(Group::All),
        prop::collection::vec(0..AGENTS, 1..=AGENTS)
            .prop_map(|v| Group::of(v.into_iter().map(AgentId::new))),
    ]
}

pub fn arb_agent() -> impl Strategy<Value = AgentId> {
    (0..AGENTS).prop_map(AgentId::new)
}

/// Random formulas over the fixed vocabulary, including announcements and events of random
/// public announcements.
pub fn arb_formula() -> impl Strategy<Value = Formula> {
    let leaf = prop_oneof![
        Just(Formula::True),
        Just(Formula::False),
        (0..ATOMS).prop_map(|p| Formula::atom(AtomId::new(p))),
    ];
    leaf.prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Formula::and),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Formula::or),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::implies(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::iff(a, b)),
            prop::collection::vec(inner.clone(), 0..4).prop_map(Formula::one_of),
            (arb_agent(), inner.clone()).prop_map(|(a, f)| Formula::knows(a, f)),
            (arb_agent(), inner.clone()).prop_map(|(a, f)| Formula::knows_whether(a, f)),
            (arb_group(), inner.clone()).prop_map(|(g, f)| Formula::everybody(g, f)),
            (arb_group(), inner.clone()).prop_map(|(g, f)| Formula::common(g, f)),
            (arb_group(), inner.clone()).prop_map(|(g, f)| Formula::distributed(g, f)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::announce(a, b)),
            (inner.clone(), inner.clone(), any::<bool>()).prop_map(|(announced, body, pos)| {
                let action = Arc::new(public_announcement("ann", vocab(), announced).unwrap());
                let event = action
                    .event_by_name(if pos { "pos" } else { "neg" })
                    .unwrap();
                Formula::after(action, event, body)
            }),
        ]
    })
}

/// A random semi-private action (sensing or announcement) of a random formula, each agent
/// observing fully or partially at random.
pub fn arb_semi_private(kind: ActionKind) -> impl Strategy<Value = EventModel> {
    (arb_formula(), prop::collection::vec(any::<bool>(), AGENTS)).prop_map(move |(phi, fully)| {
        let observers: Vec<(AgentId, ObserverRule)> = fully
            .iter()
            .enumerate()
            .map(|(a, &f)| {
                let o = if f {
                    Observer::Fully
                } else {
                    Observer::Partially
                };
                (AgentId::new(a), o.into())
            })
            .collect();
        ActionType::new(Visibility::SemiPrivate, kind)
            .build(
                "act",
                vocab(),
                vec![
                    Event::epistemic("pos", phi.clone()),
                    Event::epistemic("neg", Formula::not(phi)),
                ],
                &observers,
                None,
            )
            .unwrap()
    })
}

/// A random event model: one to four events with random preconditions and postconditions,
/// one to three random frames, each agent observing through a fixed frame or through one or
/// two conditions (so that at some worlds no condition may hold), and a random non-empty set
/// of designated events.
pub fn arb_event_model() -> impl Strategy<Value = EventModel> {
    (1..=4usize).prop_flat_map(|k| {
        (
            prop::collection::vec(arb_formula(), k),
            prop::collection::vec(
                prop::collection::vec(prop::option::of(arb_formula()), ATOMS),
                k,
            ),
            prop::collection::vec(prop::collection::vec((0..k, 0..k), 0..2 * k + 2), 1..=3),
            prop::collection::vec(
                (
                    any::<bool>(),
                    0..3usize,
                    0..3usize,
                    any::<bool>(),
                    arb_formula(),
                ),
                AGENTS,
            ),
            prop::collection::vec(any::<bool>(), k),
        )
            .prop_map(move |(pres, posts, frames, observers, designated)| {
                let mut b = del_core::EventModelBuilder::new("random", vocab());
                let events: Vec<_> = pres
                    .into_iter()
                    .zip(posts)
                    .enumerate()
                    .map(|(i, (pre, post))| {
                        let post = post
                            .into_iter()
                            .enumerate()
                            .filter_map(|(p, f)| f.map(|f| (AtomId::new(p), f)))
                            .collect();
                        b.add_event(Event::new(format!("e{i}"), pre, post))
                    })
                    .collect();
                let frame_ids: Vec<_> = frames
                    .iter()
                    .enumerate()
                    .map(|(i, edges)| {
                        b.add_frame(
                            format!("q{i}"),
                            edges.iter().map(|&(x, y)| (events[x], events[y])),
                        )
                    })
                    .collect();
                for (a, (fixed, i, j, two, cond)) in observers.into_iter().enumerate() {
                    let qi = frame_ids[i % frame_ids.len()];
                    let qj = frame_ids[j % frame_ids.len()];
                    let observability = if fixed {
                        del_core::Observability::Fixed(qi)
                    } else if two {
                        del_core::Observability::Conditional(vec![
                            (cond.clone(), qi),
                            (Formula::not(cond), qj),
                        ])
                    } else {
                        del_core::Observability::Conditional(vec![(cond, qi)])
                    };
                    b.observe(AgentId::new(a), observability);
                }
                let mut any = false;
                for (e, &d) in designated.iter().enumerate() {
                    if d {
                        b.designate(events[e]);
                        any = true;
                    }
                }
                if !any {
                    b.designate(events[0]);
                }
                b.build().unwrap()
            })
    })
}

/// Every group of two or more of the three agents.
pub fn every_group() -> DistributedGroups {
    let mut groups = DistributedGroups::new();
    for g in [&[0, 1][..], &[0, 2], &[1, 2], &[0, 1, 2]] {
        groups.add_group(&g.iter().map(|&a| AgentId::new(a)).collect::<Vec<_>>());
    }
    groups
}

/// Whether two updates of the same model by the same action have the same worlds (the same
/// pairs of old world and event, the same valuations and designation) and the same relations,
/// whatever order each numbers its worlds in.
pub fn same_update_up_to_order(x: &del_core::Update, y: &del_core::Update) -> bool {
    if x.origin.len() != y.origin.len() {
        return false;
    }
    let index: std::collections::HashMap<_, usize> = y
        .origin
        .iter()
        .enumerate()
        .map(|(i, &pair)| (pair, i))
        .collect();
    let Some(image): Option<Vec<usize>> = x
        .origin
        .iter()
        .map(|pair| index.get(pair).copied())
        .collect()
    else {
        return false;
    };
    let (m, n) = (&x.model, &y.model);
    m.worlds().all(|w| {
        let v = WorldId::new(image[w.index()]);
        m.valuations().world(w) == n.valuations().world(v)
            && m.is_designated(w) == n.is_designated(v)
            && m.vocab().agents().all(|a| {
                let mut mapped: Vec<WorldId> = m
                    .successors(a, w)
                    .iter()
                    .map(|u| WorldId::new(image[u.index()]))
                    .collect();
                mapped.sort_unstable();
                mapped == n.successors(a, v)
            })
    })
}
