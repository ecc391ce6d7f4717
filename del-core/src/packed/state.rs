//! Packed states: the words of a canonical state, owned or borrowed, and what can be read
//! from them without building a model.

use super::update::{packed_update, Source};
use super::{
    bits, header, low_bits, PackedAction, PackedCache, PackedUpdate, HEADER, PACKED_MAX_WORLDS,
};
use crate::bisim::CanonicalState;
use crate::error::{CheckError, EventError, EventErrorKind, ModelError, ModelErrorKind};
use crate::event::EventModel;
use crate::formula::Formula;
use crate::ids::WorldId;
use crate::model::{KripkeModel, Relation, Valuations};
use crate::sets::WorldSet;
use crate::small::{successor_words, DynamicFallback, WordIndex};
use crate::update::{check_action_vocab, UpdateConfig};
use crate::vocab::Vocabulary;
use crate::wellformed::check_formula;
use rustc_hash::FxHasher;
use std::cell::OnceCell;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// A packed canonical state, borrowed: from a [`PackedState`] or from a [`PackedCache`] after
/// an update.
#[derive(Copy, Clone, PartialEq, Eq, Hash)]
pub struct PackedRef<'a> {
    pub(super) words: &'a [u64],
}

impl<'a> PackedRef<'a> {
    /// The packed state whose words are `words` (as [`words`](Self::words) gave them), or
    /// `None` if they are not the words of a packed state: a header whose sizes do not match
    /// the length, no designated world, or a world or successor out of range.
    #[must_use]
    pub fn from_words(words: &'a [u64]) -> Option<Self> {
        let state = PackedRef { words };
        let header = *words.first()?;
        let n = (header & 0xff) as usize;
        if header != super::header(n.min(PACKED_MAX_WORLDS), state.stride(), state.num_agents())
            || words.len() != HEADER + n * (state.stride() + state.num_agents())
        {
            return None;
        }
        let in_range = |word: u64| word & !super::low_bits(n) == 0;
        let designated = words[1];
        (designated != 0 && in_range(designated) && state.successors().iter().all(|&w| in_range(w)))
            .then_some(state)
    }

    /// How many words the packed state whose first word is `header` has (what to slice out
    /// of a buffer of packed states laid end to end before [`from_words`](Self::from_words)).
    #[must_use]
    pub fn len_from_header(header: u64) -> usize {
        let n = (header & 0xff) as usize;
        let stride = (header >> 8 & 0xff_ffff) as usize;
        let agents = (header >> 32) as usize;
        HEADER + n * (stride + agents)
    }

    /// The number of worlds.
    #[must_use]
    pub fn num_worlds(self) -> usize {
        (self.words[0] & 0xff) as usize
    }

    pub(super) fn stride(self) -> usize {
        (self.words[0] >> 8 & 0xff_ffff) as usize
    }

    pub(super) fn num_agents(self) -> usize {
        (self.words[0] >> 32) as usize
    }

    /// The designated worlds, as a word (bit `w` for world `w`).
    #[must_use]
    pub fn designated_word(self) -> u64 {
        self.words[1]
    }

