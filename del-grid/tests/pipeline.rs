//! An end-to-end run of the map layer: scouts map a bay by laser, their maps cross a file and a
//! float32 resolution, are resampled onto the floor plan, fused into the carrier's knowledge map,
//! read region by region, and drawn.

use del_grid::mapfile::{load_map, save_map, SaveOptions};
use del_grid::resample::resample;
use del_grid::scan::{integrate_scan_with, LaserScan, ScanCache};
use del_grid::{
    render, GridGeometry, KnowledgeMap, LogOddsConfig, LogOddsGrid, OccupancyGrid, Pose2, Region,
    Thresholds, Verdict,
};

/// The floor around one bay: racks at |x| in [1.3, 3] for |y| < 2, walls at |x| = 3.9, |y| = 4.9.
fn is_solid(x: f64, y: f64) -> bool {
    let rack = y.abs() < 2.0 && (1.3..3.0).contains(&x.abs());
    rack || x.abs() > 3.9 || y.abs() > 4.9
}

/// A scan from `pose` by marching each beam through the floor.
fn scan_at(pose: Pose2) -> LaserScan {
    let increment = std::f64::consts::TAU / 360.0;
    let ranges = (0..360)
        .map(|beam| {
            let heading = pose.yaw + beam as f64 * increment;
            let mut range = 0.0;
            while range < 6.0
                && !is_solid(
                    pose.x + range * heading.cos(),
                    pose.y + range * heading.sin(),
                )
            {
                range += 0.005;
            }
            range as f32
        })
        .collect();
    LaserScan::new(0.0, increment, 0.1, 5.0, ranges).unwrap()
}

/// A robot's own map after a few scans from each of its poses.
fn survey(geometry: GridGeometry, poses: &[Pose2]) -> OccupancyGrid {
    let mut grid = LogOddsGrid::new(geometry, LogOddsConfig::default());
    let mut cache = ScanCache::new();
    for &pose in poses {
        let scan = scan_at(pose);
        for _ in 0..4 {
            integrate_scan_with(&mut cache, &mut grid, pose, &scan);
        }
    }
    grid.to_occupancy()
}

#[test]
fn scouts_to_carrier_through_files_and_f32_geometry() {
    let plan = GridGeometry::new(Pose2::new(-4.0, -5.0, 0.0), 0.05, 160, 200).unwrap();
    let interior = Region::from_box(plan, (-1.3, -2.0), (1.3, 2.0)).unwrap();
    let racks = Region::from_box(plan, (-3.0, -2.0), (-1.3, 2.0))
        .unwrap()
        .union(&Region::from_box(plan, (1.3, -2.0), (3.0, 2.0)).unwrap())
        .unwrap();
    let corridor = interior.corridor(&racks, 0.35).unwrap();
    assert_eq!(corridor.len(), 38 * 80);

    // The scouts map on their own grids: the resolution as a float32 carried it, and an origin
    // a cell and a half off the plan's.
    let scout_grid = GridGeometry::new(
        Pose2::new(-4.075, -5.075, 0.0),
        f64::from(0.05_f32),
        164,
        204,
    )
    .unwrap();
    let west = survey(
        scout_grid,
        &[Pose2::new(-0.6, -3.5, 1.57), Pose2::new(-0.6, 0.0, 1.57)],
    );
    let east = survey(scout_grid, &[Pose2::new(0.6, -3.5, 1.57)]);

    // West's map crosses a file, as map_saver would write it.
    let dir = tempfile::tempdir().unwrap();
    save_map(&west, dir.path().join("west.yaml"), &SaveOptions::default()).unwrap();
    let west_loaded = load_map(dir.path().join("west.yaml")).unwrap().grid;
    assert_eq!(west_loaded.geometry(), west.geometry());

    let mut knowledge = KnowledgeMap::new(plan, Thresholds::default());
    let own = knowledge.add_source("carrier");
    let west_id = knowledge.add_source("west");
    let east_id = knowledge.add_source("east");
    let t2 = knowledge.add_region("t2", corridor.clone()).unwrap();

    // Without resampling the sender's grid is refused, naming both geometries.
    let refused = knowledge
        .merge(west_id, &west_loaded)
        .unwrap_err()
        .to_string();
    assert!(refused.contains("width"), "{refused}");

    let report = knowledge
        .merge(west_id, &resample(&west_loaded, plan))
        .unwrap();
    assert!(report.newly_known > 0);
    let west_reading = knowledge.read(t2).unwrap();
    assert_ne!(west_reading.verdict, Verdict::Blocked, "{west_reading}");
    let report = knowledge.merge(east_id, &resample(&east, plan)).unwrap();
    assert_eq!(
        report.contradictions.per_region[t2], 0,
        "the scouts agree on the bay"
    );
    let fused = knowledge.read(t2).unwrap();
    assert!(fused.observed >= west_reading.observed);
    assert_eq!(fused.occupied, 0, "{}", fused.describe("corridor"));

    // The carrier's own map draws a wall across the bay's middle: a contradiction with what it
    // was told, located in t2.
    let mut seen = OccupancyGrid::unknown(plan);
    for x in 0..plan.width() {
        let cell = del_grid::Cell::new(x, 100);
        if corridor.contains(cell) {
            seen.set(cell, 100).unwrap();
        }
    }
    let report = knowledge.merge(own, &seen).unwrap();
    let told_free = corridor
        .cells()
        .filter(|c| c.y == 100)
        .filter(|&c| {
            knowledge
                .layer(west_id)
                .unwrap()
                .get(c)
                .is_some_and(|v| (0..=20).contains(&v))
        })
        .count();
    assert!(told_free > 0);
    assert!(report.contradictions.per_region[t2] >= told_free);
    assert_eq!(knowledge.read(t2).unwrap().verdict, Verdict::Blocked);
    assert_eq!(knowledge.read_layer(own, t2).unwrap().occupied, 38);

    // Pictures of it all decode as PNG.
    let mut picture = render::provenance(&knowledge);
    render::outline(&mut picture, &corridor, [255, 0, 0]).unwrap();
    let png = picture.scaled(2).unwrap().encode_png().unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
}
