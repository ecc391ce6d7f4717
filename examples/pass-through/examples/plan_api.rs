//! Plans the pass-through domain built with the API and prints the policy.
use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use pass_through::domain::{Exchange, PassThrough};

fn main() {
    for (exchange, semantics) in [
        (Exchange::SemiPrivate, Semantics::Strict),
        (Exchange::Private, Semantics::Lenient),
        (Exchange::Private, Semantics::Strict),
    ] {
        let d = PassThrough::new(exchange);
        let task = GroundTask::new(
            "pass-through",
            "p",
            d.initial().clone(),
            d.actions().to_vec(),
            d.goal(),
        );
        let (outcome, stats) = Planner::new(&task, PlannerConfig::new().with_semantics(semantics))
            .aostar()
            .unwrap();
        println!("{exchange:?} {semantics:?}: {stats:?}");
        match outcome {
            Outcome::Solved(p) => {
                println!(
                    "nodes {} depth {} leaves {}",
                    p.num_nodes(),
                    p.depth(),
                    p.num_leaves()
                );
                for path in p.leaves_paths() {
                    println!(
                        "  {:?}",
                        path.iter()
                            .map(|s| format!(
                                "{}{}",
                                s.action,
                                s.event
                                    .as_ref()
                                    .map(|e| format!(":{e}"))
                                    .unwrap_or_default()
                            ))
                            .collect::<Vec<_>>()
                    );
                }
            }
            other => println!("{other:?}"),
        }
        let (o, s) = Planner::new(&task, PlannerConfig::new().with_semantics(semantics))
            .bfs()
            .unwrap();
        println!("bfs {:?} {:?}", o.solved().map(|s| s.names), s);
    }
}
