//! Fuzz target: any input given to the EPDDL front end must give diagnostics, never a panic.
//!
//! The input is one file, or a domain and a problem separated by a NUL byte. Each part is
//! parsed on its own; the pair is then checked together and, if it checks without errors,
//! grounded.
#![no_main]

use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, parse_file, SourceMap};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (first, second) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    let mut sources = SourceMap::new();
    let domain = sources.add("domain.epddl", String::from_utf8_lossy(first).into_owned());
    let problem =
        second.map(|p| sources.add("problem.epddl", String::from_utf8_lossy(p).into_owned()));
    for file in std::iter::once(domain).chain(problem) {
        let (_, diagnostics) = parse_file(&sources, file);
        for d in &diagnostics {
            let _ = d.display(&sources).to_string();
        }
    }
    let (loaded, _) = load_task(&mut sources, domain, problem, &[]);
    if let Some(loaded) = loaded.filter(|l| !l.checked.has_errors()) {
        let _ = ground(&loaded);
    }
});
