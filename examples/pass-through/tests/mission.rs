//! The mission end to end in the simulator (issue 11's "Must show"): one policy, all three
//! worlds to the dock, each on its own leaf; in the t2 world the carrier crosses t2, which the
//! formula lifted by K_carrier open(t2) and no other bay, and the region reaches the carrier
//! only after the last exchange; zero disagreements between the groundings and the model.
//!
//! Driving the simulator with SLAM is slow unoptimised, so these run in release builds only
//! (`make mission-test`, part of `make test`, runs them with `cargo test --release`, over the
//! seeds 0..MISSION_SEEDS of lidar noise and odometry drift, five by default there, one here).

use pass_through::layout::Layout;
use pass_through::run::{run_world, RunOptions, RunSummary};

fn seeds() -> Vec<u64> {
    let n = std::env::var("MISSION_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1u64);
    (0..n).collect()
}

fn run(open: &str, seed: u64) -> RunSummary {
    let layout = Layout::report();
    let world = layout.world_named(open).unwrap();
    let options = RunOptions {
        seed,
        ..RunOptions::default()
    };
    run_world(&layout, world, &options).unwrap()
}

fn check(summary: &RunSummary, open: &str) {
    let f = &summary.finish;
    assert!(
        f.reached_goal,
        "{open}: {:?}\n{:#?}",
        f.reason, summary.table
    );
    assert_eq!(f.disagreements, 0, "{open}");
    assert_eq!(f.crossed_bay.as_deref(), Some(open));
    // The carrier followed μ's witness route: from its cell through the bay to the dock, at
    // least the straight line from the south aisle to the dock, and driven within a few metres
    // of it (the route is pulled taut, and detoured locally where a stretch is no longer safe).
    let witness = f.witness_m.unwrap();
    assert!(witness > 40.0, "{open}: {witness} m");
    assert!(
        (f.route_m - witness).abs() < 6.0,
        "{open}: {} m driven, {witness} m",
        f.route_m
    );
}

fn route_checks(summary: &RunSummary, open: &str) {
    let routes = &summary.routes;
    let last = routes.last().unwrap();
    if open == "t2" {
        // Before the last exchange the carrier is not in W; after it, it is, and the formula
        // lifted t2 and nothing else.
        let before = &routes[routes.len() - 3];
        let after = &routes[routes.len() - 2];
        assert!(!before.3 && after.3, "{routes:?}");
        assert!(after.1 > before.1 && after.2 > before.2, "{routes:?}");
        assert_eq!(after.4, vec!["t2".to_owned()], "{routes:?}");
        assert_eq!(last.4, vec!["t2".to_owned()]);
        assert!(summary
            .finish
            .safe_by
            .as_deref()
            .unwrap()
            .contains("open(t2)"));
        // No exchange carried a cell of t2.
        assert!(summary
            .table
            .iter()
            .filter(|r| r.action.starts_with("share"))
            .all(|r| r.reported.contains(" 0 in t2")));
    } else {
        assert!(
            last.4.is_empty(),
            "{open}: the formula lifts nothing: {routes:?}"
        );
        assert_eq!(summary.finish.safe_by.as_deref(), Some("observed free"));
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator: run in release (make mission-test)"
)]
fn the_t2_world_crosses_a_bay_known_only_by_elimination() {
    for seed in seeds() {
        let summary = run("t2", seed);
        check(&summary, "t2");
        assert_eq!(summary.finish.leaf, Some(3), "the third leaf");
        route_checks(&summary, "t2");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator: run in release (make mission-test)"
)]
fn the_t1_world_crosses_the_bay_its_scout_saw_free() {
    for seed in seeds() {
        let summary = run("t1", seed);
        check(&summary, "t1");
        assert_eq!(summary.finish.leaf, Some(2), "the second leaf");
        route_checks(&summary, "t1");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator: run in release (make mission-test)"
)]
fn the_t3_world_crosses_the_bay_its_scout_saw_free() {
    for seed in seeds() {
        let summary = run("t3", seed);
        check(&summary, "t3");
        assert_eq!(summary.finish.leaf, Some(1), "the first leaf");
        route_checks(&summary, "t3");
    }
}

/// The drift case (Sections 8 and 13): the carrier maps at its drifting odometry's poses. Its
/// own map reproduces the report's Section 8: the lane's rack ends drawn in place at the south
/// end and sliding west as it drives north (the report: 0.3 m at y = -12, 0.45 m at y = -9);
/// inside t2, a bay it knows open by elimination, it draws a wall. The run still reaches the
/// dock, and the contradiction is logged for t2 with its cell count and what it cost W.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator: run in release (make mission-test)"
)]
fn the_drifted_carrier_logs_seen_versus_told_in_t2_and_docks() {
    use pass_through::executor::{Mission, MissionConfig};
    use pass_through::run::{write_outputs, RunInputs};
    use pass_through::sim::{OdometryNoise, SimConfig, Simulator};
    use pass_through::slam::{face_drift, WallFace};
    use pass_through::world::World;

    let layout = Layout::report();
    let world = layout.world_named("t2").unwrap();
    let sim_config = SimConfig::new().with_odometry_noise(OdometryNoise::drifted());
    let mut sim = Simulator::new(&layout, world, sim_config).unwrap();
    let mut mission = Mission::new(&layout, MissionConfig::new().with_carrier_drift()).unwrap();
    let mut observations = sim.observe();
    while mission.finish().is_none() {
        let commands = mission.step(&observations);
        observations = sim.step(&commands).unwrap();
    }
    // Where the carrier's own map draws the lane's rack ends (x = -1.5 facing east, x = 1.5
    // facing west): the mean westward shift of the two faces of each storage row.
    let own = mission.knowledge(layout.carrier()).own();
    let thresholds = del_grid::Thresholds::default();
    let west_shift = |y: f64| {
        let face = |x: f64, normal: f64| {
            let f = WallFace::new((x, y - 0.44), (x, y + 0.44), (normal, 0.0));
            face_drift(own, layout.floor_plan(), &thresholds, &f, 1.2).unwrap()
        };
        0.5 * (-face(-1.5, 1.0) + face(1.5, -1.0))
    };
    let (south, middle, north) = (west_shift(-18.0), west_shift(-12.0), west_shift(-9.0));
    assert!(south.abs() <= 0.1, "in place at y = -18: {south}");
    assert!((0.15..0.5).contains(&middle), "y = -12: {middle}");
    assert!(
        north > middle && north < 0.7,
        "y = -9: {north} after {middle}"
    );

    let dir = tempfile::tempdir().unwrap();
    let inputs = RunInputs {
        open: Some(world),
        seed: 0,
        wall_s: 1.0,
    };
    let summary = write_outputs(dir.path(), &layout, &mission, &inputs).unwrap();
    check(&summary, "t2");
    assert!(summary.finish.contradictions > 0, "{:?}", summary.finish);
    let log = std::fs::read_to_string(dir.path().join("run.jsonl")).unwrap();
    let t2: Vec<serde_json::Value> = log
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
        .filter(|e| e["kind"] == "contradiction" && e["data"]["bay"] == "t2")
        .collect();
    assert!(!t2.is_empty(), "no contradiction logged in t2");
    assert!(t2.iter().all(|e| e["data"]["cells"].as_u64().unwrap() > 0));
    // The largest count is the one the summary reports, and the wall cost W cells of the bay.
    let last = t2.last().unwrap();
    assert_eq!(
        last["data"]["cells"].as_u64().unwrap() as usize,
        summary.finish.contradictions
    );
    let (now, then) = (
        last["data"]["bay_cells_in_w"].as_u64().unwrap(),
        last["data"]["bay_cells_in_w_at_start"].as_u64().unwrap(),
    );
    assert!(now < then, "{now} of {then}");
    for file in [
        "summary.json",
        "policy.dot",
        "region.png",
        "carrier-knowledge.png",
        "contradiction-t2.png",
    ] {
        assert!(dir.path().join(file).exists(), "{file}");
    }
}

