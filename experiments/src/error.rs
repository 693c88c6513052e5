//! How the command line ends: input the user can fix ([`BadInput`], exit code 2; the study
//! crate's, with [`read_input`]), work stopped by Ctrl-C ([`Interrupted`], exit code 130),
//! printing that returns a closed pipe as an error (`outln!`, `out!`, [`is_broken_pipe`]).

pub use uav_coalitions_study::error::{bad_input, read_input, BadInput};

/// Work stopped by Ctrl-C: reported with exit code 130 and a message that says what was kept
/// and how to go on.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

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
