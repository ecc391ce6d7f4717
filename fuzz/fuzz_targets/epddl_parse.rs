//! Fuzz target: any byte string given to the EPDDL parser and, when it parses as a domain, to
//! the type checker, must give diagnostics and never panic.
#![no_main]

use del_plan::epddl::{load_task, parse_file, SourceMap};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut sources = SourceMap::new();
    let file = sources.add("fuzz.epddl", text.as_ref());
    let (_, diagnostics) = parse_file(&sources, file);
    for d in &diagnostics {
        let _ = d.display(&sources).to_string();
    }
    // Also run the checker on the input as a domain without a problem.
    let _ = load_task(&mut sources, file, None, &[]);
});
