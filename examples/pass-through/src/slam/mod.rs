//! SLAM per robot: each robot its own log-odds map and its own pose estimate, corrected by a
//! correlative scan matcher against that map.
//!
//! - [`Slam`] (in `mapper`): odometry predicts, [`ScanMatcher`] corrects, the scan is integrated
//!   into the robot's own [`del_grid::LogOddsGrid`] by del-grid's scan integration.
//! - [`ScanMatcher`] (in `matcher`): Olson's correlative matcher, multi-resolution branch and
//!   bound over [`LookupTable`]s (in `lookup`) kept in a scratch [`Cache`].
//! - [`PoseError`] and the rigid-motion helpers (in `pose`); [`read_face`] and [`face_drift`]
//!   (in `drift`): where a map draws a wall face the layout places, as Section 8 measures the
//!   rack ends.
//!
//! The floor plan every robot holds may enter the matcher as a prior ([`Slam::with_prior`]):
//! it is common knowledge (Section 1 of the report), and a robot that holds the plan of its
//! building and does not localise against it drifts as the report's carrier did (Section 8). It
//! never enters the robot's own map, so every reading of a region stays a reading of what the
//! robot's own laser saw. [`Slam::new`] is a bare mapper without it; [`Slam::for_robot`] (in
//! `floor`) is the SLAM a robot of a layout runs in the mission, with the plan's cells and the
//! exact faces of its hall and racks ([`floor_surfaces`]) as the prior.

mod drift;
mod error;
mod floor;
mod lookup;
mod mapper;
mod matcher;
mod pose;
#[cfg(test)]
pub(crate) mod synthetic;

pub use drift::{face_drift, face_offset_from_hits, read_face, FaceReading, WallFace};
pub use error::{Error, ErrorKind};
pub use floor::{floor_surfaces, PRIOR_SPACING};
pub use lookup::LookupTable;
pub use mapper::{Slam, SlamConfig, SlamStats, SlamUpdate, TrackPoint};
pub use matcher::{
    surface_points, Cache, HitMeans, MapEvidence, MatchOutcome, MatcherConfig, ScanMatch,
    ScanMatcher, Unmatched,
};
pub use pose::{between, compose, transform_point, wrap_angle, PoseError};

#[cfg(test)]
mod tests {
    use super::synthetic::{Boxes, Noise};
    use super::*;
    use crate::world::{Observation, RobotId};
    use del_grid::scan::integrate_scan;
    use del_grid::{Cell, CellState, GridGeometry, LogOddsConfig, LogOddsGrid, Pose2, Thresholds};

    fn geometry() -> GridGeometry {
        GridGeometry::new(Pose2::new(-1.0, -1.0, 0.0), 0.1, 100, 80).unwrap()
    }

    fn cluttered() -> Boxes {
        Boxes::room(
            8.0,
            6.0,
            &[
                (2.0, 2.0, 2.6, 2.4),
                (5.0, 1.0, 5.3, 3.0),
                (3.5, 4.2, 4.5, 4.6),
            ],
        )
    }

    /// A map built from exact scans at a few true poses.
    fn mapped(world: &Boxes, poses: &[Pose2]) -> LogOddsGrid {
        let mut map = LogOddsGrid::new(geometry(), LogOddsConfig::default());
        for &pose in poses {
            integrate_scan(&mut map, pose, &world.scan(pose, |_| 0.0));
        }
        map
    }

    fn hit_means(world: &Boxes, poses: &[Pose2]) -> HitMeans {
        let mut hits = HitMeans::new(geometry());
        for &pose in poses {
            hits.record(pose, &world.scan(pose, |_| 0.0));
        }
        hits
    }

    #[test]
    fn matcher_recovers_a_known_offset() {
        let world = cluttered();
        let truth = Pose2::new(3.6, 2.9, 0.4);
        let map = mapped(&world, &[truth, Pose2::new(4.0, 3.2, -1.0)]);
        let t = Thresholds::default();
        let hits = hit_means(&world, &[truth, Pose2::new(4.0, 3.2, -1.0)]);
        let evidence = MapEvidence::new(&map, &t).with_hits(&hits).unwrap();
        // Recovering an offset as large as the window is the likelihood's work alone: no
        // motion prior (the default's would rightly doubt a 0.2 m correction between scans).
        let flat = MatcherConfig::default()
            .with_translation_sigma(f64::INFINITY)
            .with_rotation_sigma(f64::INFINITY);
        let matcher = ScanMatcher::new(flat).unwrap();
        let mut noise = Noise(7);
        let scan = world.scan(truth, |_| 0.01 * noise.uniform());
        for offset in [
            Pose2::new(0.17, -0.12, 2.5_f64.to_radians()),
            Pose2::new(-0.22, 0.0, 0.0),
            Pose2::new(0.0, 0.0, -3.2_f64.to_radians()),
        ] {
            let predicted = Pose2::new(
                truth.x + offset.x,
                truth.y + offset.y,
                truth.yaw + offset.yaw,
            );
            let before = PoseError::between(predicted, truth);
            let outcome = matcher.match_scan(&mut Cache::new(), &evidence, &scan, predicted);
            let MatchOutcome::Matched(m) = outcome else {
                panic!("{outcome:?}");
            };
            let after = PoseError::between(m.pose, truth);
            assert!(
                after.translation <= 0.05,
                "{offset:?}: {after:?} (from {before:?})"
            );
            assert!(
                after.heading <= 1.0_f64.to_radians(),
                "{offset:?}: {after:?}"
            );
            assert!(m.score > m.predicted_score, "{m:?}");
            assert!(
                m.blocks_searched < m.blocks,
                "branch and bound pruned nothing: {m:?}"
            );
        }
    }

