//! Integration tests of resampling: identity on the same geometry, nothing invented elsewhere.

use del_grid::resample::resample;
use del_grid::{GridGeometry, OccupancyGrid, Pose2};
use proptest::prelude::*;

fn geometry() -> impl Strategy<Value = GridGeometry> {
    (
        -20.0..20.0f64,
        -20.0..20.0f64,
        -3.2..3.2f64,
        0.02..0.5f64,
        1usize..30,
        1usize..30,
    )
        .prop_map(|(x, y, yaw, r, w, h)| GridGeometry::new(Pose2::new(x, y, yaw), r, w, h).unwrap())
}

fn grid_on(geometry: GridGeometry) -> impl Strategy<Value = OccupancyGrid> {
    proptest::collection::vec(-1i8..=100, geometry.cell_count())
        .prop_map(move |data| OccupancyGrid::from_data(geometry, data).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn resampling_onto_the_same_geometry_is_the_identity(grid in geometry().prop_flat_map(grid_on)) {
        prop_assert_eq!(&resample(&grid, *grid.geometry()), &grid);
    }

    #[test]
    fn resampling_onto_the_f32_rounded_geometry_keeps_every_value(grid in geometry().prop_flat_map(grid_on)) {
        let g = grid.geometry();
        let o = g.origin();
        let rounded = GridGeometry::new(
            Pose2::new(f64::from(o.x as f32), f64::from(o.y as f32), f64::from(o.yaw as f32)),
            f64::from(g.resolution() as f32),
            g.width(),
            g.height(),
        ).unwrap();
        prop_assert!(g.is_same(&rounded));
        let out = resample(&grid, rounded);
        prop_assert_eq!(out.data(), grid.data());
    }

    #[test]
    fn resampling_never_invents_a_value(grid in geometry().prop_flat_map(grid_on), target in geometry()) {
        let values: std::collections::HashSet<i8> = grid.data().iter().copied().collect();
        let out = resample(&grid, target);
        prop_assert!(out.data().iter().all(|v| *v == -1 || values.contains(v)));
    }
}

#[test]
fn a_shifted_grid_lands_on_the_cells_it_covers() {
    let source = GridGeometry::new(Pose2::new(0.0, 0.0, 0.0), 0.1, 4, 4).unwrap();
    let target = GridGeometry::new(Pose2::new(0.2, 0.1, 0.0), 0.1, 4, 4).unwrap();
    let data: Vec<i8> = (0..16).map(|i| i as i8).collect();
    let grid = OccupancyGrid::from_data(source, data).unwrap();
    let out = resample(&grid, target);
    // Target (0, 0) lies over source (2, 1) = 6; target (2, 0) over (4, 1), outside.
    assert_eq!(&out.data()[..4], &[6, 7, -1, -1]);
    assert_eq!(&out.data()[12..], &[-1, -1, -1, -1]);
}