    pub(super) fn valuations(self) -> &'a [u64] {
        &self.words[HEADER..HEADER + self.num_worlds() * self.stride()]
    }

    /// `successors[a * num_worlds + w]`, the layout of the word index.
    pub(super) fn successors(self) -> &'a [u64] {
        &self.words[HEADER + self.num_worlds() * self.stride()..]
    }

    /// The packed words themselves (what equality and the hash are about).
    #[must_use]
    pub fn words(self) -> &'a [u64] {
        self.words
    }

    /// A 64-bit hash of the words, stable across runs.
    #[must_use]
    pub fn hash_value(self) -> u64 {
        let mut hasher = FxHasher::default();
        self.words.hash(&mut hasher);
        hasher.finish()
    }

    /// An owned copy (one allocation).
    #[must_use]
    pub fn to_state(self) -> PackedState {
        PackedState {
            words: self.words.into(),
        }
    }

    /// Whether every agent considers every world itself possible (then knowledge is factive
    /// and never vacuous, and strict and plain semantics agree).
    #[must_use]
    pub fn all_reflexive(self) -> bool {
        let n = self.num_worlds();
        self.successors()
            .chunks_exact(n.max(1))
            .all(|row| row.iter().enumerate().all(|(w, s)| s >> w & 1 == 1))
    }

    fn check_vocab(self, vocab: &Vocabulary) -> Result<(), ModelError> {
        let stride = vocab.num_atoms().div_ceil(64).max(1);
        // Bits past the vocabulary's last atom would be atoms it does not have.
        let last_word = low_bits(vocab.num_atoms() - (stride - 1) * 64);
        let atoms_fit = || {
            self.valuations()
                .chunks_exact(stride)
                .all(|world| world[stride - 1] & !last_word == 0)
        };
        if stride == self.stride() && vocab.num_agents() == self.num_agents() && atoms_fit() {
            Ok(())
        } else {
            Err(ModelError::new(
                ModelErrorKind::VocabularyMismatch,
                format!(
                    "a packed state of {} agents and {} valuation words per world",
                    self.num_agents(),
                    self.stride()
                ),
            ))
        }
    }

    /// The state as a model: equal, world for world, to the [`CanonicalState`] it packs.
    ///
    /// # Errors
    ///
    /// [`ModelErrorKind::VocabularyMismatch`] if `vocab` has another number of agents or of
    /// valuation words than the state was packed with, or fewer atoms than it has true.
    pub fn to_model(self, vocab: &Arc<Vocabulary>) -> Result<KripkeModel, ModelError> {
        self.check_vocab(vocab)?;
        let n = self.num_worlds();
        let mut valuations = Valuations::with_capacity(vocab.num_atoms(), n);
        for world in self.valuations().chunks_exact(self.stride()) {
            valuations.push(world);
        }
        let relations = self
            .successors()
            .chunks_exact(n.max(1))
            .take(self.num_agents())
            .map(|row| {
                Relation::from_row_writer(n, |w, out| {
                    out.extend(bits(row[w.index()]).map(WorldId::new));
                })
            })
            .collect();
        let designated = WorldSet::from_word(n, self.designated_word());
        Ok(KripkeModel::from_parts(
            vocab.clone(),
            valuations,
            relations,
            designated,
            None,
        ))
    }

    /// Whether `formula` holds at every designated world, evaluated on the packed words (a
    /// dynamic modality unpacks the state first).
    ///
    /// # Errors
    ///
    /// As [`KripkeModel::extension`], and [`CheckError`] with the vocabulary's mismatch if the
    /// state was packed over another vocabulary.
    pub fn satisfies(
        self,
        vocab: &Arc<Vocabulary>,
        formula: &Formula,
        cache: &mut PackedCache,
    ) -> Result<bool, CheckError> {
        self.holds_everywhere(vocab, formula, cache, |index, unpacked| {
            index.eval(unpacked, formula)
        })
    }

    /// Whether `formula` holds at every designated world on true knowledge
    /// ([`KripkeModel::strict_extension`]), evaluated on the packed words.
    ///
    /// # Errors
    ///
    /// As [`satisfies`](Self::satisfies).
    pub fn strictly_satisfies(
        self,
        vocab: &Arc<Vocabulary>,
        formula: &Formula,
        cache: &mut PackedCache,
    ) -> Result<bool, CheckError> {
        self.holds_everywhere(vocab, formula, cache, |index, unpacked| {
            index.guarded(unpacked, formula, true, crate::frames::Guard::Truthful)
        })
    }

    /// Whether the extension `extension` computes on the state's word index contains every
    /// designated world, once `formula` and the vocabulary are checked.
    fn holds_everywhere(
        self,
        vocab: &Arc<Vocabulary>,
        formula: &Formula,
        cache: &mut PackedCache,
        extension: impl FnOnce(&WordIndex, &Unpacked<'_>) -> u64,
    ) -> Result<bool, CheckError> {
        check_formula(vocab, formula)?;
        self.check_vocab(vocab).map_err(|e| {
            CheckError::new(
                crate::error::CheckErrorKind::VocabularyMismatch,
                e.culprit().to_owned(),
            )
        })?;
        cache.index.refill(
            self.num_worlds(),
            vocab.num_atoms(),
            self.stride(),
            self.valuations(),
            self.successors().iter().copied(),
        );
        let unpacked = Unpacked {
            state: self,
            vocab,
            model: OnceCell::new(),
        };
        Ok(self.designated_word() & !extension(&cache.index, &unpacked) == 0)
    }
}