/// A run that cannot finish in time ends with `reached_goal: false` and the reason, not a hang.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator: run in release (make mission-test)"
)]
fn a_run_past_its_time_limit_ends_with_the_reason() {
    let layout = Layout::report();
    let world = layout.world_named("t2").unwrap();
    let options = RunOptions {
        mission: pass_through::executor::MissionConfig::new().with_time_limit(20.0),
        ..RunOptions::default()
    };
    let summary = run_world(&layout, world, &options).unwrap();
    assert!(!summary.finish.reached_goal);
    let reason = summary.finish.reason.unwrap();
    assert!(reason.contains("time limit"), "{reason}");
    assert!(summary.finish.sim_s < 21.0, "{}", summary.finish.sim_s);
}

/// The public writer a mission driven from elsewhere (Python, MuJoCo) uses: a mission stepped
/// by hand against the simulator, its outputs written by `write_outputs`, ends exactly as
/// `run_world` does on the same seed, and writes the same files.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "drives the simulator: run in release (make mission-test)"
)]
fn a_mission_stepped_by_hand_writes_the_outputs_run_world_writes() {
    use pass_through::executor::{Mission, MissionConfig};
    use pass_through::run::{write_outputs, RunInputs};
    use pass_through::sim::{SimConfig, Simulator};
    use pass_through::world::World;

    let layout = Layout::report();
    let t2 = layout.world_named("t2").unwrap();
    let mut world = Simulator::new(&layout, t2, SimConfig::new().with_seed(1)).unwrap();
    let mut mission = Mission::new(&layout, MissionConfig::new()).unwrap();
    let mut observations = world.observe();
    let mut taken = 0;
    while mission.finish().is_none() {
        let commands = mission.step(&observations);
        taken += mission.take_events().len();
        observations = world.step(&commands).unwrap();
    }
    taken += mission.take_events().len();
    assert_eq!(taken, mission.events().len(), "every event handed out once");
    let dir = tempfile::tempdir().unwrap();
    let inputs = RunInputs {
        open: Some(t2),
        seed: 1,
        wall_s: 1.0,
    };
    let by_hand = write_outputs(dir.path(), &layout, &mission, &inputs).unwrap();
    let other = tempfile::tempdir().unwrap();
    let options = RunOptions {
        seed: 1,
        out: Some(other.path().to_owned()),
        ..RunOptions::default()
    };
    let by_run = run_world(&layout, t2, &options).unwrap();
    assert_eq!(by_hand.finish, by_run.finish);
    assert_eq!(by_hand.figures, by_run.figures);
    assert!(by_hand
        .figures
        .contains(&"region-after-last-exchange.png".to_owned()));
    for file in by_hand.figures.iter().map(String::as_str).chain([
        "run.jsonl",
        "summary.json",
        "policy.dot",
        "table4.txt",
        "table5.txt",
    ]) {
        assert!(dir.path().join(file).exists(), "{file}");
    }
    let kinds = |d: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(d.join("run.jsonl"))
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["kind"].to_string())
            .collect()
    };
    assert_eq!(kinds(dir.path()), kinds(other.path()));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["leaf"], 3, "1-based, as Table 5 prints it");
    assert_eq!(summary["open"], "t2");
    let table = std::fs::read_to_string(dir.path().join("table5.txt")).unwrap();
    assert!(table.contains("K_carrier open(t2)"), "{table}");
    let shares = summary["time_shares"].as_object().unwrap();
    let total: f64 = shares.values().map(|v| v.as_f64().unwrap()).sum();
    assert!((total - 1.0).abs() < 1e-9, "{shares:?}");
}
