//! del-core benchmarks: product update and evaluation on muddy children (n = 10 and 12, that
//! is 1 024 and 4 096 worlds), contraction of a 10^5-world model (plain, and keeping
//! distributed knowledge), and one successor of Active Muddy Child's search (update by `ask`
//! and canonical form) on 2^12, 2^14 and 2^16 worlds.
//!
//! Each group measures a baseline in the same run, so results are read as ratios: product
//! update against cloning the model (one pass over its memory), the bitset evaluator against
//! the naive reference evaluator, contraction against computing the generated submodel
//! (one traversal), and the successor on relations stored by classes against the same
//! model given by its edges (the generic path).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use del_core::action_type::public_announcement;
use del_core::KripkeModel;
use del_core::{reference, DistributedGroups};
use delkit_benches::{ask, blown_up_model, muddy_children, muddy_children_by_classes};
use std::hint::black_box;

fn product_update(c: &mut Criterion) {
    let mut group = c.benchmark_group("core/product_update");
    for n in [10, 12] {
        let puzzle = muddy_children(n);
        let model = &puzzle.model;
        let father =
            public_announcement("father", model.vocab().clone(), puzzle.at_least_one_muddy())
                .unwrap();
        let nobody =
            public_announcement("nobody", model.vocab().clone(), puzzle.nobody_knows()).unwrap();
        group.bench_with_input(BenchmarkId::new("baseline_clone", n), model, |b, m| {
            b.iter(|| black_box(m.clone()))
        });
        group.bench_with_input(BenchmarkId::new("father", n), model, |b, m| {
            b.iter(|| black_box(m.update(&father).unwrap()))
        });
        let after_father = model.update(&father).unwrap().unwrap().model;
        group.bench_with_input(
            BenchmarkId::new("nobody_knows", n),
            &after_father,
            |b, m| b.iter(|| black_box(m.update(&nobody).unwrap())),
        );
    }
    group.finish();
}

fn evaluation(c: &mut Criterion) {
    let mut group = c.benchmark_group("core/evaluation");
    group.sample_size(20);
    for n in [10, 12] {
        let puzzle = muddy_children(n);
        let model = &puzzle.model;
        let nobody = puzzle.nobody_knows();
        let common = del_core::Formula::common(del_core::Group::All, nobody.clone());
        group.bench_with_input(BenchmarkId::new("nobody_knows/bitset", n), model, |b, m| {
            b.iter(|| black_box(m.extension(&nobody).unwrap()))
        });
        group.bench_with_input(
            BenchmarkId::new("nobody_knows/baseline_naive", n),
            model,
            |b, m| {
                b.iter(|| {
                    black_box(
                        m.worlds()
                            .filter(|&w| reference::holds(m, w, &nobody).unwrap())
                            .count(),
                    )
                })
            },
        );
        group.bench_with_input(BenchmarkId::new("common/bitset", n), model, |b, m| {
            b.iter(|| black_box(m.extension(&common).unwrap()))
        });
        // The naive common knowledge walks the whole model from every world: quadratic, so it
        // is measured on the smaller model only.
        if n == 10 {
            group.bench_with_input(
                BenchmarkId::new("common/baseline_naive", n),
                model,
                |b, m| {
                    b.iter(|| {
                        black_box(
                            m.worlds()
                                .filter(|&w| reference::holds(m, w, &common).unwrap())
                                .count(),
                        )
                    })
                },
            );
        }
    }
    group.finish();
}

fn contraction(c: &mut Criterion) {
    let mut group = c.benchmark_group("core/contraction");
    group.sample_size(10);
    // 25 copies of the 12-child frame: 102 400 worlds, 3 visible atoms.
    let model = blown_up_model(12, 25, 3);
    assert_eq!(model.num_worlds(), 102_400);
    group.bench_function("baseline_generated_submodel/102400", |b| {
        b.iter(|| black_box(model.generated_submodel()))
    });
    group.bench_function("contract/102400", |b| {
        b.iter(|| black_box(model.contract()))
    });
    group.bench_function("canonical/102400", |b| {
        b.iter(|| black_box(model.canonical()))
    });
    // Keeping the distributed knowledge of all twelve children: one more relation in the
    // signatures and the exactness check.
    let mut everyone = DistributedGroups::new();
    everyone.add_group(&model.vocab().agents().collect::<Vec<_>>());
    group.bench_function("canonical_preserving_all/102400", |b| {
        b.iter(|| black_box(model.canonical_preserving(&everyone)))
    });
    group.finish();
}

/// What a breadth-first search does per successor on Active Muddy Child: the product update
/// by `ask`, then the canonical form of the result. The baseline is the generic path, the
/// same model with relations given by their edges (compressed rows: per-world successor
/// lists, sorted and deduplicated in the product, walked world by world); the measured path
/// is the model with relations stored by classes, as the grounder and contraction leave
/// every equivalence. Both give the same canonical form.
fn update_and_contraction(c: &mut Criterion) {
    let mut group = c.benchmark_group("core/update_contract");
    group.sample_size(10);
    for n in [12, 14, 16] {
        let puzzle = muddy_children(n);
        let edges = &puzzle.model;
        let classes = muddy_children_by_classes(n);
        // The last child: the actual world has it clean, so it does not know, and the
        // update keeps most of the model.
        let ask = ask(&puzzle, n - 1);
        let step = |m: &KripkeModel| m.update(&ask).unwrap().unwrap().model.canonical();
        assert!(
            step(edges) == step(&classes),
            "both paths give one canonical form"
        );
        group.bench_with_input(BenchmarkId::new("baseline_edges", n), edges, |b, m| {
            b.iter(|| black_box(step(m)))
        });
        group.bench_with_input(BenchmarkId::new("classes", n), &classes, |b, m| {
            b.iter(|| black_box(step(m)))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    product_update,
    evaluation,
    contraction,
    update_and_contraction
);
criterion_main!(benches);
