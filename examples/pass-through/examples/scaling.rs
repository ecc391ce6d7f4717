//! How AO* grows on scaled pass-through problems: n bays, s scouts, c carriers, each case with
//! a 60 s limit. Prints one tab-separated row per case.
//!
//! `cargo run --release -p pass-through --example scaling [MAX_BAYS] [MAX_SCOUTS] [MAX_CARRIERS]`

use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig};
use pass_through::domain::{Exchange, PassThrough, Shape};
use std::time::Duration;

fn main() {
    let arg = |k: usize, default: usize| {
        std::env::args()
            .nth(k)
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    };
    let (max_bays, max_scouts, max_carriers) = (arg(1, 6), arg(2, 4), arg(3, 2));
    println!("bays\tscouts\tcarriers\tactions\tresult\tdepth\tnodes\texpansions\tgenerations\tstates\tms");
    for carriers in 1..=max_carriers {
        for bays in 2..=max_bays {
            for scouts in 1..=max_scouts.min(bays) {
                let domain = PassThrough::with_shape(
                    Exchange::SemiPrivate,
                    &Shape::scaled(bays, scouts, carriers),
                );
                let task = GroundTask::new(
                    "pass-through",
                    "scaled",
                    domain.initial().clone(),
                    domain.actions().to_vec(),
                    domain.goal(),
                );
                let config = PlannerConfig::new().with_time_limit(Duration::from_secs(60));
                let (outcome, stats) = Planner::new(&task, config)
                    .aostar()
                    .expect("the task is well formed");
                let (result, depth, nodes) = match &outcome {
                    Outcome::Solved(p) => (
                        "solved".to_owned(),
                        p.depth().to_string(),
                        p.num_nodes().to_string(),
                    ),
                    Outcome::Unsolvable => {
                        ("unsolvable".to_owned(), "-".to_owned(), "-".to_owned())
                    }
                    Outcome::Stopped(r) => {
                        (format!("stopped ({r})"), "-".to_owned(), "-".to_owned())
                    }
                };
                println!(
                    "{bays}\t{scouts}\t{carriers}\t{}\t{result}\t{depth}\t{nodes}\t{}\t{}\t{}\t{}",
                    task.actions.len(),
                    stats.expansions,
                    stats.generations,
                    stats.states,
                    stats.millis
                );
            }
        }
    }
}
