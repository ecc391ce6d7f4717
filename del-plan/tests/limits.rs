//! Hard limits and caps: a node, time or memory limit stops a search inside an expansion, a
//! small bounded number of states past it, whatever a state costs to expand; grounding counts
//! in the time limit; a task over a cap is refused before it is built, with a diagnostic that
//! names the cap and the flag that raises it. No assertion here is about time: each is about
//! states, statuses or messages.

use del_plan::epddl::ground::{ground_with, Cap, GroundConfig};
use del_plan::epddl::{load_task, DiagnosticKind, SourceMap};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig, StopReason, Strategy};
use serde_json::Value;
use std::path::Path;
use std::process::Output;

mod common;
use common::{corpus, delkit};

const AMC_DOMAIN: &str = "domains/Active-Muddy-Child/amc.epddl";

/// Active Muddy Child with `children` children, the first three muddy, as the corpus's
/// problem_1 is for five: 2^children - 1 initial worlds, one `ask` per child, and every
/// expansion a product update of the whole model.
fn muddy_children(children: usize) -> String {
    common::muddy_child_problem(children, |i| i <= 3)
}

fn ground_text(
    domain: &Path,
    problem: &str,
    config: GroundConfig,
) -> Result<GroundTask, del_plan::epddl::Diagnostic> {
    let mut sources = SourceMap::new();
    let d = sources.load(domain).unwrap();
    let p = sources.add("problem.epddl", problem);
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diagnostics:?}"));
    ground_with(&loaded, config).map(Into::into)
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn json(output: &Output) -> Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {} / {}",
            String::from_utf8_lossy(&output.stdout),
            stderr(output)
        )
    })
}

#[test]
fn a_node_limit_stops_inside_the_first_expansion_of_a_costly_task() {
    // Ten children: the first expansion alone makes ten successors of 1 023 worlds each.
    // Checked between expansions only, a node limit of 3 let all ten be built (11 states);
    // checked as successors are built, the search stops at the first one past the limit.
    let task = ground_text(
        &corpus(AMC_DOMAIN),
        &muddy_children(10),
        GroundConfig::new(),
    )
    .unwrap();
    for strategy in [
        Strategy::Aostar,
        Strategy::Bfs,
        Strategy::Astar,
        Strategy::Greedy,
    ] {
        let (outcome, stats) = Planner::new(&task, PlannerConfig::new().with_node_limit(3))
            .policy(strategy)
            .unwrap();
        assert_eq!(
            outcome,
            Outcome::Stopped(StopReason::NodeLimit(3)),
            "{strategy:?}"
        );
        // One state past the limit: the successor of the one action that passed it (an
        // `ask` has one outcome here).
        assert!(stats.states <= 4, "{strategy:?}: {stats:?}");
        assert_eq!(stats.expansions, 1, "{strategy:?}: {stats:?}");
    }
}

#[test]
fn a_memory_limit_stops_cleanly_with_the_stored_states_bytes() {
    let task = ground_text(
        &corpus(AMC_DOMAIN),
        &muddy_children(10),
        GroundConfig::new(),
    )
    .unwrap();
    // A state of 1 023 worlds and ten agents takes tens of kilobytes; 64 KiB holds about two.
    let limit = 64 << 10;
    for strategy in [Strategy::Aostar, Strategy::Bfs] {
        let (outcome, stats) = Planner::new(&task, PlannerConfig::new().with_memory_limit(limit))
            .policy(strategy)
            .unwrap();
        assert_eq!(
            outcome,
            Outcome::Stopped(StopReason::MemoryLimit(limit)),
            "{strategy:?}"
        );
        assert!(stats.states <= 4, "{strategy:?}: {stats:?}");
    }
    // Without the limit the same search goes on past those states.
    let (_, stats) = Planner::new(&task, PlannerConfig::new().with_node_limit(20))
        .bfs()
        .unwrap();
    assert!(stats.states > 4, "{stats:?}");
}

