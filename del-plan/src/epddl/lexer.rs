//! The EPDDL lexer: turns a source text into [`Token`]s with spans, skipping whitespace and
//! `;` comments.
//!
//! Words (`and`, `forall`, `if`, `All`, object names, …) are all [`TokenKind::Name`]; the
//! parser decides by position which ones are reserved, so the lexer stays small.

use super::diagnostics::{Diagnostic, DiagnosticKind};
use super::source::{FileId, Span};

/// The kind of a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TokenKind {
    /// `(`
    LParen,
    /// `)`
    RParen,
    /// `[`
    LBracket,
    /// `]`
    RBracket,
    /// `<`
    LAngle,
    /// `>`
    RAngle,
    /// `-` (a type annotation)
    Dash,
    /// `=`
    Eq,
    /// `/=`
    Neq,
    /// `|` (the condition of a list comprehension)
    Bar,
    /// A word: `[A-Za-z_][A-Za-z0-9_'-]*`.
    Name,
    /// `?` followed by a word.
    Variable,
    /// `:` followed by a word, such as `:requirements`.
    Keyword,
    /// A word followed by `.`, the name of a modality: `C.`, `Kw.`, `D.`.
    ModalName,
    /// A run of decimal digits.
    Integer,
    /// The end of the text.
    Eof,
}

impl TokenKind {
    /// How the kind is named in messages.
    pub fn describe(self) -> &'static str {
        match self {
            TokenKind::LParen => "`(`",
            TokenKind::RParen => "`)`",
            TokenKind::LBracket => "`[`",
            TokenKind::RBracket => "`]`",
            TokenKind::LAngle => "`<`",
            TokenKind::RAngle => "`>`",
            TokenKind::Dash => "`-`",
            TokenKind::Eq => "`=`",
            TokenKind::Neq => "`/=`",
            TokenKind::Bar => "`|`",
            TokenKind::Name => "a name",
            TokenKind::Variable => "a variable",
            TokenKind::Keyword => "a keyword",
            TokenKind::ModalName => "a modality name",
            TokenKind::Integer => "an integer",
            TokenKind::Eof => "end of file",
        }
    }
}

/// One token: its kind, its text and where it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token<'a> {
    /// The kind.
    pub kind: TokenKind,
    /// The exact text (empty for [`TokenKind::Eof`]).
    pub text: &'a str,
    /// The position.
    pub span: Span,
}

fn is_word_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_word_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '\'' || c == '-'
}

struct Cursor<'a> {
    text: &'a str,
    file: FileId,
    pos: usize,
    line: u32,
    col: u32,
}

