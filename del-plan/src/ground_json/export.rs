//! Writing a ground task in plank's ground JSON format.

use del_core::{EventModel, KripkeModel, Observability, ObservabilitySemantics, Vocabulary};
use serde_json::{json, Map, Value};

use super::error::{ExportError, ExportErrorKind};
use super::formula::{plank_atom_name, to_json};
use super::{JsonTask, MAX_EXPORT_EDGES};

/// Writes the task as one JSON value, keys in plank's order.
pub(crate) fn export(task: &JsonTask) -> Result<Value, ExportError> {
    let ground = &task.task;
    let vocab = &*ground.vocab;
    let mut info = task.info.clone();
    let counts = [
        ("problem", json!(ground.problem)),
        ("domain", json!(ground.domain)),
        ("agents-number", json!(vocab.num_agents())),
        ("atoms-number", json!(vocab.num_atoms())),
        ("facts-number", json!(task.facts.len())),
        ("actions-number", json!(ground.actions.len())),
        ("initial-worlds-number", json!(ground.initial.num_worlds())),
    ];
    for (key, value) in counts {
        info.insert(key.to_string(), value);
    }
    let atoms: Vec<String> = vocab.atoms().map(|a| plank_atom_name(vocab, a)).collect();
    let agents: Vec<&str> = vocab.agents().map(|a| vocab.agent_name(a)).collect();
    let facts: Vec<String> = task
        .facts
        .iter()
        .map(|&a| plank_atom_name(vocab, a))
        .collect();
    let mut actions = Map::new();
    for (i, action) in ground.actions.iter().enumerate() {
        let action_type = task.action_types.get(i).map_or("", String::as_str);
        actions.insert(
            action.name().to_string(),
            event_model(action, action_type, vocab)?,
        );
    }
    let mut document = json!({
        "planning-task-info": info,
        "language": {"atoms": atoms, "agents": agents},
        "facts": facts,
        "initial-state": initial_state(&ground.initial, vocab)?,
        "actions": actions,
        "goal": {"formula": to_json(&ground.goal, vocab, "goal")?},
    });
    if let Some(extension) = delkit_extension(ground) {
        document[super::EXTENSION] = extension;
    }
    Ok(document)
}

/// What plank's format cannot say and delkit needs to read the same task back: each atom's
/// predicate and arguments (plank joins them with `_`, which cannot be split back) and the
/// update's observability semantics. None when there is nothing to add (every atom nullary,
/// the default semantics), so that a plank file exported again is the file plank wrote.
fn delkit_extension(task: &crate::ground_task::GroundTask) -> Option<Value> {
    let vocab = &*task.vocab;
    let structured = vocab.atoms().any(|a| !vocab.atom_name(a).args().is_empty());
    let semantics = task.update.observability();
    if !structured && semantics == ObservabilitySemantics::default() {
        return None;
    }
    let mut extension = Map::new();
    if structured {
        let atoms: Vec<Value> = vocab
            .atoms()
            .map(|a| {
                let name = vocab.atom_name(a);
                json!({"predicate": name.predicate(), "args": name.args()})
            })
            .collect();
        extension.insert("atoms".to_string(), Value::Array(atoms));
    }
    extension.insert(
        "observability".to_string(),
        json!(super::semantics_name(semantics)),
    );
    Some(Value::Object(extension))
}

