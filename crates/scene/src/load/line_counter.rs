//! A `BufRead` adapter that counts the lines consumed, so errors from a line-by-line parser
//! (tobj) can name the line they stopped at.

use std::cell::Cell;
use std::io::{self, BufRead, Read};

/// Reads `bytes` and counts the newlines consumed so far.
pub struct LineCounter<'a> {
    bytes: &'a [u8],
    position: usize,
    newlines: &'a Cell<usize>,
    partial: &'a Cell<bool>,
}

impl<'a> LineCounter<'a> {
    /// A reader over `bytes` that records progress in `newlines` and `partial` (bytes consumed
    /// since the last newline).
    pub fn new(bytes: &'a [u8], newlines: &'a Cell<usize>, partial: &'a Cell<bool>) -> Self {
        Self {
            bytes,
            position: 0,
            newlines,
            partial,
        }
    }
}

/// The 1-based line a parser was on, given the counts a [`LineCounter`] recorded.
pub fn current_line(newlines: &Cell<usize>, partial: &Cell<bool>) -> usize {
    (newlines.get() + usize::from(partial.get())).max(1)
}

impl Read for LineCounter<'_> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(out.len());
        out[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl BufRead for LineCounter<'_> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        Ok(&self.bytes[self.position..])
    }

    fn consume(&mut self, amount: usize) {
        let taken = &self.bytes[self.position..self.position + amount];
        if let Some(last) = taken.iter().rposition(|&b| b == b'\n') {
            let count = taken.iter().filter(|&&b| b == b'\n').count();
            self.newlines.set(self.newlines.get() + count);
            self.partial.set(last + 1 < taken.len());
        } else if !taken.is_empty() {
            self.partial.set(true);
        }
        self.position += amount;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_lines_as_a_line_reader_consumes_them() {
        let (n, p) = (Cell::new(0), Cell::new(false));
        let mut reader = LineCounter::new(b"a\nbb\nccc", &n, &p);
        let mut lines = (&mut reader).lines();
        lines.next();
        assert_eq!(current_line(&n, &p), 1);
        lines.next();
        assert_eq!(current_line(&n, &p), 2);
        lines.next();
        assert_eq!(current_line(&n, &p), 3);
    }
}
