//! The error types of del-mu: opaque structs with a public, non-exhaustive kind.

use std::fmt;

/// What is wrong with the text handed to [`crate::parse()`].
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// A character that starts no token.
    #[error("unexpected character")]
    UnexpectedCharacter,
    /// A token where another was expected (the message says which).
    #[error("unexpected token")]
    UnexpectedToken,
    /// The text ended inside a formula.
    #[error("unexpected end of input")]
    UnexpectedEnd,
    /// A binder `mu`/`nu` not followed by a variable (an identifier starting in upper case).
    #[error("expected a fixed-point variable")]
    ExpectedVariable,
    /// A modality `K[..]` or `D[..]` without a proper agent list.
    #[error("expected an agent name")]
    ExpectedAgent,
    /// The formula is nested deeper than the parser accepts.
    #[error("formula nested too deeply")]
    TooDeep,
}

/// An error of the text syntax, with the 1-based line and column where it was found.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ParseError {
    kind: ParseErrorKind,
    line: usize,
    column: usize,
    found: String,
    expected: String,
}

impl ParseError {
    pub(crate) fn new(
        kind: ParseErrorKind,
        line: usize,
        column: usize,
        found: impl Into<String>,
        expected: impl Into<String>,
    ) -> Self {
        Self {
            kind,
            line,
            column,
            found: found.into(),
            expected: expected.into(),
        }
    }

    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &ParseErrorKind {
        &self.kind
    }

    /// The 1-based line of the offending token.
    #[must_use]
    pub fn line(&self) -> usize {
        self.line
    }

    /// The 1-based column (in characters) of the offending token.
    #[must_use]
    pub fn column(&self) -> usize {
        self.column
    }

    /// The offending text (empty at the end of input).
    #[must_use]
    pub fn found(&self) -> &str {
        &self.found
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.kind)?;
        if !self.found.is_empty() {
            write!(f, " `{}`", self.found)?;
        }
        if !self.expected.is_empty() {
            write!(f, ", expected {}", self.expected)?;
        }
        Ok(())
    }
}

impl std::error::Error for ParseError {}

/// What is wrong with a formula, its atoms or its model, found before evaluation starts.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MuErrorKind {
    /// A fixed-point variable occurs outside every binder of that name.
    #[error("free fixed-point variable")]
    FreeVariable,
    /// A fixed-point variable occurs under a negation (the fixed point would not be monotone).
    #[error("negated fixed-point variable")]
    NegatedVariable,
    /// A name is not an identifier of the right case (atoms start in lower case, variables in
    /// upper case).
    #[error("invalid name")]
    InvalidName,
    /// An atom the domain does not define.
    #[error("unknown atom")]
    UnknownAtom,
    /// An atom defined twice in a domain.
    #[error("duplicate atom")]
    DuplicateAtom,
    /// A layer whose width or height differs from the domain's grid.
    #[error("layer of the wrong size")]
    WrongLayerSize,
    /// A per-world atom, or the model, with another number of worlds than the domain.
    #[error("wrong number of worlds")]
    WorldCountMismatch,
    /// An agent the model's vocabulary does not have.
    #[error("unknown agent")]
    UnknownAgent,
    /// A group modality `D[]` naming no agent.
    #[error("empty group")]
    EmptyGroup,
    /// An epistemic modality or atom used without a model.
    #[error("no model")]
    NoModel,
    /// An epistemic atom's del-core formula could not be evaluated on the model.
    #[error("epistemic atom cannot be evaluated")]
    EpistemicAtom,
    /// A grid with no cell, or too many for 32-bit cell indices.
    #[error("unsupported grid size")]
    GridSize,
    /// The formula is nested deeper than the evaluators accept.
    #[error("formula nested too deeply")]
    TooDeep,
}

/// An error raised while checking or evaluating a formula.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct MuError {
    kind: MuErrorKind,
    culprit: String,
}

impl MuError {
    pub(crate) fn new(kind: MuErrorKind, culprit: impl Into<String>) -> Self {
        Self {
            kind,
            culprit: culprit.into(),
        }
    }

    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &MuErrorKind {
        &self.kind
    }

    /// The name (variable, atom, agent) or value the error is about.
    #[must_use]
    pub fn culprit(&self) -> &str {
        &self.culprit
    }
}

impl fmt::Display for MuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.kind, self.culprit)
    }
}

impl std::error::Error for MuError {}

/// Why a witness route or a verification failed.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ResultErrorKind {
    /// The cell is outside the grid, or the world outside the model.
    #[error("cell or world out of range")]
    OutOfRange,
    /// The cell is not in the region at that world.
    #[error("cell not in the region")]
    NotInRegion,
    /// The result is not of a least fixed point, so stages do not order a route.
    #[error("no least fixed point at the root")]
    NotLeastFixedPoint,
    /// A cell of stage s > 1 has no neighbour of stage s - 1 (the formula is not a
    /// reachability formula through grid moves).
    #[error("no neighbour of the previous stage")]
    NoDecreasingNeighbour,
    /// The region is not a fixed point of the body.
    #[error("region is not a fixed point")]
    NotFixedPoint,
    /// The stages do not agree with the region or the iteration count.
    #[error("stages inconsistent")]
    InconsistentStages,
    /// The result was computed for another grid, world count or formula.
    #[error("result does not belong to this formula and domain")]
    Mismatch,
}

/// An error of a result query ([`crate::MuResult::route`], [`crate::MuResult::verify`]).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ResultError {
    kind: ResultErrorKind,
    culprit: String,
}

impl ResultError {
    pub(crate) fn new(kind: ResultErrorKind, culprit: impl Into<String>) -> Self {
        Self {
            kind,
            culprit: culprit.into(),
        }
    }

    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &ResultErrorKind {
        &self.kind
    }

    /// The cell, world or value the error is about.
    #[must_use]
    pub fn culprit(&self) -> &str {
        &self.culprit
    }
}

impl fmt::Display for ResultError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.kind, self.culprit)
    }
}

impl std::error::Error for ResultError {}
