//! Input the user can fix ([`BadInput`]: the command line reports it with exit code 2) and
//! reading the files a user names.

use std::path::Path;

/// Input the user can fix: reported with exit code 2 and one message naming the field.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// Shorthand for returning a [`BadInput`].
pub fn bad_input<T>(message: impl Into<String>) -> anyhow::Result<T> {
    Err(BadInput(message.into()).into())
}

/// Read a file given by the user; a missing or unreadable file is bad input.
pub fn read_input(path: &Path) -> anyhow::Result<String> {
    std::fs::read_to_string(path)
        .or_else(|e| bad_input(format!("cannot read {}: {e}", path.display())))
}
