//! The report's Section 11 defects that belong to the mission's layer, each as a test against
//! the real computation (the other two of the four live beside their code:
//! `knowledge::tests::unknown_written_as_205_stays_unknown_and_a_float32_resolution_is_accepted`
//! and `nav::tests::out_of_the_pinned_corner`; `cli::floorplan_writes_a_map_that_reads_back_and_figure_6`
//! reads the written map back at the map-saver threshold):
//!
//! - *every cell of a wider region*: the corridor a survey reads excludes the inflation band,
//!   so cells a laser at the mouth sees only at grazing incidence cannot keep a verdict open;
//! - *unknown written as free*: a floor plan written with unknown as grey 205 and read back
//!   leaves the bays unknown in a robot's knowledge map, so no bay arrives open;
//! - *a float32 resolution*: a map whose resolution crossed a message as a float32 is fused by
//!   an exchange, not refused as lying on another grid;
//! - *a scout pinned at an aisle end*: on the report's floor, in the simulator, a scout standing
//!   0.3 m from a rack end, facing it, gets round the row to its goal.

use del_grid::{Cell, CellState, GridGeometry, OccupancyGrid, Pose2, Thresholds, Verdict, FREE};
use pass_through::knowledge::KnowledgeNode;
use pass_through::layout::{Layout, REPORT_LAYOUT};

#[test]
fn the_corridor_excludes_the_inflation_band_and_its_reading_ignores_the_band() {
    let layout = Layout::report();
    let plan = layout.plan();
    let g = *layout.geometry();
    let t = Thresholds::default();
    let walls: Vec<(f64, f64)> = layout
        .floor_plan()
        .data()
        .iter()
        .enumerate()
        .filter(|&(_, &v)| t.classify(v) == CellState::Occupied)
        .map(|(i, _)| g.cell_center(Cell::new(i % g.width(), i / g.width())))
        .collect();
    let inflation = layout.inflation();
    for bay in layout.bay_ids() {
        let corridor = plan.corridor(bay);
        let mut band = Vec::new();
        for cell in plan.interior(bay).cells() {
            // Brute force: the cell's distance to the nearest wall cell of the plan.
            let (x, y) = g.cell_center(cell);
            let nearest = walls
                .iter()
                .map(|w| (w.0 - x).hypot(w.1 - y))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(
                corridor.contains(cell),
                nearest > inflation + 1e-9,
                "{cell:?}: {nearest} m from a wall"
            );
            if !corridor.contains(cell) {
                band.push(cell);
            }
        }
        assert!(band.len() >= 6 * 36, "{} band cells", band.len());
        // A scout whose own map has every corridor cell free and the band unobserved (what a
        // laser at the mouth leaves at grazing incidence) reads the bay clear.
        let mut own = OccupancyGrid::unknown(g);
        for cell in corridor.cells() {
            own.set(cell, FREE).unwrap();
        }
        let mut node = KnowledgeNode::new(&layout, layout.robot_named("west").unwrap());
        node.update_own(&own);
        let reading = node.read_own(bay);
        assert_eq!(reading.verdict, Verdict::Clear, "{reading}");
        assert_eq!(reading.observed, corridor.len());
    }
}

