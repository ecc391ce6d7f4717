//! The error-tolerant recursive-descent EPDDL parser.
//!
//! Each top-level section (`(:types …)`, `(:event …)`, `(:init …)`, …) is parsed on its own;
//! after an error the parser skips to the next `(` that opens a top-level section of the file,
//! so one run reports one error per broken section instead of stopping at the first.

mod domain;
mod formulas;
mod library;
mod problem;

use super::ast::{Domain, EpddlFile, Library, Name, Problem, Term};
use super::diagnostics::{Diagnostic, DiagnosticKind};
use super::lexer::{tokenize, Token, TokenKind};
use super::source::{FileId, SourceMap, Span};

/// Marks that parsing of the current section stopped; the diagnostic is already recorded.
#[derive(Debug)]
pub(crate) struct Stop;

pub(crate) type PResult<T> = Result<T, Stop>;

/// Which kind of file a `(define (… name) …)` header announces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FileKind {
    Domain,
    Problem,
    Library,
}

impl FileKind {
    fn header_word(self) -> &'static str {
        match self {
            FileKind::Domain => "domain",
            FileKind::Problem => "problem",
            FileKind::Library => "action-type-library",
        }
    }

    fn sections(self) -> &'static [&'static str] {
        match self {
            FileKind::Domain => &[
                ":requirements",
                ":action-type-libraries",
                ":types",
                ":constants",
                ":predicates",
                ":event",
                ":action",
            ],
            FileKind::Problem => &[
                ":domain",
                ":requirements",
                ":objects",
                ":agents",
                ":agent-groups",
                ":facts-init",
                ":init",
                ":goal",
            ],
            FileKind::Library => &[":requirements", ":action-type"],
        }
    }
}

/// How deeply formulas and lists may nest. Deeper input is rejected with
/// [`DiagnosticKind::NestingTooDeep`] instead of risking a stack overflow in the recursive
/// parser and checker.
pub const MAX_NESTING: usize = 200;

pub(crate) struct Parser<'a> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    /// Current nesting of formulas and lists.
    depth: usize,
    diagnostics: Vec<Diagnostic>,
    /// The declaration being parsed, for messages: "event `e-open`".
    context: Option<String>,
}

impl<'a> Parser<'a> {
    fn new(file: FileId, text: &'a str) -> Self {
        let (tokens, diagnostics) = tokenize(file, text);
        Parser {
            tokens,
            pos: 0,
            depth: 0,
            diagnostics,
            context: None,
        }
    }

