//! The grounder against plank: the counts of `GROUND-COUNTS.tsv` (atoms, ground actions,
//! agents), Blocks-World's 35 atoms and 196 actions, and, for the five JSON exports, the atoms,
//! the initial state (worlds, labels, designated worlds, relations) and every action (events,
//! designated events, frames, observability of each agent).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use del_core::{AtomId, EventId, Observability, WorldId};
use del_plan::epddl::ground::{ground_with, GroundConfig, Grounding, Scoping};
use del_plan::epddl::{load_task, SourceMap};
use serde_json::Value;

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

/// Grounds `domains/<domain_dir>/<problem>` with the corpus `intermediate` library, as plank's
/// counts were measured.
fn ground_instance(domain_dir: &str, problem: &str) -> Grounding {
    ground_instance_with(domain_dir, problem, Scoping::Lexical)
}

fn ground_instance_with(domain_dir: &str, problem: &str, scoping: Scoping) -> Grounding {
    try_ground(domain_dir, problem, scoping)
        .unwrap_or_else(|e| panic!("{domain_dir}/{problem}: {e}"))
}

fn try_ground(domain_dir: &str, problem: &str, scoping: Scoping) -> Result<Grounding, String> {
    let dir = corpus().join("domains").join(domain_dir);
    let domain_file = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "epddl"))
        .unwrap();
    let mut sources = SourceMap::new();
    let d = sources.load(&domain_file).unwrap();
    let p = sources.load(dir.join(problem)).unwrap();
    let l = sources
        .load(corpus().join("libraries/intermediate.epddl"))
        .unwrap();
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[l]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diagnostics:?}"));
    ground_with(&loaded, GroundConfig::new().with_scoping(scoping)).map_err(|e| {
        format!(
            "{:?} at {:?}: {}",
            e.kind(),
            e.line_col(),
            e.display(&sources)
        )
    })
}

/// The rows of GROUND-COUNTS.tsv, expanded to one (domain dir, problem path, counts) each.
fn counts() -> Vec<(String, String, [usize; 3])> {
    let text = std::fs::read_to_string(corpus().join("GROUND-COUNTS.tsv")).unwrap();
    let mut rows = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let fields: Vec<&str> = line.split('\t').collect();
        let numbers = [1, 2, 3].map(|i| fields[i].parse::<usize>().unwrap());
        let (domain, rest) = fields[0].split_once('/').unwrap();
        let problems: Vec<String> = match rest.split_once("..") {
            Some((prefix, last)) => {
                let (stem, first) = prefix.rsplit_once('_').unwrap();
                let (first, last): (usize, usize) = (first.parse().unwrap(), last.parse().unwrap());
                (first..=last).map(|k| format!("{stem}_{k}")).collect()
            }
            None => vec![rest.to_string()],
        };
        for problem in problems {
            rows.push((
                domain.to_string(),
                format!("instances/{problem}.epddl"),
                numbers,
            ));
        }
    }
    rows
}

#[test]
fn plank_ground_counts_are_reproduced() {
    let rows = counts();
    assert_eq!(rows.len(), 16);
    for (domain, problem, [atoms, actions, agents]) in rows {
        let g = ground_instance(&domain, &problem);
        assert_eq!(
            [g.vocab.num_atoms(), g.actions.len(), g.vocab.num_agents()],
            [atoms, actions, agents],
            "{domain}/{problem}"
        );
    }
}

#[test]
fn blocks_world_has_35_atoms_and_196_actions() {
    let g = ground_instance("Blocks-World", "instances/problem_1.epddl");
    assert_eq!((g.vocab.num_atoms(), g.actions.len()), (35, 196));
    assert!(g.actions.iter().any(|a| a.name() == "move_b3_c2_b4"));
}

fn atom_text(g: &Grounding, a: AtomId) -> String {
    let name = g.vocab.atom_name(a);
    std::iter::once(name.predicate().to_string())
        .chain(name.args().iter().cloned())
        .collect::<Vec<_>>()
        .join("_")
}

