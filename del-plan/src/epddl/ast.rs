//! The EPDDL abstract syntax tree: plain Rust values with names and spans, independent of
//! `del-core`, so that other tools can reuse the parser.
//!
//! Every node carries the [`Span`] of its first token (extended to its last token where that
//! is cheap to know).

use super::source::Span;

/// A name as written in the source (an identifier, a variable with its `?`, or a keyword).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    /// The exact text.
    pub text: String,
    /// Where it is.
    pub span: Span,
}

/// A term: the name of an entity (object, constant, agent, agent group, world) or a variable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Term {
    /// An entity name.
    Entity(Name),
    /// A variable, with its leading `?`.
    Variable(Name),
}

impl Term {
    /// The name of the term.
    pub fn name(&self) -> &Name {
        match self {
            Term::Entity(n) | Term::Variable(n) => n,
        }
    }

    /// The span of the term.
    pub fn span(&self) -> Span {
        self.name().span
    }
}

/// The type of a typed element: one type or `(either t1 t2 …)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TypeRef {
    /// A single named type.
    Named(Name),
    /// `(either …)`.
    Either(Vec<Name>, Span),
}

impl TypeRef {
    /// The span of the type.
    pub fn span(&self) -> Span {
        match self {
            TypeRef::Named(n) => n.span,
            TypeRef::Either(_, s) => *s,
        }
    }

    /// The primitive type names.
    pub fn names(&self) -> &[Name] {
        match self {
            TypeRef::Named(n) => std::slice::from_ref(n),
            TypeRef::Either(ns, _) => ns,
        }
    }
}

/// One element of a typed list such as `?x ?y - block`: the element and its type, where
/// `None` means that the list gives no type and the context's default applies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Typed {
    /// The declared name or variable.
    pub name: Name,
    /// Its type, if written.
    pub ty: Option<TypeRef>,
}

/// `params | condition`: typed variables optionally restricted by a propositional condition.
#[derive(Clone, Debug, PartialEq)]
pub struct ListComprehension {
    /// The bound variables.
    pub params: Vec<Typed>,
    /// The condition after `|`, if any.
    pub condition: Option<Box<Formula>>,
    /// The position of the first parameter (or of the closing parenthesis when empty).
    pub span: Span,
}

/// A list in EPDDL's list syntax: one element, `(:and l1 l2 …)` or `(:forall (params) l)`.
#[derive(Clone, Debug, PartialEq)]
pub enum List<T> {
    /// A single element.
    Single(T),
    /// `:and`: the concatenation of the sublists.
    And(Vec<List<T>>, Span),
    /// `:forall`: the sublist for every assignment of the parameters.
    Forall(ListComprehension, Box<List<T>>, Span),
}

impl<T> List<T> {
    /// Calls `f` on every element, without expanding `:forall` (each element once).
    pub fn for_each_element<'a>(&'a self, f: &mut impl FnMut(&'a T)) {
        match self {
            List::Single(x) => f(x),
            List::And(ls, _) => ls.iter().for_each(|l| l.for_each_element(f)),
            List::Forall(_, l, _) => l.for_each_element(f),
        }
    }
}

/// An atom: a predicate applied to terms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Atom {
    /// The predicate name.
    pub predicate: Name,
    /// The arguments.
    pub args: Vec<Term>,
    /// From `(` to `)`.
    pub span: Span,
}

/// A literal: an atom or its negation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Literal {
    /// `false` for `(not …)`.
    pub positive: bool,
    /// The atom.
    pub atom: Atom,
    /// The position.
    pub span: Span,
}

/// The operator of a modality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModalOperator {
    /// `[a]`: knowledge (or belief) of an agent, or of every agent of a group.
    Knows,
    /// `[Kw. a]`: knowing whether.
    KnowsWhether,
    /// `[C. G]`: common knowledge.
    Common,
    /// `[D. G]`: distributed knowledge. This is a delkit extension: EPDDL has no distributed
    /// modality. It needs the requirement `:distributed-knowledge`.
    Distributed,
}

