//! Small epistemic states in canonical form packed into one array of words, and the product
//! update that goes from a prepared model straight to the packed canonical form of its result.
//!
//! A planner meets hundreds of thousands of states of a few worlds each. Building every
//! successor as a [`KripkeModel`] (valuations, one relation per agent, a designated set) and
//! then its contraction (as many allocations again) costs far more than the logic does. Here a
//! state of at most [`PACKED_MAX_WORLDS`] worlds is one boxed slice: a header, the designated
//! worlds, the valuations and one successor word per agent and world. [`PreparedModel::
//! packed_update`] builds the product, contracts it and orders it canonically in the reusable
//! buffers of a [`PackedCache`], so a successor the planner has already met costs no
//! allocation at all.
//!
//! The packed form of a state is exactly its [`CanonicalState`] written as words: the fast path
//! computes the same partition, the same class numbering and the same quotient as
//! [`KripkeModel::canonical`] (the property tests in `tests/packed.rs` check it against the
//! general path on random models and actions), so two states are equal packed exactly when
//! they are bisimilar.

use crate::bisim::CanonicalState;
use crate::check::Evaluator;
use crate::error::{CheckError, EventError, ModelError, ModelErrorKind};
use crate::event::{EventModel, Observability};
use crate::formula::Formula;
use crate::ids::{AtomId, EventId, WorldId};
use crate::model::{KripkeModel, Relation, Valuations};
use crate::sets::WorldSet;
use crate::small::{DynamicFallback, WordIndex};
use crate::update::{ObservabilitySemantics, PreparedModel, UpdateConfig};
use crate::vocab::Vocabulary;
use crate::wellformed::check_formula;
use rustc_hash::FxHasher;
use std::cell::OnceCell;
use std::cmp::Ordering;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The most worlds a packed state (and the product a packed update builds) may have: one
/// machine word holds any set of them.
pub const PACKED_MAX_WORLDS: usize = 64;

/// Words before the valuations: the header (worlds, stride, agents) and the designated set.
const HEADER: usize = 2;

/// No pair, in the table from (world, event) to product world.
const NO_PAIR: u8 = u8::MAX;

/// No frame: the agent observes nothing at that world.
const NO_FRAME: u32 = u32::MAX;

/// The header word: the number of worlds, the valuation stride and the number of agents.
fn header(num_worlds: usize, stride: usize, num_agents: usize) -> u64 {
    debug_assert!(num_worlds <= PACKED_MAX_WORLDS && stride < 1 << 24);
    num_worlds as u64 | (stride as u64) << 8 | (num_agents as u64) << 32
}

/// The worlds of a word, lowest first.
fn bits(mut word: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (word != 0).then(|| {
            let b = word.trailing_zeros() as usize;
            word &= word - 1;
            b
        })
    })
}

/// A word with the lowest `n` bits set.
fn low_bits(n: usize) -> u64 {
    if n >= 64 {
        u64::MAX
    } else {
        (1u64 << n) - 1
    }
}

/// A packed canonical state, borrowed: from a [`PackedState`] or from a [`PackedCache`] after
/// an update.
#[derive(Copy, Clone, PartialEq, Eq, Hash)]
pub struct PackedRef<'a> {
    words: &'a [u64],
}

impl<'a> PackedRef<'a> {
    /// The number of worlds.
    #[must_use]
    pub fn num_worlds(self) -> usize {
        (self.words[0] & 0xff) as usize
    }

    fn stride(self) -> usize {
        (self.words[0] >> 8 & 0xff_ffff) as usize
    }

    fn num_agents(self) -> usize {
        (self.words[0] >> 32) as usize
    }

    /// The designated worlds, as a word (bit `w` for world `w`).
    #[must_use]
    pub fn designated_word(self) -> u64 {
        self.words[1]
    }

    fn valuations(self) -> &'a [u64] {
        &self.words[HEADER..HEADER + self.num_worlds() * self.stride()]
    }

    /// `successors[a * num_worlds + w]`, the layout of the word index.
    fn successors(self) -> &'a [u64] {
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
        if stride == self.stride() && vocab.num_agents() == self.num_agents() {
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
    /// valuation words than the state was packed with.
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
        check_formula(vocab, formula)?;
        self.check_vocab(vocab).map_err(|e| {
            CheckError::new(
                crate::error::CheckErrorKind::VocabularyMismatch,
                e.culprit().to_owned(),
            )
        })?;
        let n = self.num_worlds();
        cache.index.refill(
            n,
            vocab.num_atoms(),
            self.stride(),
            self.valuations(),
            self.successors(),
        );
        let unpacked = Unpacked {
            state: self,
            vocab,
            model: OnceCell::new(),
        };
        let extension = cache.index.eval(&unpacked, formula);
        Ok(self.designated_word() & !extension == 0)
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
struct Unpacked<'a> {
    state: PackedRef<'a>,
    vocab: &'a Arc<Vocabulary>,
    model: OnceCell<Option<KripkeModel>>,
}

