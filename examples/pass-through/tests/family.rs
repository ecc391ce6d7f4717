//! `delkit generate pass-through` writes the scaled family as EPDDL text; here that text is
//! grounded and compared with the domain the API builds (`Shape::scaled`): the same atoms,
//! the same actions in the same order with the same events and preconditions, a bisimilar
//! initial state; the single-world problems plan to one crossing; the domain text is the
//! example's own file.

// The generator is the `delkit` binary's module; it depends on the standard library alone, so
// it is compiled here as it is there.
#[allow(dead_code)]
#[path = "../../../del-plan/src/bin/delkit/generate/pass_through.rs"]
mod generator;

use del_plan::ground_task::GroundTask;
use del_plan::search::{relaxed_dead_end, Outcome, Planner, PlannerConfig, Semantics};
use del_plan::{load, Source};
use generator::Family;
use pass_through::domain::{Exchange, PassThrough, Shape};
use std::path::Path;

mod common;
use common::events::events;

fn ground(family: &Family) -> GroundTask {
    load(
        Source::text("domain.epddl", family.domain()),
        Source::text("problem.epddl", family.problem()),
        &[],
    )
    .unwrap_or_else(|e| panic!("{}: {e}", family.problem_name()))
}

fn atom_names(v: &del_core::Vocabulary) -> Vec<String> {
    v.atoms().map(|p| v.atom_name(p).to_string()).collect()
}

#[test]
fn scaled_problems_ground_as_the_api_builds_them() {
    for (bays, scouts, carriers, exchange) in [
        (3, 2, 1, Exchange::SemiPrivate),
        (4, 3, 1, Exchange::SemiPrivate),
        (5, 4, 2, Exchange::SemiPrivate),
        (6, 4, 1, Exchange::SemiPrivate),
        (6, 5, 1, Exchange::SemiPrivate),
        (8, 7, 1, Exchange::SemiPrivate),
        (4, 2, 1, Exchange::Private),
        (2, 1, 3, Exchange::SemiPrivate),
    ] {
        let private = exchange == Exchange::Private;
        let family = Family::new(bays, scouts, carriers, private, None).unwrap();
        let text = ground(&family);
        let api = PassThrough::with_shape(exchange, &Shape::scaled(bays, scouts, carriers));
        let agents = scouts + carriers;
        let case = family.problem_name();
        // The counts first (atoms: open per bay, covers per agent and bay, hauls per agent,
        // delivered; actions: survey and cross per agent and bay, two shares per pair and bay).
        assert_eq!(
            (text.vocab.num_atoms(), text.actions.len()),
            (
                bays + agents * bays + agents + 1,
                2 * agents * bays + 2 * agents * agents * bays
            ),
            "{case}"
        );
        assert_eq!(text.actions.len(), api.actions().len(), "{case}");
        assert_eq!(text.initial.num_worlds(), bays, "{case}");
        assert_eq!(atom_names(&text.vocab), atom_names(api.vocab()), "{case}");
        assert!(text.initial.is_bisimilar(api.initial()), "{case}");
        for (mine, theirs) in api.actions().iter().zip(&text.actions) {
            assert_eq!(mine.name(), theirs.name(), "{case}");
            assert_eq!(
                events(mine, api.vocab()),
                events(theirs, &text.vocab),
                "{case}: {}",
                mine.name()
            );
        }
    }
}

#[test]
fn single_world_problems_plan_one_crossing() {
    for k in 1..=5 {
        let family = Family::new(5, 3, 1, false, Some(k)).unwrap();
        let task = ground(&family);
        assert_eq!(task.initial.num_worlds(), 1);
        let (outcome, _) = Planner::new(&task, PlannerConfig::new()).bfs().unwrap();
        let plan = outcome.solved().expect("everybody knows which bay is open");
        assert_eq!(plan.names, vec![format!("cross_c1_t{k}")]);
    }
}

#[test]
fn the_generated_domain_is_the_examples_domain() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("epddl");
    for (private, file) in [(false, "domain.epddl"), (true, "domain-private.epddl")] {
        let family = Family::new(3, 2, 1, private, None).unwrap();
        assert_eq!(family.domain_file(), file);
        assert_eq!(
            family.domain(),
            std::fs::read_to_string(dir.join(file)).unwrap()
        );
    }
}

fn scaled(bays: usize, scouts: usize, carriers: usize) -> GroundTask {
    let domain = PassThrough::with_shape(
        Exchange::SemiPrivate,
        &Shape::scaled(bays, scouts, carriers),
    );
    domain.task("scaled")
}

#[test]
fn bays_no_scout_covers_are_refuted_before_any_search() {
    let refuted = |task: &GroundTask, conditional| {
        relaxed_dead_end(
            &task.initial,
            task.actions.iter().map(|a| &**a),
            &task.goal,
            Semantics::Strict,
            conditional,
        )
    };
    // Two uncovered bays: their worlds are never told apart, and the carrier can cross
    // neither on true knowledge.
    let task = scaled(6, 4, 1);
    let proof = refuted(&task, true).expect("(6,4,1) has two uncovered bays");
    assert_eq!(proof.companions.len(), 2);
    let (outcome, stats) = Planner::new(&task, PlannerConfig::new()).aostar().unwrap();
    assert_eq!((outcome, stats.expansions), (Outcome::Unsolvable, 0));
    // The search without the relaxation agrees where it can finish.
    let small = scaled(4, 2, 1);
    assert!(refuted(&small, true).is_some());
    let off = PlannerConfig::new().with_relaxation(false);
    let (outcome, stats) = Planner::new(&small, off).aostar().unwrap();
    assert_eq!(outcome, Outcome::Unsolvable);
    assert!(stats.expansions > 0);
    // One uncovered bay is known by elimination: nothing is refuted.
    assert_eq!(refuted(&scaled(5, 4, 1), true), None);
    assert_eq!(refuted(&scaled(3, 2, 1), true), None);
}
