//! Fuzz target: any text given to the ground-JSON import must give a typed error or a task,
//! and any task it gives must plan (breadth-first and AO*, strict and lenient, within a
//! small node limit) and validate without a panic.
#![no_main]

use del_plan::ground_json::import_str;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use del_plan::validate::{validate_policy, validate_sequence, Step};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(imported) = import_str(text) else {
        return;
    };
    let task = &imported.task;
    for semantics in [Semantics::Strict, Semantics::Lenient] {
        let config = PlannerConfig::new()
            .with_semantics(semantics)
            .with_node_limit(200);
        let planner = Planner::new(task, config);
        if let Ok((Outcome::Solved(plan), _)) = planner.bfs() {
            let steps: Vec<Step> = plan
                .names
                .iter()
                .map(|name| Step {
                    action: name.clone(),
                    event: None,
                })
                .collect();
            let report = validate_sequence(task, &steps, semantics);
            assert!(report.map(|r| r.valid).unwrap_or(false), "a plan BFS found fails validation");
        }
        if let Ok((Outcome::Solved(policy), _)) = planner.aostar() {
            let report = validate_policy(task, &policy, semantics);
            assert!(report.map(|r| r.valid).unwrap_or(false), "a policy AO* found fails validation");
        }
    }
});
