//! Product update M ⊗ E, applicability, and the split of an update into the outcomes a
//! branching planner (and an executor that observes which event happened) distinguishes.
//!
//! The updated model is generated from its designated worlds as it is built, the way
//! planners use it: worlds no designated world reaches are never created.
//!
//! # Plain and strict applicability
//!
//! Applicability here is plain DEL: a precondition holds at a world wherever it is true,
//! including through knowledge that holds only because an agent considers no world possible
//! there (Proposition 1 of the report). The strict applicability that delkit's planners and
//! validator use by default, which refuses such vacuous knowledge and knowledge that is false
//! where it is used, is built on this crate's guarded evaluation
//! ([`KripkeModel::strict_extension`], [`PreparedModel::strictly_failing`]) and defined once,
//! for planners and validator alike, in del-plan:
//! [`del_plan::search::step`](../del_plan/search/space/fn.step.html) (with
//! `Semantics::Strict`, or `Semantics::Lenient` for this module's plain reading).

use crate::check::Evaluator;
use crate::error::{CheckError, EventError, EventErrorKind};
use crate::event::{EventModel, Observability};
use crate::formula::Formula;
use crate::ids::{AgentId, EventId, FrameId, WorldId};
use crate::model::{dedup_sorted, same_vocabulary, KripkeModel, Relation, Valuations};
use crate::sets::WorldSet;
use crate::vocab::Vocabulary;
use std::sync::Arc;

/// How conditional observability (EPDDL's `if … else` observability conditions) picks an
/// agent's frame.
#[derive(Copy, Clone, PartialEq, Eq, Debug, Default)]
#[non_exhaustive]
pub enum ObservabilitySemantics {
    /// The frame whose condition holds at every designated world of the state, for all worlds
    /// alike, as plank does it. When no condition holds at every designated world (the
    /// designated worlds disagree on how the agent observes), the agent observes
    /// [per world](Self::PerWorld) instead: at each world through the frame whose condition
    /// holds there. This is the default. It agrees with plank wherever the designated worlds
    /// agree; where they disagree plank gives the agent the action's first frame (see
    /// [`Plank`](Self::Plank)), which can grant an agent full observation at a world where
    /// the condition that grants it is false, and so knowledge nothing in the task gives it.
    #[default]
    AtDesignated,
    /// At each world w, the frame whose condition holds at w: the agent's way of observing
    /// depends on how things really are at w.
    PerWorld,
    /// plank's semantics exactly: the frame whose condition holds at every designated world,
    /// for all worlds alike, and the action's first frame (its action type's first
    /// observability type) when no condition does.
    Plank,
}

/// Options of [`KripkeModel::update`], by value (`UpdateConfig::new().with_…`).
#[derive(Copy, Clone, PartialEq, Eq, Debug, Default)]
pub struct UpdateConfig {
    observability: ObservabilitySemantics,
}

impl UpdateConfig {
    /// The defaults: [`ObservabilitySemantics::AtDesignated`].
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets how conditional observability is resolved.
    #[must_use]
    pub fn with_observability(mut self, semantics: ObservabilitySemantics) -> Self {
        self.observability = semantics;
        self
    }

    /// How conditional observability is resolved.
    #[must_use]
    pub fn observability(&self) -> ObservabilitySemantics {
        self.observability
    }
}

/// Whether an action can be applied, and where it cannot.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Applicability {
    /// Designated worlds at which no designated event's precondition holds.
    pub failing: WorldSet,
}

impl Applicability {
    /// Whether every designated world admits some designated event.
    #[must_use]
    pub fn is_applicable(&self) -> bool {
        self.failing.is_empty()
    }
}

/// The result of a product update: the model, and for each of its worlds the pair (world of
/// the old model, event) it stands for.
#[derive(Clone, Debug)]
pub struct Update {
    /// M ⊗ E, generated from its designated worlds.
    pub model: KripkeModel,
    /// `origin[w]` is the pair (old world, event) that world `w` of `model` stands for.
    pub origin: Vec<(WorldId, EventId)>,
}