/// Whom a modality is about.
#[derive(Clone, Debug, PartialEq)]
pub enum ModalityIndex {
    /// A single term: an agent, an agent variable, or the name of an agent group.
    Term(Term),
    /// A parenthesised list of agent terms, such as `(?i ?j)`.
    Group(List<Vec<Term>>, Span),
    /// `All`: every agent.
    All(Span),
}

/// A modality: operator and index.
#[derive(Clone, Debug, PartialEq)]
pub struct Modality {
    /// The operator.
    pub operator: ModalOperator,
    /// The index.
    pub index: ModalityIndex,
    /// From `[` or `<` on.
    pub span: Span,
}

/// A formula.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula {
    /// What the formula is.
    pub kind: FormulaKind,
    /// Its position (of the opening parenthesis where there is one).
    pub span: Span,
}

/// The forms of a formula.
#[derive(Clone, Debug, PartialEq)]
pub enum FormulaKind {
    /// `(true)`
    True,
    /// `(false)`
    False,
    /// `(p t1 … tn)`
    Atom(Atom),
    /// `(= t1 t2)`
    Eq(Term, Term),
    /// `(/= t1 t2)`
    Neq(Term, Term),
    /// `(not f)`
    Not(Box<Formula>),
    /// `(and f1 … fn)`
    And(Vec<Formula>),
    /// `(or f1 … fn)`
    Or(Vec<Formula>),
    /// `(imply f1 f2)`
    Imply(Box<Formula>, Box<Formula>),
    /// `([m] f)`
    Box(Modality, Box<Formula>),
    /// `(<m> f)`
    Diamond(Modality, Box<Formula>),
    /// `(forall (params) f)`
    Forall(ListComprehension, Box<Formula>),
    /// `(exists (params) f)`
    Exists(ListComprehension, Box<Formula>),
}

/// A requirement keyword, such as `:typing`.
pub type Requirement = Name;

/// One type declaration `name - parent`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypeDecl {
    /// The new type.
    pub name: Name,
    /// Its parent; `None` means `object`.
    pub parent: Option<Name>,
}

/// A predicate declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PredicateDecl {
    /// The predicate name.
    pub name: Name,
    /// The typed parameters.
    pub params: Vec<Typed>,
    /// Whether it was declared with `:fact` (static, initialised by `:facts-init`).
    pub is_fact: bool,
    /// From `(` on.
    pub span: Span,
}

/// An effect of an event.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// An unconditional literal.
    Literal(Literal),
    /// `(when cond literals)`: the literals become true when the condition holds.
    When(Formula, List<Literal>, Span),
    /// `(iff cond literals)`: the literals take the truth value of the condition.
    Iff(Formula, List<Literal>, Span),
}

/// An event declaration.
#[derive(Clone, Debug, PartialEq)]
pub struct EventDecl {
    /// The event name.
    pub name: Name,
    /// The typed parameters.
    pub params: Vec<Typed>,
    /// The precondition; `None` means `true`.
    pub precondition: Option<Formula>,
    /// The effects; `None` means no effect.
    pub effects: Option<List<Effect>>,
    /// From `(` on.
    pub span: Span,
}

/// One event of an action's type instance: `(e-open ?i)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EventRef {
    /// The event's name.
    pub event: Name,
    /// The actual arguments.
    pub args: Vec<Term>,
    /// From `(` on.
    pub span: Span,
}

/// `:action-type (name events…)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActionSignature {
    /// The action type (`basic` or one of a library).
    pub action_type: Name,
    /// The events bound to the action type's event variables, in order.
    pub events: Vec<EventRef>,
    /// From `(` on.
    pub span: Span,
}

