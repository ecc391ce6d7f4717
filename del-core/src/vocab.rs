//! The vocabulary of a model: interned agents and ground atoms, with their names.
//!
//! Models, event models and formulas refer to agents and atoms by dense ids; the vocabulary
//! keeps the names so that everything can be printed and parsed back. Atoms are structured
//! (a predicate and its arguments, `open(t2)`), which is what lets a knowledge table ask for
//! the family `open(?)`.

use crate::error::{VocabError, VocabErrorKind};
use crate::ids::{AgentId, AtomId};
use rustc_hash::FxHashMap;
use std::fmt;

/// Words of the formula syntax that cannot name an atom's predicate.
const RESERVED: &[&str] = &["true", "false", "oneof", "K", "Kw", "not"];

/// A ground atom: a predicate applied to zero or more objects.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct AtomName {
    predicate: String,
    args: Vec<String>,
}

impl AtomName {
    /// The predicate, `open` in `open(t2)`.
    #[must_use]
    pub fn predicate(&self) -> &str {
        &self.predicate
    }

    /// The arguments, `["t2"]` in `open(t2)`.
    #[must_use]
    pub fn args(&self) -> &[String] {
        &self.args
    }
}

impl fmt::Display for AtomName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.predicate)?;
        if !self.args.is_empty() {
            write!(f, "({})", self.args.join(", "))?;
        }
        Ok(())
    }
}

/// Interned agents and atoms.
///
/// A vocabulary only grows: ids handed out stay valid. Models share it behind an
/// [`Arc`](std::sync::Arc), so build the vocabulary first and the models after.
///
/// # Example
///
/// ```
/// use del_core::Vocabulary;
///
/// let mut vocab = Vocabulary::new();
/// let carrier = vocab.add_agent("carrier").unwrap();
/// let open_t2 = vocab.add_atom("open", &["t2"]).unwrap();
/// assert_eq!(vocab.agent("carrier"), Some(carrier));
/// assert_eq!(vocab.atom_name(open_t2).to_string(), "open(t2)");
/// assert_eq!(vocab.parse_atom("open(t2)"), Some(open_t2));
/// ```
#[derive(Clone, Default, Debug)]
pub struct Vocabulary {
    agents: Vec<String>,
    agent_index: FxHashMap<String, AgentId>,
    atoms: Vec<AtomName>,
    atom_index: FxHashMap<AtomName, AtomId>,
}

impl Vocabulary {
    /// An empty vocabulary.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// A vocabulary with the given agents and nullary atoms, in order.
    ///
    /// # Errors
    ///
    /// As [`add_agent`](Self::add_agent) and [`add_atom`](Self::add_atom).
    pub fn with_names<'a>(
        agents: impl IntoIterator<Item = &'a str>,
        atoms: impl IntoIterator<Item = &'a str>,
    ) -> Result<Self, VocabError> {
        let mut vocab = Self::new();
        for agent in agents {
            vocab.add_agent(agent)?;
        }
        for atom in atoms {
            vocab.add_atom(atom, &[])?;
        }
        Ok(vocab)
    }

    /// Adds an agent.
    ///
    /// # Errors
    ///
    /// [`VocabErrorKind::InvalidName`] if `name` is not an identifier and
    /// [`VocabErrorKind::DuplicateAgent`] if the agent exists already.
    pub fn add_agent(&mut self, name: &str) -> Result<AgentId, VocabError> {
        check_identifier(name)?;
        if self.agent_index.contains_key(name) {
            return Err(VocabError::new(VocabErrorKind::DuplicateAgent, name));
        }
        let id = AgentId::new(self.agents.len());
        self.agents.push(name.to_owned());
        self.agent_index.insert(name.to_owned(), id);
        Ok(id)
    }

    /// Adds the atom `predicate(args...)`, or returns its id if it exists already.
    ///
    /// # Errors
    ///
    /// [`VocabErrorKind::InvalidName`] if a part is not an identifier, and
    /// [`VocabErrorKind::ReservedWord`] if the predicate is a word of the formula syntax.
    pub fn add_atom(&mut self, predicate: &str, args: &[&str]) -> Result<AtomId, VocabError> {
        check_identifier(predicate)?;
        if RESERVED.contains(&predicate) {
            return Err(VocabError::new(VocabErrorKind::ReservedWord, predicate));
        }
        for arg in args {
            check_identifier(arg)?;
        }
        let key = AtomName {
            predicate: predicate.to_owned(),
            args: args.iter().map(|s| (*s).to_owned()).collect(),
        };
        if let Some(&id) = self.atom_index.get(&key) {
            return Ok(id);
        }
        let id = AtomId::new(self.atoms.len());
        self.atoms.push(key.clone());
        self.atom_index.insert(key, id);
        Ok(id)
    }

    /// The number of agents.
    #[must_use]
    pub fn num_agents(&self) -> usize {
        self.agents.len()
    }

    /// The number of atoms.
    #[must_use]
    pub fn num_atoms(&self) -> usize {
        self.atoms.len()
    }

    /// All agent ids, in order.
    pub fn agents(&self) -> impl ExactSizeIterator<Item = AgentId> + '_ {
        (0..self.agents.len()).map(AgentId::new)
    }

    /// All atom ids, in order.
    pub fn atoms(&self) -> impl ExactSizeIterator<Item = AtomId> + '_ {
        (0..self.atoms.len()).map(AtomId::new)
    }

    /// The agent called `name`.
    #[must_use]
    pub fn agent(&self, name: &str) -> Option<AgentId> {
        self.agent_index.get(name).copied()
    }

    /// The atom `predicate(args...)`.
    #[must_use]
    pub fn atom(&self, predicate: &str, args: &[&str]) -> Option<AtomId> {
        let key = AtomName {
            predicate: predicate.to_owned(),
            args: args.iter().map(|s| (*s).to_owned()).collect(),
        };
        self.atom_index.get(&key).copied()
    }

    /// The atom written `open(t2)` (spaces after commas allowed), or `delivered`.
    #[must_use]
    pub fn parse_atom(&self, text: &str) -> Option<AtomId> {
        let text = text.trim();
        match text.split_once('(') {
            None => self.atom(text, &[]),
            Some((predicate, rest)) => {
                let inner = rest.strip_suffix(')')?;
                let args: Vec<&str> = inner.split(',').map(str::trim).collect();
                self.atom(predicate.trim(), &args)
            }
        }
    }

    /// The name of an agent.
    ///
    /// # Panics
    ///
    /// Panics if the id does not belong to this vocabulary.
    #[must_use]
    pub fn agent_name(&self, agent: AgentId) -> &str {
        &self.agents[agent.index()]
    }

    /// The name of an atom.
    ///
    /// # Panics
    ///
    /// Panics if the id does not belong to this vocabulary.
    #[must_use]
    pub fn atom_name(&self, atom: AtomId) -> &AtomName {
        &self.atoms[atom.index()]
    }

    /// Whether `agent` is an id of this vocabulary.
    #[must_use]
    pub fn has_agent(&self, agent: AgentId) -> bool {
        agent.index() < self.agents.len()
    }

    /// Whether `atom` is an id of this vocabulary.
    #[must_use]
    pub fn has_atom(&self, atom: AtomId) -> bool {
        atom.index() < self.atoms.len()
    }

    /// The atoms of a family: `predicate` with `pattern` as arguments, where `None` is a
    /// wildcard. Returns each matching atom with the arguments the wildcards matched.
    ///
    /// `family("open", &[None])` lists `open(t1)`, `open(t2)` … with `["t1"]`, `["t2"]` ….
    #[must_use]
    pub fn family(&self, predicate: &str, pattern: &[Option<&str>]) -> Vec<(AtomId, Vec<String>)> {
        self.atoms
            .iter()
            .enumerate()
            .filter(|(_, atom)| atom.predicate == predicate && atom.args.len() == pattern.len())
            .filter_map(|(index, atom)| {
                let mut values = Vec::new();
                for (arg, want) in atom.args.iter().zip(pattern) {
                    match want {
                        Some(fixed) if fixed != arg => return None,
                        Some(_) => {}
                        None => values.push(arg.clone()),
                    }
                }
                Some((AtomId::new(index), values))
            })
            .collect()
    }
}

