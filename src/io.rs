//! Files written atomically (write a temporary file in the same folder, then
//! rename it into place), so an interrupted run never leaves a half-written
//! result behind.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file could not be written: the path and what failed there.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The folder could not be created.
    #[error("{}: cannot create the folder: {cause}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The underlying I/O error.
        cause: std::io::Error,
    },
    /// The path names no file.
    #[error("{}: the output path has no file name", path.display())]
    NoFileName {
        /// The path given.
        path: PathBuf,
    },
    /// The temporary file could not be created.
    #[error("{}: cannot create: {cause}", path.display())]
    Create {
        /// The temporary file.
        path: PathBuf,
        /// The underlying I/O error.
        cause: std::io::Error,
    },
    /// The temporary file could not be written or synced to disk.
    #[error("{}: cannot write: {cause}", path.display())]
    Write {
        /// The temporary file.
        path: PathBuf,
        /// The underlying I/O error.
        cause: std::io::Error,
    },
    /// The temporary file could not be renamed to the final path.
    #[error("{}: cannot rename into place: {cause}", path.display())]
    Rename {
        /// The final path.
        path: PathBuf,
        /// The underlying I/O error.
        cause: std::io::Error,
    },
    /// A folder's lock file could not be opened or locked.
    #[error("{}: cannot take the lock: {cause}", path.display())]
    Lock {
        /// The lock file.
        path: PathBuf,
        /// The underlying I/O error.
        cause: std::io::Error,
    },
    /// The value could not be encoded as JSON.
    #[error("{}: cannot encode as JSON: {cause}", path.display())]
    Json {
        /// The file the value was for.
        path: PathBuf,
        /// The encoding error.
        cause: serde_json::Error,
    },
}

/// A temporary file's name begins and ends with these (`temporary_name`).
const TEMPORARY_PREFIX: &str = ".";
const TEMPORARY_SUFFIX: &str = ".tmp";

/// The temporary file `write_atomic` writes `name` through: hidden, and
/// named after the writing process.
fn temporary_name(name: &str) -> String {
    format!(
        "{TEMPORARY_PREFIX}{name}.{}{TEMPORARY_SUFFIX}",
        std::process::id()
    )
}

/// Whether `name` is one `temporary_name` makes.
fn is_temporary_name(name: &str) -> bool {
    name.starts_with(TEMPORARY_PREFIX) && name.ends_with(TEMPORARY_SUFFIX)
}

/// Removes the temporary files that writers killed in the middle of
/// `write_atomic` left in `folder` (the caller holds the folder: no other
/// writer is at work there).
pub fn remove_stale_temporaries(folder: &Path) {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if is_temporary_name(&name) {
            // one that cannot be removed is left: it is never read
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(folder).map_err(|cause| WriteError::Folder {
        path: folder.to_path_buf(),
        cause,
    })?;
    let name = path
        .file_name()
        .ok_or_else(|| WriteError::NoFileName {
            path: path.to_path_buf(),
        })?
        .to_string_lossy();
    let temporary = folder.join(temporary_name(&name));
    let mut file = std::fs::File::create(&temporary).map_err(|cause| WriteError::Create {
        path: temporary.clone(),
        cause,
    })?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(|cause| WriteError::Write {
            path: temporary.clone(),
            cause,
        })?;
    std::fs::rename(&temporary, path).map_err(|cause| WriteError::Rename {
        path: path.to_path_buf(),
        cause,
    })
}

/// A value as JSON, written atomically.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), WriteError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|cause| WriteError::Json {
        path: path.to_path_buf(),
        cause,
    })?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_leftovers_removed_are_exactly_the_temporary_files_a_writer_makes() {
        assert!(is_temporary_name(&temporary_name("snapshot-00.csv")));
        for kept in [
            "snapshot-00.csv",
            ".snapshot-00.csv",
            "summary.tmp",
            ".claim",
        ] {
            assert!(!is_temporary_name(kept), "{kept}");
        }
    }
}