/// An observability condition.
#[derive(Clone, Debug, PartialEq)]
pub enum ObsCondition {
    /// `(agent Type)`
    Static {
        /// The agent term.
        agent: Term,
        /// The observability type.
        obs_type: Name,
        /// The position.
        span: Span,
    },
    /// `(agent (if cond T1 else-if cond T2 … else Tn))`
    IfThenElse {
        /// The agent term.
        agent: Term,
        /// The `if` and `else-if` branches, in order.
        branches: Vec<(Formula, Name)>,
        /// The `else` type, if any.
        otherwise: Option<Name>,
        /// The position.
        span: Span,
    },
    /// `(default Type)`: the type of every agent not otherwise mentioned.
    Default {
        /// The observability type.
        obs_type: Name,
        /// The position.
        span: Span,
    },
}

/// An action declaration.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDecl {
    /// The action name.
    pub name: Name,
    /// The parameters and their condition.
    pub params: ListComprehension,
    /// The action type and its events.
    pub signature: ActionSignature,
    /// The observability conditions, if given.
    pub obs_conditions: Option<List<ObsCondition>>,
    /// From `(` on.
    pub span: Span,
}

/// A domain.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Domain {
    /// The `(` that opens the definition (`None` only for a domain built by hand).
    pub span: Option<Span>,
    /// The domain name.
    pub name: Option<Name>,
    /// Declared requirements.
    pub requirements: Vec<Requirement>,
    /// `:action-type-libraries`.
    pub libraries: Vec<Name>,
    /// `:types`.
    pub types: Vec<TypeDecl>,
    /// `:constants`.
    pub constants: Vec<Typed>,
    /// `:predicates`.
    pub predicates: Vec<PredicateDecl>,
    /// `:event`s.
    pub events: Vec<EventDecl>,
    /// `:action`s.
    pub actions: Vec<ActionDecl>,
}

/// A pair of a relation: `(x y)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pair {
    /// Source node.
    pub from: Term,
    /// Target node.
    pub to: Term,
    /// The position.
    pub span: Span,
}

/// The relation of one agent (in an initial state) or one observability type (in an action
/// type).
#[derive(Clone, Debug, PartialEq)]
pub struct RelationDecl {
    /// The agent or observability type.
    pub owner: Name,
    /// The pairs.
    pub pairs: List<Pair>,
}

/// One condition an action type puts on an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventCondition {
    /// `:trivial-precondition`
    TrivialPrecondition,
    /// `:non-trivial-precondition`
    NonTrivialPrecondition,
    /// `:trivial-postconditions`
    TrivialPostconditions,
    /// `:non-trivial-postconditions`
    NonTrivialPostconditions,
    /// `:trivial-event`
    TrivialEvent,
    /// `:non-trivial-event`
    NonTrivialEvent,
    /// `:propositional-precondition`
    PropositionalPrecondition,
    /// `:propositional-postconditions`
    PropositionalPostconditions,
    /// `:propositional-event`
    PropositionalEvent,
}

impl EventCondition {
    /// Reads a condition keyword.
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        Some(match keyword {
            ":trivial-precondition" => EventCondition::TrivialPrecondition,
            ":non-trivial-precondition" => EventCondition::NonTrivialPrecondition,
            ":trivial-postconditions" => EventCondition::TrivialPostconditions,
            ":non-trivial-postconditions" => EventCondition::NonTrivialPostconditions,
            ":trivial-event" => EventCondition::TrivialEvent,
            ":non-trivial-event" => EventCondition::NonTrivialEvent,
            ":propositional-precondition" => EventCondition::PropositionalPrecondition,
            ":propositional-postconditions" => EventCondition::PropositionalPostconditions,
            ":propositional-event" => EventCondition::PropositionalEvent,
            _ => return None,
        })
    }
}

/// The conditions on one event variable of an action type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EventConditions {
    /// The event variable.
    pub event: Name,
    /// Its conditions, with their positions.
    pub conditions: Vec<(EventCondition, Span)>,
}

