//! A permutation of a task's points (agents and objects) carried to its atoms, agents,
//! formulas and actions, and the structural keys that say whether an action's image is one
//! of the task's actions.

use del_core::{AgentId, AtomId, EventModel, Formula, Group, Observability};
use std::fmt::Write;

/// A permutation of atoms and agents induced by a permutation of points.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Renaming {
    /// The image of each atom.
    pub(super) atoms: Vec<AtomId>,
    /// The image of each agent.
    pub(super) agents: Vec<AgentId>,
}

impl Renaming {
    fn atom(&self, p: AtomId) -> AtomId {
        self.atoms[p.index()]
    }

    fn agent(&self, a: AgentId) -> AgentId {
        self.agents[a.index()]
    }

    fn group(&self, group: &Group) -> Group {
        match group {
            Group::All => Group::All,
            Group::Agents(list) => Group::of(list.iter().map(|&a| self.agent(a))),
        }
    }

    /// The image of `formula`, or `None` if it holds a dynamic modality over an event model
    /// (whose image this does not build: a task with one is treated as having no symmetry).
    pub(super) fn formula(&self, formula: &Formula) -> Option<Formula> {
        let boxed = |f: &Formula| self.formula(f).map(Box::new);
        let all = |fs: &[Formula]| {
            fs.iter()
                .map(|f| self.formula(f))
                .collect::<Option<Vec<_>>>()
        };
        Some(match formula {
            Formula::True => Formula::True,
            Formula::False => Formula::False,
            Formula::Atom(p) => Formula::Atom(self.atom(*p)),
            Formula::Not(f) => Formula::Not(boxed(f)?),
            Formula::And(fs) => Formula::And(all(fs)?),
            Formula::Or(fs) => Formula::Or(all(fs)?),
            Formula::OneOf(fs) => Formula::OneOf(all(fs)?),
            Formula::Implies(a, b) => Formula::Implies(boxed(a)?, boxed(b)?),
            Formula::Iff(a, b) => Formula::Iff(boxed(a)?, boxed(b)?),
            Formula::Knows(a, f) => Formula::Knows(self.agent(*a), boxed(f)?),
            Formula::KnowsWhether(a, f) => Formula::KnowsWhether(self.agent(*a), boxed(f)?),
            Formula::Everybody(g, f) => Formula::Everybody(self.group(g), boxed(f)?),
            Formula::Common(g, f) => Formula::Common(self.group(g), boxed(f)?),
            Formula::Distributed(g, f) => Formula::Distributed(self.group(g), boxed(f)?),
            Formula::Announce(a, b) => Formula::Announce(boxed(a)?, boxed(b)?),
            Formula::After { .. } => return None,
        })
    }

    /// The structural key of the image of `action` (see [`action_key`]).
    pub(super) fn action_key(&self, action: &EventModel) -> Option<String> {
        let events = action
            .event_ids()
            .map(|e| {
                let event = action.event(e);
                let precondition = self.formula(event.precondition())?;
                let post = event
                    .postconditions()
                    .iter()
                    .map(|(p, f)| Some((self.atom(*p), self.formula(f)?)))
                    .collect::<Option<Vec<_>>>()?;
                Some((precondition, post))
            })
            .collect::<Option<Vec<_>>>()?;
        let mut observability: Vec<Option<Observability>> = vec![None; action.vocab().num_agents()];
        for a in action.vocab().agents() {
            let image = match action.observability(a) {
                Observability::Fixed(frame) => Observability::Fixed(*frame),
                Observability::Conditional(cases) => Observability::Conditional(
                    cases
                        .iter()
                        .map(|(f, frame)| Some((self.formula(f)?, *frame)))
                        .collect::<Option<Vec<_>>>()?,
                ),
            };
            observability[self.agent(a).index()] = Some(image);
        }
        Some(key(action, &events, &observability))
    }
}

