//! The tokenizer of the ASCII MSH text: whitespace-separated tokens and
//! whole lines, numbers, and errors that name the file and the current line.

use std::path::Path;
use std::str::FromStr;

use crate::Error;

pub(super) struct Lexer<'a> {
    pub(super) text: &'a str,
    pub(super) pos: usize,
    pub(super) line: usize,
    pub(super) path: &'a Path,
}

impl<'a> Lexer<'a> {
    pub(super) fn err(&self, reason: impl Into<String>) -> Error {
        Error::MeshFile {
            path: self.path.to_path_buf(),
            line: self.line,
            reason: reason.into(),
        }
    }

    fn skip_space(&mut self) {
        let b = self.text.as_bytes();
        while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
            if b[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    pub(super) fn try_token(&mut self) -> Option<&'a str> {
        self.skip_space();
        let b = self.text.as_bytes();
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        (self.pos > start).then(|| &self.text[start..self.pos])
    }

    pub(super) fn token(&mut self, what: &str) -> Result<&'a str, Error> {
        self.try_token()
            .ok_or_else(|| self.err(format!("truncated: end of file where {what} was expected")))
    }

    pub(super) fn num<T: FromStr>(&mut self, what: &str) -> Result<T, Error> {
        let t = self.token(what)?;
        t.parse()
            .map_err(|_| self.err(format!("expected {what}, found `{}`", clip(t))))
    }

    pub(super) fn coord(&mut self, what: &str) -> Result<f64, Error> {
        let x: f64 = self.num(what)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(format!("{what} is not finite")))
        }
    }

    /// The tokens of the next non-blank line (the line counter is that line's).
    pub(super) fn line_tokens(&mut self, what: &str) -> Result<Vec<&'a str>, Error> {
        self.skip_space();
        if self.pos >= self.text.len() {
            return Err(self.err(format!("truncated: end of file where {what} was expected")));
        }
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        Ok(rest[..end].split_ascii_whitespace().collect())
    }

    /// The rest of the current line, trimmed.
    pub(super) fn rest_of_line(&mut self) -> &'a str {
        let rest = &self.text[self.pos..];
        let end = rest.find('\n').unwrap_or(rest.len());
        self.pos += end;
        rest[..end].trim()
    }

    pub(super) fn expect(&mut self, want: &str) -> Result<(), Error> {
        let t = self.token(want)?;
        if t == want {
            Ok(())
        } else {
            Err(self.err(format!("expected `{want}`, found `{}`", clip(t))))
        }
    }
}

pub(super) fn clip(s: &str) -> String {
    s.chars().take(40).collect()
}

pub(super) fn parse_tok<T: FromStr>(lx: &Lexer, t: Option<&&str>, what: &str) -> Result<T, Error> {
    let t = t.ok_or_else(|| lx.err(format!("line too short: {what} missing")))?;
    t.parse()
        .map_err(|_| lx.err(format!("expected {what}, found `{}`", clip(t))))
}