/// One outcome of an update: what an observer of the executed event learns it was.
#[derive(Clone, Debug)]
pub struct UpdateOutcome {
    /// The designated event that happened.
    pub event: EventId,
    /// The updated model restricted to the designated worlds of that event, generated from
    /// them.
    pub model: KripkeModel,
}

impl Update {
    /// Splits the update by designated event: one outcome per designated event that occurs at
    /// some designated world, in event order. An action with one designated event has one
    /// outcome, the whole update.
    #[must_use]
    pub fn outcomes(&self) -> Vec<UpdateOutcome> {
        let mut by_event: Vec<(EventId, WorldSet)> = Vec::new();
        for w in self.model.designated.iter() {
            let e = self.origin[w.index()].1;
            match by_event.iter_mut().find(|(event, _)| *event == e) {
                Some((_, set)) => {
                    set.insert(w);
                }
                None => {
                    let mut set = WorldSet::empty(self.model.num_worlds());
                    set.insert(w);
                    by_event.push((e, set));
                }
            }
        }
        by_event.sort_by_key(|(e, _)| *e);
        if by_event.len() == 1 {
            return vec![UpdateOutcome {
                event: by_event[0].0,
                model: self.model.clone(),
            }];
        }
        by_event
            .into_iter()
            .map(|(event, designated)| {
                let mut model = self.model.clone();
                model.designated = designated;
                model.generated = false;
                UpdateOutcome {
                    event,
                    model: model.generated_submodel(),
                }
            })
            .collect()
    }
}

impl KripkeModel {
    /// Which designated worlds admit no designated event of `action`.
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::VocabularyMismatch`] if the action has another vocabulary.
    pub fn applicability(&self, action: &EventModel) -> Result<Applicability, EventError> {
        self.prepare().applicability(action)
    }

    /// Whether `action` is applicable: every designated world admits a designated event.
    ///
    /// # Errors
    ///
    /// As [`applicability`](Self::applicability).
    pub fn is_applicable(&self, action: &EventModel) -> Result<bool, EventError> {
        Ok(self.applicability(action)?.is_applicable())
    }

    /// The product update M ⊗ E with the default [`UpdateConfig`], or `None` when the action
    /// is not applicable (in plain DEL: for strict applicability see
    /// [`update_with`](Self::update_with)).
    ///
    /// # Errors
    ///
    /// As [`update_with`](Self::update_with).
    pub fn update(&self, action: &EventModel) -> Result<Option<Update>, EventError> {
        self.update_with(action, UpdateConfig::new())
    }

    /// The product update M ⊗ E, generated from its designated worlds, or `None` when the
    /// action is not applicable (some designated world admits no designated event).
    ///
    /// Applicability is plain DEL: a precondition holds wherever it is true, including
    /// through knowledge that holds only because an agent considers no world possible there.
    /// The strict applicability that delkit's planners and validator use by default refuses
    /// such vacuous knowledge and knowledge that is false where it is used; it is built on
    /// this crate's guarded evaluation ([`KripkeModel::strict_extension`],
    /// [`PreparedModel::strictly_applicable`]) and defined once, for planners and validator
    /// alike, in del-plan: [`del_plan::search::step`](../del_plan/search/space/fn.step.html).
    ///
    /// Worlds are the pairs (w, e) with M, w ⊨ pre(e); (w, e) R_a (v, f) iff w R_a v and
    /// (e, f) is an edge of the frame through which `a` observes at w; the valuation of
    /// (w, e) sets each atom p with a postcondition p := φ of e to the truth of φ at w, and
    /// keeps the others; the designated worlds are the pairs of a designated world and a
    /// designated event.
    ///
    /// # Complexity
    ///
    /// One evaluation of each precondition, postcondition and observability condition over
    /// M, then O(Σ_a Σ_{(w,e)} |R_a(w)| · |Q(e)|) for the edges of the reachable pairs.
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::VocabularyMismatch`] if the action has another vocabulary.
    pub fn update_with(
        &self,
        action: &EventModel,
        config: UpdateConfig,
    ) -> Result<Option<Update>, EventError> {
        self.prepare().update_with(action, config)
    }

    /// This model, prepared for several product updates: the indexes formula evaluation needs
    /// are built at most once for all of them (a planner applies every action to each state
    /// it expands).
    #[must_use]
    pub fn prepare(&self) -> PreparedModel<'_> {
        PreparedModel {
            evaluator: self.evaluator(),
        }
    }

    pub(crate) fn check_action(&self, action: &EventModel) -> Result<(), EventError> {
        check_action_vocab(&self.vocab, action)
    }
}

