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

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::executor::{Finish, Mission, MissionConfig, MissionError, MissionErrorKind, TableRow};
use crate::layout::{BayId, Layout};
use crate::sim::{OdometryNoise, SimConfig, Simulator};
use crate::world::World;

pub use pictures::write_figures;
pub use tables::{table_4, table_5};

/// What one run of one world produced.
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// The open bay of the world run.
    pub open: String,
    /// The seed of the simulator's noise.
    pub seed: u64,
    /// How the mission ended.
    #[serde(flatten)]
    pub finish: Finish,
    /// Wall-clock seconds the run took.
    pub wall_s: f64,
    /// Table 4's rows.
    pub table: Vec<TableRow>,
    /// Each route evaluation: when, |W|, iterations, carrier in W, bays lifted.
    pub routes: Vec<(String, usize, usize, bool, Vec<String>)>,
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
}

fn io_error(path: &Path, e: std::io::Error) -> MissionError {
    MissionError::new(MissionErrorKind::Io, format!("{}: {e}", path.display()))
}

/// Runs the world of `open` to the end of the mission.
///
/// # Errors
/// [`MissionError`] if the plan cannot be made, the simulator refuses its configuration or a
/// step, or an output cannot be written. A mission that fails (a robot stuck, a grounding that
/// disagrees) is not an error: its summary says `reached_goal: false` and why.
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
    let mut mission = Mission::new(layout, mission_config)?;
    let mut log = match &options.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
            let dot = dir.join("policy.dot");
            std::fs::write(&dot, mission.plan().policy.to_dot()).map_err(|e| io_error(&dot, e))?;
            let path = dir.join("run.jsonl");
            let file = std::fs::File::create(&path).map_err(|e| io_error(&path, e))?;
            Some((path, std::io::BufWriter::new(file)))
        }
        None => None,
    };
    let open_name = layout.bay(open).name.clone();
    let mut observations = world.observe();
    // Past the mission's own time limit by a margin: the executor ends itself first, and this
    // bound only guards against a world whose clock does not advance.
    let max_steps = ((options.mission_time_limit() + 60.0) / 0.05) as usize * 2;
    for _ in 0..max_steps {
        let commands = mission.step(&observations);
        for event in mission.take_events() {
            if options.progress && event.kind == "sensed" {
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
            if options.progress {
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
            if let Some((path, w)) = &mut log {
                let line = serde_json::to_string(&event).unwrap_or_default();
                writeln!(w, "{line}").map_err(|e| io_error(path, e))?;
            }
        }
        if mission.finish().is_some() {
            break;
        }
        observations = world
            .step(&commands)
            .map_err(|e| MissionError::new(MissionErrorKind::World, e.to_string()))?;
    }
    if let Some((path, w)) = &mut log {
        w.flush().map_err(|e| io_error(path, e))?;
    }
    let finish = mission.finish().cloned().unwrap_or_else(|| Finish {
        reached_goal: false,
        crossed_bay: None,
        route_m: 0.0,
        sim_s: world.time(),
        disagreements: 0,
        contradictions: 0,
        reason: Some("the run was cut off before the mission ended".into()),
        leaf: None,
        safe_by: None,
        scouts_read: String::new(),
        cross_s: 0.0,
    });
    let summary = RunSummary {
        open: open_name,
        seed: options.seed,
        finish,
        wall_s: started.elapsed().as_secs_f64(),
        table: mission.table().to_vec(),
        routes: mission.routes().evaluations.clone(),
    };
    if let Some(dir) = &options.out {
        write_figures(layout, open, &mission, dir)
            .map_err(|e| MissionError::new(MissionErrorKind::Io, e))?;
        let path = dir.join("summary.json");
        let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
        std::fs::write(&path, text).map_err(|e| io_error(&path, e))?;
    }
    Ok(summary)
}

impl RunOptions {
    fn mission_time_limit(&self) -> f64 {
        self.mission.time_limit()
    }
}

/// Runs the worlds named by `open` (`all` for every world of the layout, each under
/// `out/<name>`; one name for that world under `out`).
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
    Ok(summaries)
}
