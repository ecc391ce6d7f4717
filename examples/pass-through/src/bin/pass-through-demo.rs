//! `make demo`: the best end-to-end run that exists so far. The pass-through domain is read
//! from its EPDDL text, grounded, and planned with AO*; the policy (Figure 1) is written as
//! text, JSON and DOT; Table 2 is the trace of its third leaf. The private variant of Section 5
//! is planned in plain DEL, Table 3 is the trace of that policy's second leaf, and strict
//! validation refuses it, naming the carrier. Everything is printed and written under the
//! output directory.

use del_core::{trace, KnowledgeTable, TraceStep};
use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, SourceMap};
use del_plan::ground_task::GroundTask;
use del_plan::policy::Policy;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use del_plan::validate::validate_policy;
use pass_through::tables::report_table;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The EPDDL files, embedded so that the demo runs from any directory.
const DOMAIN: &str = include_str!("../../epddl/domain.epddl");
const PROBLEM: &str = include_str!("../../epddl/problem.epddl");
const DOMAIN_PRIVATE: &str = include_str!("../../epddl/domain-private.epddl");
const PROBLEM_PRIVATE: &str = include_str!("../../epddl/problem-private.epddl");

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("out");
    while let Some(arg) = args.next() {
        match (arg.as_str(), args.next()) {
            ("--out", Some(dir)) => out = PathBuf::from(dir),
            _ => {
                eprintln!("usage: pass-through-demo [--out DIR]");
                return ExitCode::from(2);
            }
        }
    }
    match run(&out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("pass-through-demo: {message}");
            ExitCode::FAILURE
        }
    }
}

fn load(name: &str, domain: &str, problem: &str) -> Result<GroundTask, String> {
    let mut sources = SourceMap::new();
    let d = sources.add(format!("{name}/domain.epddl"), domain);
    let p = sources.add(format!("{name}/problem.epddl"), problem);
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[]);
    if let Some(first) = diagnostics.first() {
        return Err(first.display(&sources).to_string());
    }
    let loaded = loaded.ok_or("the domain did not load")?;
    Ok(ground(&loaded)
        .map_err(|d| d.display(&sources).to_string())?
        .into())
}

fn plan(task: &GroundTask, semantics: Semantics) -> Result<(Policy, String), String> {
    let (outcome, stats) = Planner::new(task, PlannerConfig::new().with_semantics(semantics))
        .aostar()
        .map_err(|e| e.to_string())?;
    let Outcome::Solved(policy) = outcome else {
        return Err(format!("no policy for {} ({semantics:?})", task.domain));
    };
    let summary = format!(
        "AO* ({semantics:?}): {} nodes, depth {}, {} leaves; {} expansions, {} generations, {} ms",
        policy.num_nodes(),
        policy.depth(),
        policy.num_leaves(),
        stats.expansions,
        stats.generations,
        stats.millis
    );
    Ok((policy, summary))
}

fn policy_text(policy: &Policy) -> String {
    let mut text = String::new();
    for (k, path) in policy.leaves_paths().iter().enumerate() {
        let steps: Vec<String> = path
            .iter()
            .map(|s| match &s.event {
                Some(e) => format!("{} → {e}", s.action),
                None => s.action.clone(),
            })
            .collect();
        let _ = writeln!(text, "  leaf {}: {}", k + 1, steps.join(", "));
    }
    text
}

/// The knowledge table of `open(?)` along leaf `leaf` of `policy`.
fn table_along(task: &GroundTask, policy: &Policy, leaf: usize) -> Result<KnowledgeTable, String> {
    let path = policy
        .leaves_paths()
        .get(leaf)
        .cloned()
        .ok_or("the policy has fewer leaves")?;
    let mut steps = Vec::new();
    for step in &path {
        let index = task.action_index(&step.action).ok_or("unknown action")?;
        let action = task.actions[index].as_ref();
        let outcome = step.event.as_ref().and_then(|e| action.event_by_name(e));
        steps.push(TraceStep { action, outcome });
    }
    let table = report_table(&task.vocab).map_err(|e| e.to_string())?;
    Ok(trace(&task.initial, &steps, table)
        .map_err(|e| e.to_string())?
        .0)
}

fn write(out: &Path, file: &str, text: &str) -> Result<(), String> {
    let path = out.join(file);
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}

fn run(out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut log = String::new();

    let task = load("pass-through", DOMAIN, PROBLEM)?;
    let (policy, summary) = plan(&task, Semantics::Strict)?;
    let _ = writeln!(
        log,
        "Figure 1: the policy for the semi-private domain\n{summary}\n{}",
        policy_text(&policy)
    );
    write(out, "policy.dot", &policy.to_dot())?;
    write(
        out,
        "policy.json",
        &serde_json::to_string_pretty(&policy.to_json()).unwrap_or_default(),
    )?;
    let table_2 = table_along(&task, &policy, 2)?;
    let _ = writeln!(
        log,
        "Table 2: the model after each action of the policy's third leaf\n\n{table_2}"
    );
    write(out, "table2.txt", &table_2.to_string())?;

    let private = load("pass-through-private", DOMAIN_PRIVATE, PROBLEM_PRIVATE)?;
    let (lenient, summary) = plan(&private, Semantics::Lenient)?;
    let _ = writeln!(
        log,
        "Section 5: the private variant in plain DEL\n{summary}\n{}",
        policy_text(&lenient)
    );
    let table_3 = table_along(&private, &lenient, 1)?;
    let _ = writeln!(
        log,
        "Table 3: the private variant along its second leaf\n\n{table_3}"
    );
    write(out, "table3.txt", &table_3.to_string())?;
    let verdict =
        validate_policy(&private, &lenient, Semantics::Strict).map_err(|e| e.to_string())?;
    let _ = writeln!(
        log,
        "Strict validation of that policy: valid = {}\n  {}",
        verdict.valid, verdict.reason
    );
    for v in &verdict.vacuous {
        let _ = writeln!(
            log,
            "  VACUOUS KNOWLEDGE at step {} ({}): {} considers no world possible at {}",
            v.step,
            v.action,
            v.agent,
            v.worlds.join(", ")
        );
    }
    let (strict, summary) = plan(&private, Semantics::Strict)?;
    let _ = writeln!(
        log,
        "\nThe strict planner on the private variant\n{summary}\n{}",
        policy_text(&strict)
    );

    print!("{log}");
    write(out, "demo.log", &log)?;
    println!(
        "written under {}: policy.dot, policy.json, table2.txt, table3.txt, demo.log",
        out.display()
    );
    Ok(())
}
