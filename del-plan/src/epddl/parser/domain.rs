//! Parsing of domain sections: types, constants, predicates, events and actions.

use super::formulas::Declares;
use super::{PResult, Parser};
use crate::epddl::ast::{
    ActionDecl, ActionSignature, Domain, Effect, EventDecl, EventRef, ListComprehension,
    ObsCondition, PredicateDecl, TypeDecl, TypeRef,
};
use crate::epddl::diagnostics::DiagnosticKind;
use crate::epddl::lexer::{Token, TokenKind};

impl<'a> Parser<'a> {
    pub(crate) fn parse_domain_section(
        &mut self,
        keyword: Token<'a>,
        domain: &mut Domain,
    ) -> PResult<()> {
        match keyword.text {
            ":requirements" => {
                self.set_context(Some("requirements".into()));
                domain.requirements.extend(self.parse_requirements_body()?);
            }
            ":action-type-libraries" => {
                self.set_context(Some("action-type libraries".into()));
                domain
                    .libraries
                    .extend(self.parse_names_until_rparen("a library name")?);
            }
            ":types" => {
                self.set_context(Some("types declaration".into()));
                let list = self.parse_typed_list(Declares::Names)?;
                self.expect(TokenKind::RParen)?;
                for typed in list {
                    let parent = match typed.ty {
                        None => None,
                        Some(TypeRef::Named(n)) => Some(n),
                        Some(TypeRef::Either(_, span)) => {
                            return Err(self.error(
                                DiagnosticKind::BadTypeHierarchy,
                                span,
                                "a type's parent must be a single type, not `either`".into(),
                            ))
                        }
                    };
                    domain.types.push(TypeDecl {
                        name: typed.name,
                        parent,
                    });
                }
            }
            ":constants" => {
                self.set_context(Some("constants declaration".into()));
                domain
                    .constants
                    .extend(self.parse_typed_list(Declares::Names)?);
                self.expect(TokenKind::RParen)?;
            }
            ":predicates" => {
                self.set_context(Some("predicates declaration".into()));
                while !self.at(TokenKind::RParen) {
                    domain.predicates.push(self.parse_predicate_decl()?);
                }
                self.bump();
            }
            ":event" => domain.events.push(self.parse_event(keyword)?),
            ":action" => domain.actions.push(self.parse_action(keyword)?),
            _ => unreachable!("parse_section only passes domain section keywords"),
        }
        Ok(())
    }

    fn parse_predicate_decl(&mut self) -> PResult<PredicateDecl> {
        let open = self.expect(TokenKind::LParen)?.span;
        let is_fact = if self.at_keyword(":fact") {
            self.bump();
            true
        } else {
            false
        };
        let name = self.expect_name("a predicate name")?;
        let params = self.parse_typed_list(Declares::Variables)?;
        self.expect(TokenKind::RParen)?;
        Ok(PredicateDecl {
            name,
            params,
            is_fact,
            span: open,
        })
    }

    fn parse_event(&mut self, keyword: Token<'a>) -> PResult<EventDecl> {
        let name = self.expect_name("an event name")?;
        self.set_context(Some(format!("event `{}`", name.text)));
        let mut event = EventDecl {
            name,
            params: Vec::new(),
            precondition: None,
            effects: None,
            span: keyword.span,
        };
        while !self.at(TokenKind::RParen) {
            let t = self.peek();
            match (t.kind, t.text) {
                (TokenKind::Keyword, ":parameters") => {
                    self.bump();
                    self.expect(TokenKind::LParen)?;
                    event.params = self.parse_typed_list(Declares::Variables)?;
                    self.expect(TokenKind::RParen)?;
                }
                (TokenKind::Keyword, ":precondition") => {
                    self.bump();
                    event.precondition = Some(self.parse_formula()?);
                }
                (TokenKind::Keyword, ":effects") => {
                    self.bump();
                    self.expect(TokenKind::LParen)?;
                    if self.at(TokenKind::RParen) {
                        self.bump();
                    } else {
                        event.effects =
                            Some(self.parse_list_body(&mut |p: &mut Self| p.parse_effect_body())?);
                    }
                }
                _ => {
                    return Err(self.unexpected("`:parameters`, `:precondition`, `:effects` or `)`"))
                }
            }
        }
        self.bump();
        Ok(event)
    }