/// Checks that `action` is over `vocab` (the same vocabulary or an equal one), as every
/// update of a model or of a packed state over `vocab` needs.
pub(crate) fn check_action_vocab(
    vocab: &Arc<Vocabulary>,
    action: &EventModel,
) -> Result<(), EventError> {
    if same_vocabulary(vocab, action.vocab()) {
        Ok(())
    } else {
        Err(EventError::new(
            EventErrorKind::VocabularyMismatch,
            action.name().to_owned(),
        ))
    }
}

/// A model prepared for several product updates ([`KripkeModel::prepare`]): the one-word fast
/// path's indexes are built once, when a formula first needs them, and shared by every update.
pub struct PreparedModel<'m> {
    pub(crate) evaluator: Evaluator<'m>,
}

impl<'m> PreparedModel<'m> {
    /// The model.
    #[must_use]
    pub fn model(&self) -> &'m KripkeModel {
        self.evaluator.model()
    }

    /// [`KripkeModel::applicability`], with the same result.
    ///
    /// # Errors
    ///
    /// As [`KripkeModel::applicability`].
    pub fn applicability(&self, action: &EventModel) -> Result<Applicability, EventError> {
        let model = self.model();
        model.check_action(action)?;
        let mut failing = model.designated.clone();
        for e in action.designated().iter() {
            failing.difference_with(&self.evaluator.eval(action.event(e).precondition()));
        }
        Ok(Applicability { failing })
    }

    /// [`KripkeModel::strict_extension`], with the same result (on words for a model of at
    /// most 64 worlds).
    ///
    /// # Errors
    ///
    /// As [`KripkeModel::strict_extension`].
    pub fn strict_extension(&self, formula: &Formula) -> Result<WorldSet, CheckError> {
        let model = self.model();
        match self.evaluator.words() {
            Some(index) => {
                crate::wellformed::check_formula(model.vocab(), formula)?;
                let word = index.guarded(model, formula, true, crate::frames::Guard::Truthful);
                Ok(WorldSet::from_word(model.num_worlds(), word))
            }
            None => model.strict_extension(formula),
        }
    }

    /// The designated worlds at which no designated event of `action` has its precondition
    /// hold on true knowledge ([`KripkeModel::strict_extension`]): where strict
    /// applicability fails.
    ///
    /// # Errors
    ///
    /// [`EventErrorKind::VocabularyMismatch`] if the action has another vocabulary.
    pub fn strictly_failing(&self, action: &EventModel) -> Result<WorldSet, EventError> {
        let model = self.model();
        model.check_action(action)?;
        let mut strictly = WorldSet::empty(model.num_worlds());
        for e in action.designated().iter() {
            let extension = self
                .strict_extension(action.event(e).precondition())
                .map_err(|e| EventError::new(EventErrorKind::IllFormedFormula, e.to_string()))?;
            strictly.union_with(&extension);
        }
        let mut failing = model.designated().clone();
        failing.difference_with(&strictly);
        Ok(failing)
    }

    /// Whether `action` is applicable in strict semantics: every designated world admits a
    /// designated event whose precondition holds there on true knowledge.
    ///
    /// # Errors
    ///
    /// As [`strictly_failing`](Self::strictly_failing).
    pub fn strictly_applicable(&self, action: &EventModel) -> Result<bool, EventError> {
        Ok(self.strictly_failing(action)?.is_empty())
    }

    /// The product update of [`KripkeModel::update_with`], with the same result.
    ///
    /// # Complexity
    ///
    /// As [`KripkeModel::update_with`], less the indexes already built.
    ///
    /// # Errors
    ///
    /// As [`KripkeModel::update_with`].
    pub fn update_with(
        &self,
        action: &EventModel,
        config: UpdateConfig,
    ) -> Result<Option<Update>, EventError> {
        let model = self.model();
        model.check_action(action)?;
        let evaluator = &self.evaluator;
        let precondition = |e: EventId| evaluator.eval(action.event(e).precondition());
        // Designated preconditions first: an inapplicable action costs no more than that.
        let mut pre: Vec<Option<WorldSet>> = vec![None; action.num_events()];
        for e in action.designated().iter() {
            pre[e.index()] = Some(precondition(e));
        }
        let mut seeds = Vec::new();
        for w in model.designated.iter() {
            let before = seeds.len();
            for e in action.designated().iter() {
                if pre[e.index()].as_ref().is_some_and(|p| p.contains(w)) {
                    seeds.push((w, e));
                }
            }
            if seeds.len() == before {
                return Ok(None);
            }
        }
        let pre: Vec<WorldSet> = action
            .event_ids()
            .zip(pre)
            .map(|(e, known)| known.unwrap_or_else(|| precondition(e)))
            .collect();
        let frames = resolve_frames(evaluator, action, config.observability);
        let mut update = build_product(evaluator, action, &pre, &frames, &seeds);
        let designated = WorldSet::from_ids(
            update.model.num_worlds(),
            (0..seeds.len()).map(WorldId::new),
        );
        update.model.designated = designated;
        // Every pair was reached from a designated one as the product was built.
        update.model.generated = true;
        Ok(Some(update))
    }
}

