//! Parsing of the pieces shared by every file kind: typed lists, list comprehensions, EPDDL
//! lists (`:and`, `:forall`), atoms, literals, modalities and formulas.

use super::{PResult, Parser};
use crate::epddl::ast::{
    Atom, Formula, FormulaKind, List, ListComprehension, Literal, ModalOperator, Modality,
    ModalityIndex, Term, TheoryFormula, TheoryShape, TypeRef, Typed,
};
use crate::epddl::diagnostics::DiagnosticKind;
use crate::epddl::lexer::TokenKind;

/// What a typed list declares: variables (`?x`) or names (`b1`).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Declares {
    Variables,
    Names,
}

impl<'a> Parser<'a> {
    /// A typed list up to (not including) `)` or `|`: `a b - t c - (either u v) d`.
    ///
    /// Elements after the last type annotation get `ty: None`.
    pub(crate) fn parse_typed_list(&mut self, declares: Declares) -> PResult<Vec<Typed>> {
        let mut items: Vec<Typed> = Vec::new();
        let mut untyped_from = 0;
        loop {
            match self.peek().kind {
                TokenKind::RParen | TokenKind::Bar => return Ok(items),
                TokenKind::Dash => {
                    let dash = self.bump();
                    if untyped_from == items.len() {
                        return Err(self.error(
                            DiagnosticKind::UnexpectedToken,
                            dash.span,
                            "a type annotation `-` must follow the names it types".to_string(),
                        ));
                    }
                    let ty = self.parse_type()?;
                    for item in &mut items[untyped_from..] {
                        item.ty = Some(ty.clone());
                    }
                    untyped_from = items.len();
                }
                TokenKind::Variable if declares == Declares::Variables => {
                    items.push(Typed {
                        name: Self::name_of(self.bump()),
                        ty: None,
                    });
                }
                TokenKind::Name if declares == Declares::Names => {
                    items.push(Typed {
                        name: Self::name_of(self.bump()),
                        ty: None,
                    });
                }
                _ => {
                    return Err(self.unexpected(match declares {
                        Declares::Variables => "a variable, `-` or `)`",
                        Declares::Names => "a name, `-` or `)`",
                    }))
                }
            }
        }
    }

    /// A type: `name` or `(either name…)`.
    pub(crate) fn parse_type(&mut self) -> PResult<TypeRef> {
        if self.at(TokenKind::LParen) {
            let open = self.bump();
            self.expect_word("either")?;
            let names = self.parse_names_until_rparen("a type name")?;
            if names.is_empty() {
                return Err(self.error(
                    DiagnosticKind::UnexpectedToken,
                    open.span,
                    "`either` needs at least one type".to_string(),
                ));
            }
            Ok(TypeRef::Either(names, open.span))
        } else {
            Ok(TypeRef::Named(self.expect_name("a type name")?))
        }
    }

    /// `params [| condition]` up to (not including) `)`.
    pub(crate) fn parse_list_comprehension(&mut self) -> PResult<ListComprehension> {
        let span = self.peek().span;
        let params = self.parse_typed_list(Declares::Variables)?;
        let condition = if self.at(TokenKind::Bar) {
            self.bump();
            Some(Box::new(self.parse_formula()?))
        } else {
            None
        };
        Ok(ListComprehension {
            params,
            condition,
            span,
        })
    }

    /// `( list-body )`: a list in EPDDL list syntax; `element` parses one element's inside
    /// (after its `(`, up to and including its `)`).
    pub(crate) fn parse_list<T>(
        &mut self,
        element: &mut impl FnMut(&mut Self) -> PResult<T>,
    ) -> PResult<List<T>> {
        self.expect(TokenKind::LParen)?;
        self.parse_list_body(element)
    }

    /// The inside of a list whose `(` was consumed, up to and including its `)`.
    pub(crate) fn parse_list_body<T>(
        &mut self,
        element: &mut impl FnMut(&mut Self) -> PResult<T>,
    ) -> PResult<List<T>> {
        self.nested(|p| p.parse_list_body_unguarded(element))
    }

