//! Temporary: prints the diagnostics of a task.
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut sources = del_plan::epddl::SourceMap::new();
    let d = sources.load(&args[0]).unwrap();
    let p = args.get(1).map(|p| sources.load(p).unwrap());
    let libs: Vec<_> = args.iter().skip(2).map(|l| sources.load(l).unwrap()).collect();
    let (_, diagnostics) = del_plan::epddl::load_task(&mut sources, d, p, &libs);
    for d in &diagnostics {
        println!("{}", d.display(&sources));
    }
}
