//! The ground JSON format against plank's five exports: each import agrees with our own
//! grounding of the same problem (atoms, agents, actions, events, frames, preconditions,
//! effects, observability and goal evaluated at every initial world, initial states
//! bisimilar); export ∘ import is the identity up to formula equivalence; an imported task
//! can be planned on.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use del_core::{
    AtomId, EventModel, Formula, KripkeModel, ModelBuilder, Observability, Vocabulary, WorldId,
};
use del_plan::epddl::ground::{ground_with, GroundConfig, Scoping};
use del_plan::epddl::{load_task, SourceMap};
use del_plan::ground_json::{export, import, import_str, ImportErrorKind, JsonTask};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use serde_json::{json, Value};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

/// Every export, with the domain directory and problem file it was made from: the file is
/// named `<domain dir>__<problem path with / as _>.json`.
fn exports() -> Vec<(PathBuf, PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(corpus().join("ground-json")).unwrap() {
        let file = entry.unwrap().path();
        let stem = file.file_stem().unwrap().to_str().unwrap().to_string();
        let (domain, problem) = stem.split_once("__").unwrap();
        let dir = corpus().join("domains").join(domain);
        let problem_file = find_problem(&dir.join("instances"), problem)
            .unwrap_or_else(|| panic!("no problem for {stem}"));
        out.push((file, dir, problem_file));
    }
    out.sort();
    assert_eq!(out.len(), 5);
    out
}

fn find_problem(dir: &Path, wanted: &str) -> Option<PathBuf> {
    for entry in std::fs::read_dir(dir).ok()? {
        let path = entry.ok()?.path();
        let name = path.file_name()?.to_str()?.to_string();
        if path.is_dir() {
            let rest = wanted.strip_prefix(&format!("{name}_"))?;
            if let Some(found) = find_problem(&path, rest) {
                return Some(found);
            }
        } else if name == format!("{wanted}.epddl") {
            return Some(path);
        }
    }
    None
}

/// Our grounding (plank's scoping, the corpus `intermediate` library) as a [`JsonTask`].
fn ground_ours(dir: &Path, problem: &Path) -> JsonTask {
    let domain = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "epddl"))
        .unwrap();
    let mut sources = SourceMap::new();
    let d = sources.load(&domain).unwrap();
    let p = sources.load(problem).unwrap();
    let l = sources
        .load(corpus().join("libraries/intermediate.epddl"))
        .unwrap();
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[l]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diagnostics:?}"));
    let config = GroundConfig::new().with_scoping(Scoping::Plank);
    JsonTask::from(ground_with(&loaded, config).unwrap())
}

fn read(file: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap()
}

fn plank_name(vocab: &Vocabulary, a: AtomId) -> String {
    let name = vocab.atom_name(a);
    std::iter::once(name.predicate())
        .chain(name.args().iter().map(String::as_str))
        .collect::<Vec<_>>()
        .join("_")
}

/// `model` rewritten over `target` (atoms matched by plank name, agents by name), world for
/// world, so that formulas of either vocabulary can be evaluated at the same worlds.
fn translate(model: &KripkeModel, target: &Arc<Vocabulary>) -> KripkeModel {
    let source = model.vocab();
    // By plank name, whether the target's atoms are nullary (plank's file) or structured
    // (delkit's export, whose extension gives them their arguments back).
    let by_plank_name: std::collections::HashMap<String, AtomId> =
        target.atoms().map(|a| (plank_name(target, a), a)).collect();
    let atom = |a: AtomId| {
        let name = plank_name(source, a);
        *by_plank_name
            .get(&name)
            .unwrap_or_else(|| panic!("atom {name}"))
    };
    let mut b = ModelBuilder::new(target.clone());
    for w in model.worlds() {
        b.add_named_world(&model.world_name(w), model.true_atoms(w).map(atom));
    }
    for a in source.agents() {
        let t = target.agent(source.agent_name(a)).unwrap();
        b.add_edges(t, model.relation(a).edges());
    }
    for w in model.designated().iter() {
        b.designate(w);
    }
    b.build().unwrap()
}

fn holds(model: &KripkeModel, w: WorldId, f: &Formula) -> bool {
    model.holds_at(w, f).unwrap()
}

