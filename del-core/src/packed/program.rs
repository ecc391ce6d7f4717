//! An action's formulas compiled into one shared graph, evaluated node after node: equal
//! subformulas become one node, evaluated once per update, and evaluation is a loop over an
//! array in which every node's operands come before it, with no recursion and no memo.
//!
//! Grounded conditional effects repeat the same large disjunctions in many postconditions
//! (EPDDL's `close ?i ?j` and `close ?j ?i` get the same condition), and each update of a
//! packed state evaluates all of them. Only the Boolean skeleton (atoms, ¬, ∧, ∨) is
//! compiled; any other subformula is one opaque node, evaluated by the word index, and equal
//! opaque subformulas are shared too. The graph is evaluated in segments (the designated
//! events' preconditions first), so that an inapplicable action costs only its first
//! segment.

use crate::formula::Formula;
use crate::ids::AtomId;
use crate::small::{DynamicFallback, WordIndex};
use rustc_hash::{FxHashMap, FxHasher};
use std::hash::{Hash, Hasher};

/// A node of a [`Program`].
pub(super) type NodeId = u32;

/// One node: its children are nodes added before it.
#[derive(Clone, Debug)]
enum Node {
    True,
    False,
    Atom(AtomId),
    Not(NodeId),
    /// `children[start..end]`.
    And(u32, u32),
    Or(u32, u32),
    /// A conjunction or disjunction of two nodes, the most common by far (grounded conditions
    /// pair atoms): read without a loop.
    And2(NodeId, NodeId),
    Or2(NodeId, NodeId),
    /// `opaque[i]`, evaluated as a whole.
    Opaque(u32),
}

/// What makes two nodes the same, for sharing.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
enum Key {
    True,
    False,
    Atom(AtomId),
    Not(NodeId),
    And(Vec<NodeId>),
    Or(Vec<NodeId>),
}

/// Formulas compiled into one graph with shared subformulas.
#[derive(Clone, Debug, Default)]
pub(super) struct Program {
    nodes: Vec<Node>,
    children: Vec<NodeId>,
    opaque: Vec<Formula>,
    shared: FxHashMap<Key, NodeId>,
    /// Opaque nodes by a structural hash of their formula (equal formulas, equal hashes).
    opaque_by_hash: FxHashMap<u64, Vec<NodeId>>,
}

impl Program {
    /// The number of nodes.
    pub(super) fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Compiles `formula` into the graph; returns its node.
    pub(super) fn add(&mut self, formula: &Formula) -> NodeId {
        match formula {
            Formula::True => self.intern(Key::True),
            Formula::False => self.intern(Key::False),
            Formula::Atom(p) => self.intern(Key::Atom(*p)),
            Formula::Not(inner) => {
                let inner = self.add(inner);
                // ¬¬φ is φ.
                if let Node::Not(x) = self.nodes[inner as usize] {
                    return x;
                }
                self.intern(Key::Not(inner))
            }
            Formula::And(fs) => {
                let children = self.operands(fs);
                self.intern(Key::And(children))
            }
            Formula::Or(fs) => {
                let children = self.operands(fs);
                self.intern(Key::Or(children))
            }
            _ => self.add_opaque(formula),
        }
    }

    /// The nodes of a connective's operands, sorted and without repetition (∧ and ∨ are
    /// commutative and idempotent, so `a ∧ b` and `b ∧ a` share one node).
    fn operands(&mut self, fs: &[Formula]) -> Vec<NodeId> {
        let mut children: Vec<NodeId> = fs.iter().map(|f| self.add(f)).collect();
        children.sort_unstable();
        children.dedup();
        children
    }

    fn intern(&mut self, key: Key) -> NodeId {
        if let Some(&id) = self.shared.get(&key) {
            return id;
        }
        let id = self.nodes.len() as NodeId;
        let node = match &key {
            Key::True => Node::True,
            Key::False => Node::False,
            Key::Atom(p) => Node::Atom(*p),
            Key::Not(x) => Node::Not(*x),
            Key::And(list) if list.len() == 2 => Node::And2(list[0], list[1]),
            Key::Or(list) if list.len() == 2 => Node::Or2(list[0], list[1]),
            Key::And(list) | Key::Or(list) => {
                let start = self.children.len() as u32;
                self.children.extend_from_slice(list);
                let end = self.children.len() as u32;
                if matches!(key, Key::And(_)) {
                    Node::And(start, end)
                } else {
                    Node::Or(start, end)
                }
            }
        };
        self.nodes.push(node);
        self.shared.insert(key, id);
        id
    }

