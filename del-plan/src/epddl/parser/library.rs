//! Parsing of action-type library sections.

use super::formulas::Declares;
use super::{PResult, Parser};
use crate::epddl::ast::{ActionTypeDecl, EventCondition, EventConditions, Library};
use crate::epddl::diagnostics::DiagnosticKind;
use crate::epddl::lexer::{Token, TokenKind};

impl<'a> Parser<'a> {
    pub(crate) fn parse_library_section(
        &mut self,
        keyword: Token<'a>,
        library: &mut Library,
    ) -> PResult<()> {
        match keyword.text {
            ":requirements" => {
                self.set_context(Some("requirements".into()));
                library.requirements.extend(self.parse_requirements_body()?);
            }
            ":action-type" => library.action_types.push(self.parse_action_type(keyword)?),
            _ => unreachable!("parse_section only passes library section keywords"),
        }
        Ok(())
    }

    fn parse_action_type(&mut self, keyword: Token<'a>) -> PResult<ActionTypeDecl> {
        let name = self.expect_name("an action type name")?;
        self.set_context(Some(format!("action type `{}`", name.text)));
        self.expect_keyword(":events")?;
        self.expect(TokenKind::LParen)?;
        let events = self.parse_variables_until_rparen("an event variable")?;
        self.expect_keyword(":observability-types")?;
        self.expect(TokenKind::LParen)?;
        let obs_types = self.parse_names_until_rparen("an observability type")?;
        self.expect_keyword(":relations")?;
        self.expect(TokenKind::LParen)?;
        let relations = self.parse_relations_body(Declares::Variables)?;
        self.expect_keyword(":designated")?;
        self.expect(TokenKind::LParen)?;
        let designated = self.parse_variables_until_rparen("an event variable")?;
        let mut conditions = Vec::new();
        if self.at_keyword(":conditions") {
            self.bump();
            self.expect(TokenKind::LParen)?;
            while !self.at(TokenKind::RParen) {
                let event = self.expect_variable("an event variable")?;
                self.expect(TokenKind::LParen)?;
                let mut list = Vec::new();
                while !self.at(TokenKind::RParen) {
                    let t = self.peek();
                    let condition = (t.kind == TokenKind::Keyword)
                        .then(|| EventCondition::from_keyword(t.text))
                        .flatten();
                    let Some(condition) = condition else {
                        return Err(
                            self.unexpected("an event condition such as `:trivial-postconditions`")
                        );
                    };
                    self.bump();
                    list.push((condition, t.span));
                }
                self.bump();
                if list.is_empty() {
                    return Err(self.error(
                        DiagnosticKind::UnexpectedToken,
                        event.span,
                        format!(
                            "event `{}` is given an empty list of conditions",
                            event.text
                        ),
                    ));
                }
                conditions.push(EventConditions {
                    event,
                    conditions: list,
                });
            }
            self.bump();
        }
        self.expect(TokenKind::RParen)?;
        Ok(ActionTypeDecl {
            name,
            events,
            obs_types,
            relations,
            designated,
            conditions,
            span: keyword.span,
        })
    }
}