#[test]
fn a_floor_plan_written_with_unknown_as_205_arrives_unknown_and_a_float32_grid_is_fused() {
    let layout = Layout::report();
    let dir = tempfile::tempdir().unwrap();
    let yaml = dir.path().join("floorplan.yaml");
    del_grid::mapfile::save_map(layout.floor_plan(), &yaml, &Default::default()).unwrap();
    let loaded = del_grid::mapfile::load_map(&yaml).unwrap().grid;
    let mut carrier = KnowledgeNode::new(&layout, layout.carrier());
    carrier.receive("plan", &loaded).unwrap();
    for bay in layout.bay_ids() {
        let reading = carrier.read(bay);
        assert_eq!(reading.observed, 0, "{reading}");
        assert_eq!(reading.verdict, Verdict::Undecided);
    }
    // The geometry as a message carries it: the resolution rounded to a float32.
    let g = *layout.geometry();
    let sent = GridGeometry::new(
        Pose2::new(g.origin().x, g.origin().y, 0.0),
        f64::from(g.resolution() as f32),
        g.width(),
        g.height(),
    )
    .unwrap();
    let t1 = layout.bay_named("t1").unwrap();
    let mut map = OccupancyGrid::unknown(sent);
    for cell in layout.plan().corridor(t1).cells() {
        map.set(cell, FREE).unwrap();
    }
    let report = carrier.receive("west", &map).unwrap();
    assert_eq!(
        report.newly_known_per_region[t1.index()],
        layout.plan().corridor(t1).len()
    );
    assert_eq!(carrier.read(t1).verdict, Verdict::Clear);
}

/// The pinned scout on the report's floor: west stands 0.3 m south of the storage row at
/// y = -12 (its face at y = -12.44), 0.3 m in from the row's west end, inside the inflation and
/// facing the rack; its goal is north of the row, round its end. Its laser holds it against the
/// rack; after two seconds it backs off, plans again and arrives. (On this floor, whose row ends
/// are 1.7 m from the wall, a scout without the back-off also frees itself, by its periodic
/// replanning, after about six seconds held; the report's floor of 1.2 m did not let it.)
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator with SLAM: run in release (make mission-test)"
)]
fn a_scout_pinned_at_a_row_end_gets_round_it() {
    use pass_through::nav::{drive, DriveConfig, DriveOutcome, FollowerConfig, Goal, Navigator};
    use pass_through::sim::{SimConfig, Simulator};
    use pass_through::slam::{Slam, SlamConfig};

    let text = REPORT_LAYOUT.replacen(
        "start = { x = -8.0, y = -13.5, yaw_deg = 180.0 }",
        "start = { x = -13.0, y = -12.74, yaw_deg = 90.0 }",
        1,
    );
    assert_ne!(text, REPORT_LAYOUT);
    let layout = Layout::from_toml(&text).unwrap();
    let west = layout.robot_named("west").unwrap();
    let goal = (-14.15, -10.5);
    let drive_from_start = |pinned_after: Option<f64>| {
        let mut sim = Simulator::new(&layout, layout.default_world(), SimConfig::new()).unwrap();
        let mut slams: Vec<Option<Slam>> = (0..layout.robots().len() as u32)
            .map(|i| {
                let id = pass_through::world::RobotId::new(i);
                (id == west).then(|| Slam::for_robot(&layout, id, SlamConfig::default()).unwrap())
            })
            .collect();
        for o in sim.observe() {
            if let Some(Some(slam)) = slams.get_mut(o.robot.index()) {
                slam.update(&o);
            }
        }
        let spec = layout.robot(west);
        let config = DriveConfig::default()
            .with_follower(
                FollowerConfig::for_radius(spec.radius)
                    .with_max_linear(spec.max_linear)
                    .with_max_angular(spec.max_angular),
            )
            .with_pinned_after(pinned_after)
            .with_time_limit(60.0);
        let mut navigator = Navigator::new(Goal::at(goal.0, goal.1), config);
        let nav = pass_through::nav::NavMapConfig::default().with_inflation(layout.inflation());
        let report = drive(
            &mut sim,
            west,
            &mut slams,
            layout.floor_plan(),
            &nav,
            &mut navigator,
        )
        .unwrap();
        (report, sim.true_pose(west))
    };
    let (report, truth) = drive_from_start(Some(2.0));
    assert_eq!(report.outcome, DriveOutcome::Arrived, "{report:?}");
    assert!(
        report.stats.backoffs >= 1 && report.stats.held_steps > 0,
        "{report:?}"
    );
    assert!(
        (truth.x - goal.0).hypot(truth.y - goal.1) < 0.3,
        "{truth:?}"
    );
}
