//! Event models: events with preconditions and postconditions, observation frames (one
//! accessibility relation over events per way of observing the action), each agent's
//! observability, and the designated events.
//!
//! Observability may be conditional, as in EPDDL (`(?j (if (looking ?j) Partially else
//! Oblivious))`): an agent is then assigned a frame by a formula evaluated when the action is
//! applied (see [`crate::update::ObservabilitySemantics`]).

use crate::error::{EventError, EventErrorKind};
use crate::formula::Formula;
use crate::ids::{AgentId, AtomId, EventId, FrameId};
use crate::model::same_vocabulary;
use crate::sets::EventSet;
use crate::vocab::Vocabulary;
use crate::wellformed::check_formula;
use std::sync::Arc;

/// An event: what must hold for it to happen, and which atoms it changes.
#[derive(Clone, PartialEq, Debug)]
pub struct Event {
    name: String,
    precondition: Formula,
    postconditions: Vec<(AtomId, Formula)>,
}

impl Event {
    /// An event with a precondition and postconditions `p := φ` (each atom at most once; an
    /// atom not listed keeps its value).
    #[must_use]
    pub fn new(
        name: impl Into<String>,
        precondition: Formula,
        postconditions: Vec<(AtomId, Formula)>,
    ) -> Self {
        Self {
            name: name.into(),
            precondition,
            postconditions,
        }
    }

    /// An epistemic event: a precondition and no postcondition.
    #[must_use]
    pub fn epistemic(name: impl Into<String>, precondition: Formula) -> Self {
        Self::new(name, precondition, Vec::new())
    }

    /// The trivial event `nil`: precondition ⊤, no postcondition. Oblivious agents believe it
    /// is what happened.
    #[must_use]
    pub fn nil() -> Self {
        Self::epistemic("nil", Formula::True)
    }

    /// The event's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The precondition.
    #[must_use]
    pub fn precondition(&self) -> &Formula {
        &self.precondition
    }

    /// The postconditions `p := φ`.
    #[must_use]
    pub fn postconditions(&self) -> &[(AtomId, Formula)] {
        &self.postconditions
    }

    /// Whether the event changes no atom.
    #[must_use]
    pub fn is_epistemic(&self) -> bool {
        self.postconditions.is_empty()
    }
}

/// One way of observing an action: an accessibility relation over its events.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Frame {
    name: String,
    successors: Vec<Vec<EventId>>,
}

impl Frame {
    /// The frame's name (`Fully`, `Partially`, `Oblivious` in the standard action types).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of events the frame is over.
    #[must_use]
    pub fn num_events(&self) -> usize {
        self.successors.len()
    }

    /// The events an observer in this frame considers possible when `e` happens.
    #[must_use]
    pub fn successors(&self, e: EventId) -> &[EventId] {
        &self.successors[e.index()]
    }

    /// Whether `(e, f)` is an edge of the frame.
    #[must_use]
    pub fn has_edge(&self, e: EventId, f: EventId) -> bool {
        self.successors[e.index()].contains(&f)
    }
}

/// How an agent observes an action.
#[derive(Clone, PartialEq, Debug)]
pub enum Observability {
    /// Always through this frame.
    Fixed(FrameId),
    /// Through the frame of the first condition that holds (conditions are meant to be
    /// mutually exclusive and exhaustive, as EPDDL's `if … else` makes them).
    Conditional(Vec<(Formula, FrameId)>),
}

/// An event model E = (E, Q, pre, post, E_d) with named observation frames.
///
/// Build one with [`EventModelBuilder`], or with the standard action types of
/// [`crate::action_type`].
#[derive(Clone, Debug)]
pub struct EventModel {
    pub(crate) name: String,
    pub(crate) vocab: Arc<Vocabulary>,
    pub(crate) events: Vec<Event>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) observability: Vec<Observability>,
    pub(crate) designated: EventSet,
}

impl PartialEq for EventModel {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.events == other.events
            && self.frames == other.frames
            && self.observability == other.observability
            && self.designated == other.designated
            && same_vocabulary(&self.vocab, &other.vocab)
    }
}

impl EventModel {
    /// The action's name (`share-shut_east_carrier_t3`).
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The vocabulary.
    #[must_use]
    pub fn vocab(&self) -> &Arc<Vocabulary> {
        &self.vocab
    }

