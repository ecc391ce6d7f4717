//! Plans one corpus problem by breadth-first search, printing length, time and states:
//! `plan_corpus DOMAIN PROBLEM [lenient|strict] [THREADS]`.
use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, SourceMap};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Planner, PlannerConfig, Semantics};
use std::time::Duration;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let domain = &args[1];
    let problem = &args[2];
    let semantics = if args.get(3).map(String::as_str) == Some("lenient") {
        Semantics::Lenient
    } else {
        Semantics::Strict
    };
    let mut sources = SourceMap::new();
    let d = sources.load(domain).unwrap();
    let p = sources.load(problem).unwrap();
    let (loaded, diags) = load_task(&mut sources, d, Some(p), &[]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diags:?}"));
    let task: GroundTask = ground(&loaded)
        .unwrap_or_else(|e| panic!("{}", e.display(&sources)))
        .into();
    let mut config = PlannerConfig::new()
        .with_semantics(semantics)
        .with_time_limit(Duration::from_secs(60));
    if let Some(threads) = args.get(4).and_then(|t| t.parse().ok()) {
        config = config.with_threads(threads);
    }
    let planner = Planner::new(&task, config);
    let (outcome, stats) = planner.bfs().unwrap();
    match outcome {
        del_plan::search::Outcome::Solved(s) => println!(
            "{} {}: len {} {:?} {:?}",
            task.domain,
            task.problem,
            s.actions.len(),
            s.names,
            stats
        ),
        other => println!("{} {}: {:?} {:?}", task.domain, task.problem, other, stats),
    }
}
