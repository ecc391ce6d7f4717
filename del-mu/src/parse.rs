//! The text syntax: `mu Z. dock | (safe & <>Z)`.
//!
//! ```text
//! formula := binder | or
//! binder  := ("mu" | "nu") VAR "." formula        (extends as far right as possible)
//! or      := and ("|" and)*                       (left-associative)
//! and     := prefix ("&" prefix)*                 (left-associative)
//! prefix  := ("!" | "<>" | "[]" | "K[" agent "]" | "D[" agent ("," agent)* "]") prefix
//!          | binder | "(" formula ")" | "true" | "false" | ATOM | VAR
//! ```
//!
//! Atoms start with a lower-case letter or `_`, variables with an upper-case letter. `K` and
//! `D` are modalities when a `[` follows them and variables otherwise. `#` starts a comment
//! that runs to the end of the line.

use crate::error::{ParseError, ParseErrorKind};
use crate::syntax::{is_atom_name, is_var_name, MuFormula, MAX_DEPTH};

#[derive(Clone, PartialEq, Eq, Debug)]
enum Tok {
    Ident(String),
    LParen,
    RParen,
    LBracket,
    RBracket,
    Comma,
    Dot,
    Bang,
    Amp,
    Bar,
    Diamond,
    Square,
    End,
}

impl Tok {
    fn text(&self) -> String {
        match self {
            Tok::Ident(s) => s.clone(),
            Tok::LParen => "(".into(),
            Tok::RParen => ")".into(),
            Tok::LBracket => "[".into(),
            Tok::RBracket => "]".into(),
            Tok::Comma => ",".into(),
            Tok::Dot => ".".into(),
            Tok::Bang => "!".into(),
            Tok::Amp => "&".into(),
            Tok::Bar => "|".into(),
            Tok::Diamond => "<>".into(),
            Tok::Square => "[]".into(),
            Tok::End => String::new(),
        }
    }
}

struct Token {
    tok: Tok,
    line: usize,
    column: usize,
}

fn lex(text: &str) -> Result<Vec<Token>, ParseError> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let (mut i, mut line, mut column) = (0, 1, 1);
    while i < chars.len() {
        let c = chars[i];
        let start = (line, column);
        let mut width = 1;
        let tok = match c {
            '\n' => {
                line += 1;
                column = 1;
                i += 1;
                continue;
            }
            c if c.is_whitespace() => None,
            '#' => {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
                continue;
            }
            '(' => Some(Tok::LParen),
            ')' => Some(Tok::RParen),
            ']' => Some(Tok::RBracket),
            ',' => Some(Tok::Comma),
            '.' => Some(Tok::Dot),
            '!' => Some(Tok::Bang),
            '&' => Some(Tok::Amp),
            '|' => Some(Tok::Bar),
            '[' if chars.get(i + 1) == Some(&']') => {
                width = 2;
                Some(Tok::Square)
            }
            '[' => Some(Tok::LBracket),
            '<' if chars.get(i + 1) == Some(&'>') => {
                width = 2;
                Some(Tok::Diamond)
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                let mut end = i;
                while end < chars.len() && (chars[end].is_ascii_alphanumeric() || chars[end] == '_')
                {
                    end += 1;
                }
                width = end - i;
                Some(Tok::Ident(chars[i..end].iter().collect()))
            }
            other => {
                return Err(ParseError::new(
                    ParseErrorKind::UnexpectedCharacter,
                    start.0,
                    start.1,
                    other.to_string(),
                    "",
                ))
            }
        };
        if let Some(tok) = tok {
            tokens.push(Token {
                tok,
                line: start.0,
                column: start.1,
            });
        }
        i += width;
        column += width;
    }
    tokens.push(Token {
        tok: Tok::End,
        line,
        column,
    });
    Ok(tokens)
}

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> &Tok {
        &self.tokens[self.pos].tok
    }

    fn peek2(&self) -> &Tok {
        &self.tokens[(self.pos + 1).min(self.tokens.len() - 1)].tok
    }

    fn next(&mut self) -> &Token {
        let t = &self.tokens[self.pos];
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        t
    }

    fn error(&self, kind: ParseErrorKind, expected: &str) -> ParseError {
        let t = &self.tokens[self.pos];
        let kind = if t.tok == Tok::End && kind == ParseErrorKind::UnexpectedToken {
            ParseErrorKind::UnexpectedEnd
        } else {
            kind
        };
        ParseError::new(kind, t.line, t.column, t.tok.text(), expected)
    }

    fn expect(&mut self, tok: Tok, expected: &str) -> Result<(), ParseError> {
        if *self.peek() == tok {
            self.next();
            Ok(())
        } else {
            Err(self.error(ParseErrorKind::UnexpectedToken, expected))
        }
    }

    fn enter(&mut self) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error(ParseErrorKind::TooDeep, ""));
        }
        Ok(())
    }

    fn formula(&mut self) -> Result<MuFormula, ParseError> {
        self.enter()?;
        let mut lhs = self.conjunction()?;
        while *self.peek() == Tok::Bar {
            self.next();
            lhs = MuFormula::or(lhs, self.conjunction()?);
        }
        self.depth -= 1;
        Ok(lhs)
    }

    fn conjunction(&mut self) -> Result<MuFormula, ParseError> {
        let mut lhs = self.prefix()?;
        while *self.peek() == Tok::Amp {
            self.next();
            lhs = MuFormula::and(lhs, self.prefix()?);
        }
        Ok(lhs)
    }

    fn agent(&mut self) -> Result<String, ParseError> {
        match self.peek().clone() {
            Tok::Ident(name) => {
                self.next();
                Ok(name)
            }
            _ => Err(self.error(ParseErrorKind::ExpectedAgent, "an agent name")),
        }
    }

    fn prefix(&mut self) -> Result<MuFormula, ParseError> {
        self.enter()?;
        let f = self.prefix_inner()?;
        self.depth -= 1;
        Ok(f)
    }

    fn prefix_inner(&mut self) -> Result<MuFormula, ParseError> {
        let tok = self.peek().clone();
        match tok {
            Tok::Bang => {
                self.next();
                Ok(MuFormula::not(self.prefix()?))
            }
            Tok::Diamond => {
                self.next();
                Ok(MuFormula::diamond(self.prefix()?))
            }
            Tok::Square => {
                self.next();
                Ok(MuFormula::square(self.prefix()?))
            }
            Tok::LParen => {
                self.next();
                let f = self.formula()?;
                self.expect(Tok::RParen, "`)`")?;
                Ok(f)
            }
            Tok::Ident(word) if (word == "K" || word == "D") && *self.peek2() == Tok::LBracket => {
                self.next();
                self.next();
                let mut agents = vec![self.agent()?];
                if word == "D" {
                    while *self.peek() == Tok::Comma {
                        self.next();
                        agents.push(self.agent()?);
                    }
                }
                self.expect(Tok::RBracket, "`]`")?;
                let body = self.prefix()?;
                Ok(if word == "K" {
                    MuFormula::Knows(agents.remove(0), Box::new(body))
                } else {
                    MuFormula::Distributed(agents, Box::new(body))
                })
            }
            Tok::Ident(word) if (word == "K" || word == "D") && *self.peek2() == Tok::Square => {
                self.next();
                Err(self.error(
                    ParseErrorKind::ExpectedAgent,
                    "an agent name inside `[...]`",
                ))
            }
            Tok::Ident(word) if word == "mu" || word == "nu" => {
                self.next();
                let var = match self.peek().clone() {
                    Tok::Ident(z) if is_var_name(&z) => z,
                    _ => {
                        return Err(self.error(
                            ParseErrorKind::ExpectedVariable,
                            "a variable (upper-case initial)",
                        ))
                    }
                };
                self.next();
                self.expect(Tok::Dot, "`.`")?;
                let body = self.formula()?;
                Ok(if word == "mu" {
                    MuFormula::mu(&var, body)
                } else {
                    MuFormula::nu(&var, body)
                })
            }
            Tok::Ident(word) => {
                self.next();
                Ok(match word.as_str() {
                    "true" => MuFormula::True,
                    "false" => MuFormula::False,
                    _ if is_var_name(&word) => MuFormula::Var(word),
                    _ => {
                        debug_assert!(is_atom_name(&word));
                        MuFormula::Atom(word)
                    }
                })
            }
            _ => Err(self.error(ParseErrorKind::UnexpectedToken, "a formula")),
        }
    }
}

