//! Token sources for the two `.nl` encodings: text (`g` files, one item per line, `#`
//! comments after the items) and binary (`b` files, native-width integers and doubles).
//! The segment and expression readers are written once against [`Source`].

use super::error::{ErrorKind, FResult, Fault, Location};

/// Largest count or index the format allows (the ASL reads them into a C `int`).
pub(crate) const MAX_INDEX: u64 = i32::MAX as u64;

/// A stream of `.nl` tokens.
pub(crate) trait Source {
    /// The next key letter (segment letter or expression node letter), skipping blank space;
    /// `None` at the end of the file.
    fn read_key(&mut self) -> FResult<Option<u8>>;
    /// A non-negative integer (count or index).
    fn read_uint(&mut self) -> FResult<u64>;
    /// A signed integer.
    fn read_int(&mut self) -> FResult<i64>;
    /// A short integer constant (`s` nodes).
    fn read_short(&mut self) -> FResult<f64>;
    /// A long integer constant (`l` nodes).
    fn read_long(&mut self) -> FResult<f64>;
    /// A floating-point number.
    fn read_f64(&mut self) -> FResult<f64>;
    /// A function or suffix name.
    fn read_name(&mut self) -> FResult<String>;
    /// The end of an item: in text files the rest of the line must be blank or a `#` comment.
    fn end_line(&mut self) -> FResult<()>;
    /// Where the last token started.
    fn location(&self) -> Location;
    /// Bytes not yet read (used to bound counts before allocating).
    fn remaining(&self) -> usize;
}

fn show(bytes: &[u8]) -> String {
    let s: String = String::from_utf8_lossy(&bytes[..bytes.len().min(24)])
        .chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    if bytes.len() > 24 {
        format!("{s}...")
    } else {
        s
    }
}

/// The text encoding.
pub(crate) struct TextSource<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
    token_line: usize,
}

impl<'a> TextSource<'a> {
    /// A source over `data`, whose first byte is on line `line`.
    pub(crate) fn new(data: &'a [u8], line: usize) -> Self {
        Self {
            data,
            pos: 0,
            line,
            token_line: line,
        }
    }

    /// The byte position (after the header, the binary body starts here).
    pub(crate) fn position(&self) -> usize {
        self.pos
    }

    fn peek(&self) -> Option<u8> {
        self.data.get(self.pos).copied()
    }

    fn skip_blanks(&mut self) {
        while let Some(b' ' | b'\t' | b'\r') = self.peek() {
            self.pos += 1;
        }
        self.token_line = self.line;
    }

    fn token(&self) -> &'a [u8] {
        let rest = &self.data[self.pos..];
        let end = rest
            .iter()
            .position(|c| c.is_ascii_whitespace() || *c == b'#')
            .unwrap_or(rest.len());
        &rest[..end]
    }

    fn fault(&self, kind: ErrorKind, message: impl Into<String>) -> Fault {
        Fault::new(Location::Line(self.token_line), kind, message)
    }

    /// What stands where a token was expected, for messages.
    fn found(&self) -> (ErrorKind, String) {
        match self.peek() {
            None => (ErrorKind::Truncated, "the end of the file".into()),
            Some(b'\n') => (ErrorKind::Token, "the end of the line".into()),
            Some(b'#') => (ErrorKind::Token, "a comment".into()),
            Some(_) => (ErrorKind::Token, format!("'{}'", show(self.token()))),
        }
    }

    fn expected(&self, what: &str) -> Fault {
        let (kind, found) = self.found();
        self.fault(kind, format!("expected {what}, found {found}"))
    }

    /// An optional non-negative integer on the current line (header fields).
    pub(crate) fn read_opt_uint(&mut self) -> FResult<Option<u64>> {
        self.skip_blanks();
        match self.peek() {
            Some(c) if c.is_ascii_digit() => self.read_uint().map(Some),
            _ => Ok(None),
        }
    }

    /// An optional number on the current line (header fields).
    pub(crate) fn read_opt_f64(&mut self) -> FResult<Option<f64>> {
        self.skip_blanks();
        match self.peek() {
            Some(c) if c.is_ascii_digit() || matches!(c, b'-' | b'+' | b'.') => {
                self.read_f64().map(Some)
            }
            _ => Ok(None),
        }
    }

    /// Skips the rest of the line whatever it holds (header lines carry free comments).
    pub(crate) fn skip_line(&mut self) -> FResult<()> {
        while let Some(c) = self.peek() {
            self.pos += 1;
            if c == b'\n' {
                self.line += 1;
                return Ok(());
            }
        }
        Err(self.fault(ErrorKind::Truncated, "the file ends inside the header"))
    }

    /// The current line number.
    pub(crate) fn line(&self) -> usize {
        self.line
    }
}