    #[test]
    fn branch_and_bound_finds_the_exhaustive_optimum() {
        let world = cluttered();
        let truth = Pose2::new(1.5, 4.0, -2.0);
        let map = mapped(&world, &[truth, Pose2::new(2.0, 1.0, 0.5)]);
        let t = Thresholds::default();
        let hits = hit_means(&world, &[truth, Pose2::new(2.0, 1.0, 0.5)]);
        let evidence = MapEvidence::new(&map, &t).with_hits(&hits).unwrap();
        // Both with the default prior and without one.
        for config in [
            MatcherConfig::default(),
            MatcherConfig::default().with_translation_sigma(f64::INFINITY),
        ] {
            let matcher = ScanMatcher::new(config).unwrap();
            let mut noise = Noise(11);
            let mut matched = 0;
            for _ in 0..6 {
                let scan = world.scan(truth, |_| 0.02 * noise.uniform());
                let predicted = Pose2::new(
                    truth.x + 0.2 * noise.uniform(),
                    truth.y + 0.2 * noise.uniform(),
                    truth.yaw + 0.05 * noise.uniform(),
                );
                let fast = matcher.match_scan(&mut Cache::new(), &evidence, &scan, predicted);
                let slow =
                    matcher.match_scan_exhaustive(&mut Cache::new(), &evidence, &scan, predicted);
                match (fast, slow) {
                    (MatchOutcome::Matched(a), MatchOutcome::Matched(b)) => {
                        assert_eq!((a.pose, a.score), (b.pose, b.score));
                        assert!(a.blocks_searched * 4 < b.blocks_searched, "{a:?} {b:?}");
                        matched += 1;
                    }
                    (a, b) => assert_eq!(a, b),
                }
            }
            assert!(matched >= 3, "{config:?}: {matched}");
        }
    }

    #[test]
    fn an_empty_map_or_a_short_scan_is_not_matched() {
        let world = cluttered();
        let map = LogOddsGrid::new(geometry(), LogOddsConfig::default());
        let t = Thresholds::default();
        let matcher = ScanMatcher::new(MatcherConfig::default()).unwrap();
        let pose = Pose2::new(4.0, 3.0, 0.0);
        let scan = world.scan(pose, |_| 0.0);
        let outcome =
            matcher.match_scan(&mut Cache::new(), &MapEvidence::new(&map, &t), &scan, pose);
        assert_eq!(outcome, MatchOutcome::Unmatched(Unmatched::EmptyMap));
        let far = Boxes::room(100.0, 100.0, &[]).scan(Pose2::new(50.0, 50.0, 0.0), |_| 0.0);
        let outcome =
            matcher.match_scan(&mut Cache::new(), &MapEvidence::new(&map, &t), &far, pose);
        assert_eq!(outcome, MatchOutcome::Unmatched(Unmatched::TooFewPoints(0)));
        let bad = MatcherConfig::default().with_resolution(0.0);
        assert!(ScanMatcher::new(bad)
            .unwrap_err()
            .to_string()
            .contains("resolution"));
    }

    fn observation(
        time: f64,
        odometry: Pose2,
        scan: Option<del_grid::scan::LaserScan>,
    ) -> Observation {
        Observation {
            robot: RobotId::new(0),
            time,
            odometry,
            scan,
            bumper: false,
        }
    }

