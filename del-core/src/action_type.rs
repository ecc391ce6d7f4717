//! The standard action types of epistemic planning, with the semantics of EPDDL's
//! `intermediate` library: public, semi-private, private and quasi-private × ontic, sensing
//! and announcement.
//!
//! An action type fixes the events' roles (`pos`, `neg`, `nil`), which are designated, and the
//! frame of each way of observing: *fully* observant agents tell every event apart,
//! *partially* observant agents see that the action happened but not which of its events did,
//! and *oblivious* agents believe the trivial event `nil` happened (nothing changed).

use crate::error::{EventError, EventErrorKind};
use crate::event::{Event, EventModel, EventModelBuilder, Observability};
use crate::formula::Formula;
use crate::ids::{AgentId, EventId, FrameId};
use crate::vocab::Vocabulary;
use std::fmt;
use std::sync::Arc;

/// Who sees an action happen.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub enum Visibility {
    /// Every agent observes fully.
    Public,
    /// Agents observe fully or partially.
    SemiPrivate,
    /// Agents observe fully or are oblivious; there is a `nil` event.
    Private,
    /// Agents observe fully, partially, or are oblivious; there is a `nil` event.
    QuasiPrivate,
}

/// What an action does.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub enum ActionKind {
    /// Changes the world: one event `pos`, designated.
    Ontic,
    /// Reveals a fact: events `pos` and `neg`, both designated (the executor learns which).
    Sensing,
    /// States a fact: events `pos` (designated) and `neg`; a private announcement has `pos`
    /// only.
    Announcement,
}

/// How one agent observes an action of a standard type.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub enum Observer {
    /// Tells every event apart.
    Fully,
    /// Knows the action happened, not which event.
    Partially,
    /// Believes nothing happened.
    Oblivious,
}

impl Observer {
    /// The frame name EPDDL uses (`Fully`, `Partially`, `Oblivious`).
    #[must_use]
    pub fn frame_name(self) -> &'static str {
        match self {
            Observer::Fully => "Fully",
            Observer::Partially => "Partially",
            Observer::Oblivious => "Oblivious",
        }
    }
}

/// How an agent observes, possibly depending on the state (EPDDL `if … else`).
#[derive(Clone, PartialEq, Debug)]
pub enum ObserverRule {
    /// Always the same way.
    Always(Observer),
    /// The way of the first condition that holds; the conditions should be exhaustive.
    Conditional(Vec<(Formula, Observer)>),
}

impl From<Observer> for ObserverRule {
    fn from(observer: Observer) -> Self {
        ObserverRule::Always(observer)
    }
}

/// A standard action type: a visibility and a kind.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
pub struct ActionType {
    /// Who sees it.
    pub visibility: Visibility,
    /// What it does.
    pub kind: ActionKind,
}

impl ActionType {
    /// The type of the given visibility and kind.
    #[must_use]
    pub const fn new(visibility: Visibility, kind: ActionKind) -> Self {
        Self { visibility, kind }
    }

    /// The EPDDL name (`semi-private-sensing`).
    #[must_use]
    pub fn epddl_name(self) -> String {
        let visibility = match self.visibility {
            Visibility::Public => "public",
            Visibility::SemiPrivate => "semi-private",
            Visibility::Private => "private",
            Visibility::QuasiPrivate => "quasi-private",
        };
        let kind = match self.kind {
            ActionKind::Ontic => "ontic",
            ActionKind::Sensing => "sensing",
            ActionKind::Announcement => "announcement",
        };
        format!("{visibility}-{kind}")
    }

    /// The type with this EPDDL name.
    #[must_use]
    pub fn from_epddl_name(name: &str) -> Option<Self> {
        let (visibility, kind) = name.rsplit_once('-')?;
        let visibility = match visibility {
            "public" => Visibility::Public,
            "semi-private" => Visibility::SemiPrivate,
            "private" => Visibility::Private,
            "quasi-private" => Visibility::QuasiPrivate,
            _ => return None,
        };
        let kind = match kind {
            "ontic" => ActionKind::Ontic,
            "sensing" => ActionKind::Sensing,
            "announcement" => ActionKind::Announcement,
            _ => return None,
        };
        Some(Self::new(visibility, kind))
    }

    /// The number of events a caller supplies (`nil` is added by the type): `pos` for ontic
    /// actions and private announcements (whose only alternative is `nil`, as in
    /// `intermediate`), `pos` and `neg` otherwise.
    #[must_use]
    pub fn num_events(self) -> usize {
        match (self.kind, self.visibility) {
            (ActionKind::Ontic, _) | (ActionKind::Announcement, Visibility::Private) => 1,
            (ActionKind::Sensing | ActionKind::Announcement, _) => 2,
        }
    }

    /// Whether the type has a `nil` event for oblivious agents.
    #[must_use]
    pub fn has_nil(self) -> bool {
        matches!(
            self.visibility,
            Visibility::Private | Visibility::QuasiPrivate
        )
    }

