//! The EPDDL text of the pass-through domain grounds into the report's 16 atoms and 72 ground
//! actions, its initial state is the one the API builds (bisimilar, same designated worlds),
//! every ground action has the same events and preconditions as the API's, and AO* on it
//! returns the same policy.

use del_plan::epddl::ground::{ground, Grounding};
use del_plan::epddl::{load_task, SourceMap};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Planner, PlannerConfig, Semantics};
use pass_through::domain::{Exchange, PassThrough};
use std::path::Path;

mod common;
use common::events::events;

fn ground_files(domain: &str, problem: &str) -> Grounding {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("epddl");
    let mut sources = SourceMap::new();
    let d = sources.load(dir.join(domain)).unwrap();
    let p = sources.load(dir.join(problem)).unwrap();
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[]);
    if let Some(diagnostic) = diagnostics.first() {
        panic!("{}", diagnostic.display(&sources));
    }
    ground(&loaded.unwrap()).unwrap_or_else(|e| panic!("{}", e.display(&sources)))
}

fn same_as_api(g: &Grounding, exchange: Exchange) {
    let api = PassThrough::new(exchange);
    let atoms = g.vocab.num_atoms();
    assert_eq!((atoms, g.actions.len()), (16, 72));
    // The grounder interns the same atoms in the same order as the API, so the two initial
    // states can be compared directly.
    let names = |v: &del_core::Vocabulary| {
        v.atoms()
            .map(|p| v.atom_name(p).to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&g.vocab), names(api.vocab()));
    assert!(g.initial.is_bisimilar(api.initial()));
    for action in api.actions() {
        let ground = g
            .actions
            .iter()
            .find(|a| a.name() == action.name())
            .unwrap_or_else(|| panic!("{} is not grounded", action.name()));
        let (mine, theirs) = (events(action, api.vocab()), events(ground, &g.vocab));
        assert_eq!(mine, theirs, "{}", action.name());
    }
}

#[test]
fn semi_private_domain_grounds_like_the_report() {
    same_as_api(
        &ground_files("domain.epddl", "problem.epddl"),
        Exchange::SemiPrivate,
    );
}

#[test]
fn private_domain_grounds_like_the_report() {
    same_as_api(
        &ground_files("domain-private.epddl", "problem-private.epddl"),
        Exchange::Private,
    );
}

#[test]
fn single_open_bay_problems_have_one_world_and_a_short_plan() {
    for k in 1..=3 {
        let g = ground_files("domain.epddl", &format!("problem-open-t{k}.epddl"));
        assert_eq!(g.initial.num_worlds(), 1);
        let task: GroundTask = g.into();
        let (outcome, _) = Planner::new(&task, PlannerConfig::new()).bfs().unwrap();
        let plan = outcome.solved().expect("everybody knows which bay is open");
        assert_eq!(plan.names, vec![format!("cross_carrier_t{k}")]);
    }
}

#[test]
fn aostar_on_the_epddl_text_returns_the_apis_policy() {
    for (files, exchange, semantics) in [
        (
            ("domain.epddl", "problem.epddl"),
            Exchange::SemiPrivate,
            Semantics::Strict,
        ),
        (
            ("domain-private.epddl", "problem-private.epddl"),
            Exchange::Private,
            Semantics::Lenient,
        ),
        (
            ("domain-private.epddl", "problem-private.epddl"),
            Exchange::Private,
            Semantics::Strict,
        ),
    ] {
        let task: GroundTask = ground_files(files.0, files.1).into();
        let api = PassThrough::new(exchange);
        let api_task = GroundTask::new(
            "api",
            "api",
            api.initial().clone(),
            api.actions().to_vec(),
            api.goal(),
        );
        let config = PlannerConfig::new().with_semantics(semantics);
        let from_text = Planner::new(&task, config)
            .aostar()
            .unwrap()
            .0
            .solved()
            .unwrap();
        let from_api = Planner::new(&api_task, config)
            .aostar()
            .unwrap()
            .0
            .solved()
            .unwrap();
        assert_eq!(from_text, from_api, "{files:?} {semantics:?}");
    }
}