impl std::fmt::Debug for PreparedModel<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedModel")
            .field("num_worlds", &self.model().num_worlds())
            .finish_non_exhaustive()
    }
}

/// The full product M ⊗ E over every pair (w, e) with M, w ⊨ pre(e), as `[E, e]φ` needs it.
/// Conditional observability is resolved per world; its designated set is empty.
pub(crate) fn full_product(model: &KripkeModel, action: &EventModel) -> Update {
    let pre: Vec<WorldSet> = action
        .event_ids()
        .map(|e| model.eval(action.event(e).precondition()))
        .collect();
    let seeds: Vec<(WorldId, EventId)> = model
        .worlds()
        .flat_map(|w| {
            let pre = &pre;
            action
                .event_ids()
                .filter(move |e| pre[e.index()].contains(w))
                .map(move |e| (w, e))
        })
        .collect();
    let evaluator = model.evaluator();
    let frames = resolve_frames(&evaluator, action, ObservabilitySemantics::PerWorld);
    build_product(&evaluator, action, &pre, &frames, &seeds)
}

/// The frame through which an agent observes, for all worlds alike or world by world.
enum AgentFrames {
    Everywhere(FrameId),
    /// `None` where no condition of the agent holds: the agent then observes nothing, and
    /// its relation out of that world's pairs is empty.
    PerWorld(Vec<Option<FrameId>>),
}

impl AgentFrames {
    fn at(&self, w: WorldId) -> Option<FrameId> {
        match self {
            AgentFrames::Everywhere(q) => Some(*q),
            AgentFrames::PerWorld(list) => list[w.index()],
        }
    }
}

