//! One run per output directory: a run holds an exclusive lock on `<out>/.cosim.lock` (with
//! its pid inside) while it writes, so a second run into the same directory fails at once
//! with the holder's pid instead of mixing its rows into the first one's table. The lock is
//! the operating system's (`flock`), so it goes with the process however that ends; the
//! file stays, since removing it could let a third run lock a new file beside a holder.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// Name of the lock file in the output directory.
pub const LOCK_FILE: &str = ".cosim.lock";

/// Why the output directory cannot be taken.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds it.
    #[error(
        "output directory {} is in use by another cosim run (pid {holder}); wait for it to end or choose another --out",
        dir.display()
    )]
    Held {
        /// The output directory.
        dir: PathBuf,
        /// The holder's pid, as its lock file says ("unknown" if unreadable).
        holder: String,
    },
    /// The lock file cannot be opened or locked.
    #[error("cannot lock {}: {message}", path.display())]
    Io {
        /// The lock file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The lock on an output directory, released when dropped (or when the process ends).
#[derive(Debug)]
pub struct OutputLock {
    /// The locked file; the lock lives as long as it is open.
    _file: File,
}

impl OutputLock {
    /// Takes `dir`'s lock (the directory must exist), or says who holds it.
    pub fn take(dir: &Path) -> Result<Self, LockError> {
        let path = dir.join(LOCK_FILE);
        let io = |e: std::io::Error| LockError::Io {
            path: path.clone(),
            message: e.to_string(),
        };
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io)?;
        // fs4's, as std's `File::try_lock` is newer than the workspace's minimum Rust.
        match fs4::FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = holder.trim();
                return Err(LockError::Held {
                    dir: dir.to_path_buf(),
                    holder: if holder.is_empty() {
                        "unknown".into()
                    } else {
                        holder.to_owned()
                    },
                });
            }
            Err(fs4::TryLockError::Error(e)) => return Err(io(e)),
        }
        file.set_len(0).map_err(io)?;
        file.rewind().map_err(io)?;
        writeln!(file, "{}", std::process::id()).map_err(io)?;
        file.flush().map_err(io)?;
        Ok(Self { _file: file })
    }
}

#[cfg(test)]
mod tests {
    use super::{LockError, OutputLock};

    #[test]
    fn a_second_lock_on_the_same_directory_names_the_holder() {
        let dir = tempfile::tempdir().unwrap();
        let first = OutputLock::take(dir.path()).unwrap();
        let error = OutputLock::take(dir.path()).unwrap_err();
        let LockError::Held { holder, .. } = &error else {
            panic!("{error}");
        };
        assert_eq!(*holder, std::process::id().to_string());
        assert!(error.to_string().contains("in use by another cosim run"));
        drop(first);
        OutputLock::take(dir.path()).expect("free again once the holder is gone");
    }
}