impl DynamicFallback for Unpacked<'_> {
    fn dynamic(&self, formula: &Formula) -> u64 {
        // The vocabulary was checked before evaluation began, so the model always builds.
        match self
            .model
            .get_or_init(|| self.state.to_model(self.vocab).ok())
        {
            Some(model) => model.dynamic(formula),
            None => 0,
        }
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
    /// [`PACKED_MAX_WORLDS`] worlds.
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
        for a in model.vocab().agents() {
            for w in model.worlds() {
                words.push(
                    model
                        .successors(a, w)
                        .iter()
                        .fold(0u64, |acc, v| acc | 1 << v.index()),
                );
            }
        }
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

/// What [`PreparedModel::packed_update`] did.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub enum PackedUpdate {
    /// The action was applied; the result is in the cache ([`PackedCache::whole`],
    /// [`PackedCache::outcomes`]).
    Packed,
    /// Some designated world admits no designated event.
    NotApplicable,
    /// The model or the product has more than [`PACKED_MAX_WORLDS`] worlds: use
    /// [`PreparedModel::update_with`] instead.
    TooLarge,
}

/// Scratch space for packed updates and packed evaluation, reused from call to call (the
/// `Cache` of an immutable engine: one per thread).
#[derive(Default, Debug)]
pub struct PackedCache {
    /// The precondition of each event, as a word over the old worlds.
    pre: Vec<u64>,
    /// The frame of each agent at each old world (`a * n + w`).
    frame_at: Vec<u32>,
    /// The product world of each (old world, event) pair (`w * k + e`).
    pair_of: Vec<u8>,
    /// The (old world, event) pair of each product world, in the order they were reached.
    origin: Vec<(u32, u32)>,
    /// The successors of each product world (`a * 64 + p`).
    successors: Vec<u64>,
    /// The span of each event's evaluated postconditions in `post_items`.
    post_spans: Vec<Option<(u32, u32)>>,
    post_items: Vec<(AtomId, u64)>,
    /// The product's valuations, `stride` words per product world.
    valuations: Vec<u64>,
    contraction: Contraction,
    whole: Vec<u64>,
    /// Outcomes: each designated event that occurs, with its span in `outcome_words`, or
    /// `None` when it is the only one (its outcome is the whole update).
    outcomes: Vec<(EventId, Option<(usize, usize)>)>,
    outcome_words: Vec<u64>,
    index: WordIndex,
}

impl PackedCache {
    /// An empty cache; buffers grow to the sizes the updates need and stay.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The whole result of the last successful update: its canonical form, packed.
    #[must_use]
    pub fn whole(&self) -> PackedRef<'_> {
        PackedRef { words: &self.whole }
    }

    /// The outcomes of the last successful update made with `split`: one per designated event
    /// that occurs at a designated world, in event order, each the canonical form of the
    /// update restricted to that event's designated worlds (the whole update when there is
    /// one). Empty after an update without `split`.
    pub fn outcomes(&self) -> impl ExactSizeIterator<Item = (EventId, PackedRef<'_>)> + '_ {
        self.outcomes.iter().map(move |&(event, span)| {
            let words = match span {
                Some((start, end)) => &self.outcome_words[start..end],
                None => &self.whole[..],
            };
            (event, PackedRef { words })
        })
    }
}

/// Scratch space of the contraction.
#[derive(Default, Debug)]
struct Contraction {
    order: Vec<u8>,
    class: Vec<u32>,
    next_class: Vec<u32>,
    /// The classes each agent reaches from each world (`a * 64 + p`).
    signature: Vec<u64>,
}

/// A product's worlds, as the contraction reads them.
struct Product<'a> {
    stride: usize,
    num_agents: usize,
    valuations: &'a [u64],
    /// `successors[a * 64 + p]`.
    successors: &'a [u64],
}

