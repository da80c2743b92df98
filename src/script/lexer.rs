//! Line lexer of the input-script language (manual §2.2, §3.1; docs/input-language.md).
//!
//! A deck is read one line at a time: statements end at the end of a line,
//! `#` and `//` start comments (outside strings), and typographic quotes
//! `“ ”` count as `"` because the manual's examples were typeset with them.
//! Columns are 1-based and count characters, not bytes.

use super::ast::Span;
use super::error::{ScriptError, ScriptErrorKind};
use std::sync::Arc;

/// One token of a line.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    Num(f64),
    Ident(String),
    Str(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Eq,
    Comma,
    Semi,
}

impl Tok {
    /// How the token reads in messages.
    pub fn describe(&self) -> String {
        match self {
            Tok::Num(x) => format!("number {x}"),
            Tok::Ident(s) => format!("'{s}'"),
            Tok::Str(s) => format!("string \"{s}\""),
            Tok::Plus => "'+'".into(),
            Tok::Minus => "'-'".into(),
            Tok::Star => "'*'".into(),
            Tok::Slash => "'/'".into(),
            Tok::Caret => "'^'".into(),
            Tok::LParen => "'('".into(),
            Tok::RParen => "')'".into(),
            Tok::Eq => "'='".into(),
            Tok::Comma => "','".into(),
            Tok::Semi => "';'".into(),
        }
    }

    /// True for tokens that continue an expression after a complete operand.
    pub fn is_binary_op(&self) -> bool {
        matches!(
            self,
            Tok::Plus | Tok::Minus | Tok::Star | Tok::Slash | Tok::Caret
        )
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    pub tok: Tok,
    /// 1-based column of the first character.
    pub col: u32,
    /// Character index one past the token's end.
    pub end: usize,
}

/// One line of a deck, split into characters.
pub struct Line<'a> {
    pub file: &'a Arc<str>,
    pub line: u32,
    pub chars: Vec<char>,
}

fn is_quote(c: char) -> bool {
    matches!(c, '"' | '\u{201C}' | '\u{201D}')
}

fn is_ident_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

impl<'a> Line<'a> {
    pub fn new(file: &'a Arc<str>, line: u32, text: &str) -> Self {
        Line {
            file,
            line,
            chars: text.chars().collect(),
        }
    }

    /// The span of character index `i`.
    pub fn span_at(&self, i: usize) -> Span {
        Span::new(self.file.clone(), self.line, col_of(i))
    }

    pub fn span_col(&self, col: u32) -> Span {
        Span::new(self.file.clone(), self.line, col)
    }

    fn err(&self, i: usize, kind: ScriptErrorKind) -> ScriptError {
        ScriptError::new(self.span_at(i), kind)
    }

    /// Index where the code part of the line ends (start of a comment, or the
    /// line's end). Quotes hide comment markers; an unterminated string runs
    /// to the end of the line and is reported by [`Line::tokens`].
    pub fn code_end(&self) -> usize {
        let c = &self.chars;
        let mut i = 0;
        while i < c.len() {
            if is_quote(c[i]) {
                i += 1;
                while i < c.len() && !is_quote(c[i]) {
                    i += 1;
                }
                i += 1;
                continue;
            }
            if c[i] == '#' || (c[i] == '/' && c.get(i + 1) == Some(&'/')) {
                return i;
            }
            i += 1;
        }
        c.len()
    }

    /// Index of the first non-blank character at or after `i` (before `end`).
    pub fn skip_blank(&self, mut i: usize, end: usize) -> usize {
        while i < end && self.chars[i].is_whitespace() {
            i += 1;
        }
        i
    }

    /// The identifier starting at `i`, if any, and the index after it.
    pub fn word_at(&self, i: usize, end: usize) -> Option<(String, usize)> {
        if i >= end || !is_ident_start(self.chars[i]) {
            return None;
        }
        let mut j = i;
        while j < end && is_ident_char(self.chars[j]) {
            j += 1;
        }
        Some((self.chars[i..j].iter().collect(), j))
    }

