//! The points of a ground task, the agents and the objects its atoms name, and the renaming
//! of atoms and agents a permutation of points induces.

use super::rename::Renaming;
use crate::ground_task::GroundTask;
use del_core::{AgentId, AtomId};
use rustc_hash::FxHashMap;

/// The agents and objects of a task, numbered, with each atom as its predicate and
/// arguments over them.
#[derive(Debug)]
pub(super) struct Points {
    /// How many points there are.
    pub(super) len: usize,
    /// The agent each point is, if it is one.
    pub(super) agent: Vec<Option<AgentId>>,
    /// The point of each agent.
    pub(super) of_agent: Vec<usize>,
    /// Each atom's predicate (numbered) and argument points.
    pub(super) atoms: Vec<(usize, Vec<usize>)>,
    /// Each atom by its predicate and argument points.
    by_args: FxHashMap<(usize, Vec<usize>), AtomId>,
}

impl Points {
    /// The points of `task`: its agents first, in their order, then the objects in the order
    /// the atoms first name them. An object and an agent of the same name are one point (EPDDL
    /// agents are objects that atoms can name).
    pub(super) fn of(task: &GroundTask) -> Self {
        let vocab = &task.vocab;
        let mut index: FxHashMap<String, usize> = FxHashMap::default();
        let mut agent = Vec::new();
        let mut of_agent = Vec::new();
        for a in vocab.agents() {
            index.insert(vocab.agent_name(a).to_owned(), agent.len());
            of_agent.push(agent.len());
            agent.push(Some(a));
        }
        let mut predicates: FxHashMap<String, usize> = FxHashMap::default();
        let mut atoms = Vec::new();
        let mut by_args = FxHashMap::default();
        for p in vocab.atoms() {
            let name = vocab.atom_name(p);
            let next = predicates.len();
            let predicate = *predicates
                .entry(name.predicate().to_owned())
                .or_insert(next);
            let args: Vec<usize> = name
                .args()
                .iter()
                .map(|arg| {
                    let next = agent.len();
                    *index.entry(arg.clone()).or_insert_with(|| {
                        agent.push(None);
                        next
                    })
                })
                .collect();
            by_args.insert((predicate, args.clone()), p);
            atoms.push((predicate, args));
        }
        Self {
            len: agent.len(),
            agent,
            of_agent,
            atoms,
            by_args,
        }
    }

    /// The renaming of atoms and agents that `image` (the image of each point) induces, or
    /// `None` if it maps an agent to an object or an atom to one the task does not have.
    pub(super) fn renaming(&self, image: &[usize]) -> Option<Renaming> {
        let agents = self
            .of_agent
            .iter()
            .map(|&point| self.agent[image[point]])
            .collect::<Option<Vec<AgentId>>>()?;
        let atoms = self
            .atoms
            .iter()
            .map(|(predicate, args)| {
                let mapped: Vec<usize> = args.iter().map(|&x| image[x]).collect();
                self.by_args.get(&(*predicate, mapped)).copied()
            })
            .collect::<Option<Vec<AtomId>>>()?;
        Some(Renaming { atoms, agents })
    }
}
