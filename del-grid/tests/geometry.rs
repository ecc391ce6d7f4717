//! Integration tests of grid geometry: transforms and the float32-tolerant comparison.

use del_grid::{Cell, ErrorKind, GridGeometry, Pose2};
use proptest::prelude::*;

fn floor_plan(resolution: f64) -> GridGeometry {
    GridGeometry::new(Pose2::new(-15.5, -25.5, 0.0), resolution, 310, 510).unwrap()
}

#[test]
fn a_resolution_that_went_through_f32_is_the_same_geometry() {
    let receiver = floor_plan(0.1);
    let sender = floor_plan(f64::from(0.1_f32));
    assert!(
        (receiver.resolution() - sender.resolution()).abs() > 1e-9,
        "the case the report hit: a 1e-9 comparison refuses this"
    );
    receiver.check_same(&sender).unwrap();
    sender.check_same(&receiver).unwrap();
}

#[test]
fn a_different_resolution_is_refused_naming_both_geometries() {
    let receiver = floor_plan(0.1);
    let sender = floor_plan(0.05);
    let error = receiver.check_same(&sender).unwrap_err();
    match error.kind() {
        ErrorKind::GeometryMismatch {
            expected,
            found,
            field,
        } => {
            assert_eq!(*field, "resolution");
            assert_eq!(expected.resolution(), 0.1);
            assert_eq!(found.resolution(), 0.05);
        }
        other => panic!("unexpected kind {other:?}"),
    }
    let message = error.to_string();
    assert!(
        message.contains("at 0.1 m") && message.contains("at 0.05 m"),
        "{message}"
    );
}

#[test]
fn sizes_and_origins_must_match() {
    let a = floor_plan(0.1);
    let wider = GridGeometry::new(a.origin(), 0.1, 311, 510).unwrap();
    assert!(a
        .check_same(&wider)
        .unwrap_err()
        .to_string()
        .contains("width"));
    let shifted = GridGeometry::new(Pose2::new(-15.45, -25.5, 0.0), 0.1, 310, 510).unwrap();
    assert!(a
        .check_same(&shifted)
        .unwrap_err()
        .to_string()
        .contains("origin.x"));
    let f32_origin = GridGeometry::new(
        Pose2::new(f64::from(-15.5_f32), f64::from(-25.5_f32), 0.0),
        0.1,
        310,
        510,
    )
    .unwrap();
    assert!(a.is_same(&f32_origin));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn every_cell_centre_lies_in_its_cell(
        x in -50.0..50.0f64, y in -50.0..50.0f64, yaw in -3.2..3.2f64,
        resolution in 0.01..1.0f64, width in 1usize..60, height in 1usize..60,
        index_seed in any::<usize>(),
    ) {
        let g = GridGeometry::new(Pose2::new(x, y, yaw), resolution, width, height).unwrap();
        let cell = g.cell(index_seed % g.cell_count()).unwrap();
        let (cx, cy) = g.cell_center(cell);
        prop_assert_eq!(g.world_to_cell(cx, cy), Some(cell));
        let (gx, gy) = g.world_to_grid(cx, cy);
        prop_assert!((gx - (cell.x as f64 + 0.5)).abs() < 1e-6);
        prop_assert!((gy - (cell.y as f64 + 0.5)).abs() < 1e-6);
        prop_assert_eq!(g.index(cell).and_then(|i| g.cell(i)), Some(cell));
        prop_assert_eq!(g.index(Cell::new(width, 0)), None);
    }

    #[test]
    fn f32_rounding_is_always_accepted(resolution in 0.001..2.0f64, x in -1e3..1e3f64, y in -1e3..1e3f64) {
        let exact = GridGeometry::new(Pose2::new(x, y, 0.0), resolution, 10, 10).unwrap();
        let rounded = GridGeometry::new(
            Pose2::new(f64::from(x as f32), f64::from(y as f32), 0.0),
            f64::from(resolution as f32),
            10,
            10,
        )
        .unwrap();
        prop_assert!(exact.check_same(&rounded).is_ok());
        let other = GridGeometry::new(Pose2::new(x, y, 0.0), resolution * 1.001, 10, 10).unwrap();
        prop_assert!(exact.check_same(&other).is_err());
    }
}