fn resolve_frames(
    evaluator: &Evaluator<'_>,
    action: &EventModel,
    semantics: ObservabilitySemantics,
) -> Vec<AgentFrames> {
    let model = evaluator.model();
    model
        .vocab
        .agents()
        .map(|a: AgentId| match action.observability(a) {
            Observability::Fixed(q) => AgentFrames::Everywhere(*q),
            Observability::Conditional(conditions) => {
                let extensions: Vec<(WorldSet, FrameId)> = conditions
                    .iter()
                    .map(|(cond, q)| (evaluator.eval(cond), *q))
                    .collect();
                let at_designated = extensions
                    .iter()
                    .find(|(ext, _)| model.designated.is_subset(ext))
                    .map(|(_, q)| *q);
                match (semantics, at_designated) {
                    (
                        ObservabilitySemantics::AtDesignated | ObservabilitySemantics::Plank,
                        Some(q),
                    ) => AgentFrames::Everywhere(q),
                    (ObservabilitySemantics::Plank, None) => {
                        AgentFrames::Everywhere(FrameId::new(0))
                    }
                    _ => AgentFrames::PerWorld(
                        model
                            .worlds()
                            .map(|w| {
                                extensions
                                    .iter()
                                    .find(|(ext, _)| ext.contains(w))
                                    .map(|(_, q)| *q)
                            })
                            .collect(),
                    ),
                }
            }
        })
        .collect()
}

