//! The stage convention, routes, ν stages, verification and the restriction to designated
//! worlds, on hand-checked floors.

use del_mu::{
    parse, Config, Connectivity, Domain, Evaluator, FixedPointKind, GridLayer, ResultErrorKind,
};

mod common;
use common::carrier_worlds;

/// ```text
/// D . # . .
/// . . # . .
/// . . . . #
/// ```
fn floor() -> Domain<'static> {
    let mut d = Domain::new(5, 3).unwrap();
    d.add_layer("dock", GridLayer::from_fn(5, 3, |x, y| (x, y) == (0, 0)))
        .unwrap();
    let walls = [(2, 0), (2, 1), (4, 2)];
    d.add_layer(
        "free",
        GridLayer::from_fn(5, 3, |x, y| !walls.contains(&(x, y))),
    )
    .unwrap();
    d
}

#[test]
fn dock_cells_enter_at_stage_one_and_stages_count_moves() {
    let d = floor();
    let f = parse("mu Z. dock | free & <>Z").unwrap();
    let r = Evaluator::default().evaluate(&f, &d).unwrap();
    assert_eq!(r.kind(), Some(FixedPointKind::Least));
    assert_eq!(r.stage(0, 0, 0), Some(1));
    assert_eq!(r.stage(0, 1, 0), Some(2));
    // (3, 0): down to row 2, across the gap at x = 2, and up: 3 + 2 + 2 = 7 moves.
    assert_eq!(r.stage(0, 3, 0), Some(8));
    assert_eq!(r.stage(0, 4, 0), Some(9));
    assert_eq!(r.stage(0, 2, 0), None);
    assert_eq!(r.iterations(), 9);
    assert_eq!(r.count(0), 12);
    let route = r.route(0, 4, 0).unwrap();
    assert_eq!(route.len(), 9);
    assert_eq!(route[0], (4, 0));
    assert_eq!(*route.last().unwrap(), (0, 0));
    for pair in route.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        assert_eq!(a.0.abs_diff(b.0) + a.1.abs_diff(b.1), 1, "{route:?}");
    }
    r.verify(&f, &d, &Config::new()).unwrap();

    // With diagonals the gap is crossed sooner.
    let eight = Config::new().connectivity(Connectivity::Eight);
    let r8 = Evaluator::new(eight).evaluate(&f, &d).unwrap();
    assert_eq!(r8.stage(0, 3, 0), Some(5));
    r8.verify(&f, &d, &eight).unwrap();
    // A result checked against another connectivity is refused.
    assert_eq!(
        r8.verify(&f, &d, &Config::new()).unwrap_err().kind(),
        &ResultErrorKind::Mismatch
    );
}

#[test]
fn empty_region_has_zero_iterations() {
    let d = floor();
    let f = parse("mu Z. false | free & <>Z").unwrap();
    let r = Evaluator::default().evaluate(&f, &d).unwrap();
    assert_eq!((r.count(0), r.iterations()), (0, 0));
}

#[test]
fn greatest_fixed_point_stages_say_when_cells_left() {
    // νZ. free ∧ ◇Z on a row `. . #`: (1,0) keeps (0,0) and vice versa; a lone cell leaves.
    let mut d = Domain::new(4, 1).unwrap();
    d.add_layer("free", GridLayer::from_fn(4, 1, |x, _| x != 2))
        .unwrap();
    let f = parse("nu Z. free & <>Z").unwrap();
    let r = Evaluator::default().evaluate(&f, &d).unwrap();
    assert_eq!(r.kind(), Some(FixedPointKind::Greatest));
    // Z1 = free ∧ ◇all removes the wall (2,0); Z2 removes (3,0), whose only neighbour left.
    assert_eq!((r.stage(0, 2, 0), r.stage(0, 3, 0)), (Some(1), Some(2)));
    assert_eq!((r.stage(0, 0, 0), r.stage(0, 1, 0)), (None, None));
    assert_eq!(r.iterations(), 2);
    r.verify(&f, &d, &Config::new()).unwrap();
}

#[test]
fn verify_rejects_a_result_of_another_formula() {
    let d = floor();
    let reach = parse("mu Z. dock | free & <>Z").unwrap();
    let r = Evaluator::default().evaluate(&reach, &d).unwrap();
    let other = parse("mu Z. dock | <>Z").unwrap();
    assert_eq!(
        r.verify(&other, &d, &Config::new()).unwrap_err().kind(),
        &ResultErrorKind::NotFixedPoint
    );
    let nu = parse("nu Z. dock | free & <>Z").unwrap();
    assert!(r.verify(&nu, &d, &Config::new()).is_err());
}

