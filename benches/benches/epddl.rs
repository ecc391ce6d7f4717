//! EPDDL front-end benchmarks on corpus problems: parsing, type checking (with the built-in
//! libraries), grounding, and the whole path from text to ground task, each read against a
//! baseline of the same run that only tokenizes the two files (one pass over their text).
//!
//! Tiger is the largest initial state of the corpus: a finitary S5 theory of 20 480 worlds
//! whose single agent cannot tell any two apart (4.2 × 10⁸ edges, stored as one class).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use del_plan::epddl::ground::ground;
use del_plan::epddl::lexer::tokenize;
use del_plan::epddl::{load_task, parse_domain, parse_problem, SourceMap};
use std::hint::black_box;
use std::path::Path;

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/epddl/domains");

/// (label, domain file, problem file, library files) of the problems measured.
const INSTANCES: [(&str, &str, &str, &[&str]); 6] = [
    (
        "blocks-world",
        "Blocks-World/bw.epddl",
        "Blocks-World/instances/problem_1.epddl",
        &[],
    ),
    (
        "collaboration-6",
        "Collaboration-through-Communication/cc.epddl",
        "Collaboration-through-Communication/instances/cc_2_2_3/problem_6.epddl",
        &[],
    ),
    (
        "consecutive-5",
        "Consecutive-Numbers/cn.epddl",
        "Consecutive-Numbers/instances/cn5.epddl",
        &[],
    ),
    (
        "n-consecutive-1",
        "N-Consecutive-Numbers/ncn.epddl",
        "N-Consecutive-Numbers/instances/ncn-1.epddl",
        &[],
    ),
    (
        "selective-communication",
        "Selective-Communication/sc.epddl",
        "Selective-Communication/instances/problem_1.epddl",
        &[],
    ),
    (
        "tiger-1",
        "Tiger/tig.epddl",
        "Tiger/instances/problem_1.epddl",
        &[],
    ),
];

fn front_end(c: &mut Criterion) {
    let mut group = c.benchmark_group("epddl/front_end");
    group.sample_size(20);
    for (label, domain, problem, _) in INSTANCES {
        let mut sources = SourceMap::new();
        let d = sources.load(Path::new(CORPUS).join(domain)).unwrap();
        let p = sources.load(Path::new(CORPUS).join(problem)).unwrap();
        group.bench_with_input(
            BenchmarkId::new("baseline_tokenize", label),
            &sources,
            |b, s| {
                b.iter(|| {
                    black_box(tokenize(d, s.text(d)));
                    black_box(tokenize(p, s.text(p)));
                })
            },
        );
        group.bench_with_input(BenchmarkId::new("parse", label), &sources, |b, s| {
            b.iter(|| {
                black_box(parse_domain(s, d));
                black_box(parse_problem(s, p));
            })
        });
        group.bench_with_input(
            BenchmarkId::new("parse_and_check", label),
            &sources,
            |b, s| {
                b.iter(|| {
                    let mut s = s.clone();
                    black_box(load_task(&mut s, d, Some(p), &[]))
                })
            },
        );
        group.bench_with_input(
            BenchmarkId::new("parse_and_ground", label),
            &sources,
            |b, s| {
                b.iter(|| {
                    let mut s = s.clone();
                    let (loaded, _) = load_task(&mut s, d, Some(p), &[]);
                    black_box(ground(&loaded.unwrap()).unwrap())
                })
            },
        );
        let mut loading = sources.clone();
        let (loaded, _) = load_task(&mut loading, d, Some(p), &[]);
        let loaded = loaded.unwrap();
        group.bench_with_input(BenchmarkId::new("ground", label), &loaded, |b, l| {
            b.iter(|| black_box(ground(l).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, front_end);
criterion_main!(benches);
