//! Writing a file whole: to a temporary file beside it, renamed into place,
//! so that no partial file is ever left under its name.

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Where `path` is written before it is renamed into place:
/// `NAME.partial` beside it.
pub fn partial(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    path.with_file_name(name)
}

/// Writes `text` to `path` through [`partial`].
pub fn write_whole(path: &Path, text: &str) -> Result<()> {
    let temporary = partial(path);
    std::fs::write(&temporary, text)
        .with_context(|| format!("cannot write `{}`", path.display()))?;
    std::fs::rename(&temporary, path).with_context(|| format!("cannot write `{}`", path.display()))
}
