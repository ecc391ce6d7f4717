//! The `pass-through` command: `check` prints every floor check and exits 0, 1 naming the first
//! failure, or 2 for bad usage; `floorplan` writes the map_server map and Figure 6.

use std::process::Command;

use del_grid::mapfile::load_map;
use del_grid::{Cell, Thresholds};
use pass_through::figures::{floor_plan_picture, map_with_track, AMBER, LOAD, TRACK, WALL};
use pass_through::layout::{Layout, REPORT_LAYOUT};

fn pass_through(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_pass-through"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_passes_on_the_report_and_names_the_first_failure_otherwise() {
    let (code, stdout, _) = pass_through(&["check"]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("12 of 12 checks passed"), "{stdout}");
    assert!(stdout.contains(
        "pass  through t2: the carrier reaches the dock once t2 is known open: route 43.1 m"
    ));

    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("narrow.toml");
    let text = REPORT_LAYOUT
        .replacen(
            "name = \"t2\"\nx = 0.0\nwidth = 2.6",
            "name = \"t2\"\nx = 0.0\nwidth = 0.6",
            1,
        )
        .replacen("width = 1.8", "width = 0.5", 1);
    std::fs::write(&broken, text).unwrap();
    let (code, stdout, stderr) = pass_through(&["check", "--layout", broken.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(stdout.contains("FAIL  through t2"), "{stdout}");
    assert!(
        stderr.contains("floor check failed: through t2: the carrier reaches the dock once t2 is known open: bay t2: 0.00 m wide after the 0.35 m inflation"),
        "{stderr}"
    );

    // A layout refused names its field and line.
    std::fs::write(
        &broken,
        REPORT_LAYOUT.replacen("x = -10.44", "x = -40.0", 1),
    )
    .unwrap();
    let (code, _, stderr) = pass_through(&["check", "--layout", broken.to_str().unwrap()]);
    assert_eq!(code, 1);
    let line = REPORT_LAYOUT[..REPORT_LAYOUT.find("x = -10.44").unwrap()]
        .matches('\n')
        .count()
        + 1;
    assert!(
        stderr.contains(&format!("narrow.toml:{line}:5: bay[0].x:")),
        "{stderr}"
    );

    for bad in [&["check", "--bogus"][..], &["frobnicate"], &["floorplan"]] {
        assert_eq!(pass_through(bad).0, 2, "{bad:?}");
    }
}

#[test]
fn floorplan_writes_a_map_that_reads_back_and_figure_6() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan");
    let (code, stdout, stderr) =
        pass_through(&["floorplan", "--out", out.to_str().unwrap(), "--world", "t1"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let loaded = load_map(out.join("floorplan.yaml")).unwrap();
    let layout = Layout::report();
    // The map reads back cell for cell: the bays unknown (205 is unknown under 0.196).
    let t = Thresholds::default();
    let classify = |data: &[i8]| data.iter().map(|&v| t.classify(v)).collect::<Vec<_>>();
    assert_eq!(
        classify(loaded.grid.data()),
        classify(layout.floor_plan().data())
    );
    assert!(out.join("floorplan.png").exists());
    assert_eq!(
        pass_through(&["floorplan", "--out", out.to_str().unwrap(), "--world", "t9"]).0,
        1
    );
}

#[test]
fn figure_6_draws_bays_amber_and_a_worlds_loads_apart() {
    let layout = Layout::report();
    let g = *layout.geometry();
    let t2 = layout.bay_named("t2").unwrap();
    let t1 = layout.bay_named("t1").unwrap();
    let picture = floor_plan_picture(&layout, Some(t2), 1);
    assert_eq!((picture.width(), picture.height()), (310, 510));
    let at = |x: f64, y: f64| picture.at_cell(g.world_to_cell(x, y).unwrap()).unwrap();
    // The open bay's interior: amber, as unknown as the others in the plan.
    assert_eq!(at(0.55, -2.05), AMBER);
    // t1 holds a load in the t2 world: hatched in red over the amber.
    let load = layout.load_in(t1);
    let cells: Vec<Cell> = pass_through::layout::cells_of(&g, &load).cells().collect();
    let red = cells
        .iter()
        .filter(|&&c| picture.at_cell(c) == Some(LOAD))
        .count();
    let amber = cells
        .iter()
        .filter(|&&c| picture.at_cell(c) == Some(AMBER))
        .count();
    assert!(
        red > cells.len() / 3 && amber > 0,
        "{red} red, {amber} amber of {}",
        cells.len()
    );
    // A rack and the hall's wall band are dark; the plan alone draws no load.
    assert_eq!(at(-5.0, -9.0), WALL);
    assert_eq!(at(-15.3, 0.0), WALL);
    let plain = floor_plan_picture(&layout, None, 1);
    assert!(cells.iter().all(|&c| plain.at_cell(c) != Some(LOAD)));
    // North is up: the dock (north) is drawn above the carrier's start (south).
    let dock = g.world_to_cell(0.0, 22.0).unwrap();
    assert!(
        picture
            .pixel(dock.x, picture.height() - 1 - dock.y)
            .unwrap()
            != WALL
    );
    assert!(picture.height() - 1 - dock.y < picture.height() / 2);
}

#[test]
fn a_robots_map_is_drawn_with_its_track() {
    let layout = Layout::report();
    let track: Vec<del_grid::Pose2> = (0..50)
        .map(|i| del_grid::Pose2::new(0.0, -22.0 + 0.2 * f64::from(i), std::f64::consts::FRAC_PI_2))
        .collect();
    let picture = map_with_track(layout.floor_plan(), &track, 2);
    let g = *layout.geometry();
    // Midway along the track, the pixel on it is the track's colour.
    let cell = g.world_to_cell(0.0, -17.0).unwrap();
    let (x, y) = (2 * cell.x + 1, 2 * (g.height() - 1 - cell.y) + 1);
    let hit = (x.saturating_sub(2)..x + 2)
        .any(|px| (y.saturating_sub(2)..y + 2).any(|py| picture.pixel(px, py) == Some(TRACK)));
    assert!(hit);
    // Unknown cells are map_saver's grey.
    assert_eq!(
        picture.at_cell(g.world_to_cell(0.55, -2.05).unwrap()),
        Some([205; 3])
    );
    let dir = tempfile::tempdir().unwrap();
    let files = pass_through::figures::write_map_with_track(
        dir.path(),
        "carrier",
        layout.floor_plan(),
        &track,
    )
    .unwrap();
    assert!(files.iter().all(|p| p.exists()), "{files:?}");
}

#[test]
fn scene_lists_every_box_the_simulator_collides_with() {
    let layout = Layout::report();
    let scene: serde_json::Value = serde_json::from_str(&layout.scene_json()).unwrap();
    let solids = scene["solids"].as_array().unwrap();
    // Four walls; the block's 4 rows cut into 4 stretches by 3 bays; 11 floor rows, both sides.
    assert_eq!(solids.len(), 4 + 4 * 4 + 2 * 11);
    assert_eq!(
        solids.iter().filter(|b| b["kind"] == "rack").count(),
        layout.racks().len()
    );
    let sim = pass_through::sim::Simulator::new(
        &layout,
        layout.default_world(),
        pass_through::sim::SimConfig::new(),
    )
    .unwrap();
    // The simulator's boxes are the solids and the default world's two loads.
    assert_eq!(sim.boxes().boxes().len(), solids.len() + 2);
    let worlds = scene["worlds"].as_array().unwrap();
    assert_eq!(worlds.len(), 3);
    assert!(worlds
        .iter()
        .all(|w| w["loads"].as_array().unwrap().len() == 2));
    assert_eq!(scene["default_world"], "t2");
    assert_eq!(scene["grid"]["width"], 310);
    assert_eq!(scene["robots"][0]["covers"], "t1");
    let (code, stdout, _) = pass_through(&["scene", "--out", "-"]);
    assert_eq!(code, 0);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&stdout).unwrap(),
        scene
    );
    // The scene's own world is the default one; its loads are that world's entry.
    assert_eq!(scene["open"], "t2");
    assert_eq!(scene["loads"], worlds[1]["loads"]);
    // The simulator's steps and noise, as the simulator's defaults hold them.
    let config = pass_through::sim::SimConfig::new();
    assert_eq!(scene["sim"]["control_period"], config.control_period());
    assert_eq!(scene["sim"]["physics_step"], config.physics_step());
    assert_eq!(
        scene["lidar"]["range_sigma"],
        config.lidar_noise().range_sigma
    );
    assert_eq!(scene["lidar"]["dropout"], config.lidar_noise().dropout);
    let carrier = &scene["robots"][2];
    assert_eq!(
        carrier["odometry"]["yaw_bias"],
        config.odometry_noise().yaw_bias
    );
    assert_eq!(
        carrier["odometry_drift"]["yaw_bias"],
        pass_through::sim::OdometryNoise::drifted().yaw_bias
    );
    // Another world by its open bay; an unknown one is refused by name.
    let (code, stdout, _) = pass_through(&["scene", "--out", "-", "--open", "t1"]);
    assert_eq!(code, 0);
    let t1: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(t1["open"], "t1");
    assert_eq!(t1["loads"], worlds[0]["loads"]);
    let (code, _, stderr) = pass_through(&["scene", "--out", "-", "--open", "t9"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("no bay named \"t9\""), "{stderr}");
}

#[test]
fn run_refuses_an_unknown_world_a_failing_floor_and_a_policy_of_another_problem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    // An unknown world is bad usage, named with the choices.
    let (code, _, stderr) = pass_through(&["run", "--open", "t9", "--out", out]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--open t9") && stderr.contains("t1, t2, t3 (or all)"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // A floor that fails a check: refused before anything moves, the check named.
    let narrow = dir.path().join("narrow.toml");
    let text = REPORT_LAYOUT
        .replacen(
            "name = \"t2\"\nx = 0.0\nwidth = 2.6",
            "name = \"t2\"\nx = 0.0\nwidth = 0.6",
            1,
        )
        .replacen("width = 1.8", "width = 0.5", 1);
    std::fs::write(&narrow, text).unwrap();
    let (code, _, stderr) = pass_through(&["run", "--layout", narrow.to_str().unwrap()]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("floor check failed: through t2:"),
        "{stderr}"
    );
    // A policy that does not solve the problem (crossing t2 before anybody knows anything),
    // one naming an action the problem does not have, and a file that is not a policy: each
    // refused naming the file.
    for (file, body, why) in [
        (
            "rash.json",
            r#"{"root": 0, "nodes": [{"action": "cross_carrier_t2", "sensing": false,
                "branches": [{"event": null, "next": null}]}]}"#,
            "not a policy of the pass-through problem",
        ),
        (
            "alien.json",
            r#"{"root": 0, "nodes": [{"action": "fly_carrier_t2", "sensing": false,
                "branches": [{"event": null, "next": null}]}]}"#,
            "fly_carrier_t2",
        ),
        ("broken.json", "{", "not JSON"),
    ] {
        let path = dir.path().join(file);
        std::fs::write(&path, body).unwrap();
        let (code, _, stderr) = pass_through(&["run", "--policy", path.to_str().unwrap()]);
        assert_eq!(code, 1, "{file}: {stderr}");
        assert!(
            stderr.contains(file) && stderr.contains(why),
            "{file}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    let missing = dir.path().join("missing.json");
    let (code, _, stderr) = pass_through(&["run", "--policy", missing.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(stderr.contains("missing.json"), "{stderr}");
    let (code, _, stderr) = pass_through(&["run", "--time-limit", "-1"]);
    assert_eq!(code, 2, "{stderr}");
}

/// A run that cannot finish in its time limit ends, writes `reached_goal: false` and the reason
/// into summary.json, and exits 1 naming it; never a hang.
#[test]
fn a_run_past_its_time_limit_writes_the_reason_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t2");
    let (code, stdout, stderr) = pass_through(&[
        "run",
        "--open",
        "t2",
        "--time-limit",
        "3",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stderr.contains("time limit of 3 s passed"), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["reached_goal"], false);
    assert!(summary["reason"]
        .as_str()
        .unwrap()
        .contains("time limit of 3 s passed"));
    assert!(summary["sim_s"].as_f64().unwrap() < 4.0);
    assert!(out.join("run.jsonl").exists() && out.join("floorplan.png").exists());
    // The policy the run was given by file runs as the one it plans.
    let policy = dir.path().join("policy.json");
    let plan = pass_through::executor::MissionPlan::new(&Layout::report()).unwrap();
    std::fs::write(&policy, plan.policy.to_json().to_string()).unwrap();
    let (code, stdout, _) = pass_through(&[
        "run",
        "--policy",
        policy.to_str().unwrap(),
        "--time-limit",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 1);
    assert!(stdout.contains("Table 4: the open = t2 world"), "{stdout}");
}
