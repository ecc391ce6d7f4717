//! The grounder against plank: the counts of `GROUND-COUNTS.tsv` (atoms, ground actions,
//! agents), Blocks-World's 35 atoms and 196 actions, and, for the five JSON exports, the atoms,
//! the initial state (worlds, labels, designated worlds, relations) and every action (events,
//! designated events, frames, observability of each agent).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use del_core::{AtomId, EventId, Observability, WorldId};
use del_plan::epddl::ground::{ground, Grounding};
use del_plan::epddl::{load_task, SourceMap};
use serde_json::Value;

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

/// Grounds `domains/<domain_dir>/<problem>` with the corpus `intermediate` library, as plank's
/// counts were measured.
fn ground_instance(domain_dir: &str, problem: &str) -> Grounding {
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
    ground(&loaded).unwrap_or_else(|e| panic!("{}", e.display(&sources)))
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
