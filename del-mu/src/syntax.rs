//! The formula language: abstract syntax, a builder API, the printer, and the checks that
//! make a formula evaluable (bound variables, positive occurrences, well-formed names).

use crate::error::{MuError, MuErrorKind};
use std::fmt;

/// The deepest nesting the parser, the checker and the evaluators accept; deeper formulas
/// are rejected with a typed error instead of overflowing the stack.
pub const MAX_DEPTH: usize = 256;

/// A formula of the grid μ-calculus with epistemic modalities.
///
/// It is evaluated at every pair (cell, world) of a [`crate::Domain`]:
///
/// - `Atom(name)` reads a layer of the domain: the same layer in every world, one layer per
///   world, or an epistemic atom (a del-core formula, one bit per world, the same at every cell).
/// - `Diamond(φ)` (`<>φ`) holds at a cell if φ holds at some neighbour inside the grid, in the
///   same world; `Square(φ)` (`[]φ`) if φ holds at every neighbour inside the grid. The cell
///   itself is not its own neighbour. Neighbours are those of the evaluation's
///   [`crate::Connectivity`].
/// - `Knows(a, φ)` (`K[a] φ`) holds at (c, w) iff φ holds at (c, v) for every v with w R_a v;
///   `Distributed(G, φ)` (`D[a,b] φ`) the same through the intersection of the members'
///   relations.
/// - `Mu(Z, φ)` (`mu Z. φ`) and `Nu(Z, φ)` (`nu Z. φ`) are the least and greatest fixed points.
/// - `Not(φ)` is allowed over any subformula in which no variable bound outside it occurs
///   (a closed subformula, for instance an atom); a variable under a negation is rejected.
///
/// In the text syntax atoms start with a lower-case letter or `_`, variables with an
/// upper-case letter.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum MuFormula {
    /// ⊤.
    True,
    /// ⊥.
    False,
    /// A named layer of the domain.
    Atom(String),
    /// A fixed-point variable.
    Var(String),
    /// Negation (of a closed subformula).
    Not(Box<MuFormula>),
    /// Conjunction.
    And(Box<MuFormula>, Box<MuFormula>),
    /// Disjunction.
    Or(Box<MuFormula>, Box<MuFormula>),
    /// Some grid move leads to a cell satisfying the operand.
    Diamond(Box<MuFormula>),
    /// Every grid move leads to a cell satisfying the operand.
    Square(Box<MuFormula>),
    /// The least fixed point binding the variable.
    Mu(String, Box<MuFormula>),
    /// The greatest fixed point binding the variable.
    Nu(String, Box<MuFormula>),
    /// K_a φ, by agent name.
    Knows(String, Box<MuFormula>),
    /// D_G φ, by agent names (in the order given).
    Distributed(Vec<String>, Box<MuFormula>),
}

impl MuFormula {
    /// A named atom.
    #[must_use]
    pub fn atom(name: &str) -> Self {
        MuFormula::Atom(name.to_owned())
    }

    /// A fixed-point variable.
    #[must_use]
    pub fn var(name: &str) -> Self {
        MuFormula::Var(name.to_owned())
    }

    /// ¬φ.
    #[must_use]
    #[allow(clippy::should_implement_trait)]
    pub fn not(inner: MuFormula) -> Self {
        MuFormula::Not(Box::new(inner))
    }

    /// φ ∧ ψ.
    #[must_use]
    pub fn and(lhs: MuFormula, rhs: MuFormula) -> Self {
        MuFormula::And(Box::new(lhs), Box::new(rhs))
    }

    /// φ ∨ ψ.
    #[must_use]
    pub fn or(lhs: MuFormula, rhs: MuFormula) -> Self {
        MuFormula::Or(Box::new(lhs), Box::new(rhs))
    }

    /// The conjunction of all parts, left-nested (⊤ when there is none).
    #[must_use]
    pub fn and_all(parts: impl IntoIterator<Item = MuFormula>) -> Self {
        parts
            .into_iter()
            .reduce(Self::and)
            .unwrap_or(MuFormula::True)
    }