/// An action type of a library.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionTypeDecl {
    /// The action type name.
    pub name: Name,
    /// The event variables, in order.
    pub events: Vec<Name>,
    /// The observability types.
    pub obs_types: Vec<Name>,
    /// The relation of each observability type over the event variables.
    pub relations: Vec<RelationDecl>,
    /// The designated event variables.
    pub designated: Vec<Name>,
    /// The conditions on events.
    pub conditions: Vec<EventConditions>,
    /// From `(` on.
    pub span: Span,
}

/// An action-type library.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Library {
    /// The `(` that opens the definition (`None` only for a library built by hand).
    pub span: Option<Span>,
    /// The library name.
    pub name: Option<Name>,
    /// Declared requirements.
    pub requirements: Vec<Requirement>,
    /// The action types.
    pub action_types: Vec<ActionTypeDecl>,
}

/// An agent group declaration: `(name - type members)`.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentGroupDecl {
    /// The group name.
    pub name: Name,
    /// Its type (a subtype of `agent-group`), if given.
    pub ty: Option<Name>,
    /// The members.
    pub members: List<Vec<Term>>,
    /// From `(` on.
    pub span: Span,
}

/// The admissible shapes of a formula in a finitary S5 theory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TheoryShape {
    /// φ: true at the designated worlds.
    Propositional,
    /// `[C. All] φ`
    Common,
    /// `[C. All] [i] φ`
    CommonKnows(Term),
    /// `[C. All] [Kw. i] φ`
    CommonKnowsWhether(Term),
    /// `[C. All] <Kw. i> φ`
    CommonNotKnowsWhether(Term),
}

/// A formula of a finitary S5 theory, split into its shape and its propositional part.
#[derive(Clone, Debug, PartialEq)]
pub struct TheoryFormula {
    /// The shape.
    pub shape: TheoryShape,
    /// The propositional part φ.
    pub formula: Formula,
    /// The whole formula, as written (for messages).
    pub span: Span,
}

/// The label of a world: the atoms true in it.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldLabel {
    /// The world.
    pub world: Name,
    /// The true atoms.
    pub atoms: List<Atom>,
}

/// An explicit initial state.
#[derive(Clone, Debug, PartialEq)]
pub struct ExplicitState {
    /// `:worlds`.
    pub worlds: Vec<Name>,
    /// `:relations`, one per agent.
    pub relations: Vec<RelationDecl>,
    /// `:labels`.
    pub labels: Vec<WorldLabel>,
    /// `:designated`.
    pub designated: Vec<Name>,
    /// From `:worlds` on.
    pub span: Span,
}

/// The initial state of a problem.
#[derive(Clone, Debug, PartialEq)]
pub enum InitialState {
    /// Given world by world.
    Explicit(ExplicitState),
    /// Given by a finitary S5 theory.
    Theory(List<TheoryFormula>, Span),
}

/// A problem.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Problem {
    /// The `(` that opens the definition (`None` only for a problem built by hand).
    pub span: Option<Span>,
    /// The problem name.
    pub name: Option<Name>,
    /// The domain it belongs to.
    pub domain: Option<Name>,
    /// Declared requirements.
    pub requirements: Vec<Requirement>,
    /// `:objects`.
    pub objects: Vec<Typed>,
    /// `:agents`.
    pub agents: Vec<Typed>,
    /// `:agent-groups`.
    pub agent_groups: Vec<AgentGroupDecl>,
    /// `:facts-init`.
    pub facts: Vec<Atom>,
    /// `:init`.
    pub init: Option<InitialState>,
    /// `:goal`.
    pub goal: Option<Formula>,
}

/// Any EPDDL file.
#[derive(Clone, Debug, PartialEq)]
pub enum EpddlFile {
    /// `(define (domain …) …)`
    Domain(Box<Domain>),
    /// `(define (problem …) …)`
    Problem(Box<Problem>),
    /// `(define (action-type-library …) …)`
    Library(Box<Library>),
}
