//! Integration tests of inflation: the distance transform against a brute-force distance check.

use del_grid::inflate::{costmap, inflate, CostConfig, DistanceField, INSCRIBED, LETHAL};
use del_grid::{GridGeometry, OccupancyGrid, Pose2, Region, Thresholds};
use proptest::prelude::*;

fn random_grid() -> impl Strategy<Value = OccupancyGrid> {
    (1usize..28, 1usize..28, 0.0..0.3f64).prop_flat_map(|(w, h, density)| {
        proptest::collection::vec(prop::bool::weighted(density.max(0.001)), w * h).prop_map(
            move |bits| {
                let geometry = GridGeometry::new(Pose2::new(1.0, 2.0, 0.0), 0.05, w, h).unwrap();
                let data = bits.iter().map(|&b| if b { 100 } else { 0 }).collect();
                OccupancyGrid::from_data(geometry, data).unwrap()
            },
        )
    })
}

/// The squared distance, in cells, from each cell to the nearest occupied one, by checking every
/// pair.
fn brute_force(grid: &OccupancyGrid) -> Vec<f64> {
    let g = grid.geometry();
    let obstacles: Vec<_> = (0..g.cell_count())
        .filter(|&i| grid.data()[i] == 100)
        .map(|i| g.cell(i).unwrap())
        .collect();
    (0..g.cell_count())
        .map(|i| {
            let c = g.cell(i).unwrap();
            obstacles
                .iter()
                .map(|o| {
                    let (dx, dy) = (c.x as f64 - o.x as f64, c.y as f64 - o.y as f64);
                    dx * dx + dy * dy
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn distance_transform_equals_brute_force(grid in random_grid()) {
        let field = DistanceField::of_occupied(&grid, &Thresholds::default());
        prop_assert_eq!(field.squared_cells(), &brute_force(&grid)[..]);
    }

    #[test]
    fn inflation_equals_a_brute_force_distance_check(grid in random_grid(), radius in 0.0..0.6f64) {
        let inflated = inflate(&grid, &Thresholds::default(), radius).unwrap();
        let limit = (radius / 0.05).powi(2) * (1.0 + 1e-6);
        let expected = brute_force(&grid);
        for (i, &d) in expected.iter().enumerate() {
            prop_assert_eq!(inflated.mask().contains(i), d <= limit, "cell {}", i);
        }
        let obstacles = Region::from_cells(*grid.geometry(), (0..grid.data().len()).filter(|&i| grid.data()[i] == 100).map(|i| grid.geometry().cell(i).unwrap())).unwrap();
        prop_assert_eq!(obstacles.dilate(radius).unwrap(), inflated);
    }

    #[test]
    fn costs_are_lethal_on_obstacles_and_inscribed_within_the_radius(grid in random_grid(), radius in 0.0..0.4f64) {
        let costs = costmap(&grid, &Thresholds::default(), &CostConfig::inscribed(radius)).unwrap();
        let inflated = inflate(&grid, &Thresholds::default(), radius).unwrap();
        for (i, &cost) in costs.iter().enumerate() {
            let expected = if grid.data()[i] == 100 { LETHAL } else if inflated.mask().contains(i) { INSCRIBED } else { 0 };
            prop_assert_eq!(cost, expected);
        }
    }
}

#[test]
fn a_radius_refuses_nonsense() {
    let g = GridGeometry::new(Pose2::default(), 0.05, 3, 3).unwrap();
    let grid = OccupancyGrid::free(g);
    assert!(inflate(&grid, &Thresholds::default(), -0.1)
        .unwrap_err()
        .to_string()
        .contains("radius"));
    assert!(inflate(&grid, &Thresholds::default(), f64::NAN).is_err());
}