#[test]
fn the_cli_names_the_limit_that_stopped_it() {
    let dir = tempfile::tempdir().unwrap();
    let problem = dir.path().join("amc-10.epddl");
    std::fs::write(&problem, muddy_children(10)).unwrap();
    let domain = corpus(AMC_DOMAIN);
    let (d, p) = (domain.to_str().unwrap(), problem.to_str().unwrap());
    for (flag, value, limit) in [
        ("--node-limit", "3", "nodes"),
        ("--memory-limit", "64K", "memory"),
    ] {
        let out = delkit(&["plan", "-d", d, "-p", p, flag, value, "--json"]);
        assert_eq!(out.status.code(), Some(3), "{flag}: {}", stderr(&out));
        let v = json(&out);
        assert_eq!(v["status"], "stopped", "{flag}");
        assert_eq!(v["limit"], limit, "{flag}");
        assert!(v["stats"]["states"].as_u64().unwrap() <= 4, "{flag}: {v}");
    }
    let out = delkit(&["plan", "-d", d, "-p", p, "--memory-limit", "lots"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("not a byte count"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn grounding_counts_in_the_time_limit() {
    // A time limit of zero has passed by the time grounding ends: the search never starts,
    // and the report says where the time went.
    let domain = corpus("domains/Coin-in-the-Box/cb.epddl");
    let problem = corpus("domains/Coin-in-the-Box/instances/problem_1.epddl");
    let library = corpus("libraries/intermediate.epddl");
    let out = delkit(&[
        "plan",
        "-d",
        domain.to_str().unwrap(),
        "-p",
        problem.to_str().unwrap(),
        "-l",
        library.to_str().unwrap(),
        "--time-limit",
        "0",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["status"], "stopped");
    assert_eq!(v["limit"], "time");
    assert!(
        v["reason"].as_str().unwrap().contains("while grounding"),
        "{v}"
    );
    // In the library, a deadline already passed stops grounding with its own kind.
    let past = std::time::Instant::now();
    let error = ground_text(
        &corpus(AMC_DOMAIN),
        &muddy_children(5),
        GroundConfig::new().with_deadline(past),
    )
    .unwrap_err();
    assert_eq!(error.kind(), DiagnosticKind::DeadlinePassed);
}

#[test]
fn a_five_ary_predicate_over_forty_objects_is_refused_before_its_atoms_are_built() {
    let dir = tempfile::tempdir().unwrap();
    let domain = dir.path().join("five.epddl");
    std::fs::write(
        &domain,
        "(define (domain five)
            (:requirements :partial-observability :ontic-actions)
            (:action-type-libraries basic)
            (:predicates (r ?a ?b ?c ?d ?e - object))
            (:event e-put :parameters (?x - object) :effects (r ?x ?x ?x ?x ?x))
            (:action put :parameters (?x - object)
                :action-type (public-ontic (e-put ?x)) :observability-conditions (default Fully)))",
    )
    .unwrap();
    let objects: Vec<String> = (0..40).map(|k| format!("o{k}")).collect();
    let problem = format!(
        "(define (problem five-1) (:domain five) (:requirements :finitary-S5-theories)
            (:objects {}) (:agents A)
            (:init ([C. All] (not (r o0 o0 o0 o0 o0)))) (:goal (r o0 o0 o0 o0 o0)))",
        objects.join(" ")
    );
    // 40^5 = 102 400 000 ground atoms: counted, not built.
    let error = ground_text(&domain, &problem, GroundConfig::new()).unwrap_err();
    assert_eq!(error.kind(), DiagnosticKind::CapExceeded);
    assert!(error.message().contains("102400000"), "{}", error.message());
    assert!(
        error.message().contains("--max-atoms"),
        "{}",
        error.message()
    );
    let problem_file = dir.path().join("five-1.epddl");
    std::fs::write(&problem_file, &problem).unwrap();
    let out = delkit(&[
        "ground",
        "-d",
        domain.to_str().unwrap(),
        "-p",
        problem_file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(4));
    let message = stderr(&out);
    assert!(
        message.contains("five.epddl:4:") && message.contains("`r` alone has 102400000"),
        "{message}"
    );
    assert!(message.contains("--max-atoms N"), "{message}");
}

#[test]
fn a_cap_is_raised_by_its_flag_and_lowered_by_its_setter() {
    let dir = tempfile::tempdir().unwrap();
    let (domain, problem) = common::write_wide_task(dir.path(), 30);
    let (d, p) = (domain.to_str().unwrap(), problem.to_str().unwrap());
    // 900 atoms and 30 actions.
    for (flag, low, high, what) in [
        ("--max-atoms", "899", "900", "ground atoms"),
        ("--max-actions", "29", "30", "ground actions"),
    ] {
        let out = delkit(&["ground", "-d", d, "-p", p, flag, low]);
        assert_eq!(out.status.code(), Some(4), "{flag}");
        assert!(
            stderr(&out).contains(what) && stderr(&out).contains(flag),
            "{flag}: {}",
            stderr(&out)
        );
        let out = delkit(&["ground", "-d", d, "-p", p, flag, high]);
        assert_eq!(out.status.code(), Some(0), "{flag}: {}", stderr(&out));
    }
    // The same caps in the library.
    let text = std::fs::read_to_string(&problem).unwrap();
    for (config, cap) in [
        (GroundConfig::new().with_max_atoms(899), Cap::Atoms),
        (GroundConfig::new().with_max_actions(29), Cap::Actions),
        (GroundConfig::new().with_max_worlds(0), Cap::Worlds),
    ] {
        let error = ground_text(&domain, &text, config).unwrap_err();
        assert_eq!(error.kind(), DiagnosticKind::CapExceeded, "{cap:?}");
        assert!(error.message().contains(cap.flag()), "{}", error.message());
    }
    assert!(ground_text(&domain, &text, GroundConfig::new()).is_ok());
}

#[test]
fn an_explicit_model_of_a_hundred_thousand_worlds_with_a_total_relation_is_refused_cheaply() {
    let dir = tempfile::tempdir().unwrap();
    let domain = dir.path().join("one.epddl");
    std::fs::write(
        &domain,
        "(define (domain one)
            (:requirements :partial-observability :ontic-actions)
            (:action-type-libraries basic)
            (:predicates (p))
            (:event e-set :parameters () :effects (p))
            (:action set :parameters ()
                :action-type (public-ontic (e-set)) :observability-conditions (default Fully)))",
    )
    .unwrap();
    let worlds: Vec<String> = (0..100_000).map(|k| format!("w{k}")).collect();
    let problem = format!(
        "(define (problem many) (:domain one) (:requirements :lists :list-comprehensions)
            (:agents A)
            (:init :worlds ({}) :relations (A (:forall (?x ?y - world) (?x ?y)))
                   :labels (w0 (p)) :designated (w0))
            (:goal (p)))",
        worlds.join(" ")
    );
    // 10^10 edges: refused from the count of the quantifier, before one edge is built.
    let error = ground_text(&domain, &problem, GroundConfig::new()).unwrap_err();
    assert_eq!(error.kind(), DiagnosticKind::CapExceeded);
    assert!(
        error.message().contains("at least 10000000000 edges")
            && error.message().contains("--max-edges"),
        "{}",
        error.message()
    );
    // And the worlds themselves have a cap.
    let error = ground_text(
        &domain,
        &problem,
        GroundConfig::new().with_max_worlds(99_999),
    )
    .unwrap_err();
    assert!(
        error.message().contains("100000 worlds") && error.message().contains("--max-worlds"),
        "{}",
        error.message()
    );
}

#[test]
fn a_fifty_megabyte_file_of_parentheses_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.epddl");
    std::fs::write(&big, "(".repeat(50_000_000)).unwrap();
    let problem = corpus("domains/Coin-in-the-Box/instances/problem_1.epddl");
    let out = delkit(&[
        "parse",
        "-d",
        big.to_str().unwrap(),
        "-p",
        problem.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(
        message.contains("big.epddl")
            && message.contains("50000000 bytes")
            && message.contains("--max-input-bytes"),
        "{message}"
    );
    // A policy or ground JSON file is capped the same way.
    let out = delkit(&[
        "plan",
        "--ground-json",
        big.to_str().unwrap(),
        "--max-input-bytes",
        "1000",
    ]);
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).contains("over the cap of 1000 bytes"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn progress_goes_to_stderr_only_when_asked_or_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let problem = dir.path().join("amc-8.epddl");
    std::fs::write(&problem, muddy_children(8)).unwrap();
    let domain = corpus(AMC_DOMAIN);
    let (d, p) = (domain.to_str().unwrap(), problem.to_str().unwrap());
    // A dozen states of 255 worlds: long enough for reports a millisecond apart.
    let run = |extra: &[&str]| {
        let mut args = vec![
            "plan",
            "-d",
            d,
            "-p",
            p,
            "--strategy",
            "bfs",
            "--node-limit",
            "12",
        ];
        args.extend_from_slice(extra);
        delkit(&args)
    };
    let asked = run(&["--progress", "--progress-interval", "0.001"]);
    assert!(
        matches!(asked.status.code(), Some(0 | 3)),
        "{}",
        stderr(&asked)
    );
    let message = stderr(&asked);
    assert!(
        message.contains("bfs: ") && message.contains("expansions/s") && message.contains("depth"),
        "{message}"
    );
    // Standard error is a pipe here, not a terminal: no report unless asked.
    for quiet in [
        &["--progress-interval", "0.001"][..],
        &["--quiet", "--progress-interval", "0.001"],
    ] {
        let out = run(quiet);
        assert!(matches!(out.status.code(), Some(0 | 3)));
        assert!(!stderr(&out).contains("expansions/s"), "{}", stderr(&out));
    }
}
