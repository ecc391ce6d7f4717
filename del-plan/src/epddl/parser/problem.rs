//! Parsing of problem sections: objects, agents, agent groups, facts, initial state and goal.

use super::formulas::{theory_formula, Declares};
use super::{PResult, Parser};
use crate::epddl::ast::{
    AgentGroupDecl, ExplicitState, InitialState, Pair, Problem, RelationDecl, WorldLabel,
};
use crate::epddl::diagnostics::DiagnosticKind;
use crate::epddl::lexer::{Token, TokenKind};

impl<'a> Parser<'a> {
    pub(crate) fn parse_problem_section(
        &mut self,
        keyword: Token<'a>,
        problem: &mut Problem,
    ) -> PResult<()> {
        match keyword.text {
            ":domain" => {
                self.set_context(Some("problem domain".into()));
                let name = self.expect_name("the domain name")?;
                self.expect(TokenKind::RParen)?;
                if let Some(previous) = &problem.domain {
                    let span = previous.span;
                    return Err(self.error(
                        DiagnosticKind::DuplicateDeclaration,
                        name.span,
                        format!(
                            "the problem's domain is already given at {}:{}",
                            span.line, span.col
                        ),
                    ));
                }
                problem.domain = Some(name);
            }
            ":requirements" => {
                self.set_context(Some("requirements".into()));
                problem.requirements.extend(self.parse_requirements_body()?);
            }
            ":objects" => {
                self.set_context(Some("objects declaration".into()));
                problem
                    .objects
                    .extend(self.parse_typed_list(Declares::Names)?);
                self.expect(TokenKind::RParen)?;
            }
            ":agents" => {
                self.set_context(Some("agents declaration".into()));
                problem
                    .agents
                    .extend(self.parse_typed_list(Declares::Names)?);
                self.expect(TokenKind::RParen)?;
            }
            ":agent-groups" => {
                self.set_context(Some("agent groups declaration".into()));
                while !self.at(TokenKind::RParen) {
                    let open = self.expect(TokenKind::LParen)?.span;
                    let name = self.expect_name("an agent group name")?;
                    let ty = if self.at(TokenKind::Dash) {
                        self.bump();
                        Some(self.expect_name("an agent group type")?)
                    } else {
                        None
                    };
                    let members =
                        self.parse_list(&mut |p: &mut Self| p.parse_agent_terms_body())?;
                    self.expect(TokenKind::RParen)?;
                    problem.agent_groups.push(AgentGroupDecl {
                        name,
                        ty,
                        members,
                        span: open,
                    });
                }
                self.bump();
            }
            ":facts-init" => {
                self.set_context(Some("facts initialisation".into()));
                while !self.at(TokenKind::RParen) {
                    problem.facts.push(self.parse_atom()?);
                }
                self.bump();
            }
            ":init" => {
                self.set_context(Some("initial state".into()));
                let init = self.parse_init(keyword)?;
                if problem.init.is_some() {
                    return Err(self.error(
                        DiagnosticKind::DuplicateDeclaration,
                        keyword.span,
                        "the initial state is declared twice".into(),
                    ));
                }
                problem.init = Some(init);
            }
            ":goal" => {
                self.set_context(Some("goal".into()));
                let goal = self.parse_formula()?;
                self.expect(TokenKind::RParen)?;
                if problem.goal.is_some() {
                    return Err(self.error(
                        DiagnosticKind::DuplicateDeclaration,
                        keyword.span,
                        "the goal is declared twice".into(),
                    ));
                }
                problem.goal = Some(goal);
            }
            _ => unreachable!("parse_section only passes problem section keywords"),
        }
        Ok(())
    }

    fn parse_init(&mut self, keyword: Token<'a>) -> PResult<InitialState> {
        if self.at_keyword(":worlds") {
            return self.parse_explicit_state().map(InitialState::Explicit);
        }
        if !self.at(TokenKind::LParen) {
            return Err(self.unexpected("`:worlds` or a finitary S5 theory"));
        }
        let theory = self.parse_list(&mut |p: &mut Self| {
            let open = p.tokens[p.pos - 1].span;
            p.parse_formula_body(open).map(theory_formula)
        })?;
        self.expect(TokenKind::RParen)?;
        Ok(InitialState::Theory(theory, keyword.span))
    }

    fn parse_explicit_state(&mut self) -> PResult<ExplicitState> {
        let span = self.expect_keyword(":worlds")?.span;
        self.expect(TokenKind::LParen)?;
        let worlds = self.parse_names_until_rparen("a world name")?;
        self.expect_keyword(":relations")?;
        self.expect(TokenKind::LParen)?;
        let relations = self.parse_relations_body(Declares::Names)?;
        self.expect_keyword(":labels")?;
        self.expect(TokenKind::LParen)?;
        let mut labels = Vec::new();
        while !self.at(TokenKind::RParen) {
            let world = self.expect_name("a world name")?;
            let atoms = self.parse_list(&mut |p: &mut Self| {
                let open = p.tokens[p.pos - 1].span;
                p.parse_atom_body(open)
            })?;
            labels.push(WorldLabel { world, atoms });
        }
        self.bump();
        self.expect_keyword(":designated")?;
        self.expect(TokenKind::LParen)?;
        let designated = self.parse_names_until_rparen("a world name")?;
        self.expect(TokenKind::RParen)?;
        Ok(ExplicitState {
            worlds,
            relations,
            labels,
            designated,
            span,
        })
    }

    /// `owner list owner list … )` where each list holds pairs `(x y)`; `nodes` says whether
    /// the pairs' ends may be names (worlds) or only variables (event variables).
    pub(crate) fn parse_relations_body(&mut self, nodes: Declares) -> PResult<Vec<RelationDecl>> {
        let mut relations = Vec::new();
        while !self.at(TokenKind::RParen) {
            let owner = self.expect_name(match nodes {
                Declares::Names => "an agent name",
                Declares::Variables => "an observability type",
            })?;
            let pairs = self.parse_list(&mut |p: &mut Self| {
                let span = p.tokens[p.pos - 1].span;
                let from = p.parse_term()?;
                let to = p.parse_term()?;
                p.expect(TokenKind::RParen)?;
                Ok(Pair { from, to, span })
            })?;
            relations.push(RelationDecl { owner, pairs });
        }
        self.bump();
        Ok(relations)
    }
}