fn strings(v: &Value) -> BTreeSet<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

/// A world's label: every atom that holds there, true facts included (as in plank's JSON).
fn label(g: &Grounding, w: WorldId) -> BTreeSet<String> {
    g.initial.true_atoms(w).map(|a| atom_text(g, a)).collect()
}

fn compare_with_export(domain_dir: &str, problem: &str, export: &str) {
    let g = ground_instance(domain_dir, problem);
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(corpus().join("ground-json").join(export)).unwrap(),
    )
    .unwrap();
    // Atoms and agents.
    let atoms: BTreeSet<String> = g.vocab.atoms().map(|a| atom_text(&g, a)).collect();
    assert_eq!(
        atoms,
        strings(&json["language"]["atoms"]),
        "{export}: atoms"
    );
    let agents: BTreeSet<String> = g
        .vocab
        .agents()
        .map(|a| g.vocab.agent_name(a).to_string())
        .collect();
    assert_eq!(
        agents,
        strings(&json["language"]["agents"]),
        "{export}: agents"
    );
    let facts: BTreeSet<String> = g.true_facts.iter().map(|&a| atom_text(&g, a)).collect();
    assert_eq!(facts, strings(&json["facts"]), "{export}: facts");

    // The initial state, matched world by world through the labels (which are distinct).
    let state = &json["initial-state"];
    let plank_labels: BTreeMap<String, BTreeSet<String>> = state["labels"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(w, atoms)| (w.clone(), strings(atoms)))
        .collect();
    assert_eq!(
        g.initial.num_worlds(),
        plank_labels.len(),
        "{export}: worlds"
    );
    let mut ours_by_label = BTreeMap::new();
    for w in g.initial.worlds() {
        assert!(
            ours_by_label.insert(label(&g, w), w).is_none(),
            "{export}: labels repeat"
        );
    }
    let to_ours = |plank_world: &str| ours_by_label[&plank_labels[plank_world]];
    let designated: BTreeSet<WorldId> = strings(&state["designated"])
        .iter()
        .map(|w| to_ours(w))
        .collect();
    let ours_designated: BTreeSet<WorldId> = g.initial.designated().iter().collect();
    assert_eq!(ours_designated, designated, "{export}: designated worlds");
    for (agent, relation) in state["relations"].as_object().unwrap() {
        let a = g.vocab.agent(agent).unwrap();
        let plank_edges: BTreeSet<(WorldId, WorldId)> = relation
            .as_object()
            .unwrap()
            .iter()
            .flat_map(|(w, vs)| strings(vs).into_iter().map(move |v| (w.clone(), v)))
            .map(|(w, v)| (to_ours(&w), to_ours(&v)))
            .collect();
        let ours: BTreeSet<(WorldId, WorldId)> = g
            .initial
            .worlds()
            .flat_map(|w| g.initial.successors(a, w).iter().map(move |&v| (w, v)))
            .collect();
        assert_eq!(ours, plank_edges, "{export}: relation of {agent}");
    }

    // Actions.
    let plank_actions = json["actions"].as_object().unwrap();
    let names: BTreeSet<String> = g.actions.iter().map(|a| a.name().to_string()).collect();
    assert_eq!(
        names,
        plank_actions.keys().cloned().collect(),
        "{export}: action names"
    );
    for action in &g.actions {
        let plank = &plank_actions[action.name()];
        let event_name = |e: EventId| action.event(e).name().to_string();
        let events: Vec<String> = action.event_ids().map(event_name).collect();
        let plank_events: Vec<String> = plank["events"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e.as_str().unwrap().to_string())
            .collect();
        assert_eq!(events, plank_events, "{}: events", action.name());
        let designated: BTreeSet<String> = action.designated().iter().map(event_name).collect();
        assert_eq!(
            designated,
            strings(&plank["designated"]),
            "{}: designated",
            action.name()
        );
        for frame in action.frames() {
            let plank_frame = &plank["relations"][frame.name()];
            let mut ours = BTreeSet::new();
            for e in action.event_ids() {
                for &f in frame.successors(e) {
                    ours.insert((event_name(e), event_name(f)));
                }
            }
            let theirs: BTreeSet<(String, String)> = plank_frame
                .as_object()
                .unwrap()
                .iter()
                .flat_map(|(e, fs)| strings(fs).into_iter().map(move |f| (e.clone(), f)))
                .collect();
            assert_eq!(ours, theirs, "{}: frame {}", action.name(), frame.name());
        }
        for agent in g.vocab.agents() {
            let plank_obs = &plank["observability-conditions"][g.vocab.agent_name(agent)];
            let frames_used: BTreeSet<String> = match action.observability(agent) {
                Observability::Fixed(f) => [action.frames()[f.index()].name().to_string()].into(),
                Observability::Conditional(cases) => cases
                    .iter()
                    .map(|(_, f)| action.frames()[f.index()].name().to_string())
                    .collect(),
            };
            let theirs: BTreeSet<String> = plank_obs.as_object().unwrap().keys().cloned().collect();
            assert_eq!(
                frames_used,
                theirs,
                "{}: observability of {agent:?}",
                action.name()
            );
        }
        // Which atoms each event changes.
        for e in action.event_ids() {
            let ours: BTreeSet<String> = action
                .event(e)
                .postconditions()
                .iter()
                .map(|(a, _)| atom_text(&g, *a))
                .collect();
            let theirs: BTreeSet<String> = plank["effects"][event_name(e)]
                .as_object()
                .map(|m| m.keys().cloned().collect())
                .unwrap_or_default();
            assert_eq!(
                ours,
                theirs,
                "{}: effects of {}",
                action.name(),
                event_name(e)
            );
        }
    }
}

