//! Integration tests of ray traversal against a brute-force oracle: the cells a segment crosses.

use std::collections::HashSet;

use del_grid::ray::GridRay;
use del_grid::Cell;
use proptest::prelude::*;

const W: usize = 16;
const H: usize = 12;

/// The parameter interval, within [0, 1], on which the segment lies in `(lo, hi)` along one axis
/// (open or closed by `slack`: negative slack shrinks the slab, positive slack widens it).
fn slab(a: f64, d: f64, lo: f64, hi: f64, slack: f64) -> (f64, f64) {
    if d == 0.0 {
        if a > lo - slack && a < hi + slack {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (1.0, 0.0)
        }
    } else {
        let (t0, t1) = ((lo - slack - a) / d, (hi + slack - a) / d);
        (t0.min(t1), t0.max(t1))
    }
}

/// Whether the segment meets the cell's box, shrunk (negative slack) or grown (positive).
fn meets(a: (f64, f64), b: (f64, f64), cell: Cell, slack: f64) -> bool {
    let (x0, x1) = slab(a.0, b.0 - a.0, cell.x as f64, cell.x as f64 + 1.0, slack);
    let (y0, y1) = slab(a.1, b.1 - a.1, cell.y as f64, cell.y as f64 + 1.0, slack);
    let lo = x0.max(y0).max(0.0);
    let hi = x1.min(y1).min(1.0);
    lo < hi
}

fn point() -> impl Strategy<Value = (f64, f64)> {
    (-6.0..22.0f64, -6.0..18.0f64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn the_ray_is_exactly_the_cells_the_segment_crosses(a in point(), b in point()) {
        let cells: Vec<Cell> = GridRay::new(W, H, a, b).collect();
        let set: HashSet<Cell> = cells.iter().copied().collect();
        prop_assert_eq!(set.len(), cells.len(), "no cell twice");
        for y in 0..H {
            for x in 0..W {
                let cell = Cell::new(x, y);
                if meets(a, b, cell, -1e-9) {
                    prop_assert!(set.contains(&cell), "missed {:?}", cell);
                }
                if set.contains(&cell) {
                    prop_assert!(meets(a, b, cell, 1e-9), "{:?} is off the segment", cell);
                }
            }
        }
        for pair in cells.windows(2) {
            let step = pair[0].x.abs_diff(pair[1].x) + pair[0].y.abs_diff(pair[1].y);
            prop_assert_eq!(step, 1, "4-connected: {:?}", pair);
        }
        let inside = |p: (f64, f64)| p.0 >= 0.0 && p.1 >= 0.0 && p.0 < W as f64 && p.1 < H as f64;
        if inside(a) {
            prop_assert_eq!(cells.first(), Some(&Cell::new(a.0 as usize, a.1 as usize)));
        }
        if inside(b) {
            prop_assert_eq!(cells.last(), Some(&Cell::new(b.0 as usize, b.1 as usize)));
        }
        prop_assert_eq!(GridRay::new(W, H, a, b).ends_inside(), inside(b));
    }
}

#[test]
fn a_diagonal_visits_one_cell_per_crossing() {
    let cells: Vec<Cell> = GridRay::new(W, H, (0.2, 0.7), (5.2, 3.4)).collect();
    // 5 vertical and 3 horizontal grid lines crossed: 9 cells.
    assert_eq!(cells.len(), 9);
    assert_eq!(cells[0], Cell::new(0, 0));
    assert_eq!(cells[8], Cell::new(5, 3));
}

fn any_coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -30.0..30.0f64,
        any::<f64>(),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::INFINITY),
        Just(f64::NAN),
        Just(0.0),
        Just(16.0),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Any coordinates at all: no panic, every cell inside the grid, 4-connected, and no more
    /// cells than a ray can cross.
    #[test]
    fn any_input_gives_a_well_formed_ray(
        ax in any_coordinate(), ay in any_coordinate(), bx in any_coordinate(), by in any_coordinate(),
    ) {
        let cells: Vec<Cell> = GridRay::new(W, H, (ax, ay), (bx, by)).collect();
        prop_assert!(cells.len() <= W + H);
        prop_assert!(cells.iter().all(|c| c.x < W && c.y < H));
        for pair in cells.windows(2) {
            prop_assert_eq!(pair[0].x.abs_diff(pair[1].x) + pair[0].y.abs_diff(pair[1].y), 1);
        }
    }
}
