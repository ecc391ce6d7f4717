//! Symmetry reduction against the search without it (the oracle): on random tasks made
//! symmetric under a swap of two agents and their atoms, on Active Muddy Child, and on the
//! corpus, sequential search finds the same outcome and the same plan length with it on and
//! off, and every plan it returns (mapped back to the task's actions) validates on the
//! uncontracted models.

use del_core::action_type::{ActionKind, ActionType, Observer, ObserverRule, Visibility};
use del_core::{
    AgentId, AtomId, EventModel, Formula, KripkeModel, ModelBuilder, Vocabulary, WorldId,
};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics, Sequence, StateSpace};
use del_plan::validate::{validate_policy, validate_sequence, Step};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use std::path::Path;
use std::sync::{Arc, OnceLock};

mod common;
use common::{corpus, random_task, tree_size};

/// Agents a and b; atoms p(a), p(b) and q. The swap of a and b maps p(a) to p(b).
fn vocab() -> Arc<Vocabulary> {
    static VOCAB: OnceLock<Arc<Vocabulary>> = OnceLock::new();
    VOCAB
        .get_or_init(|| {
            let mut v = Vocabulary::new();
            v.add_agent("a").unwrap();
            v.add_agent("b").unwrap();
            v.add_atom("p", &["a"]).unwrap();
            v.add_atom("p", &["b"]).unwrap();
            v.add_atom("q", &[]).unwrap();
            Arc::new(v)
        })
        .clone()
}

const ATOMS: usize = 3;

/// The swap of a and b on atoms and agents.
fn swap_atom(k: usize) -> usize {
    [1, 0, 2][k]
}

fn swap_formula(f: &Formula) -> Formula {
    let agent = |a: &AgentId| AgentId::new(1 - a.index());
    match f {
        Formula::True => Formula::True,
        Formula::Atom(p) => Formula::atom(AtomId::new(swap_atom(p.index()))),
        Formula::Not(g) => Formula::not(swap_formula(g)),
        Formula::And(gs) => Formula::and(gs.iter().map(swap_formula)),
        Formula::Knows(a, g) => Formula::knows(agent(a), swap_formula(g)),
        other => panic!("not generated: {other:?}"),
    }
}

fn literal() -> impl Strategy<Value = Formula> {
    (0..ATOMS, any::<bool>()).prop_map(|(k, pos)| {
        let atom = Formula::atom(AtomId::new(k));
        if pos {
            atom
        } else {
            Formula::not(atom)
        }
    })
}

fn arb_formula() -> impl Strategy<Value = Formula> {
    prop_oneof![
        3 => literal(),
        2 => (0..2usize, literal()).prop_map(|(a, l)| Formula::knows(AgentId::new(a), l)),
        1 => (literal(), literal()).prop_map(|(x, y)| Formula::and([x, y])),
        2 => Just(Formula::True),
    ]
}

/// A random S5 model over 1 to 3 worlds, and its image under the swap beside it (a disjoint
/// union, both halves designated where the original is): a state the swap maps to itself.
fn arb_initial() -> impl Strategy<Value = KripkeModel> {
    (1usize..=3).prop_flat_map(|n| {
        (
            prop::collection::vec(prop::collection::vec(any::<bool>(), ATOMS), n),
            prop::collection::vec(prop::collection::vec(0..2usize, n), 2),
            0..n,
            any::<bool>(),
        )
            .prop_map(move |(vals, labels, actual, joined)| {
                let mut b = ModelBuilder::new(vocab());
                for mirrored in [false, true] {
                    for val in &vals {
                        b.add_world(
                            (0..ATOMS)
                                .filter(|&k| if mirrored { val[swap_atom(k)] } else { val[k] })
                                .map(AtomId::new),
                        );
                    }
                }
                for a in 0..2 {
                    for (half, label) in [(0, &labels[a]), (n, &labels[1 - a])] {
                        for x in 0..n {
                            for y in 0..n {
                                // `joined`: each agent also confuses the two halves' copies.
                                if label[x] == label[y] {
                                    b.add_edge(
                                        AgentId::new(a),
                                        WorldId::new(half + x),
                                        WorldId::new(half + y),
                                    );
                                }
                            }
                        }
                    }
                    if joined {
                        for x in 0..n {
                            for y in 0..n {
                                if labels[a][x] == labels[1 - a][y] {
                                    b.add_edge(
                                        AgentId::new(a),
                                        WorldId::new(x),
                                        WorldId::new(n + y),
                                    );
                                    b.add_edge(
                                        AgentId::new(a),
                                        WorldId::new(n + y),
                                        WorldId::new(x),
                                    );
                                }
                            }
                        }
                    }
                }
                b.designate(WorldId::new(actual));
                b.designate(WorldId::new(n + actual));
                b.build().unwrap()
            })
    })
}