    fn add_opaque(&mut self, formula: &Formula) -> NodeId {
        let hash = structural_hash(formula);
        if let Some(ids) = self.opaque_by_hash.get(&hash) {
            for &id in ids {
                if let Node::Opaque(i) = self.nodes[id as usize] {
                    if self.opaque[i as usize] == *formula {
                        return id;
                    }
                }
            }
        }
        let id = self.nodes.len() as NodeId;
        self.nodes.push(Node::Opaque(self.opaque.len() as u32));
        self.opaque.push(formula.clone());
        self.opaque_by_hash.entry(hash).or_default().push(id);
        id
    }
}

/// A hash of a formula's structure: equal formulas hash equal (an event model inside a
/// dynamic modality is hashed by identity, which equal formulas also share or compare
/// unequal by, and only ever costs a comparison).
fn structural_hash(formula: &Formula) -> u64 {
    fn go(f: &Formula, h: &mut FxHasher) {
        std::mem::discriminant(f).hash(h);
        match f {
            Formula::True | Formula::False => {}
            Formula::Atom(p) => p.hash(h),
            Formula::Not(x) => go(x, h),
            Formula::And(fs) | Formula::Or(fs) | Formula::OneOf(fs) => {
                fs.len().hash(h);
                fs.iter().for_each(|f| go(f, h));
            }
            Formula::Implies(a, b) | Formula::Iff(a, b) | Formula::Announce(a, b) => {
                go(a, h);
                go(b, h);
            }
            Formula::Knows(a, x) | Formula::KnowsWhether(a, x) => {
                a.hash(h);
                go(x, h);
            }
            Formula::Everybody(g, x) | Formula::Common(g, x) | Formula::Distributed(g, x) => {
                g.hash(h);
                go(x, h);
            }
            Formula::After { event, body, .. } => {
                event.hash(h);
                go(body, h);
            }
        }
    }
    let mut h = FxHasher::default();
    go(formula, &mut h);
    h.finish()
}

/// The values of a program's nodes in one update.
#[derive(Clone, Debug, Default)]
pub(super) struct Values {
    values: Vec<u64>,
}

impl Values {
    /// Evaluates the nodes `from..to` of `program` at the model `index` is of (`model`
    /// evaluates dynamic modalities); their operands must be evaluated already (they are
    /// when the segments before were).
    pub(super) fn run<D: DynamicFallback + ?Sized>(
        &mut self,
        program: &Program,
        from: usize,
        to: usize,
        index: &WordIndex,
        model: &D,
    ) {
        if self.values.len() < program.len() {
            self.values.resize(program.len(), 0);
        }
        let full = index.full();
        for at in from..to {
            let value = match program.nodes[at] {
                Node::True => full,
                Node::False => 0,
                Node::Atom(p) => index.atom(p),
                Node::Not(x) => !self.values[x as usize] & full,
                Node::And2(a, b) => self.values[a as usize] & self.values[b as usize],
                Node::Or2(a, b) => self.values[a as usize] | self.values[b as usize],
                Node::And(start, end) => program.children[start as usize..end as usize]
                    .iter()
                    .fold(full, |acc, &c| acc & self.values[c as usize]),
                Node::Or(start, end) => program.children[start as usize..end as usize]
                    .iter()
                    .fold(0, |acc, &c| acc | self.values[c as usize]),
                Node::Opaque(i) => index.eval(model, &program.opaque[i as usize]),
            };
            self.values[at] = value;
        }
    }

    /// The value of an evaluated node.
    #[inline]
    pub(super) fn get(&self, node: NodeId) -> u64 {
        self.values[node as usize]
    }
}
