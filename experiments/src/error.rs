//! Input the user can fix ([`BadInput`], exit code 2) and reading files named on the command
//! line.

use std::path::Path;

/// Input the user can fix: reported with exit code 2 and one message naming the field.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// Work stopped by Ctrl-C: reported with exit code 130 and a message that says what was kept
/// and how to go on.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

/// Shorthand for returning a [`BadInput`].
pub fn bad_input<T>(message: impl Into<String>) -> anyhow::Result<T> {
    Err(BadInput(message.into()).into())
}

/// `println!` that returns the write error instead of panicking on it: `uavc … | head` closes
/// the pipe early, and [`crate::cli::main`] ends quietly on a broken pipe.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?;
    }};
}

/// `print!` that returns the write error instead of panicking on it (see `outln!`).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)?;
    }};
}

/// Whether `error` comes from writing to a pipe whose reader has gone.
pub fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Read a file given on the command line; a missing or unreadable file is bad input.
pub fn read_input(path: &Path) -> anyhow::Result<String> {
    std::fs::read_to_string(path)
        .or_else(|e| bad_input(format!("cannot read {}: {e}", path.display())))
}