    /// The ways of observing the type admits, in frame order.
    #[must_use]
    pub fn observers(self) -> &'static [Observer] {
        match self.visibility {
            Visibility::Public => &[Observer::Fully],
            Visibility::SemiPrivate => &[Observer::Fully, Observer::Partially],
            Visibility::Private => &[Observer::Fully, Observer::Oblivious],
            Visibility::QuasiPrivate => {
                &[Observer::Fully, Observer::Partially, Observer::Oblivious]
            }
        }
    }

    /// Builds the event model of this type from its events (`pos`, then `neg` where the type
    /// has one: see [`num_events`](Self::num_events)) and each agent's observability (every agent of the vocabulary must have
    /// one, in `observers` or through `default`).
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::WrongEventCount`] for the wrong number of events,
    /// [`EventErrorKind::ObservabilityNotAdmitted`] for a way of observing the type does not
    /// have (an oblivious agent of a public action, say), and the errors of
    /// [`EventModelBuilder::build`].
    ///
    /// # Example
    ///
    /// ```
    /// use del_core::action_type::{ActionKind, ActionType, Observer, Visibility};
    /// use del_core::{Event, Formula, Vocabulary};
    /// use std::sync::Arc;
    ///
    /// let mut v = Vocabulary::new();
    /// let (a, b) = (v.add_agent("a").unwrap(), v.add_agent("b").unwrap());
    /// let p = v.add_atom("p", &[]).unwrap();
    /// let sense = ActionType::new(Visibility::SemiPrivate, ActionKind::Sensing)
    ///     .build(
    ///         "sense_p",
    ///         Arc::new(v),
    ///         vec![
    ///             Event::epistemic("pos", Formula::atom(p)),
    ///             Event::epistemic("neg", Formula::not(Formula::atom(p))),
    ///         ],
    ///         &[(a, Observer::Fully.into()), (b, Observer::Partially.into())],
    ///         None,
    ///     )
    ///     .unwrap();
    /// assert_eq!(sense.num_events(), 2);
    /// assert!(sense.is_branching());
    /// ```
    pub fn build(
        self,
        name: &str,
        vocab: Arc<Vocabulary>,
        events: Vec<Event>,
        observers: &[(AgentId, ObserverRule)],
        default: Option<ObserverRule>,
    ) -> Result<EventModel, EventError> {
        if events.len() != self.num_events() {
            return Err(EventError::new(
                EventErrorKind::WrongEventCount,
                format!(
                    "{} takes {} events, action {name} gave {}",
                    self.epddl_name(),
                    self.num_events(),
                    events.len()
                ),
            ));
        }
        let mut builder = EventModelBuilder::new(name, vocab);
        let real: Vec<EventId> = events.into_iter().map(|e| builder.add_event(e)).collect();
        let nil = self.has_nil().then(|| builder.add_event(Event::nil()));
        let all: Vec<EventId> = real.iter().copied().chain(nil).collect();

        let frame_ids: Vec<(Observer, FrameId)> = self
            .observers()
            .iter()
            .map(|&observer| {
                let edges = frame_edges(observer, &all, nil);
                (observer, builder.add_frame(observer.frame_name(), edges))
            })
            .collect();
        let frame_of = |observer: Observer| -> Result<FrameId, EventError> {
            frame_ids
                .iter()
                .find(|(o, _)| *o == observer)
                .map(|(_, q)| *q)
                .ok_or_else(|| {
                    EventError::new(
                        EventErrorKind::ObservabilityNotAdmitted,
                        format!(
                            "{} in {} action {name}",
                            observer.frame_name(),
                            self.epddl_name()
                        ),
                    )
                })
        };
        let to_observability = |rule: &ObserverRule| -> Result<Observability, EventError> {
            Ok(match rule {
                ObserverRule::Always(o) => Observability::Fixed(frame_of(*o)?),
                ObserverRule::Conditional(list) => Observability::Conditional(
                    list.iter()
                        .map(|(cond, o)| Ok((cond.clone(), frame_of(*o)?)))
                        .collect::<Result<_, EventError>>()?,
                ),
            })
        };
        for (agent, rule) in observers {
            builder.observe(*agent, to_observability(rule)?);
        }
        if let Some(rule) = &default {
            builder.observe_default(&to_observability(rule)?);
        }
        match self.kind {
            ActionKind::Ontic | ActionKind::Announcement => builder.designate(real[0]),
            ActionKind::Sensing => {
                builder.designate(real[0]);
                builder.designate(real[1]);
            }
        }
        builder.build()
    }
}

impl fmt::Display for ActionType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.epddl_name())
    }
}

/// The edges of one way of observing, over `events` (the real ones and `nil`, if any).
fn frame_edges(
    observer: Observer,
    events: &[EventId],
    nil: Option<EventId>,
) -> Vec<(EventId, EventId)> {
    let mut edges = Vec::new();
    for &e in events {
        match observer {
            Observer::Fully => edges.push((e, e)),
            // Partial observers confuse the real events with one another; nil stays apart
            // (as `intermediate` writes it: e ≠ f only when neither is nil).
            Observer::Partially => edges.extend(
                events
                    .iter()
                    .filter(|&&f| e == f || (Some(e) != nil && Some(f) != nil))
                    .map(|&f| (e, f)),
            ),
            Observer::Oblivious => edges.extend(nil.map(|nil| (e, nil))),
        }
    }
    edges
}

/// A public announcement of `announced`: every agent learns it. (The `neg` event has
/// precondition ¬φ and is not designated.)
///
/// # Errors
///
/// As [`ActionType::build`].
pub fn public_announcement(
    name: &str,
    vocab: Arc<Vocabulary>,
    announced: Formula,
) -> Result<EventModel, EventError> {
    ActionType::new(Visibility::Public, ActionKind::Announcement).build(
        name,
        vocab,
        vec![
            Event::epistemic("pos", announced.clone()),
            Event::epistemic("neg", Formula::not(announced)),
        ],
        &[],
        Some(Observer::Fully.into()),
    )
}
