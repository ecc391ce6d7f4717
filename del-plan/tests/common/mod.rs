//! Helpers the integration tests share: where the files are, how to ground a corpus problem,
//! and how to run `delkit`.

#![allow(dead_code)] // Each test file uses the helpers it needs.

pub mod random_task;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A file of the shared EPDDL corpus.
pub fn corpus(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/epddl")
        .join(file)
}

/// A file of the pass-through example's EPDDL.
pub fn pass_through(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/pass-through/epddl")
        .join(file)
}

/// The Active Muddy Child problem (the corpus's domain) with `children` children, child `i`
/// (from 1) muddy when `muddy(i)`: 2^children - 1 initial worlds, one `ask` per child, and
/// every expansion a product update of the whole model. Its goal is Kw Child1 (muddy Child1).
pub fn muddy_child_problem(children: usize, muddy: impl Fn(usize) -> bool) -> String {
    let agents: Vec<String> = (1..=children).map(|i| format!("Child{i}")).collect();
    let literals: String = (1..=children)
        .map(|i| {
            if muddy(i) {
                format!("(muddy Child{i}) ")
            } else {
                format!("(not (muddy Child{i})) ")
            }
        })
        .collect();
    format!(
        "(define (problem amc-{children}) (:domain active-muddy-child)
            (:requirements :equality :list-comprehensions :finitary-S5-theories :modal-goals)
            (:agents {})
            (:init (:and {literals}
                ([C. All] (exists (?i - agent) (muddy ?i)))
                (:forall (?i ?j - agent | (/= ?i ?j)) ([C. All] ([Kw. ?i] (muddy ?j))))))
            (:goal ([Kw. Child1] (muddy Child1))))",
        agents.join(" ")
    )
}

/// The number of action nodes of `policy`'s tree (a node shared by several branches counted
/// once per branch): the size AO* minimises.
pub fn tree_size(policy: &del_plan::policy::Policy) -> usize {
    fn below(policy: &del_plan::policy::Policy, node: Option<usize>) -> usize {
        node.map_or(0, |id| {
            1 + policy.nodes[id]
                .branches
                .iter()
                .map(|b| below(policy, b.next))
                .sum::<usize>()
        })
    }
    below(policy, policy.root)
}

/// Runs `delkit` with `args`.
pub fn delkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_delkit"))
        .args(args)
        .output()
        .expect("delkit runs")
}

/// The grounded task of a corpus domain and problem (paths under `domains/`), with the
/// corpus's `intermediate` library as plank was run.
pub fn ground_corpus(domain: &str, problem: &str) -> del_plan::ground_task::GroundTask {
    use del_plan::epddl::{ground::ground, load_task, SourceMap};
    let mut sources = SourceMap::new();
    let d = sources.load(corpus(&format!("domains/{domain}"))).unwrap();
    let p = sources.load(corpus(&format!("domains/{problem}"))).unwrap();
    let l = sources
        .load(corpus("libraries/intermediate.epddl"))
        .unwrap();
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[l]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diagnostics:?}"));
    ground(&loaded)
        .unwrap_or_else(|e| panic!("{}", e.display(&sources)))
        .into()
}

/// Writes a domain with one binary predicate and a problem over `objects` objects whose
/// initial state fixes every atom false (`objects²` ground atoms and `objects` actions, cheap to
/// ground, with a `ground --json` output far larger than a pipe's buffer) into `dir`; returns
/// the domain's and the problem's paths.
pub fn write_wide_task(dir: &Path, objects: usize) -> (PathBuf, PathBuf) {
    let domain = dir.join("wide.epddl");
    let problem = dir.join("wide-1.epddl");
    std::fs::write(
        &domain,
        "(define (domain wide)
            (:requirements :partial-observability :ontic-actions)
            (:action-type-libraries basic)
            (:predicates (at ?x ?y - object))
            (:event e-put :parameters (?x - object) :effects (at ?x ?x))
            (:action put :parameters (?x - object)
                :action-type (public-ontic (e-put ?x)) :observability-conditions (default Fully)))",
    )
    .unwrap();
    let names: Vec<String> = (0..objects).map(|k| format!("o{k}")).collect();
    std::fs::write(
        &problem,
        format!(
            "(define (problem wide-1) (:domain wide)
                (:requirements :finitary-S5-theories :list-comprehensions)
                (:objects {}) (:agents A)
                (:init (:forall (?x ?y - object) ([C. All] (not (at ?x ?y)))))
                (:goal (at o0 o0)))",
            names.join(" ")
        ),
    )
    .unwrap();
    (domain, problem)
}
