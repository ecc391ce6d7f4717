//! Validates a sequence on a corpus problem in both semantics.
use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, SourceMap};
use del_plan::ground_task::GroundTask;
use del_plan::search::Semantics;
use del_plan::validate::{validate_sequence, Step};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut sources = SourceMap::new();
    let d = sources.load(&args[1]).unwrap();
    let p = sources.load(&args[2]).unwrap();
    let (loaded, diags) = load_task(&mut sources, d, Some(p), &[]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diags:?}"));
    let task: GroundTask = ground(&loaded)
        .unwrap_or_else(|e| panic!("{}", e.display(&sources)))
        .into();
    let steps: Vec<Step> = args[3..].iter().map(|s| Step::parse(s)).collect();
    for sem in [Semantics::Strict, Semantics::Lenient] {
        let v = validate_sequence(&task, &steps, sem).unwrap();
        println!(
            "{sem:?}: {} {} vac={:?} false={:?}",
            v.valid, v.reason, v.vacuous, v.false_beliefs
        );
    }
}