    fn parse_list_body_unguarded<T>(
        &mut self,
        element: &mut impl FnMut(&mut Self) -> PResult<T>,
    ) -> PResult<List<T>> {
        if self.at_keyword(":and") {
            let span = self.bump().span;
            let mut lists = Vec::new();
            while !self.at(TokenKind::RParen) {
                lists.push(self.parse_list(element)?);
            }
            self.bump();
            Ok(List::And(lists, span))
        } else if self.at_keyword(":forall") {
            let span = self.bump().span;
            self.expect(TokenKind::LParen)?;
            let params = self.parse_list_comprehension()?;
            self.expect(TokenKind::RParen)?;
            let list = self.parse_list(element)?;
            self.expect(TokenKind::RParen)?;
            Ok(List::Forall(params, Box::new(list), span))
        } else {
            element(self).map(List::Single)
        }
    }

    /// The inside of an atom after its `(`: `name terms… )`.
    pub(crate) fn parse_atom_body(&mut self, open: crate::epddl::source::Span) -> PResult<Atom> {
        let predicate = self.expect_name("a predicate name")?;
        let args = self.parse_terms()?;
        let close = self.bump();
        Ok(Atom {
            predicate,
            args,
            span: open.to(close.span),
        })
    }

    /// `(p t…)`.
    pub(crate) fn parse_atom(&mut self) -> PResult<Atom> {
        let open = self.expect(TokenKind::LParen)?.span;
        self.parse_atom_body(open)
    }

    /// The inside of a literal after its `(`: `p t… )` or `not (p t…) )`.
    pub(crate) fn parse_literal_body(
        &mut self,
        open: crate::epddl::source::Span,
    ) -> PResult<Literal> {
        if self.at_word("not") {
            self.bump();
            let atom = self.parse_atom()?;
            self.expect(TokenKind::RParen)?;
            Ok(Literal {
                positive: false,
                atom,
                span: open,
            })
        } else {
            let atom = self.parse_atom_body(open)?;
            Ok(Literal {
                positive: true,
                atom,
                span: open,
            })
        }
    }

    /// A parenthesised formula.
    pub(crate) fn parse_formula(&mut self) -> PResult<Formula> {
        if !self.at(TokenKind::LParen) {
            return Err(self.unexpected("`(` opening a formula"));
        }
        let open = self.bump().span;
        self.parse_formula_body(open)
    }

    /// The inside of a formula after its `(`, up to and including its `)`.
    pub(crate) fn parse_formula_body(
        &mut self,
        open: crate::epddl::source::Span,
    ) -> PResult<Formula> {
        self.nested(|p| p.parse_formula_body_unguarded(open))
    }

    fn parse_formula_body_unguarded(
        &mut self,
        open: crate::epddl::source::Span,
    ) -> PResult<Formula> {
        let t = self.peek();
        let kind = match (t.kind, t.text) {
            (TokenKind::Name, "true") => {
                self.bump();
                FormulaKind::True
            }
            (TokenKind::Name, "false") => {
                self.bump();
                FormulaKind::False
            }
            (TokenKind::Name, "not") => {
                self.bump();
                FormulaKind::Not(Box::new(self.parse_formula()?))
            }
            (TokenKind::Name, "and") | (TokenKind::Name, "or") => {
                self.bump();
                let mut parts = Vec::new();
                while !self.at(TokenKind::RParen) {
                    parts.push(self.parse_formula()?);
                }
                if parts.is_empty() {
                    return Err(self.unexpected(&format!("a formula inside `{}`", t.text)));
                }
                if t.text == "and" {
                    FormulaKind::And(parts)
                } else {
                    FormulaKind::Or(parts)
                }
            }
            (TokenKind::Name, "imply") => {
                self.bump();
                let premise = self.parse_formula()?;
                let conclusion = self.parse_formula()?;
                FormulaKind::Imply(Box::new(premise), Box::new(conclusion))
            }
            (TokenKind::Name, "forall") | (TokenKind::Name, "exists") => {
                self.bump();
                self.expect(TokenKind::LParen)?;
                let params = self.parse_list_comprehension()?;
                self.expect(TokenKind::RParen)?;
                let body = Box::new(self.parse_formula()?);
                if t.text == "forall" {
                    FormulaKind::Forall(params, body)
                } else {
                    FormulaKind::Exists(params, body)
                }
            }
            (TokenKind::Eq, _) | (TokenKind::Neq, _) => {
                self.bump();
                let left = self.parse_term()?;
                let right = self.parse_term()?;
                if t.kind == TokenKind::Eq {
                    FormulaKind::Eq(left, right)
                } else {
                    FormulaKind::Neq(left, right)
                }
            }
            (TokenKind::LBracket, _) | (TokenKind::LAngle, _) => {
                let is_box = t.kind == TokenKind::LBracket;
                let modality = self.parse_modality()?;
                let body = Box::new(self.parse_formula()?);
                if is_box {
                    FormulaKind::Box(modality, body)
                } else {
                    FormulaKind::Diamond(modality, body)
                }
            }
            (TokenKind::Name, _) => {
                let atom = self.parse_atom_body(open)?;
                return Ok(Formula {
                    span: atom.span,
                    kind: FormulaKind::Atom(atom),
                });
            }
            _ => return Err(self.unexpected("a formula")),
        };
        let close = self.expect(TokenKind::RParen)?;
        Ok(Formula {
            kind,
            span: open.to(close.span),
        })
    }

