//! How AO* grows on scaled pass-through problems: n bays, s scouts, c carriers, each case with
//! a 60 s limit. Prints one tab-separated row per case.
//!
//! ```text
//! cargo run --release -p pass-through --example scaling [MAX_BAYS] [MAX_SCOUTS] [MAX_CARRIERS]
//! cargo run --release -p pass-through --example scaling -- --case 6,4,1 [--case ...] [--no-relaxation] [--no-unsolvable-memo] [--time-limit S]
//! ```
//!
//! With `--case` only the cases named run; the `--no-…` switches turn the search's
//! techniques off one by one, to measure each alone.

use del_plan::search::{Outcome, Planner, PlannerConfig};
use pass_through::domain::{Exchange, PassThrough, Shape};
use std::time::Duration;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut config = PlannerConfig::new();
    let mut cases: Vec<(usize, usize, usize)> = Vec::new();
    let mut limits: Vec<usize> = Vec::new();
    let mut seconds = 60.0;
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "--no-relaxation" => config = config.with_relaxation(false),
            "--no-unsolvable-memo" => config = config.with_unsolvable_memo(false),
            "--case" => {
                k += 1;
                let parts: Vec<usize> = args
                    .get(k)
                    .map(|s| s.split(',').filter_map(|x| x.parse().ok()).collect())
                    .unwrap_or_default();
                let [bays, scouts, carriers] = parts[..] else {
                    eprintln!("--case takes BAYS,SCOUTS,CARRIERS");
                    std::process::exit(2);
                };
                cases.push((bays, scouts, carriers));
            }
            "--time-limit" => {
                k += 1;
                seconds = args.get(k).and_then(|s| s.parse().ok()).unwrap_or(seconds);
            }
            other => match other.parse() {
                Ok(n) => limits.push(n),
                Err(_) => {
                    eprintln!("unknown argument `{other}`");
                    std::process::exit(2);
                }
            },
        }
        k += 1;
    }
    if cases.is_empty() {
        let arg = |k: usize, default: usize| limits.get(k).copied().unwrap_or(default);
        let (max_bays, max_scouts, max_carriers) = (arg(0, 6), arg(1, 4), arg(2, 2));
        for carriers in 1..=max_carriers {
            for bays in 2..=max_bays {
                for scouts in 1..=max_scouts.min(bays) {
                    cases.push((bays, scouts, carriers));
                }
            }
        }
    }
    let config = config.with_time_limit(Duration::from_secs_f64(seconds));
    println!("bays\tscouts\tcarriers\tactions\tresult\tdepth\tnodes\texpansions\tgenerations\tstates\tms");
    for (bays, scouts, carriers) in cases {
        let domain = PassThrough::with_shape(
            Exchange::SemiPrivate,
            &Shape::scaled(bays, scouts, carriers),
        );
        let task = domain.task("scaled");
        let (outcome, stats) = Planner::new(&task, config)
            .aostar()
            .expect("the task is well formed");
        let (result, depth, nodes) = match &outcome {
            Outcome::Solved(p) => (
                "solved".to_owned(),
                p.depth().to_string(),
                p.num_nodes().to_string(),
            ),
            Outcome::Unsolvable => ("unsolvable".to_owned(), "-".to_owned(), "-".to_owned()),
            Outcome::Stopped(r) => (format!("stopped ({r})"), "-".to_owned(), "-".to_owned()),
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
