//! The epistemic domain of the report's Section 3, built with the del-core API: agents west,
//! east and carrier, bays t1..t3 of which exactly one is open, and the 72 ground actions
//! survey, share-open, share-shut and cross; and its scaled family (n bays, s scouts, c
//! carriers) for measuring the planner as the problem grows.
//!
//! The EPDDL text of the report's domain lives in `examples/pass-through/epddl/` (same action,
//! event and atom names); this module is the reference its grounding is compared with.

use del_core::{
    ActionKind, ActionType, AgentId, AtomId, Event, EventModel, Formula, KripkeModel, ModelBuilder,
    Observer, ObserverRule, Visibility, Vocabulary,
};
use std::sync::Arc;

/// How the scouts' exchanges are observed by the agents not taking part.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub enum Exchange {
    /// Semi-private announcements: bystanders see that an exchange happened, not its content.
    /// Every relation stays an equivalence. The domain of Figure 1.
    SemiPrivate,
    /// Private announcements: bystanders are oblivious. The flawed variant of Section 5.
    Private,
}

/// The size of a pass-through problem: its bays, its scouts with the bay each covers, and its
/// carriers.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Shape {
    bays: usize,
    scouts: Vec<(String, usize)>,
    carriers: Vec<String>,
}

impl Shape {
    /// The report's: bays t1..t3, west covering t1, east covering t3, one carrier.
    #[must_use]
    pub fn report() -> Self {
        Self {
            bays: 3,
            scouts: vec![("west".to_owned(), 0), ("east".to_owned(), 2)],
            carriers: vec!["carrier".to_owned()],
        }
    }

    /// `bays` bays, `scouts` scouts `s1`… spread over them (the first covers t1, the last
    /// the last bay, as in the report), and `carriers` carriers `c1`….
    ///
    /// # Panics
    ///
    /// Panics unless `1 <= scouts <= bays` and `carriers >= 1`.
    #[must_use]
    pub fn scaled(bays: usize, scouts: usize, carriers: usize) -> Self {
        assert!(
            (1..=bays).contains(&scouts) && carriers >= 1,
            "a shape needs scouts on distinct bays and a carrier"
        );
        let bay_of = |k: usize| {
            if scouts == 1 {
                0
            } else {
                (k * (bays - 1) + (scouts - 1) / 2) / (scouts - 1)
            }
        };
        Self {
            bays,
            scouts: (0..scouts)
                .map(|k| (format!("s{}", k + 1), bay_of(k)))
                .collect(),
            carriers: (0..carriers).map(|k| format!("c{}", k + 1)).collect(),
        }
    }

    /// The bays' names, `t1`….
    #[must_use]
    pub fn bay_names(&self) -> Vec<String> {
        (1..=self.bays).map(|k| format!("t{k}")).collect()
    }

    /// Every agent's name, in alphabetical order (the order the EPDDL problem declares them:
    /// the planners break ties by the order of grounding, and with this order AO* returns the
    /// report's Figure 1).
    #[must_use]
    pub fn agent_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .carriers
            .iter()
            .cloned()
            .chain(self.scouts.iter().map(|(name, _)| name.clone()))
            .collect();
        names.sort();
        names
    }
}

/// The grounded domain: vocabulary, the ground actions and the initial state.
#[derive(Clone, Debug)]
pub struct PassThrough {
    vocab: Arc<Vocabulary>,
    actions: Vec<Arc<EventModel>>,
    initial: KripkeModel,
}

/// The ids of the domain's atoms, by agent and bay index.
struct Atoms {
    open: Vec<AtomId>,
    covers: Vec<Vec<AtomId>>,
    hauls: Vec<AtomId>,
    delivered: AtomId,
}

/// What the action builders need.
struct Parts<'a> {
    vocab: &'a Arc<Vocabulary>,
    agents: &'a [AgentId],
    agent_names: &'a [String],
    bays: &'a [String],
    atoms: &'a Atoms,
}

impl PassThrough {
    /// The report's domain with its initial state: three worlds, all designated, world k with
    /// `open(t_k)` and the static facts, every relation total.
    #[must_use]
    pub fn new(exchange: Exchange) -> Self {
        Self::with_shape(exchange, &Shape::report())
    }

    /// The domain of `shape`: one world per bay (the bay open there), all designated, every
    /// relation total; actions survey, share-open, share-shut and cross for every agent (and
    /// recipient) and bay, in that order.
    #[must_use]
    pub fn with_shape(exchange: Exchange, shape: &Shape) -> Self {
        let agent_names = shape.agent_names();
        let bays = shape.bay_names();
        let mut vocab = Vocabulary::new();
        let agents: Vec<AgentId> = agent_names
            .iter()
            .map(|a| vocab.add_agent(a).expect("agent names are identifiers"))
            .collect();
        let atoms = Atoms {
            open: bays.iter().map(|t| add(&mut vocab, "open", &[t])).collect(),
            covers: agent_names
                .iter()
                .map(|i| {
                    bays.iter()
                        .map(|t| add(&mut vocab, "covers", &[i, t]))
                        .collect()
                })
                .collect(),
            hauls: agent_names
                .iter()
                .map(|i| add(&mut vocab, "hauls", &[i]))
                .collect(),
            delivered: add(&mut vocab, "delivered", &[]),
        };
        let vocab = Arc::new(vocab);
        let parts = Parts {
            vocab: &vocab,
            agents: &agents,
            agent_names: &agent_names,
            bays: &bays,
            atoms: &atoms,
        };
        let (n_agents, n_bays) = (agents.len(), bays.len());
        let mut actions = Vec::with_capacity(2 * n_agents * n_bays * (n_agents + 1));
        for i in 0..n_agents {
            for t in 0..n_bays {
                actions.push(survey(&parts, i, t));
            }
        }
        for shut in [false, true] {
            for i in 0..n_agents {
                for j in 0..n_agents {
                    for t in 0..n_bays {
                        actions.push(share(&parts, exchange, shut, (i, j, t)));
                    }
                }
            }
        }
        for i in 0..n_agents {
            for t in 0..n_bays {
                actions.push(cross(&parts, i, t));
            }
        }
        let index = |name: &str| {
            agent_names
                .iter()
                .position(|a| a == name)
                .expect("a domain agent")
        };
        let mut statics: Vec<AtomId> = shape
            .scouts
            .iter()
            .map(|(name, bay)| atoms.covers[index(name)][*bay])
            .collect();
        statics.extend(shape.carriers.iter().map(|name| atoms.hauls[index(name)]));
        let initial = initial_state(&vocab, &agents, &atoms, &statics);
        Self {
            vocab,
            actions: actions.into_iter().map(Arc::new).collect(),
            initial,
        }
    }

