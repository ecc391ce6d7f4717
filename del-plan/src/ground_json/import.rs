//! Reading plank's ground JSON format into a ground task.

use std::sync::Arc;

use del_core::{
    AgentId, Event, EventId, EventModel, EventModelBuilder, Formula, FrameId, KripkeModel,
    ModelBuilder, Observability, Vocabulary, WorldId,
};
use rustc_hash::FxHashMap;
use serde_json::Value;

use super::error::{ImportError, ImportErrorKind};
use super::formula::{from_json, Names};
use super::read::At;
use super::JsonTask;
use crate::ground_task::GroundTask;

/// Reads the whole document.
pub(crate) fn import(document: &Value) -> Result<JsonTask, ImportError> {
    let root = At::root(document);
    let info_at = root.field("planning-task-info")?;
    let info = info_at
        .value()
        .as_object()
        .cloned()
        .ok_or_else(|| info_at.error(ImportErrorKind::WrongType, "expected an object"))?;
    let name_of =
        |key: &str| -> Result<String, ImportError> { Ok(info_at.field(key)?.str()?.to_string()) };
    let (domain, problem) = (name_of("domain")?, name_of("problem")?);
    let extension = root.optional(super::EXTENSION)?;
    let structured = match &extension {
        Some(e) => e
            .optional("atoms")?
            .map(|a| structured_atoms(&a))
            .transpose()?,
        None => None,
    };
    let (vocab, names) = language(&root.field("language")?, structured.as_deref())?;
    let mut facts = Vec::new();
    for (name, at) in root.field("facts")?.strings()? {
        facts.push(atom(&names, name, &at)?);
    }
    let initial = initial_state(&root.field("initial-state")?, &vocab, &names)?;
    let mut actions = Vec::new();
    let mut action_types = Vec::new();
    for (name, at) in root.field("actions")?.entries()? {
        action_types.push(at.field("action-type")?.str()?.to_string());
        actions.push(Arc::new(event_model(name, &at, &vocab, &names)?));
    }
    let goal = from_json(&root.field("goal")?.field("formula")?, &names)?;
    let mut task = GroundTask::new(domain, problem, initial, actions, goal);
    if let Some(at) = extension
        .map(|e| e.optional("observability"))
        .transpose()?
        .flatten()
    {
        let name = at.str()?;
        let semantics = super::semantics_by_name(name).ok_or_else(|| {
            unknown(
                &at,
                "an observability semantics (at-designated, per-world, plank)",
                name,
            )
        })?;
        task.update = task.update.with_observability(semantics);
    }
    Ok(JsonTask {
        task,
        facts,
        action_types,
        info,
    })
}

fn duplicate(at: &At<'_>, what: &str, name: &str) -> ImportError {
    at.error(
        ImportErrorKind::Duplicate,
        format!("{what} `{name}` is declared twice"),
    )
}

fn unknown(at: &At<'_>, what: &str, name: &str) -> ImportError {
    at.error(
        ImportErrorKind::UnknownName,
        format!("`{name}` is not {what}"),
    )
}

fn atom(names: &Names, name: &str, at: &At<'_>) -> Result<del_core::AtomId, ImportError> {
    names
        .atoms
        .get(name)
        .copied()
        .ok_or_else(|| unknown(at, "an atom of the language", name))
}

fn agent(names: &Names, name: &str, at: &At<'_>) -> Result<AgentId, ImportError> {
    names
        .agents
        .get(name)
        .copied()
        .ok_or_else(|| unknown(at, "an agent of the language", name))
}

/// The `delkit` extension's atoms: each one's predicate and arguments.
fn structured_atoms(at: &At<'_>) -> Result<Vec<(String, Vec<String>)>, ImportError> {
    at.array()?
        .into_iter()
        .map(|atom| {
            let predicate = atom.field("predicate")?.str()?.to_string();
            let args = atom.field("args")?.strings()?;
            Ok((
                predicate,
                args.into_iter().map(|(a, _)| a.to_string()).collect(),
            ))
        })
        .collect()
}

/// The vocabulary: every atom named as plank names it (nullary), or by its predicate and
/// arguments when the `delkit` extension gives them (`structured`, in the order of the
/// language's atoms; each must join to the plank name it stands beside).
fn language(
    at: &At<'_>,
    structured: Option<&[(String, Vec<String>)]>,
) -> Result<(Arc<Vocabulary>, Names), ImportError> {
    let mut vocab = Vocabulary::new();
    let mut names = Names {
        atoms: FxHashMap::default(),
        agents: FxHashMap::default(),
    };
    for (name, a) in at.field("agents")?.strings()? {
        let id = vocab
            .add_agent(name)
            .map_err(|e| a.error(ImportErrorKind::InvalidModel, e.to_string()))?;
        if names.agents.insert(name.to_string(), id).is_some() {
            return Err(duplicate(&a, "agent", name));
        }
    }
    let atoms = at.field("atoms")?.strings()?;
    if let Some(structured) = structured {
        if structured.len() != atoms.len() {
            return Err(at.error(
                ImportErrorKind::InvalidModel,
                format!(
                    "the delkit extension names {} atoms and the language {}",
                    structured.len(),
                    atoms.len()
                ),
            ));
        }
    }
    for (k, (name, a)) in atoms.into_iter().enumerate() {
        if matches!(name, "true" | "false") {
            return Err(a.error(
                ImportErrorKind::InvalidModel,
                format!("`{name}` cannot name an atom: it denotes a truth value in formulas"),
            ));
        }
        if names.atoms.contains_key(name) {
            return Err(duplicate(&a, "atom", name));
        }
        let (predicate, args): (&str, Vec<&str>) = match structured.map(|s| &s[k]) {
            Some((predicate, args)) => {
                let joined = std::iter::once(predicate.as_str())
                    .chain(args.iter().map(String::as_str))
                    .collect::<Vec<_>>()
                    .join("_");
                if joined != name {
                    return Err(a.error(
                        ImportErrorKind::InvalidModel,
                        format!("the delkit extension names this atom `{joined}`, not `{name}`"),
                    ));
                }
                (predicate, args.iter().map(String::as_str).collect())
            }
            None => (name, Vec::new()),
        };
        let id = vocab
            .add_atom(predicate, &args)
            .map_err(|e| a.error(ImportErrorKind::InvalidModel, e.to_string()))?;
        names.atoms.insert(name.to_string(), id);
    }
    Ok((Arc::new(vocab), names))
}