/// Plank's exported initial state, for evaluating its exported formulas.
struct PlankModel {
    labels: BTreeMap<String, BTreeSet<String>>,
    relations: BTreeMap<String, BTreeMap<String, BTreeSet<String>>>,
}

impl PlankModel {
    fn new(state: &Value) -> Self {
        let labels = state["labels"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(w, atoms)| (w.clone(), strings(atoms)))
            .collect();
        let relations = state["relations"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(a, r)| {
                let r = r
                    .as_object()
                    .unwrap()
                    .iter()
                    .map(|(w, vs)| (w.clone(), strings(vs)))
                    .collect();
                (a.clone(), r)
            })
            .collect();
        PlankModel { labels, relations }
    }

    fn successors(&self, agent: &str, w: &str) -> BTreeSet<String> {
        self.relations[agent].get(w).cloned().unwrap_or_default()
    }

    /// Plank's formula JSON evaluated at world `w` (a reference evaluator, independent of
    /// del-core).
    fn eval(&self, f: &Value, w: &str) -> bool {
        if let Some(atom) = f.as_str() {
            return match atom {
                "true" => true,
                "false" => false,
                _ => self.labels[w].contains(atom),
            };
        }
        if let Some(inner) = f
            .get("formula")
            .filter(|_| f.get("connective").is_none() && f.get("modality-name").is_none())
        {
            return self.eval(inner, w);
        }
        if let Some(c) = f.get("connective").and_then(Value::as_str) {
            let parts = || f["formulas"].as_array().unwrap().iter();
            return match c {
                "not" => !self.eval(&f["formula"], w),
                "and" => parts().all(|g| self.eval(g, w)),
                "or" => parts().any(|g| self.eval(g, w)),
                "imply" => {
                    let p: Vec<&Value> = parts().collect();
                    !self.eval(p[0], w) || self.eval(p[1], w)
                }
                other => panic!("connective {other}"),
            };
        }
        let name = f["modality-name"].as_str().unwrap();
        let agents: Vec<String> = f["modality-index"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap().to_string())
            .collect();
        let body = &f["formula"];
        let knows = |a: &str, g: &dyn Fn(&str) -> bool| self.successors(a, w).iter().all(|v| g(v));
        match name {
            "box" => agents.iter().all(|a| knows(a, &|v| self.eval(body, v))),
            "Kw.box" => agents
                .iter()
                .all(|a| knows(a, &|v| self.eval(body, v)) || knows(a, &|v| !self.eval(body, v))),
            "Kw.diamond" => !agents
                .iter()
                .all(|a| knows(a, &|v| self.eval(body, v)) || knows(a, &|v| !self.eval(body, v))),
            "C.box" => {
                // Every world reachable in one or more steps of the group's relations.
                let mut seen = BTreeSet::new();
                let mut frontier = vec![w.to_string()];
                while let Some(u) = frontier.pop() {
                    for a in &agents {
                        for v in self.successors(a, &u) {
                            if seen.insert(v.clone()) {
                                frontier.push(v);
                            }
                        }
                    }
                }
                seen.iter().all(|v| self.eval(body, v))
            }
            other => panic!("modality {other}"),
        }
    }
}

