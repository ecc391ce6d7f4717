//! Fuzz target: the del-core formula parser never panics; what it accepts prints back to text
//! that parses to the same formula, and evaluates without panicking.
#![no_main]

use del_core::parse::parse_formula;
use del_core::{ModelBuilder, Vocabulary};
use libfuzzer_sys::fuzz_target;
use std::sync::Arc;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut vocab = Vocabulary::new();
    let a = vocab.add_agent("a").unwrap();
    let b = vocab.add_agent("b").unwrap();
    let p = vocab.add_atom("p", &[]).unwrap();
    let q = vocab.add_atom("open", &["t1"]).unwrap();
    let vocab = Arc::new(vocab);
    let Ok(formula) = parse_formula(text, &vocab) else {
        return;
    };
    let printed = formula.display(&vocab).to_string();
    let reparsed = parse_formula(&printed, &vocab).expect("printed formulas parse");
    assert_eq!(reparsed.display(&vocab).to_string(), printed);

    let mut builder = ModelBuilder::new(vocab);
    let w0 = builder.add_world([p]);
    let w1 = builder.add_world([q]);
    let w2 = builder.add_world([]);
    builder.add_class(a, &[w0, w1]);
    builder.add_edge(b, w1, w2);
    builder.designate(w0);
    let model = builder.build().unwrap();
    let _ = model.extension(&formula);
    let _ = model.vacuous_knowledge(&formula);
});
