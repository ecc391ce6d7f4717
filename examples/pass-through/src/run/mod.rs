//! `pass-through run`: the mission in the simulator, one world or all three, with its outputs.
//!
//! Each run drives a [`Simulator`] of one world with a [`Mission`] (the executor sees only
//! observations), prints the report's Table 4 as the run reported it, and writes under its
//! directory `run.jsonl` (one event a line), `summary.json`, `policy.dot` and the PNG figures
//! of [`write_figures`]. A set of runs
//! prints Table 5. The simulator is the only place that knows which bay is open; the executor
//! learns it from its robots' maps.

mod pictures;
mod tables;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::executor::{
    Finish, Mission, MissionConfig, MissionError, MissionErrorKind, MissionEvent, MissionPlan,
    TableRow, Timings,
};
use crate::layout::{BayId, Layout};
use crate::sim::{OdometryNoise, SimConfig, Simulator};
use crate::world::World;

pub use pictures::{knowledge_picture, region_picture, write_figures};
pub use tables::{table_4, table_5};

/// What one run of one world produced (the fields of `summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// The open bay of the world run, when the caller said (the mission itself never knows).
    pub open: Option<String>,
    /// The seed of the world's noise.
    pub seed: u64,
    /// How the mission ended.
    #[serde(flatten)]
    pub finish: Finish,
    /// Wall-clock seconds the run took, as the caller measured it.
    pub wall_s: f64,
    /// Wall seconds of the mission's parts (planning, SLAM, fusion, μ, navigation).
    pub time: Timings,
    /// Each part's share of `wall_s`, and `rest` for the world and the loop around it.
    pub time_shares: BTreeMap<&'static str, f64>,
    /// Table 4's rows.
    pub table: Vec<TableRow>,
    /// Each route evaluation: when, |W|, iterations, carrier in W, bays lifted.
    pub routes: Vec<(String, usize, usize, bool, Vec<String>)>,
    /// The figures written, file names in the run's directory (empty when nothing was
    /// written).
    pub figures: Vec<String>,
}

/// What the caller of a mission knows that the mission does not: which world it ran in, the
/// world's seed, and the wall time the run took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunInputs {
    /// The open bay of the world (ground truth, for the floor plan figure and the summary);
    /// `None` if the caller does not say.
    pub open: Option<BayId>,
    /// The world's seed.
    pub seed: u64,
    /// Wall-clock seconds the run took.
    pub wall_s: f64,
}

/// Options of a run (the default: seed 0, nothing written, no progress, the default mission).
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// The simulator's seed.
    pub seed: u64,
    /// Where to write the outputs (`None`: nothing written).
    pub out: Option<PathBuf>,
    /// Print progress (every event as it is logged) on standard error.
    pub progress: bool,
    /// The mission's parameters.
    pub mission: MissionConfig,
    /// The report's drifted carrier (Section 8): odometry whose wheels differ by 0.1 % (the
    /// carrier's heading drifts 2.5 mrad per metre, over half a metre sideways by t2) and a carrier
    /// that maps at its odometry's poses ([`MissionConfig::with_carrier_drift`]).
    pub drift: bool,
    /// A policy to run instead of planning one (it must belong to the layout's problem).
    pub plan: Option<MissionPlan>,
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> MissionError {
    MissionError::new(MissionErrorKind::Io, format!("{}: {e}", path.display()))
}

/// The summary of `mission` as it stands: its finish (or, if it has not ended, a finish saying
/// it was cut off), its tables, routes and time shares.
pub fn summarize(layout: &Layout, mission: &Mission, inputs: &RunInputs) -> RunSummary {
    let finish = mission.finish().cloned().unwrap_or_else(|| Finish {
        reached_goal: false,
        crossed_bay: None,
        route_m: 0.0,
        sim_s: mission.now(),
        disagreements: 0,
        contradictions: 0,
        reason: Some("the run was cut off before the mission ended".into()),
        leaf: None,
        safe_by: None,
        scouts_read: String::new(),
        cross_s: 0.0,
        witness_m: None,
    });
    let time = mission.timings();
    RunSummary {
        open: inputs.open.map(|b| layout.bay(b).name.clone()),
        seed: inputs.seed,
        finish,
        wall_s: inputs.wall_s,
        time,
        time_shares: time.shares(inputs.wall_s).into_iter().collect(),
        table: mission.table().to_vec(),
        routes: mission.routes().evaluations.clone(),
        figures: Vec::new(),
    }
}

/// Writes a finished (or stopped) mission's outputs into `dir` (created if absent), whichever
/// world ran it (the Rust simulator here, MuJoCo from Python): `run.jsonl` (every event, one a
/// line), `summary.json`, `policy.dot`, the report's Tables 4 and 5 of this run as
/// `table4.txt` and `table5.txt`, and the figures of [`write_figures`]. Returns the summary
/// written.
///
/// # Errors
/// [`MissionError`] of kind `Io` naming the first file that could not be written.
pub fn write_outputs(
    dir: &Path,
    layout: &Layout,
    mission: &Mission,
    inputs: &RunInputs,
) -> Result<RunSummary, MissionError> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let dot = dir.join("policy.dot");
    std::fs::write(&dot, mission.plan().policy.to_dot()).map_err(|e| io_error(&dot, e))?;
    let path = dir.join("run.jsonl");
    let mut lines = String::new();
    for event in mission.events() {
        let line = serde_json::to_string(event).map_err(|e| io_error(&path, e))?;
        lines.push_str(&line);
        lines.push('\n');
    }
    std::fs::write(&path, lines).map_err(|e| io_error(&path, e))?;
    let mut summary = summarize(layout, mission, inputs);
    summary.figures = write_figures(layout, inputs.open, mission, dir)
        .map_err(|e| MissionError::new(MissionErrorKind::Io, e))?;
    for (name, text) in [
        ("table4.txt", table_4(&summary)),
        ("table5.txt", table_5(std::slice::from_ref(&summary))),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| io_error(&path, e))?;
    }
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&summary).map_err(|e| io_error(&path, e))?;
    std::fs::write(&path, text).map_err(|e| io_error(&path, e))?;
    Ok(summary)
}