fn initial_state(model: &KripkeModel, vocab: &Vocabulary) -> Result<Value, ExportError> {
    let edges: usize = vocab.agents().map(|a| model.relation(a).num_edges()).sum();
    if edges > MAX_EXPORT_EDGES {
        return Err(ExportError::new(
            ExportErrorKind::TooLarge,
            "initial-state.relations",
            format!(
                "the initial state has {edges} edges; the format lists each one and delkit writes at most {MAX_EXPORT_EDGES}"
            ),
        ));
    }
    let names: Vec<String> = model
        .worlds()
        .map(|w| model.world_name(w).into_owned())
        .collect();
    let mut relations = Map::new();
    for a in vocab.agents() {
        let mut rows = Map::new();
        for w in model.worlds() {
            let successors: Vec<&str> = model
                .successors(a, w)
                .iter()
                .map(|v| names[v.index()].as_str())
                .collect();
            rows.insert(names[w.index()].clone(), json!(successors));
        }
        relations.insert(vocab.agent_name(a).to_string(), Value::Object(rows));
    }
    let mut labels = Map::new();
    for w in model.worlds() {
        let atoms: Vec<String> = model
            .true_atoms(w)
            .map(|a| plank_atom_name(vocab, a))
            .collect();
        labels.insert(names[w.index()].clone(), json!(atoms));
    }
    let designated: Vec<&str> = model
        .designated()
        .iter()
        .map(|w| names[w.index()].as_str())
        .collect();
    Ok(json!({
        "worlds": names,
        "relations": relations,
        "labels": labels,
        "designated": designated,
    }))
}

fn event_model(
    action: &EventModel,
    action_type: &str,
    vocab: &Vocabulary,
) -> Result<Value, ExportError> {
    let at = |what: &str| format!("actions.{}.{what}", action.name());
    let event_name = |e: del_core::EventId| action.event(e).name();
    let events: Vec<&str> = action.event_ids().map(event_name).collect();
    let mut relations = Map::new();
    for frame in action.frames() {
        let mut rows = Map::new();
        for e in action.event_ids() {
            let successors: Vec<&str> =
                frame.successors(e).iter().map(|&f| event_name(f)).collect();
            rows.insert(event_name(e).to_string(), json!(successors));
        }
        relations.insert(frame.name().to_string(), Value::Object(rows));
    }
    let designated: Vec<&str> = action.designated().iter().map(event_name).collect();
    let mut preconditions = Map::new();
    let mut effects = Map::new();
    for e in action.event_ids() {
        let event = action.event(e);
        let path = at(&format!("preconditions.{}", event.name()));
        preconditions.insert(
            event.name().to_string(),
            json!({"formula": to_json(event.precondition(), vocab, &path)?}),
        );
        let effect = if event.is_epistemic() {
            Value::Null
        } else {
            let mut post = Map::new();
            for (atom, formula) in event.postconditions() {
                let name = plank_atom_name(vocab, *atom);
                let path = at(&format!("effects.{}.{name}", event.name()));
                post.insert(name, json!({"formula": to_json(formula, vocab, &path)?}));
            }
            Value::Object(post)
        };
        effects.insert(event.name().to_string(), effect);
    }
    let mut observability = Map::new();
    for a in vocab.agents() {
        let path = at(&format!("observability-conditions.{}", vocab.agent_name(a)));
        observability.insert(
            vocab.agent_name(a).to_string(),
            observability_conditions(action, action.observability(a), vocab, &path)?,
        );
    }
    Ok(json!({
        "action-type": action_type,
        "events": events,
        "relations": relations,
        "designated": designated,
        "preconditions": preconditions,
        "effects": effects,
        "observability-conditions": observability,
    }))
}

/// One agent's observability as plank writes it: each frame with the condition under which
/// the agent observes through it. Several conditions for one frame are joined by `or`.
fn observability_conditions(
    action: &EventModel,
    observability: &Observability,
    vocab: &Vocabulary,
    path: &str,
) -> Result<Value, ExportError> {
    let frame_name = |f: del_core::FrameId| action.frames()[f.index()].name().to_string();
    let mut by_frame: Map<String, Value> = Map::new();
    match observability {
        Observability::Fixed(f) => {
            by_frame.insert(frame_name(*f), json!({"formula": "true"}));
        }
        Observability::Conditional(cases) => {
            for (condition, f) in cases {
                let condition = to_json(condition, vocab, path)?;
                match by_frame.get_mut(&frame_name(*f)) {
                    Some(previous) => {
                        let earlier = previous["formula"].take();
                        previous["formula"] =
                            json!({"connective": "or", "formulas": [earlier, condition]});
                    }
                    None => {
                        by_frame.insert(frame_name(*f), json!({ "formula": condition }));
                    }
                }
            }
        }
    }
    Ok(Value::Object(by_frame))
}
