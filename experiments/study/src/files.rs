//! Output files written whole or not at all.

use anyhow::Context;
use std::io::Write;
use std::path::Path;

/// Write `contents` to `path` atomically: a temporary file beside it (tempfile), synced, then
/// renamed over `path`, so a failure never leaves a partial file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let result = (|| -> std::io::Result<()> {
        let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
        tmp.write_all(contents)?;
        publish(tmp, path)
    })();
    result.with_context(|| format!("writing {}", path.display()))
}

/// Sync a finished temporary file and rename it over `path`, readable by all as an ordinary
/// output file is (a temporary file is created private to its owner).
pub fn publish(tmp: tempfile::NamedTempFile, path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