impl std::fmt::Debug for PackedRef<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PackedRef")
            .field("num_worlds", &self.num_worlds())
            .field("designated", &format_args!("{:#b}", self.designated_word()))
            .finish_non_exhaustive()
    }
}

/// A packed state that builds its model only if a dynamic modality asks for it.
/// Its vocabulary is checked against the state before one is made, so the model always
/// builds.
struct Unpacked<'a> {
    state: PackedRef<'a>,
    vocab: &'a Arc<Vocabulary>,
    model: OnceCell<KripkeModel>,
}

impl Unpacked<'_> {
    fn model(&self) -> &KripkeModel {
        self.model.get_or_init(|| {
            self.state
                .to_model(self.vocab)
                .expect("the vocabulary was checked against the state")
        })
    }
}

impl DynamicFallback for Unpacked<'_> {
    fn dynamic(&self, formula: &Formula) -> u64 {
        self.model().dynamic(formula)
    }
}

/// An epistemic state of at most [`PACKED_MAX_WORLDS`] worlds in canonical form, in one
/// allocation: what a planner stores per state.
///
/// Two packed states are equal exactly when the states are bisimilar (over the same
/// vocabulary).
///
/// # Example
///
/// ```
/// use del_core::{ModelBuilder, PackedState, Vocabulary};
/// use std::sync::Arc;
///
/// let mut v = Vocabulary::new();
/// let a = v.add_agent("a").unwrap();
/// let p = v.add_atom("p", &[]).unwrap();
/// let v = Arc::new(v);
/// let mut b = ModelBuilder::new(v.clone());
/// // Two copies of a p-world and one ¬p-world, all indistinguishable to a.
/// let ws = [b.add_world([p]), b.add_world([p]), b.add_world([])];
/// b.add_class(a, &ws);
/// b.designate(ws[0]);
/// let m = b.build().unwrap();
/// let packed = PackedState::of_model(&m).unwrap();
/// assert_eq!(packed.num_worlds(), 2);
/// assert!(packed.to_model(&v).unwrap().is_bisimilar(&m));
/// ```
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct PackedState {
    words: Box<[u64]>,
}

impl PackedState {
    /// The canonical form of `model`, packed, or `None` if its contraction has more than
    /// [`PACKED_MAX_WORLDS`] worlds. It is contracted by plain bisimulation, so distributed
    /// knowledge of groups may differ from `model`'s (see [`crate::DistributedGroups`]).
    #[must_use]
    pub fn of_model(model: &KripkeModel) -> Option<Self> {
        Self::from_canonical(&model.canonical())
    }

    /// A canonical state, packed, or `None` if it has more than [`PACKED_MAX_WORLDS`]
    /// worlds.
    #[must_use]
    pub fn from_canonical(state: &CanonicalState) -> Option<Self> {
        let model = state.model();
        let n = model.num_worlds();
        if n > PACKED_MAX_WORLDS {
            return None;
        }
        let stride = model.valuations().stride();
        let num_agents = model.vocab().num_agents();
        let mut words = Vec::with_capacity(HEADER + n * (stride + num_agents));
        words.push(header(n, stride, num_agents));
        words.push(model.designated().as_words().first().copied().unwrap_or(0));
        for w in model.worlds() {
            words.extend_from_slice(model.valuations().world(w));
        }
        words.extend(successor_words(model));
        Some(Self {
            words: words.into(),
        })
    }

    /// The state, borrowed.
    #[must_use]
    pub fn as_packed_ref(&self) -> PackedRef<'_> {
        PackedRef { words: &self.words }
    }

    /// The number of worlds.
    #[must_use]
    pub fn num_worlds(&self) -> usize {
        self.as_packed_ref().num_worlds()
    }

    /// The state as a model (see [`PackedRef::to_model`]).
    ///
    /// # Errors
    ///
    /// As [`PackedRef::to_model`].
    pub fn to_model(&self, vocab: &Arc<Vocabulary>) -> Result<KripkeModel, ModelError> {
        self.as_packed_ref().to_model(vocab)
    }
}