fn initial_state(
    at: &At<'_>,
    vocab: &Arc<Vocabulary>,
    names: &Names,
) -> Result<KripkeModel, ImportError> {
    let mut builder = ModelBuilder::new(vocab.clone());
    let mut worlds: FxHashMap<&str, WorldId> = FxHashMap::default();
    let world_list = at.field("worlds")?.strings()?;
    let labels = at.field("labels")?;
    for (name, w) in &world_list {
        if worlds.contains_key(name) {
            return Err(duplicate(w, "world", name));
        }
        let mut true_atoms = Vec::new();
        // A world without a label has every atom false.
        if let Some(label) = labels.optional(name)? {
            for (atom_name, a) in label.strings()? {
                true_atoms.push(atom(names, atom_name, &a)?);
            }
        }
        worlds.insert(name, builder.add_named_world(name, true_atoms));
    }
    let world = |name: &str, at: &At<'_>| {
        worlds
            .get(name)
            .copied()
            .ok_or_else(|| unknown(at, "a world of the initial state", name))
    };
    for (name, label) in labels.entries()? {
        world(name, &label)?;
    }
    let relations = at.field("relations")?;
    for (agent_name, rows) in relations.entries()? {
        let a = agent(names, agent_name, &rows)?;
        for (from, successors) in rows.entries()? {
            let from_id = world(from, &successors)?;
            for (to, t) in successors.strings()? {
                builder.add_edge(a, from_id, world(to, &t)?);
            }
        }
    }
    for a in vocab.agents() {
        relations.field(vocab.agent_name(a))?;
    }
    for (name, d) in at.field("designated")?.strings()? {
        builder.designate(world(name, &d)?);
    }
    builder
        .build()
        .map_err(|e| at.error(ImportErrorKind::InvalidModel, e.to_string()))
}

fn event_model(
    action_name: &str,
    at: &At<'_>,
    vocab: &Arc<Vocabulary>,
    names: &Names,
) -> Result<EventModel, ImportError> {
    let mut builder = EventModelBuilder::new(action_name, vocab.clone());
    let event_list = at.field("events")?.strings()?;
    let preconditions = at.field("preconditions")?;
    let effects = at.field("effects")?;
    let mut events: FxHashMap<&str, EventId> = FxHashMap::default();
    for (name, e) in &event_list {
        if events.contains_key(name) {
            return Err(duplicate(e, "event", name));
        }
        let precondition = from_json(&preconditions.field(name)?.field("formula")?, names)?;
        let mut postconditions = Vec::new();
        if let Some(effect) = effects.optional(name)? {
            if !effect.value().is_null() {
                for (atom_name, post) in effect.entries()? {
                    let p = atom(names, atom_name, &post)?;
                    postconditions.push((p, from_json(&post.field("formula")?, names)?));
                }
            }
        }
        let id = builder.add_event(Event::new(*name, precondition, postconditions));
        events.insert(name, id);
    }
    let event = |name: &str, at: &At<'_>| {
        events
            .get(name)
            .copied()
            .ok_or_else(|| unknown(at, "an event of the action", name))
    };
    for (name, p) in preconditions.entries()? {
        event(name, &p)?;
    }
    for (name, p) in effects.entries()? {
        event(name, &p)?;
    }
    let mut frames: FxHashMap<&str, FrameId> = FxHashMap::default();
    for (frame_name, rows) in at.field("relations")?.entries()? {
        let mut edges = Vec::new();
        for (from, successors) in rows.entries()? {
            let from_id = event(from, &successors)?;
            for (to, t) in successors.strings()? {
                edges.push((from_id, event(to, &t)?));
            }
        }
        frames.insert(frame_name, builder.add_frame(frame_name, edges));
    }
    let conditions = at.field("observability-conditions")?;
    for (agent_name, by_frame) in conditions.entries()? {
        let a = agent(names, agent_name, &by_frame)?;
        let mut cases = Vec::new();
        for (frame_name, condition) in by_frame.entries()? {
            let frame = frames.get(frame_name).copied().ok_or_else(|| {
                unknown(&condition, "an observation frame of the action", frame_name)
            })?;
            cases.push((from_json(&condition.field("formula")?, names)?, frame));
        }
        // One frame under the condition `true` is plain, unconditional observability.
        let observability = match cases.as_slice() {
            [] => {
                return Err(by_frame.error(
                    ImportErrorKind::MissingField,
                    "an agent needs at least one observation frame",
                ))
            }
            [(Formula::True, frame)] => Observability::Fixed(*frame),
            _ => Observability::Conditional(cases),
        };
        builder.observe(a, observability);
    }
    for a in vocab.agents() {
        conditions.field(vocab.agent_name(a))?;
    }
    for (name, d) in at.field("designated")?.strings()? {
        builder.designate(event(name, &d)?);
    }
    builder
        .build()
        .map_err(|e| at.error(ImportErrorKind::InvalidModel, e.to_string()))
}
