//! Property tests of the laws of the logic on random models (up to 30 worlds, 3 agents):
//! the bitset evaluator agrees with the naive reference (oracle), contraction preserves
//! truth (and, with distributed knowledge, the contraction that keeps it), [!⊤] is the
//! identity up to bisimulation, public and semi-private updates keep S5 models S5,
//! D_{a} = K_a, and C_G → E_G → K_a for a ∈ G.

mod common;

use common::*;
use del_core::action_type::public_announcement;
use del_core::{
    maximal_bisimulation, preserving_bisimulation, reference, ActionKind, AgentId, AtomId,
    DistributedGroups, EventModel, Formula, Group, Guard, WorldId,
};
use proptest::prelude::*;
use std::sync::Arc;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(160))]

    #[test]
    fn bitset_evaluator_agrees_with_the_naive_reference(m in arb_model(30), f in arb_formula()) {
        let ext = m.extension(&f).unwrap();
        for w in m.worlds() {
            prop_assert_eq!(ext.contains(w), reference::holds(&m, w, &f).unwrap(), "world {}: {}", w, f.display(m.vocab()));
        }
    }

    #[test]
    fn evaluators_agree_with_the_naive_reference_on_partitioned_s5_models(
        small in arb_s5_model(30),
        large in arb_s5_model(90),
        f in arb_formula(),
    ) {
        for m in [&small, &large] {
            let ext = m.extension(&f).unwrap();
            for w in m.worlds() {
                prop_assert_eq!(ext.contains(w), reference::holds(m, w, &f).unwrap());
            }
        }
    }

    #[test]
    fn general_evaluator_agrees_with_the_naive_reference_past_one_word(
        m in arb_model_between(65, 100),
        f in arb_formula(),
    ) {
        // Past 64 worlds the evaluator leaves the one-word fast path.
        let ext = m.extension(&f).unwrap();
        for w in m.worlds() {
            prop_assert_eq!(ext.contains(w), reference::holds(&m, w, &f).unwrap());
        }
    }

    #[test]
    fn contraction_preserves_truth(
        m in prop_oneof![arb_model(30), arb_model_varying(1, 30, 1)],
        f in arb_formula(),
    ) {
        let contracted = m.contract();
        prop_assert!(contracted.num_worlds() <= m.generated_submodel().num_worlds());
        // Bisimulation keeps every formula but distributed knowledge of larger groups.
        if DistributedGroups::of_formula(&f, AGENTS).is_empty() {
            prop_assert_eq!(m.satisfies(&f).unwrap(), contracted.satisfies(&f).unwrap());
        }
        prop_assert!(contracted.is_bisimilar(&m));
        // Contraction is idempotent and canonical.
        prop_assert_eq!(contracted.contract().num_worlds(), contracted.num_worlds());
        prop_assert_eq!(contracted.canonical(), m.canonical());
    }

    #[test]
    fn contraction_preserving_distributed_knowledge_preserves_truth(
        m in prop_oneof![arb_model(30), arb_model_varying(1, 30, 1)],
        f in arb_formula(),
    ) {
        let groups = DistributedGroups::of_formula(&f, AGENTS);
        let contracted = m.contract_preserving(&groups);
        prop_assert_eq!(m.satisfies(&f).unwrap(), contracted.satisfies(&f).unwrap());
        // Every world that matters, not only the designated ones: the contraction relates
        // each world of the generated submodel to its class.
        let generated = m.generated_submodel();
        let partition = preserving_bisimulation(&generated, &groups);
        let plain = maximal_bisimulation(&generated);
        let in_generated = generated.extension(&f).unwrap();
        let in_quotient = contracted.extension(&f).unwrap();
        for w in generated.worlds() {
            prop_assert_eq!(in_generated.contains(w), in_quotient.contains(WorldId::new(partition.class_of(w))));
            // The partition refines the maximal bisimulation.
            for v in generated.worlds() {
                if partition.class_of(w) == partition.class_of(v) {
                    prop_assert_eq!(plain.class_of(w), plain.class_of(v));
                }
            }
        }
        // Exact for every group: the joint successors of a class in the quotient are the
        // classes of the joint successors of its members.
        let all = every_group();
        let partition = preserving_bisimulation(&generated, &all);
        let quotient = m.contract_preserving(&all);
        for w in generated.worlds() {
            for g in all.iter() {
                let mut expected: Vec<usize> = generated
                    .joint_successors(g, w)
                    .iter()
                    .map(|&v| partition.class_of(v))
                    .collect();
                expected.sort_unstable();
                expected.dedup();
                let class = WorldId::new(partition.class_of(w));
                let found: Vec<usize> =
                    quotient.joint_successors(g, class).iter().map(|v| v.index()).collect();
                prop_assert_eq!(found, expected);
            }
        }
        // Contracting again merges nothing more.
        prop_assert_eq!(quotient.contract_preserving(&all).num_worlds(), quotient.num_worlds());
        // With no group it is plain contraction.
        prop_assert_eq!(m.canonical_preserving(&DistributedGroups::new()), m.canonical());
    }

    #[test]
    fn announcing_true_is_the_identity_up_to_bisimulation(m in arb_model(30)) {
        let action = public_announcement("top", vocab(), Formula::True).unwrap();
        let after = m.update(&action).unwrap().expect("⊤ is always announceable");
        prop_assert!(after.model.is_bisimilar(&m));
        prop_assert_eq!(after.model.canonical().hash_value(), m.canonical().hash_value());
    }

    #[test]
    fn public_and_semi_private_updates_keep_s5(
        m in arb_s5_model(20),
        announced in arb_formula(),
        sensing in arb_semi_private(ActionKind::Sensing),
        telling in arb_semi_private(ActionKind::Announcement),
    ) {
        prop_assert!(m.is_s5());
        let public = public_announcement("pub", vocab(), announced).unwrap();
        for action in [&public, &sensing, &telling] {
            if let Some(update) = m.update(action).unwrap() {
                prop_assert!(update.model.is_s5(), "{} broke S5", action.name());
                for outcome in update.outcomes() {
                    prop_assert!(outcome.model.is_s5());
                    prop_assert!(outcome.model.vacuity_audit().is_empty());
                }
            }
        }
    }

    #[test]
    fn product_update_of_class_stored_relations_equals_the_plain_one(
        (by_classes, by_edges) in arb_s5_pair(40, ATOMS),
        announced in arb_formula(),
        sensing in arb_semi_private(ActionKind::Sensing),
    ) {
        // Relations stored by classes take the linear path of product update; the same
        // relations given by edges take the general one. Both must give the same model.
        let public = public_announcement("pub", vocab(), announced).unwrap();
        for action in [&public, &sensing] {
            let fast = by_classes.update(action).unwrap();
            let plain = by_edges.update(action).unwrap();
            prop_assert_eq!(fast.is_some(), plain.is_some());
            let (Some(fast), Some(plain)) = (fast, plain) else { continue };
            // The same pairs, related alike; the fast path numbers them in another order.
            prop_assert!(same_update_up_to_order(&fast, &plain));
            for a in fast.model.vocab().agents() {
                prop_assert!(fast.model.relation(a).classes().is_some());
            }
            prop_assert_eq!(fast.model.canonical().model().num_worlds(), plain.model.canonical().model().num_worlds());
        }
    }

    #[test]
    fn relations_stored_by_classes_evaluate_as_their_edges(
        (by_classes, by_edges) in prop_oneof![
            arb_s5_pair(40, 1),
            arb_s5_pair(100, 3).prop_filter("past one word", |(m, _)| m.num_worlds() > 64),
        ],
        f in arb_formula(),
    ) {
        // Every agent's relation of `by_classes` is stored by classes, so the evaluators'
        // shortcuts for them (boxes, whether, distributed knowledge by joint classes, common
        // knowledge by components) all run, on one word and past it.
        prop_assert_eq!(by_classes.extension(&f).unwrap(), by_edges.extension(&f).unwrap());
        // Random formulas rarely hold across whole classes; a formula false at one world in
        // eight makes common knowledge turn on which worlds the group's classes join.
        let rare = Formula::not(Formula::and((0..ATOMS).map(|p| Formula::atom(AtomId::new(p)))));
        for g in [Group::All, Group::of([AgentId::new(0), AgentId::new(2)])] {
            for modal in [Formula::common(g.clone(), rare.clone()), Formula::distributed(g, rare.clone())] {
                prop_assert_eq!(by_classes.extension(&modal).unwrap(), by_edges.extension(&modal).unwrap());
            }
        }
    }

    #[test]
    fn contraction_of_class_stored_relations_equals_the_plain_one(
        (by_classes, by_edges) in arb_s5_pair(40, 1),
    ) {
        // One atom only, so that bisimilar worlds in different classes are common.
        let fast = by_classes.contract();
        let plain = by_edges.contract();
        prop_assert_eq!(fast.num_worlds(), plain.num_worlds());
        for a in fast.vocab().agents() {
            prop_assert!(fast.relation(a).classes().is_some());
            for w in fast.worlds() {
                prop_assert_eq!(fast.successors(a, w), plain.successors(a, w));
            }
        }
        prop_assert!(fast.is_bisimilar(&plain));
    }

    #[test]
    fn distributed_knowledge_of_one_agent_is_knowledge(m in arb_model(30), f in arb_formula(), a in arb_agent()) {
        let d = m.extension(&Formula::distributed(Group::of([a]), f.clone())).unwrap();
        let k = m.extension(&Formula::knows(a, f)).unwrap();
        prop_assert_eq!(d, k);
    }

    #[test]
    fn common_implies_everybody_implies_each(m in arb_model(30), f in arb_formula(), g in arb_group()) {
        let c = m.extension(&Formula::common(g.clone(), f.clone())).unwrap();
        let e = m.extension(&Formula::everybody(g.clone(), f.clone())).unwrap();
        prop_assert!(c.is_subset(&e));
        for a in g.members(AGENTS) {
            let k = m.extension(&Formula::knows(a, f.clone())).unwrap();
            prop_assert!(e.is_subset(&k));
        }
    }

    #[test]
    fn strict_truth_implies_truth_and_equals_it_on_serial_models(
        m in arb_model(30), s5 in arb_s5_model(20), f in arb_formula()
    ) {
        let strict = m.strict_extension(&f).unwrap();
        prop_assert!(strict.is_subset(&m.extension(&f).unwrap()));
        // Where every relation is serial nothing can hold vacuously.
        prop_assert_eq!(s5.strict_extension(&f).unwrap(), s5.extension(&f).unwrap());
        // Where every relation is reflexive, knowledge is factive: nothing is vacuous or false.
        // (Seriality alone would not do: D_G can be vacuous over serial relations whose
        // intersection is empty.)
        if m.vocab().agents().all(|a| m.frame_properties(a).reflexive) {
            prop_assert!(m.vacuous_extension(&f).unwrap().is_empty());
            prop_assert_eq!(m.strict_extension(&f).unwrap(), m.extension(&f).unwrap());
        }
    }

    #[test]
    fn guarded_evaluations_agree_with_the_naive_reference(
        m in prop_oneof![arb_model(30), arb_s5_model(30)],
        f in arb_formula(),
    ) {
        // Both guarded evaluators (on sets, and on words through a prepared model) against the
        // definition read world by world.
        for guard in [Guard::Serial, Guard::Truthful] {
            let ext = m.guarded_extension(&f, guard).unwrap();
            for w in m.worlds() {
                prop_assert_eq!(
                    ext.contains(w),
                    reference::holds_guarded(&m, w, &f, guard).unwrap(),
                    "{:?} at world {}: {}", guard, w, f.display(m.vocab())
                );
            }
        }
        let on_words = m.prepare().strict_extension(&f).unwrap();
        for w in m.worlds() {
            prop_assert_eq!(on_words.contains(w), reference::holds_guarded(&m, w, &f, Guard::Truthful).unwrap());
        }
    }

    #[test]
    fn strict_failure_is_blamed_on_knowledge_that_fails_its_guard(m in arb_model(12), f in arb_formula()) {
        let plain = m.extension(&f).unwrap();
        let strict = m.strict_extension(&f).unwrap();
        let blamed = m.unfounded_knowledge(&f, &del_core::WorldSet::full(m.num_worlds())).unwrap();
        if plain.iter().any(|w| !strict.contains(w)) {
            prop_assert!(!blamed.is_empty(), "{}", f.display(m.vocab()));
        } else {
            prop_assert!(blamed.is_empty());
        }
        for b in &blamed {
            // Each blamed modality holds plainly where it is blamed, and fails its guard there.
            let holds = m.extension(&b.subformula).unwrap();
            for &w in &b.worlds {
                match b.kind {
                    del_core::Unfoundedness::Vacuous => {
                        let empty = match &b.subformula {
                            Formula::Distributed(..) => m.joint_successors(&b.agents, w).is_empty(),
                            _ => b.agents.iter().all(|&a| m.successors(a, w).is_empty()),
                        };
                        prop_assert!(empty, "{} at {}", b.subformula.display(m.vocab()), w);
                    }
                    del_core::Unfoundedness::False => {
                        prop_assert!(holds.contains(w));
                        let content = b.subformula.children()[0].clone();
                        prop_assert!(!m.extension(&content).unwrap().contains(w));
                    }
                }
            }
        }
    }

    #[test]
    fn printing_then_parsing_is_the_identity(f in arb_formula()) {
        let v = vocab();
        let actions: Vec<Arc<EventModel>> = f
            .subformulas()
            .into_iter()
            .filter_map(|s| match s {
                Formula::After { action, .. } => Some(action.clone()),
                _ => None,
            })
            .collect();
        // Every random event model is called "ann"; parse against the first and compare the
        // printed forms, which name actions rather than hold them.
        let text = f.display(&v).to_string();
        let ctx = del_core::parse::ParseContext::new(&v).with_actions(&actions);
        let parsed = ctx.parse(&text).unwrap();
        prop_assert_eq!(parsed.display(&v).to_string(), text);
        if actions.len() <= 1 {
            prop_assert_eq!(parsed, f);
        }
    }
}

proptest! {
    // Some under-approximations go wrong only on rare shapes (a modality under Kw, say), so
    // this law gets many small cases.
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn guarded_truth_needs_the_seriality_it_is_said_to_demand(
        m in arb_model(8),
        f in arb_formula(),
        truthful in any::<bool>(),
    ) {
        let guard = if truthful { Guard::Truthful } else { Guard::Serial };
        let demanded = del_core::frames::seriality_demanded(&f, guard, AGENTS);
        for w in m.guarded_extension(&f, guard).unwrap().iter() {
            for &a in &demanded {
                prop_assert!(!m.successors(a, w).is_empty(), "{a} at {w}");
            }
        }
    }
}