/// Parses a formula of the text syntax (see the module documentation).
///
/// The printer ([`MuFormula`]'s `Display`) is its inverse: `parse(&f.to_string()) == Ok(f)`
/// for every formula whose names are well formed.
///
/// # Errors
///
/// A [`ParseError`] with the line and column of the offending token.
///
/// # Example
///
/// ```
/// use del_mu::{parse, MuFormula};
/// let f = parse("mu Z. dock | (safe & <>Z)").unwrap();
/// assert_eq!(f, MuFormula::reach(MuFormula::atom("dock"), MuFormula::atom("safe")));
/// let err = parse("mu Z. dock |\n  & safe").unwrap_err();
/// assert_eq!((err.line(), err.column()), (2, 3));
/// ```
pub fn parse(text: &str) -> Result<MuFormula, ParseError> {
    let mut parser = Parser {
        tokens: lex(text)?,
        pos: 0,
        depth: 0,
    };
    let f = parser.formula()?;
    if *parser.peek() != Tok::End {
        return Err(parser.error(ParseErrorKind::UnexpectedToken, "`|`, `&` or the end"));
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use MuFormula as F;

    #[test]
    fn parses_the_report_formula_and_modalities() {
        let f = parse("mu Z. dock | (free | bay & kopen) & <>Z").unwrap();
        assert_eq!(f.to_string(), "mu Z. dock | (free | bay & kopen) & <>Z");
        let f = parse("K[carrier] open & D[a, b] []x").unwrap();
        assert_eq!(
            f,
            F::and(
                F::knows("carrier", F::atom("open")),
                F::distributed(["a", "b"], F::square(F::atom("x")))
            )
        );
        assert_eq!(parse("K & D").unwrap(), F::and(F::var("K"), F::var("D")));
        assert_eq!(
            parse("nu X. # comment\n X").unwrap(),
            F::nu("X", F::var("X"))
        );
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse("a & ?").unwrap_err();
        assert_eq!(
            (e.kind(), e.line(), e.column()),
            (&ParseErrorKind::UnexpectedCharacter, 1, 5)
        );
        let e = parse("mu z. z").unwrap_err();
        assert_eq!(e.kind(), &ParseErrorKind::ExpectedVariable);
        assert_eq!(e.column(), 4);
        let e = parse("(a | b").unwrap_err();
        assert_eq!(e.kind(), &ParseErrorKind::UnexpectedEnd);
        let e = parse("a b").unwrap_err();
        assert_eq!(
            (e.kind(), e.column()),
            (&ParseErrorKind::UnexpectedToken, 3)
        );
        assert_eq!(
            parse("K[] a").unwrap_err().kind(),
            &ParseErrorKind::ExpectedAgent
        );
        assert_eq!(
            parse("K[a b").unwrap_err().kind(),
            &ParseErrorKind::UnexpectedToken
        );
        let deep = "!".repeat(10_000) + "a";
        assert_eq!(parse(&deep).unwrap_err().kind(), &ParseErrorKind::TooDeep);
    }
}