/// A random action and its mirror image (performer and atoms swapped).
fn arb_action_pair(index: usize) -> impl Strategy<Value = [EventModel; 2]> {
    let kinds = prop_oneof![
        Just(ActionType::new(Visibility::Public, ActionKind::Ontic)),
        Just(ActionType::new(Visibility::Public, ActionKind::Sensing)),
        Just(ActionType::new(
            Visibility::SemiPrivate,
            ActionKind::Sensing
        )),
        Just(ActionType::new(
            Visibility::Public,
            ActionKind::Announcement
        )),
        Just(ActionType::new(
            Visibility::Private,
            ActionKind::Announcement
        )),
    ];
    (kinds, arb_formula(), 0..ATOMS, any::<bool>()).prop_map(move |(kind, pre, target, value)| {
        let build = |mirror: bool| {
            let f = |g: &Formula| if mirror { swap_formula(g) } else { g.clone() };
            let t = AtomId::new(if mirror { swap_atom(target) } else { target });
            let events = random_task::events_of(kind, f(&pre), t, value);
            let other = random_task::bystander(kind);
            let (performer, rest) = if mirror { (1, 0) } else { (0, 1) };
            let observers: Vec<(AgentId, ObserverRule)> = vec![
                (AgentId::new(performer), Observer::Fully.into()),
                (AgentId::new(rest), other.into()),
            ];
            let name = format!("act{index}{}", if mirror { "_b" } else { "_a" });
            kind.build(&name, vocab(), events, &observers, None)
                .unwrap()
        };
        [build(false), build(true)]
    })
}

/// Symmetric goals.
fn arb_goal() -> impl Strategy<Value = Formula> {
    prop_oneof![
        literal().prop_map(|l| Formula::and([
            Formula::knows(AgentId::new(0), l.clone()),
            Formula::knows(AgentId::new(1), swap_formula(&l))
        ])),
        literal().prop_map(|l| Formula::and([l.clone(), swap_formula(&l)])),
        Just(Formula::knows(
            AgentId::new(0),
            Formula::atom(AtomId::new(2))
        )),
    ]
}

fn arb_task() -> impl Strategy<Value = GroundTask> {
    (
        arb_initial(),
        arb_action_pair(0),
        arb_action_pair(1),
        arb_action_pair(2),
        arb_goal(),
    )
        .prop_map(|(initial, [a0, b0], [a1, b1], [a2, b2], goal)| {
            let actions = [a0, b0, a1, b1, a2, b2].into_iter().map(Arc::new).collect();
            GroundTask::new("sym", "sym", initial, actions, goal)
        })
}

fn validates(task: &GroundTask, plan: &Sequence, semantics: Semantics) -> Result<(), String> {
    let steps: Vec<Step> = plan.names.iter().map(|n| Step::parse(n)).collect();
    let verdict = validate_sequence(task, &steps, semantics).unwrap();
    if verdict.valid {
        Ok(())
    } else {
        Err(format!("{plan}: {}", verdict.reason))
    }
}

/// The outcome kinds and lengths with symmetry on and off must agree; every plan with it on
/// validates. Returns the two outcomes.
fn same_with_and_without(
    task: &GroundTask,
    config: PlannerConfig,
) -> (Outcome<Sequence>, Outcome<Sequence>) {
    let (on, _) = Planner::new(task, config.with_symmetry(true))
        .bfs()
        .unwrap();
    let (off, _) = Planner::new(task, config.with_symmetry(false))
        .bfs()
        .unwrap();
    match (&on, &off) {
        (Outcome::Solved(a), Outcome::Solved(b)) => {
            assert_eq!(a.actions.len(), b.actions.len(), "{a} / {b}");
            validates(task, a, config.semantics()).unwrap();
        }
        (Outcome::Unsolvable, Outcome::Unsolvable) => {}
        (Outcome::Stopped(_), _) | (_, Outcome::Stopped(_)) => {}
        _ => panic!("symmetry on: {on:?}, off: {off:?}"),
    }
    (on, off)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn symmetry_keeps_outcome_and_length(task in arb_task(), lenient in any::<bool>()) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let config = PlannerConfig::new().with_semantics(semantics).with_node_limit(20_000);
        let (on, _) = Planner::new(&task, config.with_symmetry(true)).bfs().unwrap();
        let (off, _) = Planner::new(&task, config.with_symmetry(false)).bfs().unwrap();
        match (&on, &off) {
            (Outcome::Solved(a), Outcome::Solved(b)) => {
                prop_assert_eq!(a.actions.len(), b.actions.len());
                prop_assert!(validates(&task, a, semantics).is_ok(), "{:?}", validates(&task, a, semantics));
                let (astar, _) = Planner::new(&task, config).astar().unwrap();
                prop_assert_eq!(astar.solved().map(|p| p.actions.len()), Some(a.actions.len()));
            }
            (Outcome::Unsolvable, Outcome::Unsolvable) => {}
            _ => prop_assert!(false, "symmetry on: {:?}, off: {:?}", on, off),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn symmetry_keeps_policy_depth_and_size(task in arb_task(), lenient in any::<bool>()) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let config = PlannerConfig::new().with_semantics(semantics).with_node_limit(20_000);
        let (on, _) = Planner::new(&task, config.with_symmetry(true)).aostar().unwrap();
        let (off, _) = Planner::new(&task, config.with_symmetry(false)).aostar().unwrap();
        match (&on, &off) {
            (Outcome::Solved(a), Outcome::Solved(b)) => {
                prop_assert_eq!(a.depth(), b.depth());
                prop_assert_eq!(tree_size(a), tree_size(b));
                let verdict = validate_policy(&task, a, semantics).unwrap();
                prop_assert!(verdict.valid, "{}", verdict.reason);
            }
            (Outcome::Unsolvable, Outcome::Unsolvable) => {}
            _ => prop_assert!(false, "symmetry on: {:?}, off: {:?}", on, off),
        }
    }
}

