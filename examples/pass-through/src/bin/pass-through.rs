//! `pass-through`: the mission's command line. `check` runs the floor checks of Section 9 on a
//! layout (the report's `validate.sh`, no simulator); `floorplan` writes the floor plan every
//! robot holds as a map_server map and as a picture (Figure 6); `scene` writes the scene as JSON
//! for a second world implementation (MuJoCo from Python); `run` runs the mission in the
//! simulator (Tables 4 and 5, run.jsonl, summary.json, policy.dot).
//!
//! Exit status: 0 when everything passed, 1 when the layout or a policy was refused, a check
//! failed (the first failure is named) or a run did not reach the goal, 2 for bad usage (an
//! unknown option or world to run).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use del_grid::mapfile::{save_map, write_atomically, SaveOptions};
use pass_through::executor::{MissionConfig, MissionPlan};
use pass_through::figures::floor_plan_picture;
use pass_through::floor::check_floor;
use pass_through::layout::Layout;
use pass_through::run::{run_worlds, table_4, table_5, RunOptions};

#[derive(Parser, Debug)]
#[command(
    name = "pass-through",
    about = "The warehouse pass-through mission: floor checks and floor plan files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Runs every floor check and prints its verdict and figures.
    Check {
        /// The layout file (default: the report's floor, embedded).
        #[arg(long)]
        layout: Option<PathBuf>,
    },
    /// Writes the floor plan as floorplan.pgm + floorplan.yaml (map_server) and floorplan.png
    /// (Figure 6: the bays amber, the loads of `--world` hatched).
    Floorplan {
        /// The directory to write into (created if absent).
        #[arg(long)]
        out: PathBuf,
        /// The layout file (default: the report's floor, embedded).
        #[arg(long)]
        layout: Option<PathBuf>,
        /// The world whose loads the picture shows, by its open bay (default: the layout's).
        #[arg(long)]
        world: Option<String>,
        /// Pixels per cell in the picture.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=16))]
        scale: u32,
    },
    /// Runs the mission in the simulator: prints Table 4 per world and Table 5 for the set, and
    /// writes run.jsonl, summary.json and policy.dot per world (under DIR/<open> for `all`).
    Run(RunArgs),
    /// Writes the scene (every box, robot, bay and world's loads, derived from the layout) as
    /// JSON, for a second world implementation such as a MuJoCo scene.
    Scene {
        /// The file to write (`-` for standard output).
        #[arg(long)]
        out: PathBuf,
        /// The world whose loads the scene places, by its open bay (default: the layout's).
        #[arg(long)]
        open: Option<String>,
        /// The layout file (default: the report's floor, embedded).
        #[arg(long)]
        layout: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    let outcome = match cli.command {
        Command::Check { layout } => check(layout.as_deref()).map_err(Failure::Failed),
        Command::Floorplan {
            out,
            layout,
            world,
            scale,
        } => floorplan(&out, layout.as_deref(), world.as_deref(), scale as usize)
            .map_err(Failure::Failed),
        Command::Run(args) => run(&args),
        Command::Scene { out, open, layout } => {
            scene(&out, open.as_deref(), layout.as_deref()).map_err(Failure::Failed)
        }
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Failed(message)) => {
            eprintln!("pass-through: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Usage(message)) => {
            eprintln!("pass-through: {message}");
            ExitCode::from(2)
        }
    }
}

/// Why a command did not succeed: exit 1 (refused or failed) or 2 (bad usage).
enum Failure {
    Failed(String),
    Usage(String),
}

impl From<String> for Failure {
    fn from(message: String) -> Failure {
        Failure::Failed(message)
    }
}

/// The options of `run`.
#[derive(Args, Debug)]
struct RunArgs {
    /// The world, by its open bay, or `all` for every world of the layout.
    #[arg(long, default_value = "t2")]
    open: String,
    /// The directory to write into (created if absent).
    #[arg(long)]
    out: Option<PathBuf>,
    /// The seed of the simulator's lidar noise and odometry drift.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The layout file (default: the report's floor, embedded).
    #[arg(long)]
    layout: Option<PathBuf>,
    /// Print only the tables, not every event as it happens.
    #[arg(long)]
    quiet: bool,
    /// The report's drifted carrier (Section 8): odometry drifting 2.5 mrad per metre and
    /// a carrier that maps at its odometry's poses, over half a metre off by t2.
    #[arg(long)]
    drift: bool,
    /// Run this policy (JSON, as `delkit plan --json` writes it) instead of planning one;
    /// it must solve the pass-through problem and name the layout's robots and bays.
    #[arg(long)]
    policy: Option<PathBuf>,
    /// Seconds of simulated time after which a run that has not docked ends with
    /// `reached_goal: false` and the reason.
    #[arg(long, default_value_t = 600.0)]
    time_limit: f64,
}

