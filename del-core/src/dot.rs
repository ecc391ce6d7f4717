//! Graphviz DOT for Kripke models and event models.
//!
//! Designated worlds and events are drawn with a double outline; edges are labelled with the
//! agents (or frames) they belong to, and an edge shared by several agents is drawn once.
//! Reflexive loops are left out when every world has them for every agent (S5 drawings
//! conventionally omit them), and drawn otherwise, since there they carry information.

use crate::event::EventModel;
use crate::ids::{EventId, WorldId};
use crate::model::KripkeModel;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Quotes a string for DOT; a newline becomes DOT's `\n` line break.
fn quote(text: &str) -> String {
    let escaped = text
        .replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace('\n', "\\n");
    format!("\"{escaped}\"")
}

impl KripkeModel {
    /// The model in Graphviz DOT: worlds labelled with their name and true atoms.
    ///
    /// # Example
    ///
    /// ```
    /// use del_core::{ModelBuilder, Vocabulary};
    /// use std::sync::Arc;
    ///
    /// let mut v = Vocabulary::new();
    /// let a = v.add_agent("a").unwrap();
    /// let p = v.add_atom("p", &[]).unwrap();
    /// let mut b = ModelBuilder::new(Arc::new(v));
    /// let (w0, w1) = (b.add_world([p]), b.add_world([]));
    /// b.add_class(a, &[w0, w1]);
    /// b.designate(w0);
    /// let dot = b.build().unwrap().to_dot();
    /// assert!(dot.starts_with("digraph"));
    /// assert!(dot.contains("\"w0\" -> \"w1\" [label=\"a\"]"));
    /// ```
    #[must_use]
    pub fn to_dot(&self) -> String {
        let vocab = &self.vocab;
        let mut out = String::from("digraph model {\n  rankdir=LR;\n  node [shape=ellipse];\n");
        for w in self.worlds() {
            let atoms: Vec<String> = self
                .true_atoms(w)
                .map(|p| vocab.atom_name(p).to_string())
                .collect();
            let label = format!("{}\n{}", self.world_name(w), atoms.join(", "));
            let peripheries = if self.is_designated(w) { 2 } else { 1 };
            let _ = writeln!(
                out,
                "  {} [label={}, peripheries={peripheries}];",
                quote(&self.world_name(w)),
                quote(&label)
            );
        }
        let all_reflexive = self
            .vocab
            .agents()
            .all(|a| self.worlds().all(|w| self.relation(a).has_edge(w, w)));
        let mut edges: BTreeMap<(WorldId, WorldId), Vec<&str>> = BTreeMap::new();
        for a in vocab.agents() {
            for (from, to) in self.relation(a).edges() {
                if !(all_reflexive && from == to) {
                    edges
                        .entry((from, to))
                        .or_default()
                        .push(vocab.agent_name(a));
                }
            }
        }
        for ((from, to), agents) in edges {
            let _ = writeln!(
                out,
                "  {} -> {} [label={}];",
                quote(&self.world_name(from)),
                quote(&self.world_name(to)),
                quote(&agents.join(","))
            );
        }
        out.push_str("}\n");
        out
    }
}

impl EventModel {
    /// The event model in Graphviz DOT: events labelled with precondition and
    /// postconditions, edges labelled with the frames (and the agents that observe through
    /// them when observability is fixed).
    #[must_use]
    pub fn to_dot(&self) -> String {
        let vocab = &self.vocab;
        let mut out = format!(
            "digraph {} {{\n  rankdir=LR;\n  node [shape=box];\n",
            quote(self.name())
        );
        for e in self.event_ids() {
            let event = self.event(e);
            let mut label = format!(
                "{}\npre: {}",
                event.name(),
                event.precondition().display(vocab)
            );
            for (p, post) in event.postconditions() {
                let _ = write!(
                    label,
                    "\n{} := {}",
                    vocab.atom_name(*p),
                    post.display(vocab)
                );
            }
            let peripheries = if self.designated().contains(e) { 2 } else { 1 };
            let _ = writeln!(
                out,
                "  {} [label={}, peripheries={peripheries}];",
                quote(event.name()),
                quote(&label)
            );
        }
        let mut edges: BTreeMap<(EventId, EventId), Vec<String>> = BTreeMap::new();
        for (q, frame) in self.frames().iter().enumerate() {
            let observers: Vec<&str> = vocab
                .agents()
                .filter(|&a| matches!(self.observability(a), crate::Observability::Fixed(f) if f.index() == q))
                .map(|a| vocab.agent_name(a))
                .collect();
            let label = if observers.is_empty() {
                frame.name().to_owned()
            } else {
                format!("{} ({})", frame.name(), observers.join(","))
            };
            for e in self.event_ids() {
                for &f in frame.successors(e) {
                    edges.entry((e, f)).or_default().push(label.clone());
                }
            }
        }
        for ((e, f), labels) in edges {
            let _ = writeln!(
                out,
                "  {} -> {} [label={}];",
                quote(self.event(e).name()),
                quote(self.event(f).name()),
                quote(&labels.join("; "))
            );
        }
        out.push_str("}\n");
        out
    }
}
