//! Oracle tests of the fast paths for S5 models whose relations are stored by their classes
//! (product update class by class, refinement with one signature part per class, the quotient
//! and the canonical form on class numbers) against the generic path, which takes the same
//! relations given by their edges world by world: the same partition, numbered the same, and
//! the same canonical form, word for word.

mod common;

use common::*;
use del_core::action_type::public_announcement;
use del_core::{
    maximal_bisimulation, preserving_bisimulation, ActionKind, AgentId, AtomId, Formula,
    KripkeModel, ModelBuilder, Vocabulary, WorldId, PACKED_MAX_WORLDS,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::sync::{Arc, OnceLock};

/// Three agents and eight atoms: enough valuations for contractions past the packed size.
fn wide_vocab() -> Arc<Vocabulary> {
    static VOCAB: OnceLock<Arc<Vocabulary>> = OnceLock::new();
    VOCAB
        .get_or_init(|| {
            let atoms: Vec<String> = (0..8).map(|i| format!("p{i}")).collect();
            Arc::new(
                Vocabulary::with_names(["a", "b", "c"], atoms.iter().map(String::as_str)).unwrap(),
            )
        })
        .clone()
}

/// A random S5 model of 65 to `max` worlds over [`wide_vocab`] twice, by classes and by
/// edges, whose valuations are drawn from `valuations` distinct ones: with many, its
/// contraction keeps more than [`PACKED_MAX_WORLDS`] worlds; with few, refinement splits
/// worlds of one valuation.
fn arb_wide_s5_pair(
    max: usize,
    valuations: u16,
) -> impl Strategy<Value = (KripkeModel, KripkeModel)> {
    (65..=max).prop_flat_map(move |n| {
        (
            prop::collection::vec(0..valuations, n),
            prop::collection::vec(prop::collection::vec(0..(n as u32 / 3).max(2), n), 3),
            prop::collection::vec(prop::bool::weighted(0.05), n),
        )
            .prop_map(move |(vals, labels, designated)| {
                let build = |by_classes: bool| {
                    let mut b = ModelBuilder::new(wide_vocab());
                    for &v in &vals {
                        b.add_world((0..8).filter(|i| v >> i & 1 == 1).map(AtomId::new));
                    }
                    for (a, label) in labels.iter().enumerate() {
                        let agent = AgentId::new(a);
                        if by_classes {
                            b.set_partition(agent, label);
                            continue;
                        }
                        for x in 0..n {
                            for y in (0..n).filter(|&y| label[x] == label[y]) {
                                b.add_edge(agent, WorldId::new(x), WorldId::new(y));
                            }
                        }
                    }
                    b.designate(WorldId::new(0));
                    for (w, &d) in designated.iter().enumerate() {
                        if d {
                            b.designate(WorldId::new(w));
                        }
                    }
                    b.build().unwrap()
                };
                (build(true), build(false))
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn refinement_by_classes_gives_the_partition_of_refinement_by_edges(
        (by_classes, by_edges) in prop_oneof![
            arb_s5_pair(60, 1),
            arb_s5_pair(150, 2),
            arb_wide_s5_pair(200, 4),
        ],
    ) {
        // Few atoms, so that worlds of equal valuation are common and refinement has work.
        prop_assert_eq!(maximal_bisimulation(&by_classes), maximal_bisimulation(&by_edges));
        let groups = every_group();
        prop_assert_eq!(
            preserving_bisimulation(&by_classes, &groups),
            preserving_bisimulation(&by_edges, &groups)
        );
    }

    #[test]
    fn canonical_forms_by_classes_are_the_canonical_forms_by_edges(
        (by_classes, by_edges) in prop_oneof![
            arb_s5_pair(60, 1),
            arb_wide_s5_pair(200, 256),
            arb_wide_s5_pair(200, 4),
        ],
    ) {
        let (fast, plain) = (by_classes.canonical(), by_edges.canonical());
        prop_assert!(fast == plain);
        prop_assert_eq!(fast.hash_value(), plain.hash_value());
        // Every relation of a canonical S5 form past the packed size is stored by its
        // classes, whichever way it was given.
        if plain.model().num_worlds() > del_core::PACKED_MAX_WORLDS {
            for a in fast.model().vocab().agents() {
                prop_assert!(plain.model().relation(a).classes().is_some());
            }
        }
        let groups = every_group();
        prop_assert!(
            by_classes.canonical_preserving(&groups) == by_edges.canonical_preserving(&groups)
        );
    }

    #[test]
    fn successors_by_classes_have_the_canonical_forms_of_successors_by_edges(
        (by_classes, by_edges) in prop_oneof![arb_s5_pair(60, 2), arb_s5_pair(150, 3)],
        announced in arb_formula(),
        sensed in arb_formula(),
        semi_private in arb_semi_private(ActionKind::Sensing),
    ) {
        // What a search does per successor: the update, its outcomes, their canonical forms.
        let public = public_announcement("pub", vocab(), announced).unwrap();
        let sensing = del_core::ActionType::new(
            del_core::Visibility::Public,
            ActionKind::Sensing,
        )
        .build(
            "sense",
            vocab(),
            vec![
                del_core::Event::epistemic("pos", sensed.clone()),
                del_core::Event::epistemic("neg", Formula::not(sensed)),
            ],
            &[],
            Some(del_core::Observer::Fully.into()),
        )
        .unwrap();
        for action in [&public, &sensing, &semi_private] {
            let fast = by_classes.update(action).unwrap();
            let plain = by_edges.update(action).unwrap();
            prop_assert_eq!(fast.is_some(), plain.is_some());
            let (Some(fast), Some(plain)) = (fast, plain) else { continue };
            prop_assert!(fast.model.canonical() == plain.model.canonical());
            let (fast, plain) = (fast.outcomes(), plain.outcomes());
            prop_assert_eq!(fast.len(), plain.len());
            for (f, p) in fast.iter().zip(&plain) {
                prop_assert_eq!(f.event, p.event);
                prop_assert_eq!(f.model.num_worlds(), p.model.num_worlds());
                prop_assert!(f.model.canonical() == p.model.canonical());
            }
        }
    }
}

#[test]
fn the_wide_generator_makes_contractions_past_the_packed_size() {
    // The properties above test the class-stored canonical forms only if some contractions
    // are that large, and refinement only if some worlds of one valuation are split.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut large, mut split) = (0, 0);
    for valuations in [256, 4] {
        for _ in 0..20 {
            let (m, _) = arb_wide_s5_pair(200, valuations)
                .new_tree(&mut runner)
                .unwrap()
                .current();
            let contracted = m.contract();
            large += usize::from(contracted.num_worlds() > PACKED_MAX_WORLDS);
            let distinct: std::collections::HashSet<&[u64]> = contracted
                .worlds()
                .map(|w| contracted.valuations().world(w))
                .collect();
            split += usize::from(distinct.len() < contracted.num_worlds());
        }
    }
    assert!(
        large >= 10,
        "only {large} of 40 contractions past the packed size"
    );
    assert!(
        split >= 10,
        "only {split} of 40 contractions split a valuation"
    );
}