impl Product<'_> {
    fn valuation(&self, p: usize) -> &[u64] {
        &self.valuations[p * self.stride..(p + 1) * self.stride]
    }

    fn successors(&self, a: usize, p: usize) -> u64 {
        self.successors[a * PACKED_MAX_WORLDS + p]
    }

    /// The worlds reachable from `from` (itself included) through any agent's edges.
    fn reachable(&self, from: u64) -> u64 {
        let mut reached = from;
        let mut frontier = from;
        while frontier != 0 {
            let mut next = 0;
            for p in bits(frontier) {
                for a in 0..self.num_agents {
                    next |= self.successors(a, p);
                }
            }
            frontier = next & !reached;
            reached |= next;
        }
        reached
    }

    /// Appends to `out` the canonical form of the submodel on `keep` (closed under
    /// successors) with designated worlds `designated`: exactly what
    /// [`KripkeModel::canonical`] computes, written as packed words.
    ///
    /// The refinement is [`crate::maximal_bisimulation`]'s, step for step: classes start by
    /// sorted valuation, and each round sorts the worlds by signature (class, then per agent
    /// the sorted list of classes reached, compared by length first) and numbers the runs.
    /// With classes as bits of a word, two sorted lists of equal length compare as their
    /// least differing class: the list that has it is the smaller.
    fn canonical_into(
        &self,
        keep: u64,
        designated: u64,
        scratch: &mut Contraction,
        out: &mut Vec<u64>,
    ) {
        let Contraction {
            order,
            class,
            next_class,
            signature,
        } = scratch;
        order.clear();
        order.extend(bits(keep).map(|p| p as u8));
        class.clear();
        class.resize(PACKED_MAX_WORLDS, 0);
        next_class.clear();
        next_class.resize(PACKED_MAX_WORLDS, 0);
        signature.clear();
        signature.resize(self.num_agents * PACKED_MAX_WORLDS, 0);

        order.sort_unstable_by(|&a, &b| self.valuation(a as usize).cmp(self.valuation(b as usize)));
        let mut num_classes =
            number_runs(order, class, |a, b| self.valuation(a) == self.valuation(b));
        let class_word =
            |class: &[u32], word: u64| bits(word).fold(0u64, |acc, v| acc | 1 << class[v]);
        if num_classes < order.len() {
            loop {
                for &p in order.iter() {
                    for a in 0..self.num_agents {
                        signature[a * PACKED_MAX_WORLDS + p as usize] =
                            class_word(class, self.successors(a, p as usize));
                    }
                }
                let compare = |x: usize, y: usize| {
                    class[x].cmp(&class[y]).then_with(|| {
                        (0..self.num_agents)
                            .map(|a| {
                                compare_class_lists(
                                    signature[a * PACKED_MAX_WORLDS + x],
                                    signature[a * PACKED_MAX_WORLDS + y],
                                )
                            })
                            .find(|o| o.is_ne())
                            .unwrap_or(Ordering::Equal)
                    })
                };
                order.sort_unstable_by(|&x, &y| compare(x as usize, y as usize));
                let count = number_runs(order, next_class, |x, y| compare(x, y).is_eq());
                std::mem::swap(class, next_class);
                if count == num_classes {
                    break;
                }
                num_classes = count;
            }
        }
        // The quotient: each class through its least world (bisimilar worlds share their
        // valuation and, the partition being stable, the classes they reach).
        let mut representative = [NO_PAIR; PACKED_MAX_WORLDS];
        for p in bits(keep) {
            let slot = &mut representative[class[p] as usize];
            if *slot == NO_PAIR {
                *slot = p as u8;
            }
        }
        let representatives = &representative[..num_classes];
        out.push(header(num_classes, self.stride, self.num_agents));
        out.push(class_word(class, designated));
        for &p in representatives {
            out.extend_from_slice(self.valuation(p as usize));
        }
        for a in 0..self.num_agents {
            for &p in representatives {
                out.push(class_word(class, self.successors(a, p as usize)));
            }
        }
    }
}

/// How two sorted lists of classes, given as words, compare: by length, then at the least
/// class in which they differ (the list holding it is the smaller).
fn compare_class_lists(x: u64, y: u64) -> Ordering {
    if x == y {
        return Ordering::Equal;
    }
    x.count_ones().cmp(&y.count_ones()).then_with(|| {
        let least = (x ^ y).trailing_zeros();
        if x >> least & 1 == 1 {
            Ordering::Less
        } else {
            Ordering::Greater
        }
    })
}

