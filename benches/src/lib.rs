//! Shared fixtures for the criterion benchmarks under `benches/benches/`.
//!
//! The benchmarks live in `benches/benches/*.rs`; this library holds the model generators they
//! share, so that every benchmark builds its inputs the same way.
#![deny(missing_docs)]

use del_core::puzzles::MuddyChildren;
use del_core::{AgentId, AtomId, KripkeModel, ModelBuilder, Vocabulary, WorldId};
use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, SourceMap};
use del_plan::ground_task::GroundTask;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// The muddy children with `n` children, the first half muddy.
#[must_use]
pub fn muddy_children(n: usize) -> MuddyChildren {
    let actual: Vec<bool> = (0..n).map(|i| i < n.div_ceil(2)).collect();
    MuddyChildren::new(n, &actual)
}

/// The same muddy-children model as [`muddy_children`], with each child's relation stored by
/// its classes (the pairs of worlds that differ in the child's own bit), as the grounder
/// builds the initial states of S5 theories and as contraction stores every equivalence.
#[must_use]
pub fn muddy_children_by_classes(n: usize) -> KripkeModel {
    let puzzle = muddy_children(n);
    let model = &puzzle.model;
    let mut builder = ModelBuilder::new(model.vocab().clone());
    for w in model.worlds() {
        builder.add_world(model.true_atoms(w).collect::<Vec<_>>());
    }
    for (i, &child) in puzzle.children.iter().enumerate() {
        // Worlds w and w ^ (1 << i) share the class numbered by w with bit i cleared.
        let classes: Vec<u32> = (0..1u32 << n).map(|w| w & !(1 << i)).collect();
        builder.set_partition(child, &classes);
    }
    for w in model.designated().iter() {
        builder.designate(w);
    }
    builder
        .build()
        .expect("the muddy children model is well formed")
}

/// Active Muddy Child's `ask(child)` on the muddy-children vocabulary: a public sensing of
/// whether `child` knows whether it is muddy (events `Kw` and `¬Kw`, everyone observing).
#[must_use]
pub fn ask(puzzle: &MuddyChildren, child: usize) -> del_core::EventModel {
    use del_core::{ActionKind, ActionType, Event, Formula, Observer, Visibility};
    let knows = Formula::knows_whether(puzzle.children[child], Formula::atom(puzzle.muddy[child]));
    ActionType::new(Visibility::Public, ActionKind::Sensing)
        .build(
            &format!("ask_c{child}"),
            puzzle.model.vocab().clone(),
            vec![
                Event::epistemic("pos", knows.clone()),
                Event::epistemic("neg", Formula::not(knows)),
            ],
            &[],
            Some(Observer::Fully.into()),
        )
        .expect("a public sensing action of two events")
}

/// A model of `copies × 2^n` worlds that contracts to far fewer: `copies` copies of the
/// muddy-children frame on `n` children, where each child's relation links a world to its
/// twin in every copy chosen by a fixed pseudo-random pattern, and only the first `visible`
/// atoms are in the vocabulary. Refinement then needs several rounds to separate the worlds
/// the visible atoms do not tell apart.
///
/// # Panics
///
/// Panics if `visible > n` or `n > 20`.
#[must_use]
pub fn blown_up_model(n: usize, copies: usize, visible: usize) -> KripkeModel {
    assert!(visible <= n && n <= 20);
    let mut vocab = Vocabulary::new();
    let children: Vec<AgentId> = (0..n)
        .map(|i| vocab.add_agent(&format!("c{i}")).expect("identifier"))
        .collect();
    let atoms: Vec<AtomId> = (0..visible)
        .map(|i| {
            vocab
                .add_atom("muddy", &[&format!("c{i}")])
                .expect("identifier")
        })
        .collect();
    let mut builder = ModelBuilder::new(Arc::new(vocab));
    let base = 1usize << n;
    let index = |world: usize, copy: usize| WorldId::new(copy * base + world);
    for _copy in 0..copies {
        for w in 0..base {
            builder.add_world((0..visible).filter(|&i| w >> i & 1 == 1).map(|i| atoms[i]));
        }
    }
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        // A fixed xorshift sequence: the same model on every run and every machine.
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for copy in 0..copies {
        for w in 0..base {
            for (i, &child) in children.iter().enumerate() {
                let twin = w ^ (1 << i);
                let other = (next() % copies as u64) as usize;
                builder.add_edge(child, index(w, copy), index(w, copy));
                builder.add_edge(child, index(w, copy), index(twin, other));
                builder.add_edge(child, index(twin, other), index(w, copy));
            }
        }
    }
    builder.designate(index(0, 0));
    builder.build().expect("the blown-up model is well formed")
}

/// The median wall time of `runs` calls of `f`, in seconds (for the ratio tables the
/// benchmarks print beside criterion's own figures).
///
/// # Panics
///
/// Panics if `runs` is 0.
pub fn median_seconds<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

/// The public EPDDL corpus (`../shared/epddl` beside the repository).
#[must_use]
pub fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

/// The ground task of an EPDDL domain and problem, with an action-type library if given.
///
/// # Panics
///
/// When a file cannot be read or has errors: a benchmark's input is fixed.
#[must_use]
pub fn load_epddl(domain: &Path, problem: &Path, library: Option<&Path>) -> GroundTask {
    let mut sources = SourceMap::new();
    let d = sources.load(domain).expect("domain file");
    let p = sources.load(problem).expect("problem file");
    let libraries: Vec<_> = library
        .into_iter()
        .map(|l| sources.load(l).expect("library file"))
        .collect();
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &libraries);
    let loaded = loaded.unwrap_or_else(|| {
        panic!(
            "{:?}",
            diagnostics.first().map(|d| d.display(&sources).to_string())
        )
    });
    ground(&loaded)
        .unwrap_or_else(|e| panic!("{}", e.display(&sources)))
        .into()
}
