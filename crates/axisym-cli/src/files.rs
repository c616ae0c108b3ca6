//! Writing a file whole: to a temporary file beside it, renamed into place,
//! so that no partial file is ever left under its name. A path that names
//! no regular file but a device, a pipe or a terminal (`/dev/null`,
//! `/dev/stdout`) is written in place: renaming over it would replace the
//! device with a regular file, for every program on the machine.

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Where `path` is written before it is renamed into place:
/// `NAME.partial` beside it.
pub fn partial(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    path.with_file_name(name)
}

/// Whether `path` exists and is neither a regular file nor a folder (a
/// device, a pipe, a terminal, a socket): written in place, never through
/// [`partial`].
pub fn is_stream(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Writes `text` to `path` through [`partial`] (in place where
/// [`is_stream`]).
pub fn write_whole(path: &Path, text: &str) -> Result<()> {
    if is_stream(path) {
        return std::fs::write(path, text)
            .with_context(|| format!("cannot write `{}`", path.display()));
    }
    let temporary = partial(path);
    std::fs::write(&temporary, text)
        .with_context(|| format!("cannot write `{}`", path.display()))?;
    std::fs::rename(&temporary, path).with_context(|| format!("cannot write `{}`", path.display()))
}