/// Checks that our formulas and plank's exported ones hold at the same initial worlds:
/// preconditions, effects, observability conditions and the goal.
fn compare_formulas_with_export(domain_dir: &str, problem: &str, export: &str) {
    // Plank's exports follow plank's scoping (it only matters for Grapevine).
    let g = ground_instance_with(domain_dir, problem, Scoping::Plank);
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(corpus().join("ground-json").join(export)).unwrap(),
    )
    .unwrap();
    let plank = PlankModel::new(&json["initial-state"]);
    let ours_by_label: BTreeMap<BTreeSet<String>, WorldId> =
        g.initial.worlds().map(|w| (label(&g, w), w)).collect();
    let pairs: Vec<(String, WorldId)> = plank
        .labels
        .iter()
        .map(|(name, l)| (name.clone(), ours_by_label[l]))
        .collect();
    let same = |what: &str, theirs: &Value, ours: &del_core::Formula| {
        for (pw, ow) in &pairs {
            assert_eq!(
                g.initial.holds_at(*ow, ours).unwrap(),
                plank.eval(theirs, pw),
                "{export}: {what} at {pw}"
            );
        }
    };
    same("goal", &json["goal"], &g.goal);
    let plank_actions = json["actions"].as_object().unwrap();
    for action in &g.actions {
        let pa = &plank_actions[action.name()];
        for e in action.event_ids() {
            let event = action.event(e);
            let what = format!("{} / {}", action.name(), event.name());
            same(
                &format!("precondition of {what}"),
                &pa["preconditions"][event.name()],
                event.precondition(),
            );
            for (atom, post) in event.postconditions() {
                let key = atom_text(&g, *atom);
                same(
                    &format!("effect on {key} of {what}"),
                    &pa["effects"][event.name()][&key],
                    post,
                );
            }
        }
        for agent in g.vocab.agents() {
            let name = g.vocab.agent_name(agent);
            let conditions = pa["observability-conditions"][name].as_object().unwrap();
            // Each of our cases holds exactly where plank's condition for that type holds.
            if let Observability::Conditional(cases) = action.observability(agent) {
                assert_eq!(
                    cases.len(),
                    conditions.len(),
                    "{}: cases of {name}",
                    action.name()
                );
                for (condition, frame) in cases {
                    let type_name = action.frames()[frame.index()].name();
                    same(
                        &format!("observability {type_name} of {name} in {}", action.name()),
                        &conditions[type_name],
                        condition,
                    );
                }
            }
            for (pw, ow) in &pairs {
                let theirs: Vec<&String> = conditions
                    .iter()
                    .filter(|(_, c)| plank.eval(c, pw))
                    .map(|(t, _)| t)
                    .collect();
                let ours = match action.observability(agent) {
                    Observability::Fixed(f) => *f,
                    Observability::Conditional(cases) => cases
                        .iter()
                        .find(|(c, _)| g.initial.holds_at(*ow, c).unwrap())
                        .map(|(_, f)| *f)
                        .unwrap(),
                };
                assert_eq!(
                    theirs,
                    [&action.frames()[ours.index()].name().to_string()],
                    "{export}: observability of {name} in {} at {pw}",
                    action.name()
                );
            }
        }
    }
}

