//! Benchmarks of del-mu on a 310 × 510 grid with 3 worlds: the report's reachability query
//! μZ. (dock ∨ ((free ∨ bay ∧ kopen) ∧ ◇Z)) on four floors (open, 25 % random obstacles, a
//! serpentine maze, a warehouse of racks and bays), by the fast evaluator, against a
//! hand-written padded-queue BFS on the same floor (the physical limit for this formula) and
//! against the reference Kleene iteration.
//!
//! Criterion times the fast evaluator, the BFS and the generic semi-naive engine (the fast
//! evaluator with its reachability kernel turned off). The fast evaluator's time includes its
//! result's arrays in their final form (unpadded bool region, int32 stages with −1 for none):
//! the call the Python bindings make, which hands those vectors to numpy as they are, so the
//! comparison with `bindings-python/bench/mu_overhead.py` is of the same work. The reference takes seconds to minutes per
//! query on this grid, so it is timed once per floor in the same run (set
//! `MU_BENCH_SKIP_REFERENCE=1` to leave it out). After the criterion run the ratios are
//! printed, with the fast evaluator and the BFS timed again here (the median of several runs)
//! so that every number comes from the same process and machine state.

// The three-world fixture of del-mu's grid tests (a bench cannot depend on a test module
// otherwise).
#[path = "../../del-mu/tests/common/mod.rs"]
mod common;

use criterion::Criterion;
use del_core::{Formula, KripkeModel};
use del_mu::{parse, reference, Config, Domain, Evaluator, GridLayer, MuFormula};
use std::hint::black_box;
use std::time::{Duration, Instant};

const WIDTH: usize = 310;
const HEIGHT: usize = 510;

/// A small deterministic generator (xorshift), so every run benchmarks the same floors.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// A floor: where the dock is, what is free, and the bays (lifted by K_carrier open).
struct Floor {
    name: &'static str,
    dock: GridLayer,
    free: GridLayer,
    bay: GridLayer,
}

fn dock() -> GridLayer {
    GridLayer::from_fn(WIDTH, HEIGHT, |x, y| x < 4 && y >= HEIGHT - 4)
}

fn open_floor() -> Floor {
    Floor {
        name: "open",
        dock: dock(),
        free: GridLayer::full(WIDTH, HEIGHT),
        bay: GridLayer::new(WIDTH, HEIGHT),
    }
}

fn obstacle_floor() -> Floor {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let dock = dock();
    let free = GridLayer::from_fn(WIDTH, HEIGHT, |x, y| {
        dock.get(x, y) || rng.next() % 100 >= 25
    });
    Floor {
        name: "obstacles25",
        dock,
        free,
        bay: GridLayer::new(WIDTH, HEIGHT),
    }
}

/// Horizontal walls every 30 rows, open at alternate ends: a path of about 17 × 310 moves.
fn maze_floor() -> Floor {
    let free = GridLayer::from_fn(WIDTH, HEIGHT, |x, y| {
        let wall_row = y % 30 == 28 || y % 30 == 29;
        let gap = if (y / 30) % 2 == 0 {
            x >= WIDTH - 6
        } else {
            x < 6
        };
        !wall_row || gap
    });
    Floor {
        name: "maze",
        dock: dock(),
        free,
        bay: GridLayer::new(WIDTH, HEIGHT),
    }
}

/// Storage racks either side of a lane, a racking block of four shelving rows from wall to
/// wall with three bays, and dispatch racks before the dock.
fn warehouse_floor() -> Floor {
    let block = 240..280;
    let bays = [(40, 66), (142, 168), (244, 270)];
    let in_bay =
        |x: usize, y: usize| block.contains(&y) && bays.iter().any(|&(a, b)| (a..b).contains(&x));
    let rack = |x: usize, y: usize| {
        let lane = (140..170).contains(&x);
        let storage =
            !(220..=300).contains(&y) && y % 24 < 6 && (10..WIDTH - 10).contains(&x) && !lane;
        let shelving = block.contains(&y) && (y - block.start) % 10 < 7;
        storage || (shelving && !in_bay(x, y))
    };
    let bay = GridLayer::from_fn(WIDTH, HEIGHT, in_bay);
    let free = GridLayer::from_fn(WIDTH, HEIGHT, |x, y| !rack(x, y) && !in_bay(x, y));
    Floor {
        name: "warehouse",
        dock: dock(),
        free,
        bay,
    }
}

