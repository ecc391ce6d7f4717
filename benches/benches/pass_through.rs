//! Benchmarks of the pass-through world on the report's floor: casting a 360-beam scan into the
//! true world three ways, and simulating the three robots with lidar at 10 Hz.
//!
//! Casting: the simulator's bucketed box index (`BoxIndex::cast`), the same slab test against
//! every box (`BoxIndex::cast_naive`, the baseline), and a raster cast through the true world's
//! 0.1 m grid with del-grid's Amanatides–Woo traversal (quantised to a cell, so not what the
//! simulator uses; timed to justify the choice). Simulation: one simulated second (20 control
//! periods of five physics steps, 30 scans) of the three robots driving, with noise and drift
//! on. After the criterion run the ratios are printed, timed again here (medians) so that they
//! come from the same process, and the simulation's speed as a multiple of real time.
//! SLAM joins the same run: the simulated second again with every robot's observations fed to
//! its own SLAM (log-odds mapping and the correlative matcher against the floor plan's surfaces),
//! and with mapping alone (matcher off), so that the printout says which part dominates.

use std::hint::black_box;

use criterion::Criterion;
use del_grid::ray::GridRay;
use del_grid::Pose2;
use delkit_benches::median_seconds;
use pass_through::layout::Layout;
use pass_through::sim::{BoxIndex, SimConfig, Simulator};
use pass_through::slam::{Slam, SlamConfig};
use pass_through::world::{Command, RobotId, Twist, World};

/// The east scout at the t3 standoff facing into the bay: beams meet the block, the load, the
/// bay's walls and the storage rows, and some meet nothing within 3.5 m.
const POSE: Pose2 = Pose2::new(10.44, -6.5, std::f64::consts::FRAC_PI_2);
const BEAMS: usize = 360;
const RANGE: f64 = 3.5;

fn directions(pose: Pose2) -> Vec<(f64, f64)> {
    (0..BEAMS)
        .map(|i| {
            let a = pose.yaw + i as f64 * std::f64::consts::TAU / BEAMS as f64;
            (a.cos(), a.sin())
        })
        .collect()
}

fn scan_with(directions: &[(f64, f64)], cast: impl Fn((f64, f64)) -> Option<f64>) -> f64 {
    directions.iter().map(|&d| cast(d).unwrap_or(RANGE)).sum()
}

/// The raster cast: the first occupied cell along the beam, the distance to its centre.
fn raster_scan(grid: &del_grid::OccupancyGrid, directions: &[(f64, f64)]) -> f64 {
    let g = grid.geometry();
    let data = grid.data();
    scan_with(directions, |d| {
        let end = (POSE.x + RANGE * d.0, POSE.y + RANGE * d.1);
        GridRay::world(g, (POSE.x, POSE.y), end)
            .find(|&c| g.index(c).is_some_and(|i| data[i] >= 65))
            .map(|c| {
                let (x, y) = g.cell_center(c);
                (x - POSE.x).hypot(y - POSE.y)
            })
    })
}

struct Setup {
    layout: Layout,
    boxes: BoxIndex,
    grid: del_grid::OccupancyGrid,
    directions: Vec<(f64, f64)>,
}

fn setup() -> Setup {
    let layout = Layout::report();
    let sim = Simulator::new(&layout, layout.default_world(), SimConfig::new())
        .expect("the default configuration is valid");
    Setup {
        boxes: sim.boxes().clone(),
        grid: sim.true_world().grid().clone(),
        directions: directions(POSE),
        layout,
    }
}

/// The three robots driving gently (scouts turning along arcs, the carrier up the lane).
fn commands() -> [Command; 3] {
    [
        Command {
            robot: RobotId::new(0),
            twist: Twist::new(0.3, 0.2),
        },
        Command {
            robot: RobotId::new(1),
            twist: Twist::new(0.3, -0.2),
        },
        Command {
            robot: RobotId::new(2),
            twist: Twist::new(0.5, 0.0),
        },
    ]
}

/// One simulated second: 20 control periods.
fn simulate_second(sim: &mut Simulator) -> usize {
    let commands = commands();
    let mut scans = 0;
    for _ in 0..20 {
        let obs = sim.step(&commands).expect("well-formed commands");
        scans += obs.iter().filter(|o| o.scan.is_some()).count();
    }
    scans
}

/// Every robot's own SLAM, as the mission runs them ([`Slam::for_robot`]): its start pose, and
/// the floor plan's cells and the exact faces of its racks and hall as the matcher's prior.
fn slams(layout: &Layout, config: SlamConfig) -> Vec<Slam> {
    (0..layout.robots().len() as u32)
        .map(|i| {
            Slam::for_robot(layout, RobotId::new(i), config)
                .expect("the default configuration is valid")
        })
        .collect()
}

/// A simulation with its robots' SLAMs, restarted before the carrier reaches the block so that
/// every simulated second is alike.
struct Mission<'a> {
    layout: &'a Layout,
    config: SlamConfig,
    sim: Simulator,
    slams: Vec<Slam>,
}