/// Numbers the runs of equal neighbours in `order` 0, 1, … into `class`; returns the number
/// of runs.
fn number_runs(order: &[u8], class: &mut [u32], same: impl Fn(usize, usize) -> bool) -> usize {
    let mut current = 0u32;
    for (i, &p) in order.iter().enumerate() {
        if i > 0 && !same(order[i - 1] as usize, p as usize) {
            current += 1;
        }
        class[p as usize] = current;
    }
    if order.is_empty() {
        0
    } else {
        current as usize + 1
    }
}

impl PreparedModel<'_> {
    /// The product update of [`update_with`](Self::update_with), contracted and in canonical
    /// form, packed into `cache` without building a model: [`PackedCache::whole`] is
    /// `PackedState::from_canonical(&update.model.canonical())` and, with `split`,
    /// [`PackedCache::outcomes`] are the packed canonical forms of
    /// [`Update::outcomes`](crate::Update::outcomes).
    ///
    /// Returns [`PackedUpdate::TooLarge`] (and computes nothing) when the model or the
    /// product it generates has more than [`PACKED_MAX_WORLDS`] worlds.
    ///
    /// # Complexity
    ///
    /// One evaluation of each precondition, postcondition and observability condition with
    /// word operations, then O(Σ_a Σ_(w,e) |R_a(w)| · |Q(e)|) for the product's edges, and the
    /// refinement's rounds, each sorting at most 64 worlds.
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::VocabularyMismatch`](crate::EventErrorKind::VocabularyMismatch) if
    /// the action has another vocabulary.
    pub fn packed_update(
        &self,
        action: &EventModel,
        config: UpdateConfig,
        split: bool,
        cache: &mut PackedCache,
    ) -> Result<PackedUpdate, EventError> {
        let model = self.model();
        model.check_action(action)?;
        let Some(index) = self.evaluator.words() else {
            return Ok(PackedUpdate::TooLarge);
        };
        let num_seeds = match build_packed_product(&self.evaluator, index, action, config, cache) {
            Ok(num_seeds) => num_seeds,
            Err(stopped) => return Ok(stopped),
        };
        let product = Product {
            stride: model.valuations().stride(),
            num_agents: model.vocab().num_agents(),
            valuations: &cache.valuations,
            successors: &cache.successors,
        };
        let all = low_bits(cache.origin.len());
        cache.whole.clear();
        product.canonical_into(
            all,
            low_bits(num_seeds),
            &mut cache.contraction,
            &mut cache.whole,
        );
        cache.outcomes.clear();
        if !split {
            return Ok(PackedUpdate::Packed);
        }
        // Seeds are numbered first, by designated world and then designated event, so an
        // outcome's designated worlds are the seeds with its event.
        let mut by_event: smallvec::SmallVec<[(EventId, u64); 4]> = smallvec::SmallVec::new();
        for (p, &(_, e)) in cache.origin[..num_seeds].iter().enumerate() {
            let e = EventId::new(e as usize);
            match by_event.iter_mut().find(|(event, _)| *event == e) {
                Some((_, word)) => *word |= 1 << p,
                None => by_event.push((e, 1 << p)),
            }
        }
        by_event.sort_by_key(|(e, _)| *e);
        if let [(event, _)] = by_event[..] {
            cache.outcomes.push((event, None));
            return Ok(PackedUpdate::Packed);
        }
        cache.outcome_words.clear();
        for (event, designated) in by_event {
            let keep = product.reachable(designated);
            let start = cache.outcome_words.len();
            product.canonical_into(
                keep,
                designated,
                &mut cache.contraction,
                &mut cache.outcome_words,
            );
            cache
                .outcomes
                .push((event, Some((start, cache.outcome_words.len()))));
        }
        Ok(PackedUpdate::Packed)
    }
}

/// Evaluates the action's conditions and builds the product generated from the designated
/// pairs into the cache (`origin`, `successors`, `valuations`); returns the number of
/// designated pairs (the first product worlds), or why there is no packed product.
fn build_packed_product(
    evaluator: &Evaluator<'_>,
    index: &WordIndex,
    action: &EventModel,
    config: UpdateConfig,
    cache: &mut PackedCache,
) -> Result<usize, PackedUpdate> {
    let model = evaluator.model();
    let n = model.num_worlds();
    let k = action.num_events();
    let num_agents = model.vocab().num_agents();
    let designated = model.designated().as_words().first().copied().unwrap_or(0);
    let eval = |formula: &Formula| index.eval(model, formula);

    // Designated preconditions first: an inapplicable action costs no more than that.
    cache.pre.clear();
    cache.pre.resize(k, 0);
    let mut covered = 0u64;
    for e in action.designated().iter() {
        let word = eval(action.event(e).precondition());
        cache.pre[e.index()] = word;
        covered |= word;
    }
    if designated & !covered != 0 {
        return Err(PackedUpdate::NotApplicable);
    }
    for e in action.event_ids() {
        if !action.designated().contains(e) {
            cache.pre[e.index()] = eval(action.event(e).precondition());
        }
    }

    // The frame through which each agent observes at each world.
    cache.frame_at.clear();
    cache.frame_at.resize(num_agents * n, NO_FRAME);
    for a in model.vocab().agents() {
        let row = &mut cache.frame_at[a.index() * n..(a.index() + 1) * n];
        match action.observability(a) {
            Observability::Fixed(q) => row.fill(q.index() as u32),
            Observability::Conditional(conditions) => {
                let extensions: smallvec::SmallVec<[u64; 4]> =
                    conditions.iter().map(|(cond, _)| eval(cond)).collect();
                let at_designated = extensions.iter().position(|&ext| designated & !ext == 0);
                match (config.observability(), at_designated) {
                    (ObservabilitySemantics::AtDesignated, Some(i)) => {
                        row.fill(conditions[i].1.index() as u32);
                    }
                    _ => {
                        for (w, slot) in row.iter_mut().enumerate() {
                            if let Some(i) = extensions.iter().position(|&ext| ext >> w & 1 == 1) {
                                *slot = conditions[i].1.index() as u32;
                            }
                        }
                    }
                }
            }
        }
    }

    // Seeds: every designated world with every designated event it admits.
    cache.pair_of.clear();
    cache.pair_of.resize(n * k, NO_PAIR);
    cache.origin.clear();
    for w in bits(designated) {
        for e in action.designated().iter() {
            if cache.pre[e.index()] >> w & 1 == 1 {
                if cache.origin.len() == PACKED_MAX_WORLDS {
                    return Err(PackedUpdate::TooLarge);
                }
                cache.pair_of[w * k + e.index()] = cache.origin.len() as u8;
                cache.origin.push((w as u32, e.index() as u32));
            }
        }
    }
    let num_seeds = cache.origin.len();

    // The pairs the seeds reach, numbered as they are met, with their edges.
    cache.successors.clear();
    cache.successors.resize(num_agents * PACKED_MAX_WORLDS, 0);
    let mut next = 0;
    while next < cache.origin.len() {
        let (w, e) = cache.origin[next];
        let (w, e) = (w as usize, e as usize);
        for a in 0..num_agents {
            let q = cache.frame_at[a * n + w];
            if q == NO_FRAME {
                continue;
            }
            let event_successors = action.frames()[q as usize].successors(EventId::new(e));
            let mut word = 0u64;
            for v in bits(index.successors_of(a, w)) {
                for f in event_successors {
                    let f = f.index();
                    if cache.pre[f] >> v & 1 == 0 {
                        continue;
                    }
                    let slot = &mut cache.pair_of[v * k + f];
                    if *slot == NO_PAIR {
                        if cache.origin.len() == PACKED_MAX_WORLDS {
                            return Err(PackedUpdate::TooLarge);
                        }
                        *slot = cache.origin.len() as u8;
                        cache.origin.push((v as u32, f as u32));
                    }
                    word |= 1 << *slot;
                }
            }
            cache.successors[a * PACKED_MAX_WORLDS + next] = word;
        }
        next += 1;
    }

    // Valuations: the old world's, with the event's postconditions (each evaluated once over
    // the old model, for the events that occur).
    cache.valuations.clear();
    cache.post_spans.clear();
    cache.post_spans.resize(k, None);
    cache.post_items.clear();
    for &(w, e) in &cache.origin {
        let (w, e) = (w as usize, e as usize);
        let start = cache.valuations.len();
        cache
            .valuations
            .extend_from_slice(model.valuations().world(WorldId::new(w)));
        let (from, to) = match cache.post_spans[e] {
            Some(span) => span,
            None => {
                let from = cache.post_items.len() as u32;
                for (atom, phi) in action.event(EventId::new(e)).postconditions() {
                    cache.post_items.push((*atom, eval(phi)));
                }
                let span = (from, cache.post_items.len() as u32);
                cache.post_spans[e] = Some(span);
                span
            }
        };
        for &(atom, extension) in &cache.post_items[from as usize..to as usize] {
            let word = &mut cache.valuations[start + atom.index() / 64];
            let bit = 1u64 << (atom.index() % 64);
            if extension >> w & 1 == 1 {
                *word |= bit;
            } else {
                *word &= !bit;
            }
        }
    }
    Ok(num_seeds)
}