impl Source for TextSource<'_> {
    fn read_key(&mut self) -> FResult<Option<u8>> {
        loop {
            match self.peek() {
                None => {
                    self.token_line = self.line;
                    return Ok(None);
                }
                Some(b'\n') => {
                    self.pos += 1;
                    self.line += 1;
                }
                Some(c) if c.is_ascii_whitespace() => self.pos += 1,
                Some(c) => {
                    self.token_line = self.line;
                    self.pos += 1;
                    return Ok(Some(c));
                }
            }
        }
    }

    fn read_uint(&mut self) -> FResult<u64> {
        self.skip_blanks();
        let rest = &self.data[self.pos..];
        let mut v: u64 = 0;
        let mut k = 0;
        while let Some(&c) = rest.get(k) {
            if !c.is_ascii_digit() {
                break;
            }
            v = v * 10 + u64::from(c - b'0');
            k += 1;
            if v > MAX_INDEX {
                return Err(self.fault(
                    ErrorKind::TooLarge,
                    format!(
                        "integer '{}' exceeds the format's limit {MAX_INDEX}",
                        show(self.token())
                    ),
                ));
            }
        }
        let delimited = rest
            .get(k)
            .is_none_or(|c| c.is_ascii_whitespace() || *c == b'#');
        if k == 0 || !delimited {
            return Err(self.expected("a non-negative integer"));
        }
        self.pos += k;
        Ok(v)
    }

    fn read_int(&mut self) -> FResult<i64> {
        self.skip_blanks();
        let tok = self.token();
        let digits = tok
            .strip_prefix(b"-")
            .or(tok.strip_prefix(b"+"))
            .unwrap_or(tok);
        if digits.is_empty() || digits.len() > 18 || !digits.iter().all(u8::is_ascii_digit) {
            return Err(self.expected("an integer"));
        }
        let v: i64 = std::str::from_utf8(tok)
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| self.expected("an integer"))?;
        self.pos += tok.len();
        Ok(v)
    }

    fn read_short(&mut self) -> FResult<f64> {
        self.read_int().map(|v| v as f64)
    }

    fn read_long(&mut self) -> FResult<f64> {
        self.read_int().map(|v| v as f64)
    }

    fn read_f64(&mut self) -> FResult<f64> {
        self.skip_blanks();
        let tok = self.token();
        // Fast path: small integers (most constants, indices written as numbers).
        let digits = tok.strip_prefix(b"-").unwrap_or(tok);
        if !digits.is_empty() && digits.len() <= 15 && digits.iter().all(u8::is_ascii_digit) {
            let v = digits
                .iter()
                .fold(0u64, |a, &c| a * 10 + u64::from(c - b'0')) as f64;
            self.pos += tok.len();
            return Ok(if digits.len() < tok.len() { -v } else { v });
        }
        let value: Option<f64> = std::str::from_utf8(tok).ok().and_then(|s| s.parse().ok());
        match value {
            Some(v) if !v.is_nan() => {
                self.pos += tok.len();
                Ok(v)
            }
            Some(_) => Err(self.fault(ErrorKind::Token, "NaN is not a valid number here")),
            None => Err(self.expected("a number")),
        }
    }

    fn read_name(&mut self) -> FResult<String> {
        self.skip_blanks();
        let tok = self.token();
        if tok.is_empty() {
            return Err(self.expected("a name"));
        }
        self.pos += tok.len();
        Ok(String::from_utf8_lossy(tok).into_owned())
    }

    fn end_line(&mut self) -> FResult<()> {
        self.skip_blanks();
        match self.peek() {
            None => Ok(()),
            Some(b'\n') | Some(b'#') => {
                match self.data[self.pos..].iter().position(|&c| c == b'\n') {
                    Some(k) => {
                        self.pos += k + 1;
                        self.line += 1;
                    }
                    None => self.pos = self.data.len(),
                }
                Ok(())
            }
            Some(_) => Err(self.fault(
                ErrorKind::Token,
                format!(
                    "unexpected '{}' at the end of the item (comments start with '#')",
                    show(self.token())
                ),
            )),
        }
    }

    fn location(&self) -> Location {
        Location::Line(self.token_line)
    }

    fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
}

/// The binary encoding: one key byte per item, 4-byte integers, 2-byte shorts, 8-byte
/// doubles, strings as a 4-byte length and the bytes; byte order from the header's
/// arithmetic kind.
pub(crate) struct BinarySource<'a> {
    data: &'a [u8],
    /// Offset of `data[0]` in the file.
    base: usize,
    pos: usize,
    token: usize,
    big_endian: bool,
}

impl<'a> BinarySource<'a> {
    /// A source over `data`, which starts at byte `base` of the file.
    pub(crate) fn new(data: &'a [u8], base: usize, big_endian: bool) -> Self {
        Self {
            data,
            base,
            pos: 0,
            token: 0,
            big_endian,
        }
    }