    /// `[m]` or `<m>`, from the opening bracket through the closing one.
    fn parse_modality(&mut self) -> PResult<Modality> {
        let open = self.bump();
        let closing = if open.kind == TokenKind::LBracket {
            TokenKind::RBracket
        } else {
            TokenKind::RAngle
        };
        let operator = if self.at(TokenKind::ModalName) {
            let name = self.bump();
            match name.text {
                "Kw." => ModalOperator::KnowsWhether,
                "C." => ModalOperator::Common,
                "D." => ModalOperator::Distributed,
                other => {
                    return Err(self.error(
                        DiagnosticKind::UnknownModality,
                        name.span,
                        format!("unknown modality `{other}`: expected `Kw.`, `C.` or `D.`"),
                    ))
                }
            }
        } else {
            ModalOperator::Knows
        };
        let index = match self.peek().kind {
            TokenKind::Name if self.peek().text == "All" => ModalityIndex::All(self.bump().span),
            TokenKind::Name | TokenKind::Variable => ModalityIndex::Term(self.parse_term()?),
            TokenKind::LParen => {
                let span = self.peek().span;
                let group = self.parse_list(&mut |p: &mut Self| p.parse_agent_terms_body())?;
                ModalityIndex::Group(group, span)
            }
            _ => return Err(self.unexpected("an agent, a group of agents or `All`")),
        };
        self.expect(closing)?;
        Ok(Modality {
            operator,
            index,
            span: open.span,
        })
    }

    /// One or more agent terms up to and including `)`.
    pub(crate) fn parse_agent_terms_body(&mut self) -> PResult<Vec<Term>> {
        let terms = self.parse_terms()?;
        if terms.is_empty() {
            return Err(self.unexpected("an agent"));
        }
        self.bump();
        Ok(terms)
    }
}

/// Splits a formula of an initial finitary S5 theory into its shape and propositional part.
///
/// The shapes are φ, `[C. All] φ`, `[C. All] [i] φ`, `[C. All] [Kw. i] φ` and
/// `[C. All] <Kw. i> φ`; whether φ is really propositional is checked by the type checker.
pub(crate) fn theory_formula(formula: Formula) -> TheoryFormula {
    let span = formula.span;
    let FormulaKind::Box(
        Modality {
            operator: ModalOperator::Common,
            index: ModalityIndex::All(_),
            ..
        },
        inner,
    ) = formula.kind
    else {
        return TheoryFormula {
            shape: TheoryShape::Propositional,
            formula,
            span,
        };
    };
    let inner = *inner;
    let agent_modality = |m: &Modality| match &m.index {
        ModalityIndex::Term(t) => Some(t.clone()),
        _ => None,
    };
    let (shape, body) = match inner.kind {
        FormulaKind::Box(ref m, ref body) if m.operator == ModalOperator::Knows => {
            match agent_modality(m) {
                Some(t) => (TheoryShape::CommonKnows(t), (**body).clone()),
                None => (TheoryShape::Common, inner),
            }
        }
        FormulaKind::Box(ref m, ref body) if m.operator == ModalOperator::KnowsWhether => {
            match agent_modality(m) {
                Some(t) => (TheoryShape::CommonKnowsWhether(t), (**body).clone()),
                None => (TheoryShape::Common, inner),
            }
        }
        FormulaKind::Diamond(ref m, ref body) if m.operator == ModalOperator::KnowsWhether => {
            match agent_modality(m) {
                Some(t) => (TheoryShape::CommonNotKnowsWhether(t), (**body).clone()),
                None => (TheoryShape::Common, inner),
            }
        }
        _ => (TheoryShape::Common, inner),
    };
    TheoryFormula {
        shape,
        formula: body,
        span,
    }
}