fn load(path: Option<&Path>) -> Result<Layout, String> {
    match path {
        None => Ok(Layout::report()),
        Some(path) => Layout::load(path).map_err(|e| format!("layout refused: {e}")),
    }
}

fn check(path: Option<&Path>) -> Result<(), String> {
    let layout = load(path)?;
    let source = path.map_or_else(
        || "the report's layout (embedded)".to_owned(),
        |p| p.display().to_string(),
    );
    println!("floor checks of {source}");
    println!("{layout}");
    let report = check_floor(&layout);
    println!("{report}");
    match report.first_failure() {
        None => Ok(()),
        Some(failure) => Err(format!(
            "floor check failed: {}: {}",
            failure.name, failure.figures
        )),
    }
}

fn scene(out: &Path, open: Option<&str>, path: Option<&Path>) -> Result<(), String> {
    let layout = load(path)?;
    let open = match open {
        None => layout.default_world(),
        Some(name) => layout.bay_named(name).ok_or_else(|| {
            let names: Vec<&str> = layout
                .bay_ids()
                .map(|b| layout.bay(b).name.as_str())
                .collect();
            format!(
                "no bay named {name:?}: the layout's bays are {}",
                names.join(", ")
            )
        })?,
    };
    let json = layout.scene_json_for(open);
    if out == Path::new("-") {
        println!("{json}");
        return Ok(());
    }
    write_atomically(out, json.as_bytes()).map_err(|e| e.to_string())
}

fn floorplan(
    out: &Path,
    path: Option<&Path>,
    world: Option<&str>,
    scale: usize,
) -> Result<(), String> {
    let layout = load(path)?;
    let world = match world {
        None => layout.default_world(),
        Some(name) => layout.world_named(name).map_err(|e| e.to_string())?,
    };
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let yaml = out.join("floorplan.yaml");
    save_map(layout.floor_plan(), &yaml, &SaveOptions::default()).map_err(|e| e.to_string())?;
    let png = out.join("floorplan.png");
    floor_plan_picture(&layout, Some(world), scale).write_png(&png)?;
    println!(
        "wrote {}, {} and {} (loads of the open = {} world)",
        yaml.with_extension("pgm").display(),
        yaml.display(),
        png.display(),
        layout.bay(world).name
    );
    Ok(())
}

fn run(args: &RunArgs) -> Result<(), Failure> {
    let layout = load(args.layout.as_deref())?;
    if args.open != "all" {
        if let Err(e) = layout.world_named(&args.open) {
            let worlds: Vec<&str> = layout
                .worlds()
                .iter()
                .map(|&w| layout.bay(w).name.as_str())
                .collect();
            return Err(Failure::Usage(format!(
                "--open {}: {e}; the layout's worlds are {} (or all)",
                args.open,
                worlds.join(", ")
            )));
        }
    }
    if !(args.time_limit > 0.0 && args.time_limit.is_finite()) {
        return Err(Failure::Usage(format!(
            "--time-limit {}: a positive number of seconds",
            args.time_limit
        )));
    }
    if let Some(failure) = check_floor(&layout).first_failure() {
        return Err(Failure::Failed(format!(
            "floor check failed: {}: {}",
            failure.name, failure.figures
        )));
    }
    let plan = match &args.policy {
        None => None,
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("policy {}: {e}", path.display()))?;
            let name = path.display().to_string();
            Some(MissionPlan::from_policy_json(&layout, &name, &text).map_err(|e| e.to_string())?)
        }
    };
    let options = RunOptions {
        seed: args.seed,
        out: args.out.clone(),
        progress: !args.quiet,
        drift: args.drift,
        mission: MissionConfig::new().with_time_limit(args.time_limit),
        plan,
    };
    let runs = run_worlds(&layout, &args.open, &options).map_err(|e| e.to_string())?;
    for run in &runs {
        println!("{}", table_4(run));
    }
    println!("{}", table_5(&runs));
    let failed: Vec<String> = runs
        .iter()
        .filter(|r| !r.finish.reached_goal)
        .map(|r| {
            format!(
                "{}: {}",
                r.open.as_deref().unwrap_or("?"),
                r.finish.reason.as_deref().unwrap_or("goal not reached")
            )
        })
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::Failed(format!(
            "the goal was not reached in {}",
            failed.join("; ")
        )))
    }
}