    /// Runs `f` one nesting level deeper, refusing to go beyond [`MAX_NESTING`].
    pub(crate) fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> PResult<T>) -> PResult<T> {
        if self.depth >= MAX_NESTING {
            let span = self.peek().span;
            return Err(self.error(
                DiagnosticKind::NestingTooDeep,
                span,
                format!("formulas or lists nested more than {MAX_NESTING} deep"),
            ));
        }
        self.depth += 1;
        let result = f(self);
        self.depth -= 1;
        result
    }

    pub(crate) fn peek(&self) -> Token<'a> {
        self.tokens[self.pos]
    }

    pub(crate) fn peek_nth(&self, n: usize) -> Token<'a> {
        self.tokens[(self.pos + n).min(self.tokens.len() - 1)]
    }

    pub(crate) fn bump(&mut self) -> Token<'a> {
        let token = self.tokens[self.pos];
        if token.kind != TokenKind::Eof {
            self.pos += 1;
        }
        token
    }

    pub(crate) fn at(&self, kind: TokenKind) -> bool {
        self.peek().kind == kind
    }

    pub(crate) fn at_word(&self, word: &str) -> bool {
        let t = self.peek();
        t.kind == TokenKind::Name && t.text == word
    }

    pub(crate) fn at_keyword(&self, keyword: &str) -> bool {
        let t = self.peek();
        t.kind == TokenKind::Keyword && t.text == keyword
    }

    /// Sets the declaration named in messages, returning the previous one.
    pub(crate) fn set_context(&mut self, context: Option<String>) -> Option<String> {
        std::mem::replace(&mut self.context, context)
    }

    pub(crate) fn error(&mut self, kind: DiagnosticKind, span: Span, message: String) -> Stop {
        let diagnostic = Diagnostic::error(kind, span, message).with_context(self.context.clone());
        self.diagnostics.push(diagnostic);
        Stop
    }

    /// Reports that the next token is not what `expected` describes.
    pub(crate) fn unexpected(&mut self, expected: &str) -> Stop {
        let token = self.peek();
        if token.kind == TokenKind::Eof {
            self.error(
                DiagnosticKind::UnexpectedEof,
                token.span,
                format!("unexpected end of file: expected {expected}"),
            )
        } else {
            self.error(
                DiagnosticKind::UnexpectedToken,
                token.span,
                format!("expected {expected}, found `{}`", token.text),
            )
        }
    }

    pub(crate) fn expect(&mut self, kind: TokenKind) -> PResult<Token<'a>> {
        if self.at(kind) {
            Ok(self.bump())
        } else {
            Err(self.unexpected(kind.describe()))
        }
    }

    pub(crate) fn expect_word(&mut self, word: &str) -> PResult<Token<'a>> {
        if self.at_word(word) {
            Ok(self.bump())
        } else {
            Err(self.unexpected(&format!("`{word}`")))
        }
    }

    pub(crate) fn expect_keyword(&mut self, keyword: &str) -> PResult<Token<'a>> {
        if self.at_keyword(keyword) {
            Ok(self.bump())
        } else {
            Err(self.unexpected(&format!("`{keyword}`")))
        }
    }

    pub(crate) fn name_of(token: Token<'_>) -> Name {
        Name {
            text: token.text.to_string(),
            span: token.span,
        }
    }

    /// A name (identifier); `what` says what it names, for the message.
    pub(crate) fn expect_name(&mut self, what: &str) -> PResult<Name> {
        if self.at(TokenKind::Name) {
            Ok(Self::name_of(self.bump()))
        } else {
            Err(self.unexpected(what))
        }
    }

    pub(crate) fn expect_variable(&mut self, what: &str) -> PResult<Name> {
        if self.at(TokenKind::Variable) {
            Ok(Self::name_of(self.bump()))
        } else {
            Err(self.unexpected(what))
        }
    }

    /// A term: an entity name or a variable.
    pub(crate) fn parse_term(&mut self) -> PResult<Term> {
        match self.peek().kind {
            TokenKind::Name => Ok(Term::Entity(Self::name_of(self.bump()))),
            TokenKind::Variable => Ok(Term::Variable(Self::name_of(self.bump()))),
            _ => Err(self.unexpected("a name or a variable")),
        }
    }

    /// Terms up to (not including) the next `)`.
    pub(crate) fn parse_terms(&mut self) -> PResult<Vec<Term>> {
        let mut terms = Vec::new();
        while !self.at(TokenKind::RParen) {
            terms.push(self.parse_term()?);
        }
        Ok(terms)
    }

    /// Names up to and including the closing `)` of a list whose `(` was consumed.
    pub(crate) fn parse_names_until_rparen(&mut self, what: &str) -> PResult<Vec<Name>> {
        let mut names = Vec::new();
        while !self.at(TokenKind::RParen) {
            names.push(self.expect_name(what)?);
        }
        self.bump();
        Ok(names)
    }

    /// Variables up to and including the closing `)`.
    pub(crate) fn parse_variables_until_rparen(&mut self, what: &str) -> PResult<Vec<Name>> {
        let mut names = Vec::new();
        while !self.at(TokenKind::RParen) {
            names.push(self.expect_variable(what)?);
        }
        self.bump();
        Ok(names)
    }

    /// Requirement keywords up to and including `)`.
    pub(crate) fn parse_requirements_body(&mut self) -> PResult<Vec<Name>> {
        let mut requirements = Vec::new();
        while !self.at(TokenKind::RParen) {
            if !self.at(TokenKind::Keyword) {
                return Err(self.unexpected("a requirement such as `:typing`"));
            }
            requirements.push(Self::name_of(self.bump()));
        }
        self.bump();
        Ok(requirements)
    }

    /// Skips to the next `(` that opens one of `sections` (or to the end of the file).
    fn recover(&mut self, sections: &[&str], section_start: usize) {
        if self.pos == section_start {
            self.bump();
        }
        loop {
            let t = self.peek();
            if t.kind == TokenKind::Eof {
                return;
            }
            let next = self.peek_nth(1);
            if t.kind == TokenKind::LParen
                && next.kind == TokenKind::Keyword
                && sections.contains(&next.text)
            {
                return;
            }
            self.bump();
        }
    }

    /// Parses `(define (<kind> name) sections…)`, calling `section` with the section keyword
    /// after each `(`; returns the name, or `None` if even the header is broken.
    fn parse_define(
        &mut self,
        kind: FileKind,
        mut section: impl FnMut(&mut Self, Token<'a>) -> PResult<()>,
    ) -> Option<Name> {
        let name = self.parse_header(kind).ok()?;
        let sections = kind.sections();
        loop {
            if self.at(TokenKind::RParen) {
                self.bump();
                break;
            }
            if self.at(TokenKind::Eof) {
                self.unexpected("`)` closing `define`");
                return Some(name);
            }
            let start = self.pos;
            let outcome = self.parse_section(kind, &mut section);
            self.context = None;
            self.depth = 0;
            if outcome.is_err() {
                self.recover(sections, start);
                if self.at(TokenKind::Eof) {
                    return Some(name);
                }
            }
        }
        let t = self.peek();
        if t.kind != TokenKind::Eof {
            self.error(
                DiagnosticKind::TrailingInput,
                t.span,
                format!("unexpected `{}` after the end of the definition", t.text),
            );
        }
        Some(name)
    }

    fn parse_header(&mut self, kind: FileKind) -> PResult<Name> {
        self.expect(TokenKind::LParen)?;
        self.expect_word("define")?;
        self.expect(TokenKind::LParen)?;
        let word = kind.header_word();
        if !self.at_word(word) {
            let t = self.peek();
            let found_kind = ["domain", "problem", "action-type-library"]
                .into_iter()
                .find(|w| t.kind == TokenKind::Name && t.text == *w);
            return Err(match found_kind {
                Some(found) => self.error(
                    DiagnosticKind::WrongFileKind,
                    t.span,
                    format!("expected a {word} file, found a {found} file"),
                ),
                None => self.unexpected(&format!("`{word}`")),
            });
        }
        self.bump();
        let name = self.expect_name(&format!("the {word} name"))?;
        self.expect(TokenKind::RParen)?;
        Ok(name)
    }

    fn parse_section(
        &mut self,
        kind: FileKind,
        section: &mut impl FnMut(&mut Self, Token<'a>) -> PResult<()>,
    ) -> PResult<()> {
        self.expect(TokenKind::LParen)?;
        let keyword = self.peek();
        if keyword.kind != TokenKind::Keyword || !kind.sections().contains(&keyword.text) {
            let list = kind.sections().join("`, `");
            return Err(self.unexpected(&format!("a {} section (`{list}`)", kind.header_word())));
        }
        self.bump();
        section(self, keyword)
    }

    fn finish(self) -> Vec<Diagnostic> {
        self.diagnostics
    }
}

/// Parses a domain file.
///
/// Returns the domain (as far as it could be read; `None` only if the `define` header itself is
/// broken) and every diagnostic found.
pub fn parse_domain(sources: &SourceMap, file: FileId) -> (Option<Domain>, Vec<Diagnostic>) {
    let mut parser = Parser::new(file, sources.text(file));
    let mut domain = Domain {
        span: Some(parser.peek().span),
        ..Domain::default()
    };
    let name = parser.parse_define(FileKind::Domain, |p, keyword| {
        p.parse_domain_section(keyword, &mut domain)
    });
    domain.name = name;
    let found = domain.name.is_some();
    (found.then_some(domain), parser.finish())
}

/// Parses a problem file. See [`parse_domain`].
pub fn parse_problem(sources: &SourceMap, file: FileId) -> (Option<Problem>, Vec<Diagnostic>) {
    let mut parser = Parser::new(file, sources.text(file));
    let mut problem = Problem {
        span: Some(parser.peek().span),
        ..Problem::default()
    };
    let name = parser.parse_define(FileKind::Problem, |p, keyword| {
        p.parse_problem_section(keyword, &mut problem)
    });
    problem.name = name;
    let found = problem.name.is_some();
    (found.then_some(problem), parser.finish())
}

/// Parses an action-type library file. See [`parse_domain`].
pub fn parse_library(sources: &SourceMap, file: FileId) -> (Option<Library>, Vec<Diagnostic>) {
    let mut parser = Parser::new(file, sources.text(file));
    let mut library = Library {
        span: Some(parser.peek().span),
        ..Library::default()
    };
    let name = parser.parse_define(FileKind::Library, |p, keyword| {
        p.parse_library_section(keyword, &mut library)
    });
    library.name = name;
    let found = library.name.is_some();
    (found.then_some(library), parser.finish())
}

/// Parses a file of any kind, choosing by its `(define (<kind> …))` header.
pub fn parse_file(sources: &SourceMap, file: FileId) -> (Option<EpddlFile>, Vec<Diagnostic>) {
    let (tokens, _) = tokenize(file, sources.text(file));
    let kind_word = tokens
        .iter()
        .take(4)
        .find(|t| {
            t.kind == TokenKind::Name
                && ["domain", "problem", "action-type-library"].contains(&t.text)
        })
        .map(|t| t.text);
    match kind_word {
        Some("problem") => {
            let (p, d) = parse_problem(sources, file);
            (p.map(|p| EpddlFile::Problem(Box::new(p))), d)
        }
        Some("action-type-library") => {
            let (l, d) = parse_library(sources, file);
            (l.map(|l| EpddlFile::Library(Box::new(l))), d)
        }
        _ => {
            let (dom, d) = parse_domain(sources, file);
            (dom.map(|x| EpddlFile::Domain(Box::new(x))), d)
        }
    }
}