    /// Reads a quoted string starting at the quote at `i`; returns it and the
    /// index after the closing quote.
    pub fn string_at(&self, i: usize, end: usize) -> Result<(String, usize), ScriptError> {
        debug_assert!(is_quote(self.chars[i]));
        let mut j = i + 1;
        while j < end && !is_quote(self.chars[j]) {
            j += 1;
        }
        if j >= end {
            return Err(self.err(i, ScriptErrorKind::UnterminatedString));
        }
        Ok((self.chars[i + 1..j].iter().collect(), j + 1))
    }

    /// True when the character at `i` opens a string.
    pub fn is_quote_at(&self, i: usize) -> bool {
        self.chars.get(i).copied().is_some_and(is_quote)
    }

    /// Splits `chars[start..end]` into tokens.
    pub fn tokens(&self, start: usize, end: usize) -> Result<Vec<Token>, ScriptError> {
        let c = &self.chars;
        let mut out = Vec::new();
        let mut i = start;
        while i < end {
            let ch = c[i];
            if ch.is_whitespace() {
                i += 1;
                continue;
            }
            let col = col_of(i);
            let (tok, next) = if is_quote(ch) {
                let (s, j) = self.string_at(i, end)?;
                (Tok::Str(s), j)
            } else if ch.is_ascii_digit() || (ch == '.' && i + 1 < end && c[i + 1].is_ascii_digit())
            {
                self.number_at(i, end)?
            } else if is_ident_start(ch) {
                let (w, j) = self.word_at(i, end).unwrap_or_default();
                (Tok::Ident(w), j)
            } else {
                let t = match ch {
                    '+' => Tok::Plus,
                    '-' => Tok::Minus,
                    '*' => Tok::Star,
                    '/' => Tok::Slash,
                    '^' => Tok::Caret,
                    '(' => Tok::LParen,
                    ')' => Tok::RParen,
                    '=' => Tok::Eq,
                    ',' => Tok::Comma,
                    ';' => Tok::Semi,
                    other => return Err(self.err(i, ScriptErrorKind::UnexpectedChar { ch: other })),
                };
                (t, i + 1)
            };
            out.push(Token {
                tok,
                col,
                end: next,
            });
            i = next;
        }
        Ok(out)
    }

    /// A number in any of the manual's forms: `1`, `.5`, `1.`, `1.e-3`, `1.E+5`.
    fn number_at(&self, i: usize, end: usize) -> Result<(Tok, usize), ScriptError> {
        let c = &self.chars;
        let digits = |mut j: usize| {
            while j < end && c[j].is_ascii_digit() {
                j += 1;
            }
            j
        };
        let mut j = digits(i);
        if j < end && c[j] == '.' {
            j = digits(j + 1);
        }
        if j < end && (c[j] == 'e' || c[j] == 'E') {
            let k = if j + 1 < end && (c[j + 1] == '+' || c[j + 1] == '-') {
                j + 2
            } else {
                j + 1
            };
            if k < end && c[k].is_ascii_digit() {
                j = digits(k);
            }
        }
        // A number glued to a letter, digit or dot (`3In`, `1.5.2`) is a typo, not two values.
        let mut stop = j;
        while stop < end && (is_ident_char(c[stop]) || c[stop] == '.') {
            stop += 1;
        }
        let text: String = c[i..stop].iter().collect();
        if stop > j {
            return Err(self.err(
                i,
                ScriptErrorKind::BadNumber {
                    text,
                    reason:
                        "expected digits, '.', or an exponent like 'e-3', found trailing characters"
                            .into(),
                },
            ));
        }
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok((Tok::Num(x), j)),
            Ok(_) => Err(self.err(
                i,
                ScriptErrorKind::BadNumber {
                    text,
                    reason: "not finite (expected a magnitude below 1.8e308)".into(),
                },
            )),
            Err(e) => Err(self.err(
                i,
                ScriptErrorKind::BadNumber {
                    text,
                    reason: e.to_string(),
                },
            )),
        }
    }
}

/// 1-based column of character index `i`, saturating on absurdly long lines.
pub fn col_of(i: usize) -> u32 {
    u32::try_from(i.saturating_add(1)).unwrap_or(u32::MAX)
}
