//! Prints the size of each action's formulas (preconditions and postconditions).
use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, SourceMap};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut sources = SourceMap::new();
    let d = sources.load(&args[1]).unwrap();
    let p = sources.load(&args[2]).unwrap();
    let (loaded, _) = load_task(&mut sources, d, Some(p), &[]);
    let g = ground(&loaded.unwrap()).unwrap();
    println!("initial worlds {}", g.initial.num_worlds());
    for a in &g.actions {
        let pre: usize = a
            .event_ids()
            .map(|e| a.event(e).precondition().size())
            .sum();
        let posts: Vec<usize> = a
            .event_ids()
            .flat_map(|e| {
                a.event(e)
                    .postconditions()
                    .iter()
                    .map(|(_, f)| f.size())
                    .collect::<Vec<_>>()
            })
            .collect();
        println!(
            "{}: pre {} posts {} total {}",
            a.name(),
            pre,
            posts.len(),
            posts.iter().sum::<usize>()
        );
        if args.len() > 3 {
            for e in a.event_ids() {
                for (p, f) in a.event(e).postconditions().iter().take(2) {
                    println!("   {} := {}", g.vocab.atom_name(*p), f.display(&g.vocab));
                }
            }
        }
    }
}
