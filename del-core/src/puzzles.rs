//! Models of the classic puzzles of the epistemic logic literature, as fixtures for tests,
//! benchmarks and tutorials.

use crate::formula::Formula;
use crate::ids::{AgentId, AtomId, WorldId};
use crate::model::{KripkeModel, ModelBuilder};
use crate::vocab::Vocabulary;
use std::sync::Arc;

/// The muddy children: `n` children, each seeing every forehead but their own.
#[derive(Clone, Debug)]
pub struct MuddyChildren {
    /// The model: 2^n worlds (bit i of a world's index is whether child i is muddy); child i
    /// cannot tell apart worlds that differ in bit i only. The designated world is the actual
    /// one.
    pub model: KripkeModel,
    /// The children `c0`, `c1`, ….
    pub children: Vec<AgentId>,
    /// `muddy(c_i)` for each child.
    pub muddy: Vec<AtomId>,
}

impl MuddyChildren {
    /// The puzzle with `n` children, of which those with `actual[i]` are muddy.
    ///
    /// # Panics
    ///
    /// Panics if `actual.len() != n` or `n > 20` (a million worlds; beyond that the model is
    /// not a fixture but a memory test).
    #[must_use]
    pub fn new(n: usize, actual: &[bool]) -> Self {
        assert_eq!(actual.len(), n, "one entry of `actual` per child");
        assert!(
            n <= 20,
            "muddy children beyond 20 children is not a fixture"
        );
        let mut vocab = Vocabulary::new();
        let children: Vec<AgentId> = (0..n)
            .map(|i| {
                vocab
                    .add_agent(&format!("c{i}"))
                    .expect("child names are identifiers")
            })
            .collect();
        let muddy: Vec<AtomId> = (0..n)
            .map(|i| {
                vocab
                    .add_atom("muddy", &[&format!("c{i}")])
                    .expect("atom names are identifiers")
            })
            .collect();
        let mut builder = ModelBuilder::new(Arc::new(vocab));
        for w in 0..1usize << n {
            builder.add_world((0..n).filter(|i| w >> i & 1 == 1).map(|i| muddy[i]));
        }
        for (i, &child) in children.iter().enumerate() {
            for w in 0..1usize << n {
                let twin = w ^ (1 << i);
                builder.add_edge(child, WorldId::new(w), WorldId::new(w));
                builder.add_edge(child, WorldId::new(w), WorldId::new(twin));
            }
        }
        let actual_world = (0..n).filter(|&i| actual[i]).map(|i| 1usize << i).sum();
        builder.designate(WorldId::new(actual_world));
        Self {
            model: builder
                .build()
                .expect("the muddy children model is well formed"),
            children,
            muddy,
        }
    }

    /// The father's announcement: at least one child is muddy.
    #[must_use]
    pub fn at_least_one_muddy(&self) -> Formula {
        Formula::or(self.muddy.iter().map(|&p| Formula::atom(p)))
    }

    /// Nobody knows whether they are muddy.
    #[must_use]
    pub fn nobody_knows(&self) -> Formula {
        Formula::and(
            self.children
                .iter()
                .zip(&self.muddy)
                .map(|(&c, &p)| Formula::not(Formula::knows_whether(c, Formula::atom(p)))),
        )
    }
}