impl<'a> Mission<'a> {
    fn new(layout: &'a Layout, config: SlamConfig) -> Mission<'a> {
        let mut sim =
            Simulator::new(layout, layout.default_world(), SimConfig::new()).expect("valid");
        let mut slams = slams(layout, config);
        for (slam, observation) in slams.iter_mut().zip(sim.observe()) {
            slam.update(&observation);
        }
        Mission {
            layout,
            config,
            sim,
            slams,
        }
    }

    /// One simulated second with every observation mapped.
    fn second(&mut self) -> usize {
        if self.sim.time() > 20.0 {
            *self = Mission::new(self.layout, self.config);
        }
        let commands = commands();
        let mut matched = 0;
        for _ in 0..20 {
            let observations = self.sim.step(&commands).expect("well-formed commands");
            for (slam, observation) in self.slams.iter_mut().zip(&observations) {
                matched += usize::from(slam.update(observation).matched.is_some());
            }
        }
        matched
    }
}

fn benchmarks(c: &mut Criterion) {
    let s = setup();
    let mut group = c.benchmark_group("pass_through/scan 360 beams");
    group.bench_function("naive: every box (baseline)", |b| {
        b.iter(|| {
            scan_with(&s.directions, |d| {
                s.boxes.cast_naive((POSE.x, POSE.y), d, RANGE)
            })
        })
    });
    group.bench_function("bucketed boxes (the simulator's)", |b| {
        b.iter(|| scan_with(&s.directions, |d| s.boxes.cast((POSE.x, POSE.y), d, RANGE)))
    });
    group.bench_function("raster 0.1 m (Amanatides-Woo)", |b| {
        b.iter(|| raster_scan(&s.grid, &s.directions))
    });
    group.finish();

    let mut group = c.benchmark_group("pass_through/simulate");
    group.bench_function("1 s: three robots, lidar 10 Hz, noise on", |b| {
        let mut sim =
            Simulator::new(&s.layout, s.layout.default_world(), SimConfig::new()).expect("valid");
        b.iter(|| {
            // Restart before the carrier reaches the block, so every second is alike.
            if sim.time() > 20.0 {
                sim = Simulator::new(&s.layout, s.layout.default_world(), SimConfig::new())
                    .expect("valid");
            }
            black_box(simulate_second(&mut sim))
        })
    });
    group.bench_function("1 s: three robots, lidar 10 Hz, own SLAM each", |b| {
        let mut mission = Mission::new(&s.layout, SlamConfig::default());
        b.iter(|| black_box(mission.second()))
    });
    group.bench_function("1 s: three robots, lidar 10 Hz, mapping only", |b| {
        let mut mission = Mission::new(&s.layout, SlamConfig::default().with_matching(false));
        b.iter(|| black_box(mission.second()))
    });
    group.finish();
}

fn report_ratios() {
    let s = setup();
    let runs = 101;
    let origin = (POSE.x, POSE.y);
    let naive = median_seconds(runs, || {
        scan_with(&s.directions, |d| s.boxes.cast_naive(origin, d, RANGE))
    });
    let bucketed = median_seconds(runs, || {
        scan_with(&s.directions, |d| s.boxes.cast(origin, d, RANGE))
    });
    let raster = median_seconds(runs, || raster_scan(&s.grid, &s.directions));
    println!(
        "\npass-through: a 360-beam scan at the t3 standoff against {} boxes",
        s.boxes.boxes().len()
    );
    for (name, seconds) in [
        ("naive, every box (baseline)", naive),
        ("bucketed boxes", bucketed),
        ("raster 0.1 m", raster),
    ] {
        println!(
            "  {name:<30} {:>8.1} us  = {:>5.2} x baseline",
            seconds * 1e6,
            seconds / naive
        );
    }
    let mut sim =
        Simulator::new(&s.layout, s.layout.default_world(), SimConfig::new()).expect("valid");
    let second = median_seconds(21, || simulate_second(&mut sim));
    println!(
        "  simulated second (3 robots, 30 scans, 300 physics steps): {:.2} ms = {:.0} x real time \
         = {:.1} x one naive scan",
        second * 1e3,
        1.0 / second,
        second / naive
    );
    // The same second with every robot's SLAM, and with mapping alone: the simulation is the
    // baseline of this run, and the differences say where SLAM's time goes.
    let mut mission = Mission::new(&s.layout, SlamConfig::default());
    let with_slam = median_seconds(21, || mission.second());
    let mut mapping = Mission::new(&s.layout, SlamConfig::default().with_matching(false));
    let mapping_only = median_seconds(21, || mapping.second());
    println!(
        "  with each robot's SLAM: {:.2} ms = {:.0} x real time = {:.1} x the simulation alone",
        with_slam * 1e3,
        1.0 / with_slam,
        with_slam / second
    );
    println!(
        "    of which simulation {:.2} ms, mapping (scan integration) {:.2} ms, matching {:.2} ms \
         ({:.0} us a scan)",
        second * 1e3,
        (mapping_only - second) * 1e3,
        (with_slam - mapping_only) * 1e3,
        (with_slam - mapping_only) / 30.0 * 1e6
    );
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    benchmarks(&mut criterion);
    criterion.final_summary();
    // Under `cargo test` the benchmarks only check that they run; the ratios need `--bench`.
    if std::env::args().any(|arg| arg == "--bench") {
        report_ratios();
    }
}
