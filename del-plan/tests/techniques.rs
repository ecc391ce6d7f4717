//! Oracle tests of the search's pruning techniques: with each technique on or off, the planners
//! reach the same outcome, AO* a policy of the same depth and size and BFS a plan of the same
//! length, every plan validating on the uncontracted models (the same plan, unless symmetry
//! reduction is set otherwise: then it may be the image of the plan under a symmetry of the
//! task), on the search laws' random tasks (single- and multi-pointed) and on the public
//! corpus; and a task the relaxation proves unsolvable has no plan by the search without it.

mod common;

use common::random_task::arb_task_with;
use common::tree_size;
use del_plan::ground_task::GroundTask;
use del_plan::search::{relaxed_dead_end, Outcome, Planner, PlannerConfig, Semantics};
use del_plan::validate::validate_policy;
use proptest::prelude::*;

/// Every technique on (the default), every one off, and each one on alone.
fn configs(base: PlannerConfig) -> Vec<(&'static str, PlannerConfig)> {
    let off = base.with_techniques(false);
    vec![
        ("all on", base),
        ("all off", off),
        ("relaxation alone", off.with_relaxation(true)),
        ("memo alone", off.with_unsolvable_memo(true)),
        ("size bounds alone", off.with_size_bounds(true)),
        ("all but size bounds", base.with_size_bounds(false)),
        ("commutation alone", off.with_commutation(true)),
        ("depth bound alone", off.with_depth_bound(true)),
        ("symmetry alone", off.with_symmetry(true)),
    ]
}

/// What a search decided, comparable across techniques: the policy (AO*) or the sequence as
/// one (BFS), or unsolvable; `None` if a limit stopped it.
#[derive(Clone, PartialEq, Eq, Debug)]
enum Decided {
    Solved(del_plan::policy::Policy),
    Unsolvable,
}

impl Decided {
    /// What every technique must keep: the outcome, and a policy's depth and tree size.
    fn cost(&self) -> Option<(usize, usize)> {
        match self {
            Decided::Solved(policy) => Some((policy.depth(), tree_size(policy))),
            Decided::Unsolvable => None,
        }
    }
}

fn decide<P>(
    outcome: Outcome<P>,
    policy: impl FnOnce(P) -> del_plan::policy::Policy,
    task: &GroundTask,
    semantics: Semantics,
) -> Result<Option<Decided>, String> {
    Ok(match outcome {
        Outcome::Solved(p) => {
            let policy = policy(p);
            let verdict = validate_policy(task, &policy, semantics).map_err(|e| e.to_string())?;
            if !verdict.valid {
                return Err(format!("invalid policy: {}", verdict.reason));
            }
            Some(Decided::Solved(policy))
        }
        Outcome::Unsolvable => Some(Decided::Unsolvable),
        Outcome::Stopped(_) => None,
    })
}