fn domain<'m>(floor: &Floor, model: &'m KripkeModel, kopen: &Formula) -> Domain<'m> {
    let mut d = Domain::with_model(WIDTH, HEIGHT, model).unwrap();
    d.add_layer("dock", floor.dock.clone()).unwrap();
    d.add_layer("free", floor.free.clone()).unwrap();
    d.add_layer("bay", floor.bay.clone()).unwrap();
    d.add_epistemic("kopen", kopen).unwrap();
    d
}

/// The baseline's input: one padded passable byte per cell and world (free, or a lifted bay).
struct Prepared {
    row: usize,
    passable: Vec<Vec<u8>>,
    docks: Vec<u32>,
}

fn prepare(floor: &Floor, lifted: &[bool]) -> Prepared {
    let row = WIDTH + 2;
    let passable = lifted
        .iter()
        .map(|&lift| {
            let mut p = vec![0u8; row * (HEIGHT + 2)];
            for y in 0..HEIGHT {
                for x in 0..WIDTH {
                    p[(y + 1) * row + x + 1] =
                        u8::from(floor.free.get(x, y) || (lift && floor.bay.get(x, y)));
                }
            }
            p
        })
        .collect();
    let docks = floor
        .dock
        .cells()
        .map(|(x, y)| ((y + 1) * row + x + 1) as u32)
        .collect();
    Prepared {
        row,
        passable,
        docks,
    }
}

/// Breadth-first search from the docks through passable cells, per world, with a flat queue
/// over padded arrays; returns the distances (u32::MAX unreached) of each world.
fn bfs(p: &Prepared) -> Vec<Vec<u32>> {
    let offsets = [1isize, -1, p.row as isize, -(p.row as isize)];
    p.passable
        .iter()
        .map(|passable| {
            let mut dist = vec![u32::MAX; passable.len()];
            let mut queue = Vec::with_capacity(passable.len());
            for &d in &p.docks {
                dist[d as usize] = 0;
                queue.push(d);
            }
            let mut head = 0;
            while head < queue.len() {
                let g = queue[head];
                head += 1;
                let next = dist[g as usize] + 1;
                for &o in &offsets {
                    let h = (g as isize + o) as usize;
                    if passable[h] != 0 && dist[h] == u32::MAX {
                        dist[h] = next;
                        queue.push(h as u32);
                    }
                }
            }
            dist
        })
        .collect()
}

/// The (median, minimum) of `runs` timings of `a` and of `b`, taken alternately so that both
/// see the same machine load. The minimum is the least disturbed by other processes.
fn paired_timings(
    mut a: impl FnMut(),
    mut b: impl FnMut(),
    runs: usize,
) -> ((Duration, Duration), (Duration, Duration)) {
    let time = |f: &mut dyn FnMut()| {
        let t = Instant::now();
        f();
        t.elapsed()
    };
    let (mut ta, mut tb): (Vec<Duration>, Vec<Duration>) =
        (0..runs).map(|_| (time(&mut a), time(&mut b))).unzip();
    ta.sort();
    tb.sort();
    ((ta[runs / 2], ta[0]), (tb[runs / 2], tb[0]))
}

