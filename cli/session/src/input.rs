//! Reading an input file once, at a cost bounded before it is paid: a byte cap (an endless
//! pipe or a device such as `/dev/zero` is stopped with a clear error), a cap on the length of
//! a line for the line-oriented formats (the CSV reader would otherwise grow one record
//! without bound on input with no newline), and a single open of the file, so that a pipe
//! (`--data /dev/stdin`) works.

use std::io::{self, Read};
use std::path::Path;

use crate::Error;

/// The longest line a CSV input may have (1 MiB): a row of a 26-joint arm's 104 columns is
/// about 2.5 KiB; `/dev/zero` or a binary file has no newline and is refused after this many
/// bytes instead of filling memory.
pub const MAX_LINE_BYTES: u64 = 1 << 20;

/// A reader that fails once more than `cap` bytes were read in all, or (with `max_line`)
/// more than `max_line` bytes without a newline. The error is [`io::ErrorKind::InvalidData`]
/// with a message that says which limit, so the format readers pass it on as their error.
pub struct Bounded<R> {
    inner: R,
    total: u64,
    cap: u64,
    line: u64,
    max_line: Option<u64>,
}

impl<R: Read> Bounded<R> {
    /// At most `cap` bytes of `inner`; lines of any length.
    pub fn new(inner: R, cap: u64) -> Self {
        Self {
            inner,
            total: 0,
            cap,
            line: 0,
            max_line: None,
        }
    }

    /// At most `cap` bytes of `inner`, in lines of at most [`MAX_LINE_BYTES`].
    pub fn lines(inner: R, cap: u64) -> Self {
        Self {
            max_line: Some(MAX_LINE_BYTES),
            ..Self::new(inner, cap)
        }
    }
}

impl<R: Read> Read for Bounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        // One byte beyond the cap is read, so that a file of exactly `cap` bytes passes.
        let room = (self.cap + 1).saturating_sub(self.total);
        let want = buf.len().min(usize::try_from(room).unwrap_or(usize::MAX));
        let got = self.inner.read(&mut buf[..want])?;
        self.total += got as u64;
        if self.total > self.cap {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("larger than the limit of {} bytes", self.cap),
            ));
        }
        if let Some(max) = self.max_line {
            for &b in &buf[..got] {
                self.line = if b == b'\n' { 0 } else { self.line + 1 };
                if self.line > max {
                    return Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        format!("a line longer than the limit of {max} bytes (not a text file?)"),
                    ));
                }
            }
        }
        Ok(got)
    }
}

/// Opens `path` once, for reading.
pub(crate) fn open(path: &Path) -> Result<std::fs::File, Error> {
    std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A reader that yields bytes already read, then the rest of the input.
pub(crate) type Replay<R> = io::Chain<io::Cursor<Vec<u8>>, R>;

/// The first up to `n` bytes of `r`, and a reader that yields them again followed by the rest:
/// looking ahead without reading the file a second time.
pub(crate) fn peek<R: Read>(mut r: R, n: usize) -> io::Result<(Vec<u8>, Replay<R>)> {
    let mut head = vec![0; n];
    let mut len = 0;
    while len < n {
        match r.read(&mut head[len..]) {
            Ok(0) => break,
            Ok(k) => len += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    head.truncate(len);
    Ok((head.clone(), io::Cursor::new(head).chain(r)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_of_exactly_the_cap_passes_one_byte_more_fails() {
        let mut out = Vec::new();
        Bounded::new(&[1u8; 10][..], 10)
            .read_to_end(&mut out)
            .unwrap();
        assert_eq!(out.len(), 10);
        let e = Bounded::new(&[1u8; 11][..], 10)
            .read_to_end(&mut Vec::new())
            .unwrap_err();
        assert!(e.to_string().contains("limit of 10 bytes"), "{e}");
    }

    #[test]
    fn an_endless_line_fails_at_the_line_cap() {
        let e = Bounded::lines(io::repeat(0).take(1 << 30), 1 << 40)
            .read_to_end(&mut Vec::new())
            .unwrap_err();
        assert!(e.to_string().contains("a line longer"), "{e}");
    }

    #[test]
    fn peek_gives_the_head_back() {
        let (head, mut rest) = peek(&b"hello world"[..], 5).unwrap();
        assert_eq!(head, b"hello");
        let mut all = String::new();
        rest.read_to_string(&mut all).unwrap();
        assert_eq!(all, "hello world");
    }
}