    fn take<const N: usize>(&mut self, what: &str) -> FResult<[u8; N]> {
        self.token = self.pos;
        if self.data.len() - self.pos < N {
            return Err(Fault::new(
                self.location(),
                ErrorKind::Truncated,
                format!("the file ends where {what} ({N} bytes) was expected"),
            ));
        }
        let mut b = [0u8; N];
        b.copy_from_slice(&self.data[self.pos..self.pos + N]);
        if self.big_endian {
            b.reverse();
        }
        self.pos += N;
        Ok(b)
    }

    fn int(&mut self) -> FResult<i32> {
        self.take::<4>("an integer").map(i32::from_le_bytes)
    }

    fn bytes(&mut self) -> FResult<&'a [u8]> {
        let len = self.int()?;
        if len < 0 {
            return Err(Fault::new(
                self.location(),
                ErrorKind::Token,
                format!("negative string length {len}"),
            ));
        }
        let len = len as usize;
        if len > self.data.len() - self.pos {
            return Err(Fault::new(
                self.location(),
                ErrorKind::Truncated,
                "the file ends inside a string",
            ));
        }
        let s = &self.data[self.pos..self.pos + len];
        self.pos += len;
        Ok(s)
    }
}

impl Source for BinarySource<'_> {
    fn read_key(&mut self) -> FResult<Option<u8>> {
        self.token = self.pos;
        match self.data.get(self.pos) {
            None => Ok(None),
            Some(&c) => {
                self.pos += 1;
                Ok(Some(c))
            }
        }
    }

    fn read_uint(&mut self) -> FResult<u64> {
        let v = self.int()?;
        if v < 0 {
            return Err(Fault::new(
                self.location(),
                ErrorKind::Token,
                format!("expected a non-negative integer, found {v}"),
            ));
        }
        Ok(v as u64)
    }

    fn read_int(&mut self) -> FResult<i64> {
        self.int().map(i64::from)
    }

    fn read_short(&mut self) -> FResult<f64> {
        self.take::<2>("a short integer")
            .map(|b| f64::from(i16::from_le_bytes(b)))
    }

    fn read_long(&mut self) -> FResult<f64> {
        self.int().map(f64::from)
    }

    fn read_f64(&mut self) -> FResult<f64> {
        let v = self.take::<8>("a double").map(f64::from_le_bytes)?;
        if v.is_nan() {
            return Err(Fault::new(
                self.location(),
                ErrorKind::Token,
                "NaN is not a valid number here",
            ));
        }
        Ok(v)
    }

    fn read_name(&mut self) -> FResult<String> {
        self.bytes()
            .map(|b| String::from_utf8_lossy(b).into_owned())
    }

    fn end_line(&mut self) -> FResult<()> {
        Ok(())
    }

    fn location(&self) -> Location {
        Location::Offset(self.base + self.token)
    }

    fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
}

/// Wraps a source and writes every token it reads in the binary encoding (little-endian):
/// the text-to-binary converter.
pub(crate) struct Recorder<S> {
    pub inner: S,
    pub out: Vec<u8>,
}

impl<S: Source> Source for Recorder<S> {
    fn read_key(&mut self) -> FResult<Option<u8>> {
        let k = self.inner.read_key()?;
        if let Some(c) = k {
            self.out.push(c);
        }
        Ok(k)
    }
    fn read_uint(&mut self) -> FResult<u64> {
        let v = self.inner.read_uint()?;
        self.out.extend_from_slice(&(v as i32).to_le_bytes());
        Ok(v)
    }
    fn read_int(&mut self) -> FResult<i64> {
        let v = self.inner.read_int()?;
        let w = i32::try_from(v).map_err(|_| {
            Fault::new(
                self.inner.location(),
                ErrorKind::TooLarge,
                format!("integer {v} does not fit the binary format"),
            )
        })?;
        self.out.extend_from_slice(&w.to_le_bytes());
        Ok(v)
    }
    fn read_short(&mut self) -> FResult<f64> {
        let v = self.inner.read_short()?;
        self.out.extend_from_slice(&(v as i16).to_le_bytes());
        Ok(v)
    }
    fn read_long(&mut self) -> FResult<f64> {
        let v = self.inner.read_long()?;
        self.out.extend_from_slice(&(v as i32).to_le_bytes());
        Ok(v)
    }
    fn read_f64(&mut self) -> FResult<f64> {
        let v = self.inner.read_f64()?;
        self.out.extend_from_slice(&v.to_le_bytes());
        Ok(v)
    }
    fn read_name(&mut self) -> FResult<String> {
        let s = self.inner.read_name()?;
        self.out.extend_from_slice(&(s.len() as i32).to_le_bytes());
        self.out.extend_from_slice(s.as_bytes());
        Ok(s)
    }
    fn end_line(&mut self) -> FResult<()> {
        self.inner.end_line()
    }
    fn location(&self) -> Location {
        self.inner.location()
    }
    fn remaining(&self) -> usize {
        self.inner.remaining()
    }
}
