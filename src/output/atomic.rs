//! Atomic, non-clobbering file output: a result is written to a temporary file beside its final
//! name and renamed into place only when complete, so that a failure or Ctrl-C never leaves a
//! half-written file under the final name; an existing file is replaced only when asked.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Refuses an existing `path` unless `force` is set.
pub fn check_writable(path: &Path, force: bool) -> Result<()> {
    if path.exists() && !force {
        return Err(Error::OutputExists(path.to_path_buf()));
    }
    Ok(())
}

/// Temporary name beside `path`, keeping its extension (some writers choose the format by
/// extension): `dir/.name.tmp-<pid>-<n>.ext`.
pub fn temporary_path(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let name = format!(".{stem}.tmp-{}-{n}{ext}", std::process::id());
    path.with_file_name(name)
}

/// Creates the parent folder of `path` if needed.
pub fn ensure_parent(path: &Path) -> Result<()> {
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|source| Error::Io {
                context: format!("cannot create folder {}", parent.display()),
                source,
            })?;
        }
    }
    Ok(())
}

/// Writes a file atomically: `write` fills the temporary path it is given; on success the
/// temporary file is renamed to `path`, on failure it is removed.
pub fn write_with<F>(path: &Path, force: bool, write: F) -> Result<()>
where
    F: FnOnce(&Path) -> Result<()>,
{
    check_writable(path, force)?;
    ensure_parent(path)?;
    let tmp = temporary_path(path);
    match write(&tmp) {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|source| {
            let _ = std::fs::remove_file(&tmp);
            Error::Io {
                context: format!("cannot move {} to {}", tmp.display(), path.display()),
                source,
            }
        }),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Writes bytes atomically.
pub fn write_bytes(path: &Path, force: bool, bytes: &[u8]) -> Result<()> {
    write_with(path, force, |tmp| {
        std::fs::write(tmp, bytes).map_err(|source| Error::Io {
            context: format!("cannot write {}", tmp.display()),
            source,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn existing_file_is_not_replaced_without_force() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_bytes(&path, false, b"one").unwrap();
        assert!(matches!(
            write_bytes(&path, false, b"two"),
            Err(Error::OutputExists(_))
        ));
        assert_eq!(std::fs::read(&path).unwrap(), b"one");
        write_bytes(&path, true, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
    }

    #[test]
    fn failed_write_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("b.h5");
        let r = write_with(&path, false, |tmp| {
            std::fs::write(tmp, b"partial").unwrap();
            Err(Error::Numerical("boom".into()))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
