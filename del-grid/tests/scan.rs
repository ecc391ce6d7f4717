//! Integration tests of scan integration: a 360-beam scan in a walled room.

use del_grid::scan::{integrate_scan, integrate_scan_with, LaserScan, ScanCache};
use del_grid::{Cell, CellState, GridGeometry, LogOddsConfig, LogOddsGrid, Pose2, Thresholds};
use proptest::prelude::*;

/// The room: walls on the lines x = ±3 and y = ±2 (metres), the grid 8 × 6 m at 0.05 m.
fn room() -> GridGeometry {
    GridGeometry::new(Pose2::new(-4.0, -3.0, 0.0), 0.05, 160, 120).unwrap()
}

/// The range from (x, y) along `heading` to the walls of the room.
fn range_to_walls(x: f64, y: f64, heading: f64) -> f64 {
    let (c, s) = (heading.cos(), heading.sin());
    let along = |p: f64, d: f64, half: f64| {
        if d > 0.0 {
            (half - p) / d
        } else if d < 0.0 {
            (-half - p) / d
        } else {
            f64::INFINITY
        }
    };
    along(x, c, 3.0).min(along(y, s, 2.0))
}

fn scan_from(pose: Pose2, range_max: f64) -> LaserScan {
    let increment = std::f64::consts::TAU / 360.0;
    let ranges = (0..360)
        .map(|i| range_to_walls(pose.x, pose.y, pose.yaw + i as f64 * increment) as f32)
        .collect();
    LaserScan::new(0.0, increment, 0.1, range_max, ranges).unwrap()
}

#[test]
fn cells_before_the_hit_are_free_and_the_hit_is_occupied() {
    let geometry = room();
    let mut grid = LogOddsGrid::new(geometry, LogOddsConfig::default());
    let pose = Pose2::new(0.3, -0.4, 0.2);
    let scan = scan_from(pose, 10.0);
    let mut update = Default::default();
    for _ in 0..4 {
        update = integrate_scan(&mut grid, pose, &scan);
    }
    assert_eq!(update.hit_beams, 360);
    assert_eq!(update.max_range_beams, 0);
    let occupancy = grid.to_occupancy();
    let t = Thresholds::default();
    let mut occupied = 0;
    let mut free = 0;
    for (index, state) in occupancy.states(&t).enumerate() {
        let cell = geometry.cell(index).unwrap();
        let (x, y) = geometry.cell_center(cell);
        let wall_distance = (3.0 - x.abs()).abs().min((2.0 - y.abs()).abs());
        let inside = x.abs() < 3.0 && y.abs() < 2.0;
        match state {
            CellState::Occupied => {
                occupied += 1;
                assert!(
                    wall_distance <= 0.05,
                    "occupied cell {cell:?} is {wall_distance} m from the walls"
                );
            }
            CellState::Free => {
                free += 1;
                assert!(inside, "free cell {cell:?} lies outside the room");
            }
            CellState::Unknown => {}
        }
    }
    assert_eq!(occupied, update.occupied_cells);
    assert!(free > 500, "{free} free cells");
    // The cell under the sensor is free; a cell beyond the east wall was never seen.
    let robot = geometry.world_to_cell(pose.x, pose.y).unwrap();
    assert_eq!(t.classify(occupancy.get(robot).unwrap()), CellState::Free);
    assert_eq!(
        occupancy.get(geometry.world_to_cell(3.5, 0.0).unwrap()),
        Some(-1)
    );
    assert_eq!(occupancy.get(Cell::new(0, 0)), Some(-1));
}

#[test]
fn max_range_beams_clear_without_marking() {
    let geometry = room();
    let mut grid = LogOddsGrid::new(geometry, LogOddsConfig::default());
    let pose = Pose2::new(0.0, 0.0, 0.0);
    // A sensor that sees 1.5 m reports every wall as out of range.
    let mut scan = scan_from(pose, 10.0);
    scan = LaserScan::new(
        0.0,
        std::f64::consts::TAU / 360.0,
        0.1,
        1.5,
        scan.ranges().to_vec(),
    )
    .unwrap();
    let update = integrate_scan(&mut grid, pose, &scan);
    assert_eq!(update.max_range_beams, 360);
    assert_eq!(update.occupied_cells, 0);
    let occupancy = grid.to_occupancy();
    assert!(occupancy.data().iter().all(|&v| v == -1 || v == 40));
    for (index, &value) in occupancy.data().iter().enumerate() {
        if value >= 0 {
            let (x, y) = geometry.cell_center(geometry.cell(index).unwrap());
            assert!(
                x.hypot(y) <= 1.5 + 0.08,
                "cleared beyond range_max at ({x}, {y})"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any ranges and any pose: no panic, and only cells a beam reached change.
    #[test]
    fn any_scan_at_any_pose_integrates(
        ranges in proptest::collection::vec(prop_oneof![any::<f32>(), 0.0f32..5.0, Just(f32::INFINITY), Just(f32::NAN)], 0..40),
        x in prop_oneof![-10.0..10.0f64, any::<f64>()],
        y in prop_oneof![-10.0..10.0f64, any::<f64>()],
        yaw in any::<f64>(),
    ) {
        let geometry = room();
        let mut grid = LogOddsGrid::new(geometry, LogOddsConfig::default());
        let scan = LaserScan::new(-1.0, 0.05, 0.1, 3.5, ranges.clone()).unwrap();
        let mut cache = ScanCache::new();
        let update = integrate_scan_with(&mut cache, &mut grid, Pose2::new(x, y, yaw), &scan);
        prop_assert!(update.hit_beams + update.max_range_beams + update.invalid_beams <= ranges.len());
        let changed = grid.to_occupancy().data().iter().filter(|&&v| v >= 0).count();
        prop_assert_eq!(changed, update.free_cells + update.occupied_cells);
    }
}