    #[test]
    fn mapping_clears_the_beams_and_marks_their_ends() {
        // One wall 2 m east of the robot, which faces it.
        let world = Boxes {
            boxes: vec![(3.02, -1.0, 3.3, 7.0)],
        };
        let start = Pose2::new(1.05, 3.05, 0.0);
        let mut slam = Slam::new(geometry(), start, SlamConfig::default()).unwrap();
        let update = slam.update(&observation(
            0.0,
            Pose2::default(),
            Some(world.scan(start, |_| 0.0)),
        ));
        assert!(matches!(
            update.matched,
            Some(MatchOutcome::Unmatched(Unmatched::EmptyMap))
        ));
        let map = slam.occupancy();
        let t = Thresholds::default();
        let g = geometry();
        let state = |x: f64, y: f64| t.classify(map.get(g.world_to_cell(x, y).unwrap()).unwrap());
        // The beam straight ahead crosses x = 1.05..3.0 and ends in the wall's first column.
        for x in [1.05, 1.55, 2.05, 2.55, 2.95] {
            assert_eq!(
                state(x, 3.05),
                CellState::Unknown,
                "one miss is not yet free at {x}"
            );
        }
        assert_eq!(state(3.05, 3.05), CellState::Occupied);
        assert_eq!(state(3.35, 3.05), CellState::Unknown, "behind the wall");
        assert_eq!(
            state(0.05, 3.05),
            CellState::Unknown,
            "nothing behind the robot within range"
        );
        // Three more scans from the same place make the beam's cells free.
        for k in 1..4 {
            slam.update(&observation(
                0.1 * k as f64,
                Pose2::default(),
                Some(world.scan(start, |_| 0.0)),
            ));
        }
        let map = slam.occupancy();
        let state = |x: f64, y: f64| t.classify(map.get(g.world_to_cell(x, y).unwrap()).unwrap());
        for x in [1.05, 1.55, 2.05, 2.55, 2.95] {
            assert_eq!(state(x, 3.05), CellState::Free, "at {x}");
        }
        assert_eq!(state(3.05, 3.05), CellState::Occupied);
        assert_eq!(state(3.35, 3.05), CellState::Unknown);
        assert_eq!(map.get(Cell::new(0, 0)), Some(-1));
        assert_eq!(slam.stats().scans, 4);
    }

    /// Drives along a 6 m corridor of boxes with odometry that over-reads distance by 3 % and
    /// turns 0.02 rad per metre; returns the worst pose error, with or without the matcher and
    /// the floor plan as its prior.
    fn corridor_drive(matching: bool, prior: bool) -> PoseError {
        let world = Boxes::room(
            8.0,
            6.0,
            &[
                (1.0, 1.0, 1.6, 2.0),
                (3.0, 1.0, 3.6, 2.0),
                (5.0, 1.0, 5.6, 2.0),
                (2.0, 4.0, 2.6, 5.0),
                (4.0, 4.0, 4.6, 5.0),
            ],
        );
        let start = Pose2::new(0.8, 3.0, 0.0);
        let config = SlamConfig::default().with_matching(matching);
        let mut slam = Slam::new(geometry(), start, config).unwrap();
        if prior {
            slam = slam.with_prior(&world.plan(geometry())).unwrap();
        }
        let mut noise = Noise(3);
        let mut odometry = Pose2::default();
        let mut worst = PoseError::default();
        let dt = 0.1;
        let speed = 0.5;
        for k in 0..120 {
            let truth = Pose2::new(start.x + speed * dt * k as f64, start.y, 0.0);
            if k > 0 {
                let step = Pose2::new(1.03 * speed * dt, 0.0, 0.02 * speed * dt);
                odometry = compose(odometry, step);
            }
            let scan = world.scan(truth, |_| 0.01 * noise.uniform());
            let update = slam.update(&observation(dt * k as f64, odometry, Some(scan)));
            worst = worst.max(PoseError::between(update.pose, truth));
        }
        worst
    }

    #[test]
    fn the_matcher_removes_odometry_drift() {
        let odometry = corridor_drive(false, false);
        let own_map = corridor_drive(true, false);
        let with_plan = corridor_drive(true, true);
        assert!(odometry.translation >= 0.2, "{odometry:?}");
        // Against its own map alone the robot's map is self-consistent but drifts with it
        // (no loop closes in a corridor): the error grows, though slower than odometry's.
        assert!(
            own_map.translation <= 0.5 * odometry.translation,
            "{own_map:?} {odometry:?}"
        );
        // The floor plan anchors it.
        assert!(
            with_plan.translation <= 0.04 && with_plan.heading <= 0.01,
            "{with_plan:?}"
        );
    }

    #[test]
    fn surface_points_trace_every_edge() {
        let points = surface_points([(0.0, 0.0, 1.0, 0.5)], 0.25);
        // 4 + 2 + 4 + 2 points, each on the box's boundary.
        assert_eq!(points.len(), 12);
        assert!(points
            .iter()
            .all(|&(x, y)| (x == 0.0 || x == 1.0 || y == 0.0 || y == 0.5)
                && (0.0..=1.0).contains(&x)
                && (0.0..=0.5).contains(&y)));
        assert!(surface_points([(0.0, f64::NAN, 1.0, 1.0)], 0.1).is_empty());
    }

    #[test]
    fn the_prior_must_lie_on_the_map_grid() {
        let other = GridGeometry::new(Pose2::default(), 0.05, 10, 10).unwrap();
        let slam = Slam::new(geometry(), Pose2::default(), SlamConfig::default()).unwrap();
        let error = slam
            .with_prior(&del_grid::OccupancyGrid::free(other))
            .unwrap_err();
        assert!(
            error.to_string().contains("width") || error.to_string().contains("geometry"),
            "{error}"
        );
    }
}