#[test]
fn the_generator_makes_symmetric_tasks() {
    // The swap of a and b (with p(a) and p(b)) is found in the generator's tasks: the
    // property above tests the reduction, not a search that found no symmetry.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut found = 0;
    for _ in 0..50 {
        let task = arb_task().new_tree(&mut runner).unwrap().current();
        let space = StateSpace::new(&task, PlannerConfig::new());
        if let Some(symmetry) = space.symmetry() {
            assert_eq!(symmetry.blocks(), &[vec![vec![0], vec![1]]]);
            found += 1;
        }
    }
    assert!(found >= 15, "only {found} of 50 tasks had the swap");
}

/// Active Muddy Child with `n` children, children `first + 1 ..= first + m` muddy.
fn muddy_child(n: usize, m: usize, first: usize) -> GroundTask {
    let problem = common::muddy_child_problem(n, |i| i > first && i <= first + m);
    let domain = corpus("domains/Active-Muddy-Child/amc.epddl");
    del_plan::load(
        del_plan::Source::path(domain),
        del_plan::Source::text("amc.epddl", problem),
        &[],
    )
    .unwrap()
}

#[test]
fn muddy_child_has_its_known_lengths_with_fewer_states() {
    for (n, m, first, length) in [(6, 4, 0, 3), (6, 4, 1, 4), (7, 5, 0, 4)] {
        let task = muddy_child(n, m, first);
        let config = PlannerConfig::new();
        let (on, on_stats) = Planner::new(&task, config).bfs().unwrap();
        let (off, off_stats) = Planner::new(&task, config.with_symmetry(false))
            .bfs()
            .unwrap();
        let on = on.solved().unwrap();
        let off = off.solved().unwrap();
        assert_eq!(
            (on.actions.len(), off.actions.len()),
            (length, length),
            "{n}-{m}-{first}"
        );
        validates(&task, &on, Semantics::Strict).unwrap();
        assert!(
            on_stats.states * 2 < off_stats.states,
            "{n}-{m}-{first}: {} states with symmetry, {} without",
            on_stats.states,
            off_stats.states
        );
    }
}

#[test]
fn the_corpus_has_the_same_outcomes_and_lengths() {
    let root = corpus("domains");
    let mut domains: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    domains.sort();
    let mut compared = 0;
    for dir in domains {
        let mut files: Vec<_> = walk(&dir);
        files.sort();
        let (domain, problems): (Vec<_>, Vec<_>) = files
            .into_iter()
            .partition(|p| p.parent() == Some(dir.as_path()));
        for problem in problems {
            let task =
                common::ground_corpus(&relative(&domain[0], &root), &relative(&problem, &root));
            for semantics in [Semantics::Strict, Semantics::Lenient] {
                let config = PlannerConfig::new()
                    .with_semantics(semantics)
                    .with_node_limit(5_000);
                same_with_and_without(&task, config);
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 38);
}

fn relative(path: &Path, root: &Path) -> String {
    path.strip_prefix(root)
        .unwrap()
        .to_string_lossy()
        .into_owned()
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(walk(&path));
        } else if path.extension().is_some_and(|x| x == "epddl") {
            out.push(path);
        }
    }
    out
}
