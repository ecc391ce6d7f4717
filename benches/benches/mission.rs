//! A timing benchmark of the whole mission (issue 11, "Must show" 5): the three worlds of the
//! report's floor run one after the other, each from the plan to the dock, with the wall time,
//! the share of it in planning, SLAM, fusion, μ and navigation (the executor's own measurement,
//! `Mission::timings`), and as the baseline of the same run the world alone: a fresh simulator
//! of the same seed replaying the commands the mission gave, so the ratio says what the mission
//! costs over the simulation it drives. The load average is printed before and after, since the
//! machine is shared.
//!
//! `cargo bench -p delkit-benches --bench mission` (MISSION_BENCH_RUNS=N for the median of N
//! runs of each world; one by default). Under `cargo test --benches` it only checks that a
//! mission starts.

use std::time::Instant;

use delkit_benches::median_seconds;
use pass_through::executor::{Mission, MissionConfig, Timings};
use pass_through::layout::{BayId, Layout};
use pass_through::sim::{SimConfig, Simulator};
use pass_through::world::{Command, World};

/// One world's run: its wall seconds, simulated seconds, the mission's timings, whether it
/// docked, and the commands it gave (for the baseline).
struct Run {
    wall: f64,
    sim: f64,
    timings: Timings,
    docked: bool,
    commands: Vec<Vec<Command>>,
}

fn run(layout: &Layout, world: BayId, seed: u64, time_limit: f64) -> Run {
    let started = Instant::now();
    let mut sim = Simulator::new(layout, world, SimConfig::new().with_seed(seed)).expect("valid");
    let config = MissionConfig::new().with_time_limit(time_limit);
    let mut mission = Mission::new(layout, config).expect("the report's problem plans");
    let mut observations = sim.observe();
    let mut commands = Vec::new();
    while mission.finish().is_none() {
        let step = mission.step(&observations);
        if mission.finish().is_some() {
            break;
        }
        observations = sim
            .step(&step)
            .expect("the simulator takes the mission's commands");
        commands.push(step);
    }
    Run {
        wall: started.elapsed().as_secs_f64(),
        sim: sim.time(),
        timings: mission.timings(),
        docked: mission.finish().is_some_and(|f| f.reached_goal),
        commands,
    }
}

/// The baseline: the same world and seed, the same commands, no mission.
fn world_alone(layout: &Layout, world: BayId, seed: u64, commands: &[Vec<Command>]) -> f64 {
    median_seconds(1, || {
        let mut sim =
            Simulator::new(layout, world, SimConfig::new().with_seed(seed)).expect("valid");
        for step in commands {
            std::hint::black_box(sim.step(step).expect("replayed"));
        }
    })
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".to_owned())
}

fn main() {
    let layout = Layout::report();
    if !std::env::args().any(|arg| arg == "--bench") {
        // Under `cargo test --benches`: a mission starts and steps; the timing needs `--bench`.
        let r = run(&layout, layout.default_world(), 0, 2.0);
        assert!(!r.docked && r.sim > 0.0);
        return;
    }
    let runs: usize = std::env::var("MISSION_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
        .max(1);
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!(
        "mission: the three worlds, seed 0, {runs} run(s) each (median); {cores} cores, load average {} before",
        load_average()
    );
    println!(
        "{:<5} {:>7} {:>8} {:>10} {:>7}  {:>8} {:>6} {:>7} {:>5} {:>6} {:>5}",
        "world",
        "sim s",
        "wall s",
        "world s",
        "x world",
        "planning",
        "SLAM",
        "fusion",
        "μ",
        "nav",
        "rest"
    );
    let started = Instant::now();
    let mut total_wall = 0.0;
    let mut total_sim = 0.0;
    let mut total = Timings::default();
    for &world in layout.worlds() {
        let mut results: Vec<Run> = (0..runs).map(|_| run(&layout, world, 0, 600.0)).collect();
        results.sort_by(|a, b| a.wall.total_cmp(&b.wall));
        let r = results.swap_remove(runs / 2);
        let alone = world_alone(&layout, world, 0, &r.commands);
        let shares = r.timings.shares(r.wall);
        let pct = |name: &str| 100.0 * shares.iter().find(|s| s.0 == name).map_or(0.0, |s| s.1);
        println!(
            "{:<5} {:>7.1} {:>8.2} {:>10.3} {:>7.1}  {:>7.1}% {:>5.1}% {:>6.1}% {:>4.1}% {:>5.1}% {:>4.1}%{}",
            layout.bay(world).name,
            r.sim,
            r.wall,
            alone,
            r.wall / alone,
            pct("planning"),
            pct("slam"),
            pct("fusion"),
            pct("mu"),
            pct("navigation"),
            pct("rest"),
            if r.docked { "" } else { "  (did not dock)" }
        );
        total_wall += r.wall;
        total_sim += r.sim;
        total = total.plus(&r.timings);
    }
    let shares = total.shares(total_wall);
    let list: Vec<String> = shares
        .iter()
        .map(|(name, share)| format!("{name} {:.1} %", 100.0 * share))
        .collect();
    println!(
        "three worlds: {total_wall:.2} s wall for {total_sim:.1} s simulated ({:.0} x real time); {}",
        total_sim / total_wall,
        list.join(", ")
    );
    println!(
        "(the whole benchmark {:.1} s; load average {} after)",
        started.elapsed().as_secs_f64(),
        load_average()
    );
}