#[test]
fn epistemic_bay_is_lifted_only_in_worlds_where_the_carrier_knows_it_open() {
    // Three worlds: the carrier knows t2 open in w0 only (w1, w2 are alike to it).
    let (model, knows_open) = carrier_worlds(&[0, 1]);

    // A corridor whose middle cell is the bay.
    let mut d = Domain::with_model(5, 1, &model).unwrap();
    d.add_layer("dock", GridLayer::from_fn(5, 1, |x, _| x == 0))
        .unwrap();
    d.add_layer("bay", GridLayer::from_fn(5, 1, |x, _| x == 2))
        .unwrap();
    d.add_layer("free", GridLayer::from_fn(5, 1, |x, _| x != 2))
        .unwrap();
    d.add_epistemic("kopen", &knows_open).unwrap();
    let f = parse("mu Z. dock | (free | bay & kopen) & <>Z").unwrap();
    let r = Evaluator::default().evaluate(&f, &d).unwrap();
    assert_eq!(r.stage(0, 4, 0), Some(5));
    assert_eq!((r.stage(1, 4, 0), r.stage(2, 4, 0)), (None, None));
    assert_eq!(r.count(0), 5);
    assert_eq!(r.count(1), 2);
    // The same through the K modality of the language instead of an epistemic atom.
    let mut d2 = Domain::with_model(5, 1, &model).unwrap();
    d2.add_layer("dock", GridLayer::from_fn(5, 1, |x, _| x == 0))
        .unwrap();
    d2.add_layer("bay", GridLayer::from_fn(5, 1, |x, _| x == 2))
        .unwrap();
    d2.add_layer("free", GridLayer::from_fn(5, 1, |x, _| x != 2))
        .unwrap();
    d2.add_world_bits("open", vec![true, true, false]).unwrap();
    let g = parse("mu Z. dock | (free | bay & K[carrier] open) & <>Z").unwrap();
    let r2 = Evaluator::default().evaluate(&g, &d2).unwrap();
    assert_eq!(r2.region(0), r.region(0));
    assert_eq!(r2.region(1), r.region(1));
    assert_eq!(r2.region(2), r.region(2));
    // Designated worlds w0, w1: the route exists at every designated world only up to the bay.
    assert_eq!(r.designated().len(), 2);
    assert_eq!(
        r.designated_region(),
        GridLayer::from_fn(5, 1, |x, _| x < 2)
    );
}

mod arrays {
    //! The result's arrays (what the Python bindings hand to numpy as they are), made by the
    //! fast evaluator in its final encoding, against the reference's: the reachability
    //! kernel (which writes them while it searches, branchy and branchless depending on the
    //! floor), the generic engine, a ν root solved by the kernel on its complement, and a root
    //! that is no fixed point; on three worlds whose floors differ (a bay lifted in one), and
    //! on widths whose padded rows straddle words in every way.
    use super::common::carrier_worlds;
    use del_mu::{parse, reference, Config, Connectivity, Domain, Evaluator, GridLayer};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn fast_arrays_equal_the_reference_arrays(
            width in 1usize..140,
            height in 1usize..6,
            percent in 0u64..=100,
            seed in any::<u64>(),
            eight in any::<bool>(),
        ) {
            let mut state = seed | 1;
            let mut chance = move |p: u64| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                state % 100 < p
            };
            let (model, kopen) = carrier_worlds(&[0, 1]);
            let mut d = Domain::with_model(width, height, &model).unwrap();
            let dock = GridLayer::from_fn(width, height, |_, _| chance(3));
            d.add_layer("dock", dock).unwrap();
            d.add_layer("free", GridLayer::from_fn(width, height, |_, _| chance(percent))).unwrap();
            d.add_layer("bay", GridLayer::from_fn(width, height, |_, _| chance(30))).unwrap();
            d.add_epistemic("kopen", &kopen).unwrap();
            let connectivity = if eight { Connectivity::Eight } else { Connectivity::Four };
            let config = Config::new().connectivity(connectivity);
            for text in [
                "mu Z. dock | (free | bay & kopen) & <>Z",
                "nu Z. !dock & (!free | []Z)",
                "mu Z. dock | <>Z",
                "free & !dock",
            ] {
                let f = parse(text).unwrap();
                let slow = reference::evaluate(&f, &d, &config).unwrap();
                for kernel in [true, false] {
                    let fast = Evaluator::new(config.reachability_kernel(kernel))
                        .evaluate(&f, &d)
                        .unwrap();
                    prop_assert_eq!(fast.region_cells(), slow.region_cells(), "{} kernel {}", text, kernel);
                    prop_assert_eq!(fast.stage_cells(), slow.stage_cells(), "{} kernel {}", text, kernel);
                    prop_assert_eq!(fast.iterations(), slow.iterations());
                    prop_assert_eq!(fast.region_cells().len(), 3 * width * height);
                    // Taken out and put back, the arrays answer the same queries.
                    let (rest, region, stages) = fast.clone().into_arrays();
                    let back = rest.with_arrays(&region[..], &stages[..]).unwrap();
                    for world in 0..3 {
                        prop_assert_eq!(back.count(world), fast.count(world));
                        prop_assert_eq!(back.region(world), slow.region(world));
                    }
                    let start = (0..region.len()).find(|&i| stages[i] > 1);
                    if let (Some(i), true) = (start, text.starts_with("mu")) {
                        let (world, cell) = (i / (width * height), i % (width * height));
                        let (x, y) = (cell % width, cell / width);
                        prop_assert_eq!(back.route(world, x, y).unwrap(), fast.route(world, x, y).unwrap());
                    }
                }
            }
        }
    }

    /// Arrays of another length than the result's are refused, not trusted.
    #[test]
    fn arrays_of_the_wrong_length_are_refused() {
        let mut d = Domain::new(4, 2).unwrap();
        d.add_layer("dock", GridLayer::from_fn(4, 2, |x, y| (x, y) == (0, 0)))
            .unwrap();
        let r = Evaluator::default()
            .evaluate(&parse("mu Z. dock | <>Z").unwrap(), &d)
            .unwrap();
        let (rest, region, stages) = r.into_arrays();
        assert_eq!(stages, [1, 2, 3, 4, 2, 3, 4, 5]);
        let short = rest
            .clone()
            .with_arrays(&region[1..], &stages[..])
            .unwrap_err();
        assert_eq!(short.kind(), &del_mu::ResultErrorKind::Mismatch);
        assert!(rest.with_arrays(&region[..], &stages[..7]).is_err());
    }
}
