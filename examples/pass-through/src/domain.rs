//! The epistemic domain of the report's Section 3, built with the del-core API: agents west,
//! east and carrier, bays t1..t3 of which exactly one is open, and the 72 ground actions
//! survey, share-open, share-shut and cross.
//!
//! The EPDDL text of the same domain lives in `examples/pass-through/epddl/` (same action,
//! event and atom names); this module is the reference its grounding is compared with.

use del_core::{
    ActionKind, ActionType, AgentId, AtomId, Event, EventModel, Formula, KripkeModel, ModelBuilder,
    Observer, ObserverRule, Visibility, Vocabulary,
};
use std::sync::Arc;

/// The agents, in order (alphabetical, as the EPDDL problem declares them). The order is that
/// of the actions' grounding, which is the planners' last tie-break: with it, AO* returns
/// exactly the policy of the report's Figure 1 (east surveys first, and each scout tells the
/// carrier directly).
pub const AGENTS: [&str; 3] = ["carrier", "east", "west"];
/// The bays, in order.
pub const BAYS: [&str; 3] = ["t1", "t2", "t3"];

/// How the scouts' exchanges are observed by the agents not taking part.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub enum Exchange {
    /// Semi-private announcements: bystanders see that an exchange happened, not its content.
    /// Every relation stays an equivalence. The domain of Figure 1.
    SemiPrivate,
    /// Private announcements: bystanders are oblivious. The flawed variant of Section 5.
    Private,
}

/// The grounded domain: vocabulary, the 72 actions and the initial state.
#[derive(Clone, Debug)]
pub struct PassThrough {
    vocab: Arc<Vocabulary>,
    actions: Vec<Arc<EventModel>>,
    initial: KripkeModel,
}

/// The ids of the domain's atoms.
struct Atoms {
    open: Vec<AtomId>,
    covers: Vec<Vec<AtomId>>,
    hauls: Vec<AtomId>,
    delivered: AtomId,
}

impl PassThrough {
    /// The domain with the initial state of the report: three worlds, all designated, world k
    /// with `open(t_k)` and the static facts, every relation total.
    #[must_use]
    pub fn new(exchange: Exchange) -> Self {
        let mut vocab = Vocabulary::new();
        let agents: Vec<AgentId> = AGENTS
            .iter()
            .map(|a| vocab.add_agent(a).expect("agent names are identifiers"))
            .collect();
        let atoms = Atoms {
            open: BAYS.iter().map(|t| add(&mut vocab, "open", &[t])).collect(),
            covers: AGENTS
                .iter()
                .map(|i| {
                    BAYS.iter()
                        .map(|t| add(&mut vocab, "covers", &[i, t]))
                        .collect()
                })
                .collect(),
            hauls: AGENTS
                .iter()
                .map(|i| add(&mut vocab, "hauls", &[i]))
                .collect(),
            delivered: add(&mut vocab, "delivered", &[]),
        };
        let vocab = Arc::new(vocab);
        let mut actions = Vec::with_capacity(72);
        for i in 0..3 {
            for t in 0..3 {
                actions.push(survey(&vocab, &agents, &atoms, i, t));
            }
        }
        for shut in [false, true] {
            for i in 0..3 {
                for j in 0..3 {
                    for t in 0..3 {
                        actions.push(share(&vocab, &agents, &atoms, exchange, shut, (i, j, t)));
                    }
                }
            }
        }
        for i in 0..3 {
            for t in 0..3 {
                actions.push(cross(&vocab, &agents, &atoms, i, t));
            }
        }
        let initial = initial_state(&vocab, &agents, &atoms);
        Self {
            vocab,
            actions: actions.into_iter().map(Arc::new).collect(),
            initial,
        }
    }

    /// The vocabulary (16 atoms, 3 agents).
    #[must_use]
    pub fn vocab(&self) -> &Arc<Vocabulary> {
        &self.vocab
    }

    /// The 72 ground actions.
    #[must_use]
    pub fn actions(&self) -> &[Arc<EventModel>] {
        &self.actions
    }

    /// The action called `name` (`survey_east_t3`, `share-shut_east_carrier_t3`,
    /// `cross_carrier_t2`).
    #[must_use]
    pub fn action(&self, name: &str) -> Option<&Arc<EventModel>> {
        self.actions.iter().find(|a| a.name() == name)
    }

    /// The initial state.
    #[must_use]
    pub fn initial(&self) -> &KripkeModel {
        &self.initial
    }

    /// The goal: `delivered`.
    #[must_use]
    pub fn goal(&self) -> Formula {
        Formula::atom(
            self.vocab
                .atom("delivered", &[])
                .expect("the domain has delivered"),
        )
    }
}

fn add(vocab: &mut Vocabulary, predicate: &str, args: &[&str]) -> AtomId {
    vocab
        .add_atom(predicate, args)
        .expect("domain names are identifiers")
}