/// Builds the pairs reachable from `seeds` (which get the first ids, in order), their edges
/// and valuations.
fn build_product(
    evaluator: &Evaluator<'_>,
    action: &EventModel,
    pre: &[WorldSet],
    frames: &[AgentFrames],
    seeds: &[(WorldId, EventId)],
) -> Update {
    let model = evaluator.model();
    let num_events = action.num_events();
    let mut id_of = vec![u32::MAX; model.num_worlds() * num_events];
    // There are at most |W|·|E| pairs: reserving them all spares every reallocation.
    let max_pairs = model.num_worlds() * num_events;
    let mut origin: Vec<(WorldId, EventId)> = Vec::with_capacity(max_pairs);
    for &(w, e) in seeds {
        let slot = &mut id_of[w.index() * num_events + e.index()];
        if *slot == u32::MAX {
            *slot = origin.len() as u32;
            origin.push((w, e));
        }
    }
    // Pairs are numbered in the order they are first reached and processed in that order, so
    // each agent's relation can be written straight into compressed rows.
    let num_agents = model.vocab.num_agents();
    // An agent whose relation is stored by classes and who observes through one frame that
    // is an equivalence keeps a relation stored by classes: (w, e) and (v, f) are related
    // exactly when w, v share a class and e, f share a frame class. Its pairs are discovered
    // once per such class pair, which keeps the product linear in the worlds.
    let class_keys: Vec<Option<(&[u32], Vec<usize>)>> = frames
        .iter()
        .enumerate()
        .map(|(a, agent_frames)| {
            let classes = model.relation(AgentId::new(a)).classes()?;
            let AgentFrames::Everywhere(q) = agent_frames else {
                return None;
            };
            let event_class = frame_classes(&action.frames()[q.index()])?;
            Some((classes, event_class))
        })
        .collect();
    // A key (world class, event class) is `world class · |E| + event class`: dense, so the
    // keys met and the product's class numbers are arrays, not hash tables.
    let mut keys_done: Vec<Vec<bool>> = (0..num_agents)
        .map(|a| match &class_keys[a] {
            Some(_) => {
                let classes = model.relation(AgentId::new(a)).num_classes().unwrap_or(0);
                vec![false; classes * num_events]
            }
            None => Vec::new(),
        })
        .collect();
    // Each agent of rows has one row per pair; its edges are guessed from the old model's,
    // so that rows rarely reallocate as they grow.
    let mut offsets: Vec<Vec<u32>> = class_keys
        .iter()
        .map(|keyed| match keyed {
            Some(_) => Vec::new(),
            None => {
                let mut row = Vec::with_capacity(max_pairs + 1);
                row.push(0);
                row
            }
        })
        .collect();
    let mut targets: Vec<Vec<WorldId>> = model
        .relations
        .iter()
        .zip(&class_keys)
        .map(|(rel, keyed)| match keyed {
            Some(_) => Vec::new(),
            None => Vec::with_capacity(rel.num_edges().min(max_pairs * max_pairs)),
        })
        .collect();
    let mut next = 0;
    while next < origin.len() {
        let (w, e) = origin[next];
        for (a, agent_frames) in frames.iter().enumerate() {
            if let Some((classes, event_class)) = &class_keys[a] {
                let key = classes[w.index()] as usize * num_events + event_class[e.index()];
                if !std::mem::replace(&mut keys_done[a][key], true) {
                    let frame =
                        &action.frames()[agent_frames.at(w).expect("a fixed frame").index()];
                    for &v in model.successors(AgentId::new(a), w) {
                        for &f in frame.successors(e) {
                            let slot = &mut id_of[v.index() * num_events + f.index()];
                            if *slot == u32::MAX && pre[f.index()].contains(v) {
                                *slot = origin.len() as u32;
                                origin.push((v, f));
                            }
                        }
                    }
                }
                continue;
            }
            let start = targets[a].len();
            if let Some(q) = agent_frames.at(w) {
                let frame = &action.frames()[q.index()];
                for &v in model.successors(AgentId::new(a), w) {
                    for &f in frame.successors(e) {
                        if !pre[f.index()].contains(v) {
                            continue;
                        }
                        let slot = &mut id_of[v.index() * num_events + f.index()];
                        if *slot == u32::MAX {
                            *slot = origin.len() as u32;
                            origin.push((v, f));
                        }
                        targets[a].push(WorldId::new(*slot as usize));
                    }
                }
            }
            let row = &mut targets[a][start..];
            row.sort_unstable();
            let unique = dedup_sorted(row);
            targets[a].truncate(start + unique);
            offsets[a].push(u32::try_from(targets[a].len()).expect("relation exceeds u32 edges"));
        }
        next += 1;
    }
    let relations = offsets
        .into_iter()
        .zip(targets)
        .zip(&class_keys)
        .map(|((offsets, targets), keyed)| match keyed {
            Some((classes, event_class)) => {
                // Pairs are numbered in order, so numbering keys by first appearance is the
                // dense numbering `Relation::from_classes` would make.
                let mut number = vec![u32::MAX; model.num_worlds() * num_events];
                let mut next = 0u32;
                let class_of: Vec<u32> = origin
                    .iter()
                    .map(|&(w, e)| {
                        let key = classes[w.index()] as usize * num_events + event_class[e.index()];
                        let slot = &mut number[key];
                        if *slot == u32::MAX {
                            *slot = next;
                            next += 1;
                        }
                        *slot
                    })
                    .collect();
                Relation::from_dense_classes(class_of, next as usize)
            }
            None => Relation::from_csr(offsets, targets),
        })
        .collect();

    // Postconditions are evaluated once over the old model, and only for the events some pair
    // has, then read per pair.
    let mut posts: Vec<Option<Vec<(crate::ids::AtomId, WorldSet)>>> =
        vec![None; action.num_events()];
    let mut valuations = Valuations::with_capacity(model.vocab.num_atoms(), origin.len());
    for (new, &(w, e)) in origin.iter().enumerate() {
        valuations.push(model.valuations.world(w));
        let event_posts = posts[e.index()].get_or_insert_with(|| {
            action
                .event(e)
                .postconditions()
                .iter()
                .map(|(p, phi)| (*p, evaluator.eval(phi)))
                .collect()
        });
        for (p, ext) in event_posts.iter() {
            valuations.set(WorldId::new(new), *p, ext.contains(w));
        }
    }
    let designated = WorldSet::empty(origin.len());
    Update {
        model: KripkeModel::from_parts(
            model.vocab.clone(),
            valuations,
            relations,
            designated,
            None,
        ),
        origin,
    }
}

/// The class of each event when `frame` is an equivalence relation (numbered by its least
/// member), or `None` when it is not.
fn frame_classes(frame: &crate::event::Frame) -> Option<Vec<usize>> {
    let n = frame.num_events();
    let mut class = vec![usize::MAX; n];
    for (e, slot) in class.iter_mut().enumerate() {
        let succ = frame.successors(EventId::new(e));
        let least = succ.first()?.index();
        // Reflexive, and every successor has exactly the same successors: an equivalence.
        if !succ.contains(&EventId::new(e)) || succ.iter().any(|f| frame.successors(*f) != succ) {
            return None;
        }
        *slot = least;
    }
    Some(class)
}