/// Whether `name` can be an agent, predicate or object name: a letter, digit or `_`, then
/// letters, digits, `_` and `-` (a `-` must be followed by a letter, digit or `_`, so that
/// `p->q` reads as an implication).
pub(crate) fn is_identifier(name: &str) -> bool {
    let bytes = name.as_bytes();
    let word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    !bytes.is_empty()
        && word(bytes[0])
        && bytes.iter().enumerate().all(|(i, &b)| {
            word(b) || (b == b'-' && bytes.get(i + 1).is_some_and(|&next| word(next)))
        })
}

fn check_identifier(name: &str) -> Result<(), VocabError> {
    if is_identifier(name) {
        Ok(())
    } else {
        Err(VocabError::new(VocabErrorKind::InvalidName, name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atoms_are_interned_and_agents_unique() {
        let mut v = Vocabulary::new();
        let a = v.add_atom("open", &["t1"]).unwrap();
        assert_eq!(v.add_atom("open", &["t1"]).unwrap(), a);
        v.add_agent("west").unwrap();
        let err = v.add_agent("west").unwrap_err();
        assert_eq!(err.kind(), &VocabErrorKind::DuplicateAgent);
        assert!(err.to_string().contains("west"));
    }

    #[test]
    fn identifiers_reject_operators_and_reserved_words() {
        assert!(is_identifier("has-key_A"));
        assert!(is_identifier("t2"));
        assert!(!is_identifier("p-"));
        assert!(!is_identifier("a b"));
        assert!(!is_identifier(""));
        let mut v = Vocabulary::new();
        assert_eq!(
            v.add_atom("true", &[]).unwrap_err().kind(),
            &VocabErrorKind::ReservedWord
        );
        assert_eq!(
            v.add_atom("open", &["t 2"]).unwrap_err().kind(),
            &VocabErrorKind::InvalidName
        );
    }

    #[test]
    fn family_matches_wildcards_only() {
        let mut v = Vocabulary::new();
        v.add_atom("open", &["t1"]).unwrap();
        v.add_atom("covers", &["west", "t1"]).unwrap();
        v.add_atom("open", &["t3"]).unwrap();
        let fam = v.family("open", &[None]);
        let values: Vec<_> = fam.iter().map(|(_, vals)| vals[0].as_str()).collect();
        assert_eq!(values, ["t1", "t3"]);
        assert_eq!(v.family("covers", &[Some("west"), None]).len(), 1);
        assert!(v.family("covers", &[Some("east"), None]).is_empty());
    }
}
