//! The tokenizer of the text formats (Triangle's files, gmsh `.msh`, legacy
//! VTK): words split at white space, each with its 1-based line number, taken
//! a word or a line at a time, and the `file:line` errors of the readers.

use super::ReadError;

/// A [`ReadError::Syntax`] at `file:line`.
pub(crate) fn syntax(file: &str, line: usize, message: String) -> ReadError {
    ReadError::Syntax { file: file.into(), line, message }
}

/// The words of a text. Cloning is cheap (it holds iterators over the text),
/// which is how a reader looks ahead.
#[derive(Clone)]
pub(crate) struct Tokens<'a> {
    file: &'a str,
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    /// The words left on the current line.
    words: std::str::SplitWhitespace<'a>,
    /// The number of the current line: the line of the last word read, or
    /// the last line of the text once it is used up (0 before the first).
    line: usize,
    /// The line of the last word or line returned (1 before any).
    last: usize,
    /// Whether `#` starts a comment that runs to the end of its line
    /// (Triangle's files; gmsh and legacy VTK have no such comments).
    comments: bool,
}

impl<'a> Tokens<'a> {
    /// The words of `text`; `file` names it in errors.
    pub fn new(file: &'a str, text: &'a str) -> Self {
        Tokens {
            file,
            lines: text.lines().enumerate(),
            words: "".split_whitespace(),
            line: 0,
            last: 1,
            comments: false,
        }
    }

    /// The words of `text` outside `#` comments.
    pub fn with_comments(file: &'a str, text: &'a str) -> Self {
        Tokens { comments: true, ..Tokens::new(file, text) }
    }

    pub fn file(&self) -> &'a str {
        self.file
    }

    /// The current line (see the field).
    pub fn line(&self) -> usize {
        self.line
    }

    /// The line of the last word or line returned, or 1.
    pub fn last(&self) -> usize {
        self.last
    }

    pub fn error(&self, line: usize, message: String) -> ReadError {
        syntax(self.file, line, message)
    }

    /// Moves to the next line; false at the end of the text.
    fn advance(&mut self) -> bool {
        let Some((i, l)) = self.lines.next() else { return false };
        self.line = i + 1;
        let l = if self.comments { l.split('#').next().unwrap_or("") } else { l };
        self.words = l.split_whitespace();
        true
    }

    pub fn next_word(&mut self) -> Option<(usize, &'a str)> {
        loop {
            if let Some(w) = self.words.next() {
                self.last = self.line;
                return Some((self.line, w));
            }
            if !self.advance() {
                return None;
            }
        }
    }

    /// The next word, not consumed.
    pub fn peek_word(&self) -> Option<(usize, &'a str)> {
        self.clone().next_word()
    }

    /// The words left on the current line, or else those of the next line
    /// that has any.
    pub fn next_line(&mut self) -> Option<(usize, Vec<&'a str>)> {
        loop {
            let w: Vec<&'a str> = self.words.by_ref().collect();
            if !w.is_empty() {
                self.last = self.line;
                return Some((self.line, w));
            }
            if !self.advance() {
                return None;
            }
        }
    }

    /// Skips the next `n` lines, words and all.
    pub fn skip_lines(&mut self, n: usize) {
        for _ in 0..n {
            self.advance();
        }
        self.words = "".split_whitespace();
    }

    /// Skips the rest of the current line and the lines up to and including
    /// the next blank one.
    pub fn skip_block(&mut self) {
        for (i, l) in self.lines.by_ref() {
            self.line = i + 1;
            if l.trim().is_empty() {
                break;
            }
        }
        self.words = "".split_whitespace();
    }

    /// The next word, which must exist.
    pub fn word(&mut self, what: &str) -> Result<(usize, &'a str), ReadError> {
        let line = self.line;
        self.next_word().ok_or_else(|| self.error(line, format!("file ends, expected {what}")))
    }

    /// The next word, a count.
    pub fn count(&mut self, what: &str) -> Result<(usize, usize), ReadError> {
        let (l, w) = self.word(what)?;
        w.parse().map(|n| (l, n)).map_err(|_| self.error(l, format!("{what}: cannot read {w:?} as a count")))
    }

    /// Skips `n` words.
    pub fn skip(&mut self, n: usize, what: &str) -> Result<(), ReadError> {
        for _ in 0..n {
            self.word(what)?;
        }
        Ok(())
    }

    /// Word `k` of the line `words` (line `line`), parsed.
    pub fn field<T: std::str::FromStr>(
        &self,
        line: usize,
        words: &[&str],
        k: usize,
        what: &str,
    ) -> Result<T, ReadError> {
        let w = words.get(k).ok_or_else(|| self.error(line, format!("missing {what}")))?;
        w.parse().map_err(|_| self.error(line, format!("{what}: cannot read {w:?}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines and words keep the file's line numbers across blank lines,
    /// comments and CRLF endings; `#` is a comment only where asked for.
    #[test]
    fn words_and_lines_carry_their_line_numbers() {
        let text = "a b # c\r\n\r\n# d\n  e\nf g\n";
        let mut t = Tokens::with_comments("x", text);
        assert_eq!(t.next_line(), Some((1, vec!["a", "b"])));
        assert_eq!(t.peek_word(), Some((4, "e")));
        assert_eq!(t.next_word(), Some((4, "e")));
        assert_eq!(t.next_word(), Some((5, "f")));
        assert_eq!(t.next_line(), Some((5, vec!["g"])));
        assert_eq!((t.next_line(), t.last()), (None, 5));
        let e = t.word("more").unwrap_err();
        assert_eq!(e.to_string(), "x:5: file ends, expected more");
        let mut t = Tokens::new("x", text);
        assert_eq!(t.next_line(), Some((1, vec!["a", "b", "#", "c"])));
        assert_eq!(t.next_line(), Some((3, vec!["#", "d"])));
        assert_eq!(t.field::<u8>(3, &["#"], 0, "count").unwrap_err().to_string(), "x:3: count: cannot read \"#\"");
        assert_eq!(t.field::<u8>(3, &[], 0, "count").unwrap_err().to_string(), "x:3: missing count");
    }
}