    /// The inside of one effect after its `(`.
    fn parse_effect_body(&mut self) -> PResult<Effect> {
        let open = self.tokens[self.pos - 1].span;
        if self.at_word("when") || self.at_word("iff") {
            let is_when = self.bump().text == "when";
            let condition = self.parse_formula()?;
            let literals = self.parse_list(&mut |p: &mut Self| {
                let open = p.tokens[p.pos - 1].span;
                p.parse_literal_body(open)
            })?;
            self.expect(TokenKind::RParen)?;
            Ok(if is_when {
                Effect::When(condition, literals, open)
            } else {
                Effect::Iff(condition, literals, open)
            })
        } else if self.at(TokenKind::Name) {
            Ok(Effect::Literal(self.parse_literal_body(open)?))
        } else {
            Err(self.unexpected("a literal, `when` or `iff`"))
        }
    }

    fn parse_action(&mut self, keyword: Token<'a>) -> PResult<ActionDecl> {
        let name = self.expect_name("an action name")?;
        self.set_context(Some(format!("action `{}`", name.text)));
        let mut params = None;
        let mut signature = None;
        let mut obs_conditions = None;
        while !self.at(TokenKind::RParen) {
            let t = self.peek();
            match (t.kind, t.text) {
                (TokenKind::Keyword, ":parameters") => {
                    self.bump();
                    self.expect(TokenKind::LParen)?;
                    params = Some(self.parse_list_comprehension()?);
                    self.expect(TokenKind::RParen)?;
                }
                (TokenKind::Keyword, ":action-type") => {
                    self.bump();
                    signature = Some(self.parse_action_signature()?);
                }
                (TokenKind::Keyword, ":observability-conditions") => {
                    self.bump();
                    obs_conditions =
                        Some(self.parse_list(&mut |p: &mut Self| p.parse_obs_condition_body())?);
                }
                _ => {
                    return Err(self.unexpected(
                        "`:parameters`, `:action-type`, `:observability-conditions` or `)`",
                    ))
                }
            }
        }
        let close = self.bump();
        let Some(signature) = signature else {
            return Err(self.error(
                DiagnosticKind::MissingSection,
                close.span,
                format!("action `{}` has no `:action-type`", name.text),
            ));
        };
        Ok(ActionDecl {
            params: params.unwrap_or(ListComprehension {
                params: Vec::new(),
                condition: None,
                span: name.span,
            }),
            name,
            signature,
            obs_conditions,
            span: keyword.span,
        })
    }

    fn parse_action_signature(&mut self) -> PResult<ActionSignature> {
        let open = self.expect(TokenKind::LParen)?.span;
        let action_type = self.expect_name("an action type name")?;
        let mut events = Vec::new();
        while !self.at(TokenKind::RParen) {
            let event_open = self.expect(TokenKind::LParen)?.span;
            let event = self.expect_name("an event name")?;
            let args = self.parse_terms()?;
            self.bump();
            events.push(EventRef {
                event,
                args,
                span: event_open,
            });
        }
        self.bump();
        if events.is_empty() {
            return Err(self.error(
                DiagnosticKind::UnexpectedToken,
                open,
                format!("action type `{}` is given no events", action_type.text),
            ));
        }
        Ok(ActionSignature {
            action_type,
            events,
            span: open,
        })
    }

    /// The inside of one observability condition after its `(`.
    fn parse_obs_condition_body(&mut self) -> PResult<ObsCondition> {
        let span = self.peek().span;
        if self.at_word("default") {
            self.bump();
            let obs_type = self.expect_name("an observability type")?;
            self.expect(TokenKind::RParen)?;
            return Ok(ObsCondition::Default { obs_type, span });
        }
        if self.at_word("if") || self.at_word("else") || self.at_word("else-if") {
            return Err(self.unexpected("an agent before the condition"));
        }
        let agent = self.parse_term()?;
        if self.at(TokenKind::Name) {
            let obs_type = self.expect_name("an observability type")?;
            self.expect(TokenKind::RParen)?;
            return Ok(ObsCondition::Static {
                agent,
                obs_type,
                span,
            });
        }
        self.expect(TokenKind::LParen)?;
        self.expect_word("if")?;
        let mut branches = vec![(
            self.parse_formula()?,
            self.expect_name("an observability type")?,
        )];
        while self.at_word("else-if") {
            self.bump();
            branches.push((
                self.parse_formula()?,
                self.expect_name("an observability type")?,
            ));
        }
        let otherwise = if self.at_word("else") {
            self.bump();
            Some(self.expect_name("an observability type")?)
        } else {
            None
        };
        self.expect(TokenKind::RParen)?;
        self.expect(TokenKind::RParen)?;
        Ok(ObsCondition::IfThenElse {
            agent,
            branches,
            otherwise,
            span,
        })
    }
}