/// The frame an agent observes through at `w`, by name.
fn frame_at(model: &KripkeModel, w: WorldId, action: &EventModel, agent: usize) -> String {
    let agent = del_core::AgentId::new(agent);
    let frame = match action.observability(agent) {
        Observability::Fixed(f) => *f,
        Observability::Conditional(cases) => {
            let held: Vec<_> = cases.iter().filter(|(c, _)| holds(model, w, c)).collect();
            assert_eq!(
                held.len(),
                1,
                "conditions of {} not exclusive",
                action.name()
            );
            held[0].1
        }
    };
    action.frames()[frame.index()].name().to_string()
}

/// The true atoms after `event`'s postconditions at `w`, by plank name.
fn after(model: &KripkeModel, w: WorldId, action: &EventModel, event: &str) -> BTreeSet<String> {
    let vocab = model.vocab();
    let e = action.event(action.event_by_name(event).unwrap());
    vocab
        .atoms()
        .filter(
            |&a| match e.postconditions().iter().find(|(p, _)| *p == a) {
                Some((_, f)) => holds(model, w, f),
                None => model.holds_atom(w, a),
            },
        )
        .map(|a| plank_name(vocab, a))
        .collect()
}

fn frame_edges(action: &EventModel) -> BTreeSet<(String, String, String)> {
    let mut out = BTreeSet::new();
    for frame in action.frames() {
        for e in action.event_ids() {
            for &f in frame.successors(e) {
                out.insert((
                    frame.name().to_string(),
                    action.event(e).name().to_string(),
                    action.event(f).name().to_string(),
                ));
            }
        }
    }
    out
}

/// Asserts that two tasks over vocabularies that agree by name are the same task, up to
/// formula equivalence at every world of `ours.initial`.
fn assert_same_task(ours: &JsonTask, theirs: &JsonTask, what: &str) {
    let (o, t) = (&ours.task, &theirs.task);
    let names =
        |v: &Vocabulary| -> BTreeSet<String> { v.atoms().map(|a| plank_name(v, a)).collect() };
    assert_eq!(names(&o.vocab), names(&t.vocab), "{what}: atoms");
    let agents = |v: &Vocabulary| -> Vec<String> {
        v.agents().map(|a| v.agent_name(a).to_string()).collect()
    };
    assert_eq!(agents(&o.vocab), agents(&t.vocab), "{what}: agents");
    let facts = |j: &JsonTask| -> BTreeSet<String> {
        j.facts
            .iter()
            .map(|&a| plank_name(&j.task.vocab, a))
            .collect()
    };
    assert_eq!(facts(ours), facts(theirs), "{what}: facts");
    // Our initial state over their vocabulary, world for world.
    let mine = &o.initial;
    let mapped = translate(mine, &t.vocab);
    assert!(mapped.is_bisimilar(&t.initial), "{what}: initial states");
    let action_names = |task: &del_plan::ground_task::GroundTask| -> Vec<String> {
        task.actions.iter().map(|a| a.name().to_string()).collect()
    };
    assert_eq!(
        action_names(o).into_iter().collect::<BTreeSet<_>>(),
        action_names(t).into_iter().collect::<BTreeSet<_>>(),
        "{what}: actions"
    );
    for (i, ours_action) in o.actions.iter().enumerate() {
        let j = t.action_index(ours_action.name()).unwrap();
        let theirs_action = &t.actions[j];
        let at = format!("{what}: action {}", ours_action.name());
        assert_eq!(ours.action_types[i], theirs.action_types[j], "{at}: type");
        let events = |m: &EventModel| -> BTreeSet<String> {
            m.event_ids()
                .map(|e| m.event(e).name().to_string())
                .collect()
        };
        assert_eq!(events(ours_action), events(theirs_action), "{at}: events");
        let designated = |m: &EventModel| -> BTreeSet<String> {
            m.designated()
                .iter()
                .map(|e| m.event(e).name().to_string())
                .collect()
        };
        assert_eq!(
            designated(ours_action),
            designated(theirs_action),
            "{at}: designated"
        );
        assert_eq!(
            frame_edges(ours_action),
            frame_edges(theirs_action),
            "{at}: frames"
        );
        for w in mine.worlds() {
            for e in ours_action.event_ids() {
                let name = ours_action.event(e).name();
                let te = theirs_action.event(theirs_action.event_by_name(name).unwrap());
                assert_eq!(
                    holds(mine, w, ours_action.event(e).precondition()),
                    holds(&mapped, w, te.precondition()),
                    "{at}: precondition of {name} at world {w}"
                );
                assert_eq!(
                    after(mine, w, ours_action, name),
                    after(&mapped, w, theirs_action, name),
                    "{at}: effects of {name} at world {w}"
                );
            }
            for agent in 0..o.vocab.num_agents() {
                assert_eq!(
                    frame_at(mine, w, ours_action, agent),
                    frame_at(&mapped, w, theirs_action, agent),
                    "{at}: observability of agent {agent} at world {w}"
                );
            }
        }
    }
    for w in mine.worlds() {
        assert_eq!(
            holds(mine, w, &o.goal),
            holds(&mapped, w, &t.goal),
            "{what}: goal at world {w}"
        );
    }
}

