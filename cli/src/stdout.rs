//! Standard output for every command: buffered, and every write error (a full disk, a closed
//! pipe, `/dev/full`) is an error of the command (exit 2) instead of a panic in `print!`.

use std::io::{self, BufWriter, Write};

use crate::CliError;

/// Buffered standard output whose errors are reported, not panicked on.
pub struct Stdout(BufWriter<io::StdoutLock<'static>>);

impl Stdout {
    /// Locks standard output for this command.
    pub fn new() -> Stdout {
        Stdout(BufWriter::with_capacity(1 << 16, io::stdout().lock()))
    }

    /// Writes `text` (a command's whole output, or a line of it).
    pub fn text(&mut self, text: &str) -> Result<(), CliError> {
        self.0.write_all(text.as_bytes()).map_err(stdout_error)
    }

    /// Flushes, reporting any error of the writes so far.
    pub fn finish(mut self) -> Result<(), CliError> {
        self.0.flush().map_err(stdout_error)
    }
}

impl Default for Stdout {
    fn default() -> Self {
        Stdout::new()
    }
}

impl Write for Stdout {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0.write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
}

/// The error of a failed write to standard output.
pub fn stdout_error(source: io::Error) -> CliError {
    CliError::Io {
        path: "<stdout>".into(),
        source,
    }
}

/// Writes a whole command output to standard output.
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = Stdout::new();
    out.text(text)?;
    out.finish()
}
