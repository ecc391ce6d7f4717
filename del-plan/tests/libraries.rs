//! Built-in and user action-type libraries: a domain naming a built-in library needs no file,
//! a user library adds action types or replaces a built-in library of the same name; and
//! agent groups and distributed knowledge reach the ground formulas.

use del_core::{Formula, Group};
use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, Diagnostic, DiagnosticKind, LoadedTask, SourceMap};

const DOMAIN: &str = "(define (domain d)
  (:requirements :partial-observability :ontic-actions :knowing-whether :modal-preconditions)
  (:action-type-libraries basic)
  (:predicates (p))
  (:event e :effects (p))
  (:action a :action-type (public-ontic (e)) :observability-conditions (default Fully)))";

const PROBLEM: &str = "(define (problem q) (:domain d)
  (:requirements :finitary-S5-theories :agent-groups :modal-goals :distributed-knowledge)
  (:agents A B C)
  (:agent-groups (scouts (A B)))
  (:init (:and (p) ([C. All] ([Kw. A] (p)))))
  (:goal (and ([C. scouts] (p)) ([scouts] (p)) ([D. (B C)] (p)))))";

fn load(domain: &str, problem: &str, libraries: &[&str]) -> (Option<LoadedTask>, Vec<Diagnostic>) {
    let mut sources = SourceMap::new();
    let d = sources.add("d.epddl", domain);
    let p = sources.add("p.epddl", problem);
    let libs: Vec<_> = libraries
        .iter()
        .enumerate()
        .map(|(i, text)| sources.add(format!("lib{i}.epddl"), *text))
        .collect();
    load_task(&mut sources, d, Some(p), &libs)
}

#[test]
fn a_built_in_library_needs_no_file() {
    let (loaded, diagnostics) = load(DOMAIN, PROBLEM, &[]);
    assert!(diagnostics.is_empty(), "{diagnostics:#?}");
    let loaded = loaded.unwrap();
    assert_eq!(loaded.task.libraries.len(), 1);
    assert!(loaded.task.libraries[0].name.as_ref().unwrap().text == "basic");
}

#[test]
fn a_user_library_of_the_same_name_replaces_the_built_in_one() {
    let mine = "(define (action-type-library basic)
      (:action-type public-ontic-2 :events (?e) :observability-types (Fully)
        :relations (Fully (?e ?e)) :designated (?e)))";
    let (_, diagnostics) = load(DOMAIN, PROBLEM, &[mine]);
    let errors: Vec<_> = diagnostics.iter().filter(|d| d.is_error()).collect();
    assert_eq!(errors.len(), 1, "{diagnostics:#?}");
    assert_eq!(errors[0].kind(), DiagnosticKind::UndeclaredActionType);
    assert_eq!(errors[0].line_col(), (6, 28));
}

#[test]
fn a_user_library_adds_action_types() {
    let extra = "(define (action-type-library extra)
      (:requirements :partial-observability)
      (:action-type lonely-ontic :events (?e) :observability-types (Fully)
        :relations (Fully (?e ?e)) :designated (?e)))";
    let domain = DOMAIN.replace("(public-ontic (e))", "(lonely-ontic (e))");
    let (loaded, diagnostics) = load(&domain, PROBLEM, &[extra]);
    assert!(diagnostics.is_empty(), "{diagnostics:#?}");
    let g = ground(&loaded.unwrap()).unwrap();
    assert_eq!(g.actions.len(), 1);
    assert_eq!(g.actions[0].frames()[0].name(), "Fully");
}

#[test]
fn agent_groups_and_distributed_knowledge_are_grounded() {
    let (loaded, diagnostics) = load(DOMAIN, PROBLEM, &[]);
    assert!(diagnostics.is_empty(), "{diagnostics:#?}");
    let g = ground(&loaded.unwrap()).unwrap();
    let [a, b, c] = ["A", "B", "C"].map(|n| g.vocab.agent(n).unwrap());
    let p = Formula::atom(g.vocab.atom("p", &[]).unwrap());
    let expected = Formula::and([
        Formula::common(Group::of([a, b]), p.clone()),
        Formula::everybody(Group::of([a, b]), p.clone()),
        Formula::distributed(Group::of([b, c]), p),
    ]);
    assert_eq!(g.goal, expected);
    // [C. All] [Kw. A] p: A's relation splits the two worlds (p and not p); B and C do not.
    assert_eq!(g.initial.num_worlds(), 2);
    assert_eq!(g.initial.relation(a).num_edges(), 2);
    assert_eq!(g.initial.relation(b).num_edges(), 4);
}

#[test]
fn a_group_member_that_is_not_an_agent_is_an_error() {
    let problem = PROBLEM.replace("(scouts (A B))", "(scouts (A q))");
    let (_, diagnostics) = load(DOMAIN, &problem, &[]);
    let error = diagnostics.iter().find(|d| d.is_error()).unwrap();
    assert_eq!(error.kind(), DiagnosticKind::UndeclaredEntity);
    assert_eq!(error.line_col(), (4, 29));
}