    /// The disjunction of all parts, left-nested (⊥ when there is none).
    #[must_use]
    pub fn or_all(parts: impl IntoIterator<Item = MuFormula>) -> Self {
        parts
            .into_iter()
            .reduce(Self::or)
            .unwrap_or(MuFormula::False)
    }

    /// ◇φ over grid moves.
    #[must_use]
    pub fn diamond(inner: MuFormula) -> Self {
        MuFormula::Diamond(Box::new(inner))
    }

    /// □φ over grid moves.
    #[must_use]
    pub fn square(inner: MuFormula) -> Self {
        MuFormula::Square(Box::new(inner))
    }

    /// μZ. φ.
    #[must_use]
    pub fn mu(var: &str, body: MuFormula) -> Self {
        MuFormula::Mu(var.to_owned(), Box::new(body))
    }

    /// νZ. φ.
    #[must_use]
    pub fn nu(var: &str, body: MuFormula) -> Self {
        MuFormula::Nu(var.to_owned(), Box::new(body))
    }

    /// K_a φ.
    #[must_use]
    pub fn knows(agent: &str, inner: MuFormula) -> Self {
        MuFormula::Knows(agent.to_owned(), Box::new(inner))
    }

    /// D_G φ.
    #[must_use]
    pub fn distributed<'a>(agents: impl IntoIterator<Item = &'a str>, inner: MuFormula) -> Self {
        MuFormula::Distributed(
            agents.into_iter().map(str::to_owned).collect(),
            Box::new(inner),
        )
    }

    /// The reachability formula of the report's Section 7, μZ. (target ∨ (safe ∧ ◇Z)).
    #[must_use]
    pub fn reach(target: MuFormula, safe: MuFormula) -> Self {
        Self::mu(
            "Z",
            Self::or(target, Self::and(safe, Self::diamond(Self::var("Z")))),
        )
    }

    /// The direct subformulas.
    #[must_use]
    pub fn children(&self) -> Vec<&MuFormula> {
        match self {
            MuFormula::True | MuFormula::False | MuFormula::Atom(_) | MuFormula::Var(_) => vec![],
            MuFormula::Not(f)
            | MuFormula::Diamond(f)
            | MuFormula::Square(f)
            | MuFormula::Mu(_, f)
            | MuFormula::Nu(_, f)
            | MuFormula::Knows(_, f)
            | MuFormula::Distributed(_, f) => vec![f],
            MuFormula::And(a, b) | MuFormula::Or(a, b) => vec![a, b],
        }
    }

    /// The number of nodes.
    #[must_use]
    pub fn size(&self) -> usize {
        let mut stack = vec![self];
        let mut count = 0;
        while let Some(f) = stack.pop() {
            count += 1;
            stack.extend(f.children());
        }
        count
    }

    /// The nesting depth (an atom has depth 1), computed without recursion so that any
    /// formula can be measured before it is rejected.
    #[must_use]
    pub fn depth(&self) -> usize {
        let mut stack = vec![(self, 1)];
        let mut deepest = 0;
        while let Some((f, d)) = stack.pop() {
            deepest = deepest.max(d);
            stack.extend(f.children().into_iter().map(|c| (c, d + 1)));
        }
        deepest
    }

    /// The variables that occur free, sorted and without repetition (none for a formula
    /// deeper than [`MAX_DEPTH`], which [`check`](Self::check) rejects).
    #[must_use]
    pub fn free_vars(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.depth() > MAX_DEPTH {
            return out;
        }
        collect_free(self, &mut Vec::new(), &mut out);
        out.sort();
        out.dedup();
        out
    }

    /// The atom names that occur, sorted and without repetition.
    #[must_use]
    pub fn atoms(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(f) = stack.pop() {
            if let MuFormula::Atom(name) = f {
                out.push(name.clone());
            }
            stack.extend(f.children());
        }
        out.sort();
        out.dedup();
        out
    }

    /// Whether the formula is a μ or ν at its root (then results report stages).
    #[must_use]
    pub fn is_fixed_point(&self) -> bool {
        matches!(self, MuFormula::Mu(..) | MuFormula::Nu(..))
    }

    /// Checks that the formula can be evaluated on any domain: it is at most [`MAX_DEPTH`]
    /// deep, has no free variable, no variable under a negation, and every name is an
    /// identifier of the right case.
    ///
    /// # Errors
    ///
    /// [`MuErrorKind::FreeVariable`], [`MuErrorKind::NegatedVariable`],
    /// [`MuErrorKind::InvalidName`], [`MuErrorKind::EmptyGroup`] or [`MuErrorKind::TooDeep`],
    /// naming the culprit.
    pub fn check(&self) -> Result<(), MuError> {
        if self.depth() > MAX_DEPTH {
            return Err(MuError::new(
                MuErrorKind::TooDeep,
                format!("depth > {MAX_DEPTH}"),
            ));
        }
        check_node(self, &mut Vec::new(), 0)
    }
}