#[test]
fn formulas_agree_with_the_plank_exports_at_every_initial_world() {
    for (domain, problem, export) in [
        (
            "Coin-in-the-Box",
            "instances/problem_1.epddl",
            "Coin-in-the-Box__problem_1.json",
        ),
        (
            "Active-Muddy-Child",
            "instances/problem_1.epddl",
            "Active-Muddy-Child__problem_1.json",
        ),
        (
            "Collaboration-through-Communication",
            "instances/cc_2_2_3/problem_1.epddl",
            "Collaboration-through-Communication__cc_2_2_3_problem_1.json",
        ),
        (
            "Gossip",
            "instances/problem_1.epddl",
            "Gossip__problem_1.json",
        ),
        (
            "Grapevine",
            "instances/problem_1.epddl",
            "Grapevine__problem_1.json",
        ),
    ] {
        compare_formulas_with_export(domain, problem, export);
    }
}

#[test]
fn grapevine_tell_differs_between_lexical_and_plank_scoping() {
    let precondition = |scoping| {
        let g = ground_instance_with("Grapevine", "instances/problem_1.epddl", scoping);
        let tell = g.actions.iter().find(|a| a.name() == "tell_A_B").unwrap();
        let pre = tell.event(EventId::new(0)).precondition().clone();
        match pre {
            del_core::Formula::Atom(a) => atom_text(&g, a),
            other => panic!("{other:?}"),
        }
    };
    // `(tell ?i ?j)` passes `?j` to `(e-tell ?i)`, whose precondition is `(secret ?i)`.
    assert_eq!(precondition(Scoping::Lexical), "secret_B");
    assert_eq!(precondition(Scoping::Plank), "secret_A");
}

#[test]
fn coin_in_the_box_matches_the_plank_export() {
    compare_with_export(
        "Coin-in-the-Box",
        "instances/problem_1.epddl",
        "Coin-in-the-Box__problem_1.json",
    );
}

#[test]
fn active_muddy_child_matches_the_plank_export() {
    compare_with_export(
        "Active-Muddy-Child",
        "instances/problem_1.epddl",
        "Active-Muddy-Child__problem_1.json",
    );
}

#[test]
fn collaboration_matches_the_plank_export() {
    compare_with_export(
        "Collaboration-through-Communication",
        "instances/cc_2_2_3/problem_1.epddl",
        "Collaboration-through-Communication__cc_2_2_3_problem_1.json",
    );
}

#[test]
fn gossip_matches_the_plank_export() {
    compare_with_export(
        "Gossip",
        "instances/problem_1.epddl",
        "Gossip__problem_1.json",
    );
}

#[test]
fn grapevine_matches_the_plank_export() {
    compare_with_export(
        "Grapevine",
        "instances/problem_1.epddl",
        "Grapevine__problem_1.json",
    );
}

#[test]
fn every_corpus_pair_grounds() {
    let instances = [
        ("Active-Muddy-Child", "instances/problem_1.epddl"),
        ("Blocks-World", "instances/problem_1.epddl"),
        ("Coin-in-the-Box", "instances/problem_4.epddl"),
        (
            "Collaboration-through-Communication",
            "instances/cc_2_2_3/problem_6.epddl",
        ),
        ("Consecutive-Numbers", "instances/cn5.epddl"),
        ("Gossip", "instances/problem_1.epddl"),
        ("Grapevine", "instances/problem_1.epddl"),
        ("N-Consecutive-Numbers", "instances/ncn-1.epddl"),
        ("Selective-Communication", "instances/problem_1.epddl"),
    ];
    for (domain, problem) in instances {
        let start = std::time::Instant::now();
        let g = ground_instance(domain, problem);
        eprintln!(
            "{domain}/{problem}: {} atoms, {} actions, {} worlds ({} designated) in {:?}",
            g.vocab.num_atoms(),
            g.actions.len(),
            g.initial.num_worlds(),
            g.initial.designated().len(),
            start.elapsed()
        );
        assert!(g.initial.num_worlds() > 0);
    }
}