/// Runs the world of `open` in the simulator to the end of the mission, and writes its
/// outputs with [`write_outputs`] if `options.out` says where.
///
/// # Errors
/// [`MissionError`] if the plan cannot be made or the simulator refuses its configuration, or
/// an output cannot be written. A mission that fails (a robot stuck, a grounding that
/// disagrees, the world refusing a step) is not an error: its summary says
/// `reached_goal: false` and why.
pub fn run_world(
    layout: &Layout,
    open: BayId,
    options: &RunOptions,
) -> Result<RunSummary, MissionError> {
    let started = Instant::now();
    let mut sim_config = SimConfig::new().with_seed(options.seed);
    let mut mission_config = options.mission;
    if options.drift {
        sim_config = sim_config.with_odometry_noise(OdometryNoise::drifted());
        mission_config = mission_config.with_carrier_drift();
    }
    let mut world = Simulator::new(layout, open, sim_config)
        .map_err(|e| MissionError::new(MissionErrorKind::World, e.to_string()))?;
    let plan = match &options.plan {
        Some(plan) => plan.clone(),
        None => MissionPlan::new(layout)?,
    };
    let mut mission = Mission::with_plan(layout, mission_config, plan);
    let open_name = layout.bay(open).name.clone();
    let mut observations = world.observe();
    // Past the mission's own time limit by a margin: the executor ends itself first, and this
    // bound only guards against a world whose clock does not advance.
    let max_steps = ((mission_config.time_limit() + 60.0) / 0.05) as usize * 2;
    for _ in 0..max_steps {
        let commands = mission.step(&observations);
        if options.progress {
            for event in mission.take_events() {
                progress(layout, &open_name, &world, &mission, &event);
            }
        }
        if mission.finish().is_some() {
            break;
        }
        match world.step(&commands) {
            Ok(next) => observations = next,
            Err(e) => mission.stop(format!("the world refused a step: {e}")),
        }
    }
    mission.stop("the run was cut off before the mission ended");
    if options.progress {
        for event in mission.take_events() {
            progress(layout, &open_name, &world, &mission, &event);
        }
    }
    let inputs = RunInputs {
        open: Some(open),
        seed: options.seed,
        wall_s: started.elapsed().as_secs_f64(),
    };
    match &options.out {
        Some(dir) => write_outputs(dir, layout, &mission, &inputs),
        None => Ok(summarize(layout, &mission, &inputs)),
    }
}

/// One event on the terminal, with the estimate's true error after a survey's reading.
fn progress(
    layout: &Layout,
    open_name: &str,
    world: &Simulator,
    mission: &Mission,
    event: &MissionEvent,
) {
    if event.kind == "sensed" {
        if let Some(robot) = event.robot.as_deref().and_then(|r| layout.robot_named(r)) {
            let truth = world.true_pose(robot);
            let estimate = mission.pose(robot);
            eprintln!(
                "    (measurement: {}'s estimate is off by {:.3} m, {:.3} rad)",
                event.robot.as_deref().unwrap_or_default(),
                (truth.x - estimate.x).hypot(truth.y - estimate.y),
                crate::slam::wrap_angle(truth.yaw - estimate.yaw).abs()
            );
        }
    }
    eprintln!(
        "[{open_name} {:7.2} s] {}{}",
        event.time,
        event
            .robot
            .as_deref()
            .map(|r| format!("{r}: "))
            .unwrap_or_default(),
        event.message
    );
}

/// Runs the worlds named by `open` (`all` for every world of the layout, each under
/// `out/<name>`, and the set's Table 5 as `out/table5.txt`; one name for that world under
/// `out`).
///
/// # Errors
/// [`MissionError`] naming an unknown world, and as [`run_world`].
pub fn run_worlds(
    layout: &Layout,
    open: &str,
    options: &RunOptions,
) -> Result<Vec<RunSummary>, MissionError> {
    let worlds: Vec<(BayId, Option<PathBuf>)> = if open == "all" {
        layout
            .worlds()
            .iter()
            .map(|&w| (w, options.out.as_ref().map(|d| d.join(&layout.bay(w).name))))
            .collect()
    } else {
        let w = layout
            .world_named(open)
            .map_err(|e| MissionError::new(MissionErrorKind::Policy, format!("--open: {e}")))?;
        vec![(w, options.out.clone())]
    };
    let mut summaries = Vec::new();
    for (world, out) in worlds {
        let options = RunOptions {
            out,
            ..options.clone()
        };
        summaries.push(run_world(layout, world, &options)?);
    }
    if let (true, Some(dir)) = (open == "all", &options.out) {
        // The set's Table 5 beside the worlds' directories.
        let path = dir.join("table5.txt");
        std::fs::write(&path, table_5(&summaries)).map_err(|e| io_error(&path, e))?;
    }
    Ok(summaries)
}