fn collect_free(f: &MuFormula, bound: &mut Vec<String>, out: &mut Vec<String>) {
    match f {
        MuFormula::Var(z) if !bound.contains(z) => out.push(z.clone()),
        MuFormula::Mu(z, body) | MuFormula::Nu(z, body) => {
            bound.push(z.clone());
            collect_free(body, bound, out);
            bound.pop();
        }
        _ => {
            for c in f.children() {
                collect_free(c, bound, out);
            }
        }
    }
}

/// Whether `name` is an atom name: a lower-case letter or `_`, then letters, digits or `_`,
/// and no keyword.
#[must_use]
pub fn is_atom_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !matches!(name, "mu" | "nu" | "true" | "false")
}

/// Whether `name` is a variable name: an upper-case letter, then letters, digits or `_`.
#[must_use]
pub fn is_var_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_uppercase())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Whether `name` is an agent name: a letter or `_`, then letters, digits or `_`.
#[must_use]
pub fn is_agent_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// `bound` holds each enclosing binder's variable with the number of negations above it.
fn check_node(
    f: &MuFormula,
    bound: &mut Vec<(String, usize)>,
    negations: usize,
) -> Result<(), MuError> {
    let invalid = |what: &str, name: &str| {
        Err(MuError::new(
            MuErrorKind::InvalidName,
            format!("{what} `{name}`"),
        ))
    };
    match f {
        MuFormula::Atom(name) if !is_atom_name(name) => return invalid("atom", name),
        MuFormula::Var(z) => {
            if !is_var_name(z) {
                return invalid("variable", z);
            }
            match bound.iter().rev().find(|(name, _)| name == z) {
                None => return Err(MuError::new(MuErrorKind::FreeVariable, z.clone())),
                Some(&(_, at)) if at < negations => {
                    return Err(MuError::new(MuErrorKind::NegatedVariable, z.clone()))
                }
                Some(_) => {}
            }
        }
        MuFormula::Knows(a, _) if !is_agent_name(a) => return invalid("agent", a),
        MuFormula::Distributed(group, _) => {
            if group.is_empty() {
                return Err(MuError::new(MuErrorKind::EmptyGroup, "D[]"));
            }
            if let Some(a) = group.iter().find(|a| !is_agent_name(a)) {
                return invalid("agent", a);
            }
        }
        _ => {}
    }
    match f {
        MuFormula::Mu(z, body) | MuFormula::Nu(z, body) => {
            if !is_var_name(z) {
                return invalid("variable", z);
            }
            bound.push((z.clone(), negations));
            let r = check_node(body, bound, negations);
            bound.pop();
            r
        }
        MuFormula::Not(inner) => check_node(inner, bound, negations + 1),
        _ => f
            .children()
            .into_iter()
            .try_for_each(|c| check_node(c, bound, negations)),
    }
}

/// Binding strength in the printer: binders bind loosest, then `|`, `&`, prefix operators.
const PREC_BINDER: u8 = 0;
const PREC_OR: u8 = 1;
const PREC_AND: u8 = 2;
const PREC_PREFIX: u8 = 3;