#[test]
fn every_plank_export_imports_as_our_grounding_of_the_same_problem() {
    for (file, dir, problem) in exports() {
        let what = file.file_name().unwrap().to_string_lossy().to_string();
        let theirs = import(&read(&file)).unwrap_or_else(|e| panic!("{what}: {e}"));
        let ours = ground_ours(&dir, &problem);
        assert_eq!(theirs.task.problem, ours.task.problem, "{what}");
        assert_eq!(theirs.task.domain, ours.task.domain, "{what}");
        assert_same_task(&ours, &theirs, &what);
    }
}

#[test]
fn our_export_imports_as_our_grounding() {
    for (file, dir, problem) in exports() {
        let what = file.file_name().unwrap().to_string_lossy().to_string();
        let ours = ground_ours(&dir, &problem);
        let back = import(&export(&ours).unwrap()).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_same_task(&ours, &back, &what);
    }
}

/// Whether two JSON documents of the format are equal, formulas compared by their truth at
/// every world of `model` (over the document's vocabulary) and everything else exactly.
fn assert_same_json(a: &Value, b: &Value, model: &KripkeModel, task: &JsonTask, path: &str) {
    let is_formula_holder = |v: &Value| {
        v.as_object()
            .is_some_and(|o| o.len() == 1 && o.contains_key("formula"))
    };
    if is_formula_holder(a) && is_formula_holder(b) {
        let parse = |v: &Value| {
            // Reading a formula alone: wrap it as a goal of the same task.
            let mut doc = export(task).unwrap();
            doc["goal"] = v.clone();
            import(&doc).unwrap().task.goal
        };
        let (fa, fb) = (parse(a), parse(b));
        for w in model.worlds() {
            assert_eq!(
                holds(model, w, &fa),
                holds(model, w, &fb),
                "{path} at world {w}"
            );
        }
        return;
    }
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys =
                |m: &serde_json::Map<String, Value>| m.keys().cloned().collect::<BTreeSet<_>>();
            assert_eq!(keys(x), keys(y), "{path}");
            for (k, v) in x {
                assert_same_json(v, &y[k], model, task, &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_same_json(u, v, model, task, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn export_after_import_gives_back_plank_files() {
    for (file, _, _) in exports() {
        let what = file.file_name().unwrap().to_string_lossy().to_string();
        let original = read(&file);
        let task = import(&original).unwrap();
        let written = export(&task).unwrap();
        assert_same_json(&original, &written, &task.task.initial, &task, &what);
        // Importing the export gives the very same formulas.
        let again = import(&written).unwrap();
        assert_eq!(again.task.goal, task.task.goal, "{what}");
        for (x, y) in again.task.actions.iter().zip(&task.task.actions) {
            for e in x.event_ids() {
                assert_eq!(x.event(e), y.event(e), "{what}: {}", x.name());
            }
        }
    }
}

#[test]
fn an_imported_coin_in_the_box_is_solved_in_two_steps() {
    let file = corpus().join("ground-json/Coin-in-the-Box__problem_1.json");
    let task = import(&read(&file)).unwrap().task;
    let config = PlannerConfig::new().with_semantics(Semantics::Lenient);
    let (outcome, _) = Planner::new(&task, config).bfs().unwrap();
    let Outcome::Solved(plan) = outcome else {
        panic!("no plan: {outcome:?}")
    };
    assert_eq!(plan.names.len(), 2, "{:?}", plan.names);
    // The plan achieves the goal when replayed on the imported task.
    let mut state = task.initial.clone();
    for &i in &plan.actions {
        state = state.update(&task.actions[i]).unwrap().unwrap().model;
    }
    assert!(state.satisfies(&task.goal).unwrap());
}

/// A change that breaks a document.
type Breakage = Box<dyn Fn(&mut Value)>;

#[test]
fn import_errors_name_their_json_path() {
    let file = corpus().join("ground-json/Coin-in-the-Box__problem_1.json");
    let original = read(&file);
    let cases: Vec<(Breakage, ImportErrorKind, &str)> = vec![
        (
            Box::new(|d| d["actions"]["open_A"]["events"][1] = json!("ghost")),
            ImportErrorKind::MissingField,
            "actions.open_A.preconditions",
        ),
        (
            Box::new(|d| d["actions"]["open_A"]["events"][1] = json!(3)),
            ImportErrorKind::WrongType,
            "actions.open_A.events[1]",
        ),
        (
            Box::new(|d| d["initial-state"]["labels"]["w0"][0] = json!("nowhere")),
            ImportErrorKind::UnknownName,
            "initial-state.labels.w0[0]",
        ),
        (
            Box::new(|d| d["goal"]["formula"]["modality-name"] = json!("sometimes")),
            ImportErrorKind::UnknownName,
            "goal.formula.modality-name",
        ),
        (
            Box::new(|d| d["language"]["agents"][1] = json!("A")),
            ImportErrorKind::InvalidModel,
            "language.agents[1]",
        ),
        (
            Box::new(|d| {
                d["initial-state"]
                    .as_object_mut()
                    .unwrap()
                    .remove("designated");
            }),
            ImportErrorKind::MissingField,
            "initial-state",
        ),
        (
            Box::new(|d| d["actions"]["peek_A"]["designated"] = json!([])),
            ImportErrorKind::InvalidModel,
            "actions.peek_A",
        ),
    ];
    for (i, (break_it, kind, path)) in cases.into_iter().enumerate() {
        let mut doc = original.clone();
        break_it(&mut doc);
        let error = import(&doc).map(|_| ()).unwrap_err();
        assert_eq!(
            (error.kind(), error.path()),
            (kind, path),
            "case {i}: {error}"
        );
    }
    let error = import_str("{\"planning-task-info\": ").unwrap_err();
    assert_eq!(error.kind(), ImportErrorKind::NotJson);
}

/// The pass-through tasks of the report (both variants and the three open-tunnel problems).
fn pass_through_tasks() -> Vec<(String, JsonTask)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/pass-through/epddl");
    let pairs = [
        ("domain.epddl", "problem.epddl"),
        ("domain.epddl", "problem-open-t1.epddl"),
        ("domain.epddl", "problem-open-t2.epddl"),
        ("domain.epddl", "problem-open-t3.epddl"),
        ("domain-private.epddl", "problem-private.epddl"),
    ];
    pairs
        .iter()
        .map(|(d, p)| {
            let task = del_plan::load(dir.join(d), dir.join(p), &[])
                .unwrap_or_else(|e| panic!("{p}: {e}"));
            let json = JsonTask {
                task,
                facts: Vec::new(),
                action_types: Vec::new(),
                info: serde_json::Map::new(),
            };
            (p.to_string(), json)
        })
        .collect()
}

/// Asserts that `back` is `task` read back from its export: the same atom names (predicate
/// and arguments, in order), agents, actions (in order) with the same events, designated
/// events, frames, preconditions, effects and observability, the same initial state world
/// for world (names, valuations, every agent's edges, designated worlds), the same goal and
/// update semantics. Formulas are compared as written where the format keeps them (every
/// connective the pass-through tasks use), else by their truth at every initial world.
fn assert_read_back(task: &GroundTask, back: &GroundTask, what: &str) {
    let atoms =
        |v: &Vocabulary| -> Vec<String> { v.atoms().map(|a| v.atom_name(a).to_string()).collect() };
    assert_eq!(atoms(&task.vocab), atoms(&back.vocab), "{what}: atoms");
    let agents = |v: &Vocabulary| -> Vec<String> {
        v.agents().map(|a| v.agent_name(a).to_string()).collect()
    };
    assert_eq!(agents(&task.vocab), agents(&back.vocab), "{what}: agents");
    assert_eq!(
        (&task.domain, &task.problem),
        (&back.domain, &back.problem),
        "{what}: names"
    );
    let (m, n) = (&task.initial, &back.initial);
    assert_eq!(m.num_worlds(), n.num_worlds(), "{what}: worlds");
    for w in m.worlds() {
        assert_eq!(m.world_name(w), n.world_name(w), "{what}: world {w}");
        let atoms = |k: &KripkeModel| -> Vec<String> {
            k.true_atoms(w)
                .map(|a| k.vocab().atom_name(a).to_string())
                .collect()
        };
        assert_eq!(atoms(m), atoms(n), "{what}: valuation of world {w}");
    }
    for a in task.vocab.agents() {
        let edges = |k: &KripkeModel| -> Vec<_> { k.relation(a).edges().collect() };
        assert_eq!(edges(m), edges(n), "{what}: edges of agent {a:?}");
    }
    assert_eq!(m.designated(), n.designated(), "{what}: designated worlds");
    let names = |t: &GroundTask| -> Vec<String> {
        t.actions.iter().map(|a| a.name().to_string()).collect()
    };
    assert_eq!(names(task), names(back), "{what}: actions");
    for (x, y) in task.actions.iter().zip(&back.actions) {
        let at = format!("{what}: action {}", x.name());
        assert_eq!(x.num_events(), y.num_events(), "{at}: events");
        for e in x.event_ids() {
            // Names, preconditions and postconditions, exactly.
            assert_eq!(x.event(e), y.event(e), "{at}: event {}", x.event(e).name());
        }
        assert_eq!(x.designated(), y.designated(), "{at}: designated events");
        assert_eq!(frame_edges(x), frame_edges(y), "{at}: frames");
        for w in m.worlds() {
            for agent in 0..task.vocab.num_agents() {
                assert_eq!(
                    frame_at(m, w, x, agent),
                    frame_at(n, w, y, agent),
                    "{at}: observability of agent {agent} at world {w}"
                );
            }
        }
    }
    assert_eq!(task.goal, back.goal, "{what}: goal");
    assert_eq!(
        task.update.observability(),
        back.update.observability(),
        "{what}: update semantics"
    );
}

#[test]
fn the_pass_through_tasks_read_back_from_their_export_as_the_same_tasks() {
    for (what, task) in pass_through_tasks() {
        let document = export(&task).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(
            document["delkit"]["atoms"].is_array(),
            "{what}: no extension"
        );
        let back = import(&document).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_read_back(&task.task, &back.task, &what);
        // And once more from the text, as a pickle reads it.
        let text = serde_json::to_string(&document).unwrap();
        let again = import_str(&text).unwrap();
        assert_read_back(&task.task, &again.task, &what);
    }
}

#[test]
fn the_corpus_groundings_read_back_from_their_export_with_their_atom_names() {
    for (file, dir, problem) in exports() {
        let what = file.file_name().unwrap().to_string_lossy().to_string();
        let ours = ground_ours(&dir, &problem);
        let back = import(&export(&ours).unwrap()).unwrap_or_else(|e| panic!("{what}: {e}"));
        let atoms = |v: &Vocabulary| -> Vec<String> {
            v.atoms().map(|a| v.atom_name(a).to_string()).collect()
        };
        assert_eq!(
            atoms(&ours.task.vocab),
            atoms(&back.task.vocab),
            "{what}: atoms"
        );
        assert_eq!(
            ours.task.initial.num_worlds(),
            back.task.initial.num_worlds(),
            "{what}"
        );
        assert_same_task(&ours, &back, &what);
    }
}

#[test]
fn the_update_semantics_travels_in_the_extension() {
    let (what, mut task) = pass_through_tasks().remove(0);
    task.task.update = task
        .task
        .update
        .with_observability(del_core::ObservabilitySemantics::PerWorld);
    let document = export(&task).unwrap();
    assert_eq!(document["delkit"]["observability"], "per-world", "{what}");
    let back = import(&document).unwrap();
    assert_read_back(&task.task, &back.task, &what);
}

#[test]
fn an_extension_that_disagrees_with_the_language_is_refused() {
    let (_, task) = pass_through_tasks().remove(0);
    let mut document = export(&task).unwrap();
    document["delkit"]["atoms"][0]["predicate"] = json!("elsewhere");
    let error = import(&document).unwrap_err();
    assert_eq!(error.kind(), ImportErrorKind::InvalidModel);
    assert!(error.to_string().contains("language.atoms[0]"), "{error}");
    let mut document = export(&task).unwrap();
    document["delkit"]["atoms"].as_array_mut().unwrap().pop();
    assert_eq!(
        import(&document).unwrap_err().kind(),
        ImportErrorKind::InvalidModel
    );
    let mut document = export(&task).unwrap();
    document["delkit"]["observability"] = json!("sometimes");
    assert_eq!(
        import(&document).unwrap_err().kind(),
        ImportErrorKind::UnknownName
    );
}