    /// The number of events.
    #[must_use]
    pub fn num_events(&self) -> usize {
        self.events.len()
    }

    /// Every event id.
    pub fn event_ids(&self) -> impl ExactSizeIterator<Item = EventId> {
        (0..self.events.len()).map(EventId::new)
    }

    /// The event `e`.
    ///
    /// # Panics
    ///
    /// Panics if `e` is not an event of this model.
    #[must_use]
    pub fn event(&self, e: EventId) -> &Event {
        &self.events[e.index()]
    }

    /// The event called `name`.
    #[must_use]
    pub fn event_by_name(&self, name: &str) -> Option<EventId> {
        self.events
            .iter()
            .position(|e| e.name == name)
            .map(EventId::new)
    }

    /// The designated events E_d.
    #[must_use]
    pub fn designated(&self) -> &EventSet {
        &self.designated
    }

    /// The observation frames.
    #[must_use]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// How `agent` observes the action.
    #[must_use]
    pub fn observability(&self, agent: AgentId) -> &Observability {
        &self.observability[agent.index()]
    }

    /// Whether some event changes an atom.
    #[must_use]
    pub fn is_ontic(&self) -> bool {
        self.events.iter().any(|e| !e.is_epistemic())
    }

    /// Whether the action is sensing in the planner's sense: more than one designated event,
    /// so the executor observes which one happened and a policy must branch.
    #[must_use]
    pub fn is_branching(&self) -> bool {
        self.designated.len() > 1
    }

    /// The relation agent `agent` has over events when it observes through a fixed frame, or
    /// `None` when its observability is conditional.
    #[must_use]
    pub fn fixed_frame(&self, agent: AgentId) -> Option<&Frame> {
        match &self.observability[agent.index()] {
            Observability::Fixed(q) => Some(&self.frames[q.index()]),
            Observability::Conditional(_) => None,
        }
    }
}

/// Builds an [`EventModel`], checking events, frames, agents and formulas.
#[derive(Debug)]
pub struct EventModelBuilder {
    name: String,
    vocab: Arc<Vocabulary>,
    events: Vec<Event>,
    frames: Vec<(String, Vec<(EventId, EventId)>)>,
    observability: Vec<Option<Observability>>,
    designated: Vec<EventId>,
    problem: Option<EventError>,
}

impl EventModelBuilder {
    /// A builder of the event model called `name` over `vocab`.
    #[must_use]
    pub fn new(name: impl Into<String>, vocab: Arc<Vocabulary>) -> Self {
        let n = vocab.num_agents();
        Self {
            name: name.into(),
            vocab,
            events: Vec::new(),
            frames: Vec::new(),
            observability: vec![None; n],
            designated: Vec::new(),
            problem: None,
        }
    }

    /// Adds an event.
    pub fn add_event(&mut self, event: Event) -> EventId {
        self.events.push(event);
        EventId::new(self.events.len() - 1)
    }

    /// Adds an observation frame with the given edges.
    pub fn add_frame(
        &mut self,
        name: impl Into<String>,
        edges: impl IntoIterator<Item = (EventId, EventId)>,
    ) -> FrameId {
        self.frames.push((name.into(), edges.into_iter().collect()));
        FrameId::new(self.frames.len() - 1)
    }

    /// Sets how `agent` observes the action.
    pub fn observe(&mut self, agent: AgentId, observability: Observability) {
        if let Some(slot) = self.observability.get_mut(agent.index()) {
            *slot = Some(observability);
        } else if self.problem.is_none() {
            self.problem = Some(EventError::new(
                EventErrorKind::UnknownAgent,
                format!("{agent} in action {}", self.name),
            ));
        }
    }

    /// Sets every agent that has no observability yet to `observability`.
    pub fn observe_default(&mut self, observability: &Observability) {
        for slot in self.observability.iter_mut().filter(|s| s.is_none()) {
            *slot = Some(observability.clone());
        }
    }

    /// Designates `e`.
    pub fn designate(&mut self, e: EventId) {
        self.designated.push(e);
    }