fn write_prec(f: &MuFormula, out: &mut fmt::Formatter<'_>, context: u8) -> fmt::Result {
    let (own, open) = match f {
        MuFormula::Mu(..) | MuFormula::Nu(..) => (PREC_BINDER, context > PREC_BINDER),
        MuFormula::Or(..) => (PREC_OR, context > PREC_OR),
        MuFormula::And(..) => (PREC_AND, context > PREC_AND),
        _ => (PREC_PREFIX, false),
    };
    if open {
        out.write_str("(")?;
    }
    match f {
        MuFormula::True => out.write_str("true")?,
        MuFormula::False => out.write_str("false")?,
        MuFormula::Atom(name) | MuFormula::Var(name) => out.write_str(name)?,
        MuFormula::Not(g) => {
            out.write_str("!")?;
            write_prec(g, out, PREC_PREFIX)?;
        }
        // Both connectives associate to the left, so a right operand of the same kind keeps
        // its parentheses and the parser rebuilds the same tree.
        MuFormula::Or(a, b) => {
            write_prec(a, out, own)?;
            out.write_str(" | ")?;
            write_prec(b, out, own + 1)?;
        }
        MuFormula::And(a, b) => {
            write_prec(a, out, own)?;
            out.write_str(" & ")?;
            write_prec(b, out, own + 1)?;
        }
        MuFormula::Diamond(g) => {
            out.write_str("<>")?;
            write_prec(g, out, PREC_PREFIX)?;
        }
        MuFormula::Square(g) => {
            out.write_str("[]")?;
            write_prec(g, out, PREC_PREFIX)?;
        }
        MuFormula::Knows(a, g) => {
            write!(out, "K[{a}] ")?;
            write_prec(g, out, PREC_PREFIX)?;
        }
        MuFormula::Distributed(group, g) => {
            write!(out, "D[{}] ", group.join(","))?;
            write_prec(g, out, PREC_PREFIX)?;
        }
        MuFormula::Mu(z, g) | MuFormula::Nu(z, g) => {
            let word = if matches!(f, MuFormula::Mu(..)) {
                "mu"
            } else {
                "nu"
            };
            write!(out, "{word} {z}. ")?;
            write_prec(g, out, PREC_BINDER)?;
        }
    }
    if open {
        out.write_str(")")?;
    }
    Ok(())
}

impl fmt::Display for MuFormula {
    /// The text syntax of [`crate::parse()`], with the fewest parentheses that read back as the
    /// same tree.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_prec(self, f, PREC_BINDER)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use MuFormula as F;

    #[test]
    fn prints_with_minimal_parentheses() {
        let reach = F::reach(F::atom("dock"), F::atom("safe"));
        assert_eq!(reach.to_string(), "mu Z. dock | safe & <>Z");
        let f = F::and(F::mu("Y", F::var("Y")), F::or(F::atom("a"), F::atom("b")));
        assert_eq!(f.to_string(), "(mu Y. Y) & (a | b)");
        let f = F::or(F::atom("a"), F::or(F::atom("b"), F::atom("c")));
        assert_eq!(f.to_string(), "a | (b | c)");
        let f = F::knows("carrier", F::not(F::diamond(F::atom("x"))));
        assert_eq!(f.to_string(), "K[carrier] !<>x");
    }

    #[test]
    fn check_finds_free_and_negated_variables() {
        let free = F::mu("Z", F::or(F::var("Z"), F::var("Y")));
        assert_eq!(free.check().unwrap_err().kind(), &MuErrorKind::FreeVariable);
        assert_eq!(free.free_vars(), ["Y"]);
        let negated = F::mu("Z", F::not(F::var("Z")));
        assert_eq!(
            negated.check().unwrap_err().kind(),
            &MuErrorKind::NegatedVariable
        );
        let mut deep = F::var("Y");
        for _ in 0..100_000 {
            deep = F::diamond(deep);
        }
        assert_eq!(deep.depth(), 100_001);
        assert_eq!(deep.check().unwrap_err().kind(), &MuErrorKind::TooDeep);
        // Dropping a Box chain recurses; unwind it by hand.
        while let F::Diamond(inner) = deep {
            deep = *inner;
        }
        let closed_under_not = F::mu("Z", F::or(F::var("Z"), F::not(F::nu("Y", F::var("Y")))));
        assert!(closed_under_not.check().is_ok());
        assert_eq!(
            F::atom("Bad").check().unwrap_err().kind(),
            &MuErrorKind::InvalidName
        );
        assert_eq!(
            F::distributed([], F::True).check().unwrap_err().kind(),
            &MuErrorKind::EmptyGroup
        );
    }
}
