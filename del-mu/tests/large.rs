//! The report's grid size, 310 × 510 with 3 worlds: fast against reference, and the
//! independent fixed-point check. Ignored by default (the reference takes tens of seconds in
//! release mode); run with `cargo test --release -p del-mu --test large -- --ignored`.

use del_mu::{parse, reference, Config, Domain, Evaluator, GridLayer};

mod common;
use common::carrier_worlds;

#[test]
#[ignore = "310 x 510 x 3 worlds: run in release mode with --ignored"]
fn report_grid_fast_equals_reference() {
    let (w, h) = (310, 510);
    let (model, knows_open) = carrier_worlds(&[0]);

    let mut state = 0x0123_4567_89AB_CDEFu64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut d = Domain::with_model(w, h, &model).unwrap();
    d.add_layer("dock", GridLayer::from_fn(w, h, |x, y| x < 4 && y >= h - 4))
        .unwrap();
    d.add_layer(
        "free",
        GridLayer::from_fn(w, h, |_, y| !(240..250).contains(&y) || next() % 100 < 5),
    )
    .unwrap();
    d.add_layer(
        "bay",
        GridLayer::from_fn(w, h, |x, y| {
            (240..250).contains(&y) && (142..168).contains(&x)
        }),
    )
    .unwrap();
    d.add_epistemic("kopen", &knows_open).unwrap();
    let f = parse("mu Z. dock | (free | bay & kopen) & <>Z").unwrap();
    let config = Config::new();
    let fast = Evaluator::new(config).evaluate(&f, &d).unwrap();
    let slow = reference::evaluate(&f, &d, &config).unwrap();
    assert_eq!(fast, slow);
    fast.verify(&f, &d, &config).unwrap();
    // Through the bay, the far side is reached only where the carrier knows the bay open.
    assert!(fast.contains(0, 155, 0));
    assert!(fast.count(0) > fast.count(1));
    assert_eq!(fast.region(1), fast.region(2));
}