fn name(action: &str, args: &[&str]) -> String {
    std::iter::once(action)
        .chain(args.iter().copied())
        .collect::<Vec<_>>()
        .join("_")
}

/// Everyone in `full` observes fully; the others as `others`.
fn observers(agents: &[AgentId], full: &[usize], others: Observer) -> Vec<(AgentId, ObserverRule)> {
    agents
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let observer = if full.contains(&k) {
                Observer::Fully
            } else {
                others
            };
            (a, observer.into())
        })
        .collect()
}

fn survey(
    vocab: &Arc<Vocabulary>,
    agents: &[AgentId],
    atoms: &Atoms,
    i: usize,
    t: usize,
) -> EventModel {
    let open = Formula::atom(atoms.open[t]);
    let covers = Formula::atom(atoms.covers[i][t]);
    let undecided = Formula::not(Formula::knows_whether(agents[i], open.clone()));
    let when = |bay: Formula| Formula::and([bay, covers.clone(), undecided.clone()]);
    ActionType::new(Visibility::SemiPrivate, ActionKind::Sensing)
        .build(
            &name("survey", &[AGENTS[i], BAYS[t]]),
            vocab.clone(),
            vec![
                Event::epistemic("e-open", when(open.clone())),
                Event::epistemic("e-shut", when(Formula::not(open))),
            ],
            &observers(agents, &[i], Observer::Partially),
            None,
        )
        .expect("survey is a well-formed semi-private sensing action")
}

fn share(
    vocab: &Arc<Vocabulary>,
    agents: &[AgentId],
    atoms: &Atoms,
    exchange: Exchange,
    shut: bool,
    (i, j, t): (usize, usize, usize),
) -> EventModel {
    let open = Formula::atom(atoms.open[t]);
    let fact = if shut { Formula::not(open) } else { open };
    let announced = Formula::knows(agents[i], fact);
    let (visibility, bystanders) = match exchange {
        Exchange::SemiPrivate => (Visibility::SemiPrivate, Observer::Partially),
        Exchange::Private => (Visibility::Private, Observer::Oblivious),
    };
    let verb = if shut { "share-shut" } else { "share-open" };
    let (knows, doubts) = if shut {
        ("e-knows-shut", "e-doubts-shut")
    } else {
        ("e-knows-open", "e-doubts-open")
    };
    // A private announcement's only alternative to what is said is `nil`, which the action
    // type adds; a semi-private one also has the event that it was not so.
    let mut events = vec![Event::epistemic(knows, announced.clone())];
    if exchange == Exchange::SemiPrivate {
        events.push(Event::epistemic(doubts, Formula::not(announced)));
    }
    ActionType::new(visibility, ActionKind::Announcement)
        .build(
            &name(verb, &[AGENTS[i], AGENTS[j], BAYS[t]]),
            vocab.clone(),
            events,
            &observers(agents, &[i, j], bystanders),
            None,
        )
        .expect("share is a well-formed announcement")
}

fn cross(
    vocab: &Arc<Vocabulary>,
    agents: &[AgentId],
    atoms: &Atoms,
    i: usize,
    t: usize,
) -> EventModel {
    let pre = Formula::and([
        Formula::atom(atoms.hauls[i]),
        Formula::knows(agents[i], Formula::atom(atoms.open[t])),
    ]);
    ActionType::new(Visibility::Public, ActionKind::Ontic)
        .build(
            &name("cross", &[AGENTS[i], BAYS[t]]),
            vocab.clone(),
            vec![Event::new(
                "e-cross",
                pre,
                vec![(atoms.delivered, Formula::True)],
            )],
            &observers(agents, &[0, 1, 2], Observer::Fully),
            None,
        )
        .expect("cross is a well-formed public ontic action")
}

fn initial_state(vocab: &Arc<Vocabulary>, agents: &[AgentId], atoms: &Atoms) -> KripkeModel {
    let agent = |name: &str| {
        AGENTS
            .iter()
            .position(|a| *a == name)
            .expect("a domain agent")
    };
    let statics = [
        atoms.covers[agent("west")][0],
        atoms.covers[agent("east")][2],
        atoms.hauls[agent("carrier")],
    ];
    let mut builder = ModelBuilder::new(vocab.clone());
    let worlds: Vec<_> = (0..3)
        .map(|k| {
            let true_atoms = statics.iter().copied().chain([atoms.open[k]]);
            builder.add_named_world(&format!("w{}", k + 1), true_atoms)
        })
        .collect();
    for &w in &worlds {
        builder.designate(w);
    }
    for &a in agents {
        builder.add_class(a, &worlds);
    }
    builder.build().expect("the initial state is well formed")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grounding_has_the_reports_counts() {
        let domain = PassThrough::new(Exchange::SemiPrivate);
        assert_eq!(domain.vocab().num_atoms(), 16);
        assert_eq!(domain.actions().len(), 72);
        assert!(domain.initial().is_s5());
    }
}