    /// Checks everything and builds the event model.
    ///
    /// # Errors
    ///
    /// A dangling event in a frame or designation, an unknown frame, an agent without
    /// observability or outside the vocabulary, duplicate event names or postconditions, an
    /// ill-formed formula, or no designated event; each names its culprit.
    pub fn build(self) -> Result<EventModel, EventError> {
        if let Some(problem) = self.problem {
            return Err(problem);
        }
        let n = self.events.len();
        let name = &self.name;
        for (i, event) in self.events.iter().enumerate() {
            if self.events[..i]
                .iter()
                .any(|other| other.name == event.name)
            {
                return Err(EventError::new(
                    EventErrorKind::DuplicateEvent,
                    format!("{} in action {name}", event.name),
                ));
            }
            let context = |what: &str| format!("{what} of event {} in action {name}", event.name);
            check_formula(&self.vocab, &event.precondition).map_err(|e| {
                EventError::new(
                    EventErrorKind::IllFormedFormula,
                    format!("{}: {e}", context("precondition")),
                )
            })?;
            for (k, (atom, post)) in event.postconditions.iter().enumerate() {
                if !self.vocab.has_atom(*atom) {
                    return Err(EventError::new(
                        EventErrorKind::UnknownAtom,
                        context(&format!("postcondition {atom}")),
                    ));
                }
                if event.postconditions[..k]
                    .iter()
                    .any(|(other, _)| other == atom)
                {
                    return Err(EventError::new(
                        EventErrorKind::DuplicatePostcondition,
                        context(&self.vocab.atom_name(*atom).to_string()),
                    ));
                }
                check_formula(&self.vocab, post).map_err(|e| {
                    EventError::new(
                        EventErrorKind::IllFormedFormula,
                        format!("{}: {e}", context("postcondition")),
                    )
                })?;
            }
        }
        let mut frames = Vec::with_capacity(self.frames.len());
        for (frame_name, edges) in self.frames {
            let mut successors = vec![Vec::new(); n];
            for (e, f) in edges {
                if e.index() >= n || f.index() >= n {
                    let bad = if e.index() >= n { e } else { f };
                    return Err(EventError::new(
                        EventErrorKind::DanglingEvent,
                        format!("{bad} in frame {frame_name} of action {name} ({n} events)"),
                    ));
                }
                successors[e.index()].push(f);
            }
            for list in &mut successors {
                list.sort_unstable();
                list.dedup();
            }
            frames.push(Frame {
                name: frame_name,
                successors,
            });
        }
        let mut observability = Vec::with_capacity(self.observability.len());
        for (agent, obs) in self.observability.into_iter().enumerate() {
            let agent_name = self.vocab.agent_name(AgentId::new(agent));
            let obs = obs.ok_or_else(|| {
                EventError::new(
                    EventErrorKind::MissingObservability,
                    format!("{agent_name} in action {name}"),
                )
            })?;
            let frame_ids: Vec<FrameId> = match &obs {
                Observability::Fixed(q) => vec![*q],
                Observability::Conditional(list) => {
                    for (cond, _) in list {
                        check_formula(&self.vocab, cond).map_err(|e| {
                            EventError::new(
                                EventErrorKind::IllFormedFormula,
                                format!(
                                    "observability condition of {agent_name} in action {name}: {e}"
                                ),
                            )
                        })?;
                    }
                    list.iter().map(|(_, q)| *q).collect()
                }
            };
            if let Some(bad) = frame_ids.iter().find(|q| q.index() >= frames.len()) {
                return Err(EventError::new(
                    EventErrorKind::UnknownFrame,
                    format!("{bad} for {agent_name} in action {name}"),
                ));
            }
            observability.push(obs);
        }
        if let Some(bad) = self.designated.iter().find(|e| e.index() >= n) {
            return Err(EventError::new(
                EventErrorKind::DanglingEvent,
                format!("designated {bad} in action {name} ({n} events)"),
            ));
        }
        if self.designated.is_empty() {
            return Err(EventError::new(
                EventErrorKind::NoDesignatedEvent,
                name.clone(),
            ));
        }
        Ok(EventModel {
            designated: EventSet::from_ids(n, self.designated.iter().copied()),
            name: self.name,
            vocab: self.vocab,
            events: self.events,
            frames,
            observability,
        })
    }
}