fn main() {
    let (model, kopen) = common::carrier_worlds(&[0]);
    let lifted: Vec<bool> = {
        let ext = model.extension(&kopen).unwrap();
        model.worlds().map(|w| ext.contains(w)).collect()
    };
    let formula: MuFormula = parse("mu Z. dock | (free | bay & kopen) & <>Z").unwrap();
    let evaluator = Evaluator::new(Config::new());
    // The semi-naive engine without the reachability kernel, to show what it costs.
    let generic = Evaluator::new(Config::new().reachability_kernel(false));
    let floors = [
        open_floor(),
        obstacle_floor(),
        maze_floor(),
        warehouse_floor(),
    ];
    let skip_reference = std::env::var_os("MU_BENCH_SKIP_REFERENCE").is_some();

    let mut criterion = Criterion::default()
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    let mut summary = Vec::new();
    for floor in &floors {
        let d = domain(floor, &model, &kopen);
        let prepared = prepare(floor, &lifted);
        // The fast evaluator and the baseline must agree before either is timed.
        let fast = evaluator.evaluate(&formula, &d).unwrap();
        let dist = bfs(&prepared);
        for (w, dist) in dist.iter().enumerate() {
            for y in 0..HEIGHT {
                for x in 0..WIDTH {
                    let expected = dist[(y + 1) * prepared.row + x + 1];
                    let expected = (expected != u32::MAX).then(|| expected + 1);
                    assert_eq!(
                        fast.stage(w, x, y),
                        expected,
                        "{} ({x},{y}) world {w}",
                        floor.name
                    );
                }
            }
        }
        let mut group = criterion.benchmark_group(format!("mu_reach/{}", floor.name));
        group.bench_function("fast", |b| {
            b.iter(|| black_box(evaluator.evaluate(&formula, &d).unwrap()))
        });
        group.bench_function("bfs_baseline", |b| b.iter(|| black_box(bfs(&prepared))));
        group.bench_function("generic_engine", |b| {
            b.iter(|| black_box(generic.evaluate(&formula, &d).unwrap()))
        });
        group.finish();

        let (fast_time, bfs_time) = paired_timings(
            || drop(black_box(evaluator.evaluate(&formula, &d).unwrap())),
            || drop(black_box(bfs(&prepared))),
            51,
        );
        let mut generic_runs: Vec<Duration> = (0..11)
            .map(|_| {
                let t = Instant::now();
                drop(black_box(generic.evaluate(&formula, &d).unwrap()));
                t.elapsed()
            })
            .collect();
        generic_runs.sort();
        let generic_time = generic_runs[5];
        let reference_time = (!skip_reference).then(|| {
            let t = Instant::now();
            let slow = reference::evaluate(&formula, &d, &Config::new()).unwrap();
            let elapsed = t.elapsed();
            assert_eq!(slow, fast, "reference and fast differ on {}", floor.name);
            elapsed
        });
        summary.push((
            floor.name,
            fast.iterations(),
            fast.count(0),
            fast_time,
            bfs_time,
            generic_time,
            reference_time,
        ));
    }
    criterion.final_summary();

    println!("\nmu_reach on {WIDTH} x {HEIGHT} x 3 worlds (same run; median / minimum of 51 paired runs):");
    println!(
        "{:<12} {:>6} {:>8} {:>17} {:>17} {:>10} {:>10} {:>11} {:>11} {:>10}",
        "floor",
        "iters",
        "cells_w0",
        "fast ms",
        "bfs ms",
        "generic ms",
        "reference",
        "fast/bfs",
        "generic/bfs",
        "ref/fast"
    );
    for (name, iterations, cells, (fast_med, fast_min), (bfs_med, bfs_min), generic, reference) in
        summary
    {
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let (ref_text, ratio_ref) = match reference {
            Some(r) => (
                format!("{:.2} s", r.as_secs_f64()),
                format!("{:.0}x", r.as_secs_f64() / fast_med.as_secs_f64()),
            ),
            None => ("skipped".to_owned(), "-".to_owned()),
        };
        println!(
            "{name:<12} {iterations:>6} {cells:>8} {:>8.3} / {:>6.3} {:>8.3} / {:>6.3} {:>10.3} {ref_text:>10} {:>5.2} / {:>4.2} {:>11.2} {ratio_ref:>10}",
            ms(fast_med),
            ms(fast_min),
            ms(bfs_med),
            ms(bfs_min),
            ms(generic),
            ms(fast_med) / ms(bfs_med),
            ms(fast_min) / ms(bfs_min),
            ms(generic) / ms(bfs_med),
        );
    }
    println!("(generic: median of 11 runs; ref/fast divides the single reference run by the fast median)");
}