    /// The vocabulary (16 atoms and 3 agents for the report's shape).
    #[must_use]
    pub fn vocab(&self) -> &Arc<Vocabulary> {
        &self.vocab
    }

    /// The ground actions (72 for the report's shape).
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

    /// The domain as a planning task of domain `pass-through` and the given problem name:
    /// its initial state, its actions and [`goal`](Self::goal).
    #[must_use]
    pub fn task(&self, problem: impl Into<String>) -> del_plan::ground_task::GroundTask {
        del_plan::ground_task::GroundTask::new(
            "pass-through",
            problem,
            self.initial.clone(),
            self.actions.clone(),
            self.goal(),
        )
    }
}

fn add(vocab: &mut Vocabulary, predicate: &str, args: &[&str]) -> AtomId {
    let args: Vec<&str> = args.to_vec();
    vocab
        .add_atom(predicate, &args)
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

fn survey(p: &Parts<'_>, i: usize, t: usize) -> EventModel {
    let open = Formula::atom(p.atoms.open[t]);
    let covers = Formula::atom(p.atoms.covers[i][t]);
    let undecided = Formula::not(Formula::knows_whether(p.agents[i], open.clone()));
    let when = |bay: Formula| Formula::and([bay, covers.clone(), undecided.clone()]);
    ActionType::new(Visibility::SemiPrivate, ActionKind::Sensing)
        .build(
            &name("survey", &[&p.agent_names[i], &p.bays[t]]),
            p.vocab.clone(),
            vec![
                Event::epistemic("e-open", when(open.clone())),
                Event::epistemic("e-shut", when(Formula::not(open))),
            ],
            &observers(p.agents, &[i], Observer::Partially),
            None,
        )
        .expect("survey is a well-formed semi-private sensing action")
}

fn share(
    p: &Parts<'_>,
    exchange: Exchange,
    shut: bool,
    (i, j, t): (usize, usize, usize),
) -> EventModel {
    let open = Formula::atom(p.atoms.open[t]);
    let fact = if shut { Formula::not(open) } else { open };
    let announced = Formula::knows(p.agents[i], fact);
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
            &name(verb, &[&p.agent_names[i], &p.agent_names[j], &p.bays[t]]),
            p.vocab.clone(),
            events,
            &observers(p.agents, &[i, j], bystanders),
            None,
        )
        .expect("share is a well-formed announcement")
}

fn cross(p: &Parts<'_>, i: usize, t: usize) -> EventModel {
    let pre = Formula::and([
        Formula::atom(p.atoms.hauls[i]),
        Formula::knows(p.agents[i], Formula::atom(p.atoms.open[t])),
    ]);
    let everyone: Vec<usize> = (0..p.agents.len()).collect();
    ActionType::new(Visibility::Public, ActionKind::Ontic)
        .build(
            &name("cross", &[&p.agent_names[i], &p.bays[t]]),
            p.vocab.clone(),
            vec![Event::new(
                "e-cross",
                pre,
                vec![(p.atoms.delivered, Formula::True)],
            )],
            &observers(p.agents, &everyone, Observer::Fully),
            None,
        )
        .expect("cross is a well-formed public ontic action")
}

fn initial_state(
    vocab: &Arc<Vocabulary>,
    agents: &[AgentId],
    atoms: &Atoms,
    statics: &[AtomId],
) -> KripkeModel {
    let mut builder = ModelBuilder::new(vocab.clone());
    let worlds: Vec<_> = atoms
        .open
        .iter()
        .enumerate()
        .map(|(k, &open)| {
            let true_atoms = statics.iter().copied().chain([open]);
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

    #[test]
    fn scaled_shapes_spread_scouts_like_the_report() {
        let shape = Shape::scaled(3, 2, 1);
        assert_eq!(
            shape.scouts,
            vec![("s1".to_owned(), 0), ("s2".to_owned(), 2)]
        );
        let big = PassThrough::with_shape(Exchange::SemiPrivate, &Shape::scaled(6, 4, 2));
        // 6 agents: 6·6 surveys, 2·6·6·6 shares, 6·6 crossings.
        assert_eq!(big.actions().len(), 36 + 432 + 36);
        assert_eq!(big.initial().num_worlds(), 6);
    }
}
