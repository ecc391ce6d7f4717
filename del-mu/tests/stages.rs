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

/// The flat region and stages (what the Python bindings turn into arrays) agree cell by cell
/// with `contains` and `stage`, on widths whose padded rows straddle words.
#[test]
fn flat_region_and_stages_agree_with_cell_queries() {
    for width in [1, 5, 62, 63, 64, 65, 130] {
        let height = 4;
        let mut d = Domain::new(width, height).unwrap();
        d.add_layer(
            "dock",
            GridLayer::from_fn(width, height, |x, y| (x, y) == (0, 0)),
        )
        .unwrap();
        d.add_layer(
            "free",
            GridLayer::from_fn(width, height, |x, y| (x + 2 * y) % 7 != 3),
        )
        .unwrap();
        for text in ["mu Z. dock | free & <>Z", "nu Y. free & <>Y", "dock | free"] {
            let r = Evaluator::default()
                .evaluate(&parse(text).unwrap(), &d)
                .unwrap();
            let (region, stages) = (r.to_bools(), r.stages_unpadded());
            assert_eq!(
                (region.len(), stages.len()),
                (width * height, width * height)
            );
            for y in 0..height {
                for x in 0..width {
                    let i = y * width + x;
                    assert_eq!(region[i], r.contains(0, x, y), "{text} ({x}, {y})");
                    assert_eq!(
                        stages[i],
                        r.stage(0, x, y).unwrap_or(0),
                        "{text} ({x}, {y})"
                    );
                }
            }
        }
    }
}

mod conversions {
    //! `to_bools` and `stages_with` (what the bindings turn into numpy arrays) against the cell
    //! queries, on grids whose rows straddle words in every way.
    use del_mu::{parse, Domain, Evaluator, GridLayer};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn to_bools_and_stages_with_agree_with_the_cell_queries(
            width in 1usize..140,
            height in 1usize..5,
            seed in any::<u64>(),
        ) {
            let free = move |x: usize, y: usize| {
                (x as u64).wrapping_mul(0x9e37_79b9).wrapping_add(y as u64 * 31) ^ seed
            };
            let mut d = Domain::new(width, height).unwrap();
            d.add_layer("dock", GridLayer::from_fn(width, height, |x, y| (x, y) == (0, 0))).unwrap();
            d.add_layer("free", GridLayer::from_fn(width, height, |x, y| free(x, y) % 5 != 0)).unwrap();
            for text in ["mu Z. dock | free & <>Z", "free & !dock"] {
                let r = Evaluator::default().evaluate(&parse(text).unwrap(), &d).unwrap();
                let region = r.to_bools();
                let stages = r.stages_with(|s| i64::from(s) - 1);
                prop_assert_eq!((region.len(), stages.len()), (width * height, width * height));
                for y in 0..height {
                    for x in 0..width {
                        let i = y * width + x;
                        prop_assert_eq!(region[i], r.contains(0, x, y));
                        prop_assert_eq!(stages[i], i64::from(r.stage(0, x, y).unwrap_or(0)) - 1);
                    }
                }
            }
        }
    }
}