impl<'a> Cursor<'a> {
    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn peek_second(&self) -> Option<char> {
        let mut chars = self.text[self.pos..].chars();
        chars.next();
        chars.next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.pos += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    fn eat_while(&mut self, keep: impl Fn(char) -> bool) {
        while self.peek().is_some_and(&keep) {
            self.bump();
        }
    }

    fn span_from(&self, start: usize, line: u32, col: u32) -> Span {
        Span {
            file: self.file,
            start: start as u32,
            end: self.pos as u32,
            line,
            col,
        }
    }
}

/// Splits `text` (the contents of `file`) into tokens, ending with one [`TokenKind::Eof`].
///
/// Characters that start no token are reported as [`DiagnosticKind::InvalidCharacter`] and
/// skipped, so the parser still sees the rest of the file.
///
/// # Complexity
///
/// Linear in the length of `text`.
///
/// # Example
///
/// ```
/// use del_plan::epddl::{lexer::{tokenize, TokenKind}, SourceMap};
/// let mut sources = SourceMap::new();
/// let file = sources.add("f", "([Kw. ?i] p) ; comment");
/// let (tokens, diagnostics) = tokenize(file, sources.text(file));
/// let kinds: Vec<_> = tokens.iter().map(|t| t.kind).collect();
/// assert_eq!(kinds, [TokenKind::LParen, TokenKind::LBracket, TokenKind::ModalName,
///                    TokenKind::Variable, TokenKind::RBracket, TokenKind::Name,
///                    TokenKind::RParen, TokenKind::Eof]);
/// assert!(diagnostics.is_empty());
/// ```
pub fn tokenize(file: FileId, text: &str) -> (Vec<Token<'_>>, Vec<Diagnostic>) {
    let mut cursor = Cursor {
        text,
        file,
        pos: 0,
        line: 1,
        col: 1,
    };
    let mut tokens = Vec::new();
    let mut diagnostics = Vec::new();
    while let Some(c) = cursor.peek() {
        let (start, line, col) = (cursor.pos, cursor.line, cursor.col);
        if c.is_whitespace() {
            cursor.bump();
            continue;
        }
        if c == ';' {
            cursor.eat_while(|c| c != '\n');
            continue;
        }
        cursor.bump();
        let kind = match c {
            '(' => TokenKind::LParen,
            ')' => TokenKind::RParen,
            '[' => TokenKind::LBracket,
            ']' => TokenKind::RBracket,
            '<' => TokenKind::LAngle,
            '>' => TokenKind::RAngle,
            '-' => TokenKind::Dash,
            '=' => TokenKind::Eq,
            '|' => TokenKind::Bar,
            '/' if cursor.peek() == Some('=') => {
                cursor.bump();
                TokenKind::Neq
            }
            '?' if cursor.peek().is_some_and(is_word_start) => {
                cursor.eat_while(is_word_char);
                TokenKind::Variable
            }
            ':' if cursor.peek().is_some_and(|c| c.is_ascii_alphabetic()) => {
                cursor.eat_while(is_word_char);
                TokenKind::Keyword
            }
            c if c.is_ascii_digit() => {
                cursor.eat_while(|c| c.is_ascii_digit());
                TokenKind::Integer
            }
            c if is_word_start(c) => {
                cursor.eat_while(is_word_char);
                // A word directly followed by `.` and then something that cannot continue a
                // word (space, `?`, a name) is a modality name such as `Kw.`.
                if cursor.peek() == Some('.') && cursor.peek_second() != Some('.') {
                    cursor.bump();
                    TokenKind::ModalName
                } else {
                    TokenKind::Name
                }
            }
            other => {
                let span = cursor.span_from(start, line, col);
                diagnostics.push(Diagnostic::error(
                    DiagnosticKind::InvalidCharacter,
                    span,
                    format!("invalid character `{}`", other.escape_default()),
                ));
                continue;
            }
        };
        let span = cursor.span_from(start, line, col);
        tokens.push(Token {
            kind,
            text: &text[start..cursor.pos],
            span,
        });
    }
    tokens.push(Token {
        kind: TokenKind::Eof,
        text: "",
        span: cursor.span_from(cursor.pos, cursor.line, cursor.col),
    });
    (tokens, diagnostics)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::epddl::SourceMap;

    fn kinds(text: &str) -> Vec<(TokenKind, String)> {
        let mut sources = SourceMap::new();
        let file = sources.add("t", text);
        let (tokens, _) = tokenize(file, sources.text(file));
        tokens
            .into_iter()
            .map(|t| (t.kind, t.text.to_string()))
            .collect()
    }

    #[test]
    fn words_variables_keywords_and_punctuation() {
        let toks = kinds("(:event e-open ?room - room) /= = | <C. All>");
        let expected = [
            (TokenKind::LParen, "("),
            (TokenKind::Keyword, ":event"),
            (TokenKind::Name, "e-open"),
            (TokenKind::Variable, "?room"),
            (TokenKind::Dash, "-"),
            (TokenKind::Name, "room"),
            (TokenKind::RParen, ")"),
            (TokenKind::Neq, "/="),
            (TokenKind::Eq, "="),
            (TokenKind::Bar, "|"),
            (TokenKind::LAngle, "<"),
            (TokenKind::ModalName, "C."),
            (TokenKind::Name, "All"),
            (TokenKind::RAngle, ">"),
            (TokenKind::Eof, ""),
        ];
        let expected: Vec<_> = expected.iter().map(|(k, t)| (*k, t.to_string())).collect();
        assert_eq!(toks, expected);
    }

    #[test]
    fn positions_count_lines_and_columns() {
        let mut sources = SourceMap::new();
        let file = sources.add("t", "; c\n  (a\n\tb)");
        let (tokens, _) = tokenize(file, sources.text(file));
        let positions: Vec<_> = tokens.iter().map(|t| (t.span.line, t.span.col)).collect();
        assert_eq!(positions, [(2, 3), (2, 4), (3, 2), (3, 3), (3, 4)]);
    }

    #[test]
    fn invalid_characters_are_reported_and_skipped() {
        let mut sources = SourceMap::new();
        let file = sources.add("t", "(a # b)");
        let (tokens, diagnostics) = tokenize(file, sources.text(file));
        assert_eq!(tokens.len(), 5);
        assert_eq!(diagnostics.len(), 1);
        assert_eq!(diagnostics[0].kind(), DiagnosticKind::InvalidCharacter);
        assert_eq!(diagnostics[0].line_col(), (1, 4));
    }
}