impl std::fmt::Debug for PackedState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.as_packed_ref().fmt(f)
    }
}

/// A packed state prepared for several packed updates: its word index is built once, and its
/// model only if a dynamic modality needs it. A planner prepares each state it expands and
/// applies every action to it without unpacking it.
pub struct PreparedPacked<'a> {
    index: WordIndex,
    unpacked: Unpacked<'a>,
}

impl<'a> PackedRef<'a> {
    /// Prepares the state for [`PreparedPacked::packed_update`].
    ///
    /// # Errors
    ///
    /// [`ModelErrorKind::VocabularyMismatch`] if the state was packed over a vocabulary with
    /// another number of agents or of valuation words.
    pub fn prepare(self, vocab: &'a Arc<Vocabulary>) -> Result<PreparedPacked<'a>, ModelError> {
        self.check_vocab(vocab)?;
        let mut index = WordIndex::default();
        index.refill(
            self.num_worlds(),
            vocab.num_atoms(),
            self.stride(),
            self.valuations(),
            self.successors().iter().copied(),
        );
        Ok(PreparedPacked {
            index,
            unpacked: Unpacked {
                state: self,
                vocab,
                model: OnceCell::new(),
            },
        })
    }
}

impl PreparedPacked<'_> {
    /// The packed update of this state by `action`: the same result as
    /// [`PreparedModel::packed_update`](crate::PreparedModel::packed_update) at the state's
    /// model.
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::VocabularyMismatch`](crate::EventErrorKind::VocabularyMismatch) if
    /// the action has another vocabulary.
    pub fn packed_update(
        &self,
        action: &PackedAction,
        config: UpdateConfig,
        split: bool,
        cache: &mut PackedCache,
    ) -> Result<PackedUpdate, EventError> {
        check_action_vocab(self.unpacked.vocab, action.action())?;
        let state = self.unpacked.state;
        let source = Source {
            index: &self.index,
            dynamic: &self.unpacked,
            num_worlds: state.num_worlds(),
            num_agents: state.num_agents(),
            stride: state.stride(),
            designated: state.designated_word(),
            valuations: state.valuations(),
        };
        Ok(packed_update(&source, action, config, split, cache))
    }
}

impl<'a> PreparedPacked<'a> {
    /// The state.
    #[must_use]
    pub fn state(&self) -> PackedRef<'a> {
        self.unpacked.state
    }

    /// The state's model, built on first use (and shared with the dynamic modalities that
    /// need it).
    #[must_use]
    pub fn model(&self) -> &KripkeModel {
        self.unpacked.model()
    }

    /// [`KripkeModel::strict_extension`] at the state's model, on words (bit `w` for world
    /// `w`).
    ///
    /// # Errors
    ///
    /// As [`KripkeModel::strict_extension`].
    pub fn strict_extension(&self, formula: &Formula) -> Result<u64, CheckError> {
        check_formula(self.unpacked.vocab, formula)?;
        Ok(self.index.guarded(
            &self.unpacked,
            formula,
            true,
            crate::frames::Guard::Truthful,
        ))
    }

    /// Whether `action` is applicable at the state in strict semantics, as
    /// [`PreparedModel::strictly_applicable`](crate::PreparedModel::strictly_applicable) at
    /// its model.
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::VocabularyMismatch`] if the action has another vocabulary.
    pub fn strictly_applicable(&self, action: &EventModel) -> Result<bool, EventError> {
        check_action_vocab(self.unpacked.vocab, action)?;
        let mut strictly = 0u64;
        for e in action.designated().iter() {
            strictly |= self
                .strict_extension(action.event(e).precondition())
                .map_err(|e| EventError::new(EventErrorKind::IllFormedFormula, e.to_string()))?;
        }
        Ok(self.unpacked.state.designated_word() & !strictly == 0)
    }
}

impl std::fmt::Debug for PreparedPacked<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedPacked")
            .field("state", &self.unpacked.state)
            .finish_non_exhaustive()
    }
}