/// For AO* and BFS: every configuration of `configs` decides as the last does (a search a
/// limit stopped is not compared), and every plan validates. Configurations with symmetry
/// reduction set alike return the same plan; across the two settings only the outcome and
/// the plan's depth and size are compared (a symmetric run may return the image of the
/// plan under a symmetry of the task).
fn same_under(
    task: &GroundTask,
    configs: Vec<(&'static str, PlannerConfig)>,
) -> Result<(), String> {
    // For AO* and BFS, the first decision met with symmetry reduction off and on.
    let mut reference: [[Option<(&str, Decided)>; 2]; 2] = Default::default();
    for (name, config) in configs.into_iter().rev() {
        let semantics = config.semantics();
        let symmetric = usize::from(config.symmetry() != Some(false));
        let planner = Planner::new(task, config);
        let with_name = |e: String| format!("{name}: {e}");
        let aostar = planner.aostar().map_err(|e| e.to_string())?.0;
        let aostar = decide(aostar, |p| p, task, semantics).map_err(with_name)?;
        let bfs = planner.bfs().map_err(|e| e.to_string())?.0;
        let bfs = decide(bfs, |s| s.to_policy(), task, semantics).map_err(with_name)?;
        for (k, got) in [aostar, bfs].into_iter().enumerate() {
            let Some(got) = got else { continue };
            let strategy = ["aostar", "bfs"][k];
            for (setting, known) in reference[k].iter().enumerate() {
                let Some((first, expected)) = known else {
                    continue;
                };
                let same = if setting == symmetric {
                    *expected == got
                } else {
                    matches!((expected, &got), (Decided::Unsolvable, Decided::Unsolvable))
                        || (expected.cost().is_some() && expected.cost() == got.cost())
                };
                if !same {
                    return Err(format!(
                        "{strategy} with {name}: {got:?}, with {first}: {expected:?}"
                    ));
                }
            }
            reference[k][symmetric].get_or_insert((name, got));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    #[test]
    fn techniques_change_no_outcome_on_random_tasks(
        task in prop_oneof![arb_task_with(false), arb_task_with(true)],
        lenient in any::<bool>(),
    ) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let base = PlannerConfig::new().with_semantics(semantics).with_node_limit(20_000);
        if let Err(e) = same_under(&task, configs(base)) {
            prop_assert!(false, "{}", e);
        }
    }

    #[test]
    fn what_the_relaxation_refutes_has_no_plan(
        task in prop_oneof![arb_task_with(false), arb_task_with(true)],
        lenient in any::<bool>(),
    ) {
        let semantics = if lenient { Semantics::Lenient } else { Semantics::Strict };
        let off = PlannerConfig::new()
            .with_semantics(semantics)
            .with_relaxation(false)
            .with_node_limit(20_000);
        for conditional in [true, false] {
            let refuted = relaxed_dead_end(
                &task.initial,
                task.actions.iter().map(|a| &**a),
                &task.goal,
                semantics,
                conditional,
            );
            if refuted.is_none() {
                continue;
            }
            let planner = Planner::new(&task, off);
            let outcome = if conditional {
                decide(planner.aostar().unwrap().0, |p| p, &task, semantics)
            } else {
                decide(planner.bfs().unwrap().0, |s| s.to_policy(), &task, semantics)
            };
            let outcome = outcome.map_err(TestCaseError::fail)?;
            prop_assert!(
                matches!(outcome, Some(Decided::Unsolvable) | None),
                "refuted ({refuted:?}) but {outcome:?}"
            );
        }
    }
}

/// The corpus problems (domain, problem) small enough to search every way in a debug build.
const CORPUS: &[(&str, &str)] = &[
    (
        "Active-Muddy-Child/amc.epddl",
        "Active-Muddy-Child/instances/problem_1.epddl",
    ),
    (
        "Blocks-World/bw.epddl",
        "Blocks-World/instances/problem_1.epddl",
    ),
    (
        "Coin-in-the-Box/cb.epddl",
        "Coin-in-the-Box/instances/problem_1.epddl",
    ),
    (
        "Coin-in-the-Box/cb.epddl",
        "Coin-in-the-Box/instances/problem_2.epddl",
    ),
    (
        "Coin-in-the-Box/cb.epddl",
        "Coin-in-the-Box/instances/problem_4.epddl",
    ),
    (
        "Consecutive-Numbers/cn.epddl",
        "Consecutive-Numbers/instances/cn5.epddl",
    ),
    ("Gossip/gos.epddl", "Gossip/instances/problem_1.epddl"),
    ("Grapevine/gra.epddl", "Grapevine/instances/problem_1.epddl"),
    (
        "N-Consecutive-Numbers/ncn.epddl",
        "N-Consecutive-Numbers/instances/ncn-1.epddl",
    ),
    ("Tiger/tig.epddl", "Tiger/instances/problem_1.epddl"),
    (
        "Collaboration-through-Communication/cc.epddl",
        "Collaboration-through-Communication/instances/cc_2_2_3/problem_2.epddl",
    ),
];

#[test]
fn techniques_change_no_outcome_on_the_corpus() {
    for (domain, problem) in CORPUS {
        let task = common::ground_corpus(domain, problem);
        for semantics in [Semantics::Strict, Semantics::Lenient] {
            let base = PlannerConfig::new()
                .with_semantics(semantics)
                .with_node_limit(50_000);
            // Each technique alone is compared on the random tasks; here, all against none.
            let mut both = configs(base);
            both.truncate(2);
            same_under(&task, both).unwrap_or_else(|e| panic!("{problem} ({semantics:?}): {e}"));
        }
    }
}
