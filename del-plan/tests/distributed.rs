//! Planning with distributed knowledge: the planners' states are contracted so that D_G of
//! the task's groups survives, which plain bisimulation contraction does not guarantee.

use del_core::{
    Event, EventModelBuilder, Formula, Group, KripkeModel, ModelBuilder, Observability, Vocabulary,
};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use std::sync::Arc;

/// Two worlds with equal valuations, bisimilar, where at the designated world w1 agent a
/// considers only w0 possible and agent b only w1: their distributed knowledge there is
/// inconsistent (D_{a,b} ⊥ holds), while at w0 it is not. Plain contraction merges the two
/// worlds and makes D_{a,b} ⊥ false.
fn split_minds() -> KripkeModel {
    let vocab = Arc::new(Vocabulary::with_names(["a", "b"], ["done"]).unwrap());
    let (a, b) = (vocab.agent("a").unwrap(), vocab.agent("b").unwrap());
    let mut m = ModelBuilder::new(vocab);
    let (w0, w1) = (m.add_world([]), m.add_world([]));
    for (agent, from, to) in [(a, w0, w0), (b, w0, w0), (a, w1, w0), (b, w1, w1)] {
        m.add_edge(agent, from, to);
    }
    m.designate(w1);
    m.build().unwrap()
}

fn inconsistent() -> Formula {
    Formula::distributed(Group::All, Formula::False)
}

/// One public action, `finish`, applicable where the agents' distributed knowledge is
/// inconsistent, that makes `done` true; the goal is `done` with that knowledge kept.
fn task() -> GroundTask {
    let initial = split_minds();
    let vocab = initial.vocab().clone();
    let done = vocab.atom("done", &[]).unwrap();
    let mut action = EventModelBuilder::new("finish", vocab.clone());
    let e = action.add_event(Event::new("e", inconsistent(), vec![(done, Formula::True)]));
    let frame = action.add_frame("public", [(e, e)]);
    action.observe_default(&Observability::Fixed(frame));
    action.designate(e);
    let action = Arc::new(action.build().unwrap());
    let goal = Formula::and(vec![Formula::atom(done), inconsistent()]);
    GroundTask::new("split-minds", "p1", initial, vec![action], goal)
}

#[test]
fn the_distributed_knowledge_of_the_initial_state_is_kept() {
    let task = task();
    assert!(task.initial.satisfies(&inconsistent()).unwrap());
    // The contraction plain bisimulation would give loses it: this is what the task tests.
    assert!(!task.initial.contract().satisfies(&inconsistent()).unwrap());
}

#[test]
fn lenient_planners_use_the_distributed_knowledge_the_task_has() {
    let task = task();
    let config = PlannerConfig::new().with_semantics(Semantics::Lenient);
    let planner = Planner::new(&task, config);
    let (bfs, _) = planner.bfs().unwrap();
    assert_eq!(bfs.solved().expect("a plan").names, ["finish"]);
    let (astar, _) = planner.astar().unwrap();
    assert_eq!(astar.solved().expect("a plan").names, ["finish"]);
    let (aostar, _) = planner.aostar().unwrap();
    assert_eq!(aostar.solved().expect("a policy").depth(), 1);
}

#[test]
fn strict_planners_refuse_distributed_knowledge_that_holds_only_vacuously() {
    // At w1 the agents together consider no world possible: strictly, D_{a,b} ⊥ is vacuous.
    let task = task();
    let config = PlannerConfig::new().with_semantics(Semantics::Strict);
    let planner = Planner::new(&task, config);
    let (bfs, _) = planner.bfs().unwrap();
    assert!(matches!(bfs, Outcome::Unsolvable), "{bfs:?}");
    let (aostar, _) = planner.aostar().unwrap();
    assert!(matches!(aostar, Outcome::Unsolvable), "{aostar:?}");
}