/// The structural key of `action` itself: equal for two actions exactly when they have the
/// same events in the same order (preconditions and postconditions equal up to the order of
/// conjuncts and disjuncts), the same frames, the same designated events and the same
/// observability for every agent. Names are not part of it.
pub(super) fn action_key(action: &EventModel) -> Option<String> {
    let events = action
        .event_ids()
        .map(|e| {
            let event = action.event(e);
            (
                event.precondition().clone(),
                event.postconditions().to_vec(),
            )
        })
        .collect::<Vec<_>>();
    let observability: Vec<Option<Observability>> = action
        .vocab()
        .agents()
        .map(|a| Some(action.observability(a).clone()))
        .collect();
    if events
        .iter()
        .any(|(pre, post)| has_dynamic(pre) || post.iter().any(|(_, f)| has_dynamic(f)))
    {
        return None;
    }
    Some(key(action, &events, &observability))
}

/// Whether `formula` holds a dynamic modality over an event model.
fn has_dynamic(formula: &Formula) -> bool {
    match formula {
        Formula::True | Formula::False | Formula::Atom(_) => false,
        Formula::Not(f)
        | Formula::Knows(_, f)
        | Formula::KnowsWhether(_, f)
        | Formula::Everybody(_, f)
        | Formula::Common(_, f)
        | Formula::Distributed(_, f) => has_dynamic(f),
        Formula::And(fs) | Formula::Or(fs) | Formula::OneOf(fs) => fs.iter().any(has_dynamic),
        Formula::Implies(a, b) | Formula::Iff(a, b) | Formula::Announce(a, b) => {
            has_dynamic(a) || has_dynamic(b)
        }
        Formula::After { .. } => true,
    }
}

fn key(
    action: &EventModel,
    events: &[(Formula, Vec<(AtomId, Formula)>)],
    observability: &[Option<Observability>],
) -> String {
    let mut out = String::new();
    for (precondition, post) in events {
        let mut post: Vec<String> = post
            .iter()
            .map(|(p, f)| format!("{}:={}", p.index(), normal(f)))
            .collect();
        post.sort_unstable();
        let _ = write!(out, "[{}|{}]", normal(precondition), post.join(","));
    }
    let _ = write!(out, "{:?}{:?}", action.frames(), action.designated());
    for o in observability {
        match o {
            Some(Observability::Fixed(frame)) => {
                let _ = write!(out, "F{}", frame.index());
            }
            Some(Observability::Conditional(cases)) => {
                out.push('C');
                for (f, frame) in cases {
                    let _ = write!(out, "({},{})", normal(f), frame.index());
                }
            }
            None => out.push('?'),
        }
    }
    out
}

/// A text of `formula` that does not depend on the order of the operands of ∧, ∨ and
/// exactly-one-of (grounding lists them in the order of the objects, which a permutation
/// changes).
pub(super) fn normal(formula: &Formula) -> String {
    let many = |tag: &str, fs: &[Formula]| {
        let mut parts: Vec<String> = fs.iter().map(normal).collect();
        parts.sort_unstable();
        format!("{tag}({})", parts.join(","))
    };
    let group = |g: &Group| match g {
        Group::All => "*".to_owned(),
        Group::Agents(list) => list
            .iter()
            .map(|a| a.index().to_string())
            .collect::<Vec<_>>()
            .join("."),
    };
    match formula {
        Formula::True => "T".to_owned(),
        Formula::False => "F".to_owned(),
        Formula::Atom(p) => format!("p{}", p.index()),
        Formula::Not(f) => format!("!{}", normal(f)),
        Formula::And(fs) => many("&", fs),
        Formula::Or(fs) => many("|", fs),
        Formula::OneOf(fs) => many("1", fs),
        Formula::Implies(a, b) => format!("({}>{})", normal(a), normal(b)),
        Formula::Iff(a, b) => format!("({}={})", normal(a), normal(b)),
        Formula::Knows(a, f) => format!("K{}{}", a.index(), normal(f)),
        Formula::KnowsWhether(a, f) => format!("W{}{}", a.index(), normal(f)),
        Formula::Everybody(g, f) => format!("E{}{}", group(g), normal(f)),
        Formula::Common(g, f) => format!("C{}{}", group(g), normal(f)),
        Formula::Distributed(g, f) => format!("D{}{}", group(g), normal(f)),
        Formula::Announce(a, b) => format!("[!{}]{}", normal(a), normal(b)),
        // Keys are only built for formulas without event models (see `action_key`).
        Formula::After { event, body, .. } => format!("<{}>{}", event.index(), normal(body)),
    }
}
