//! Unpacking a `.fmu` safely: every entry must stay inside the temporary directory, which is
//! removed when the returned [`tempfile::TempDir`] is dropped (on every error path too), and
//! the archive must stay within [`UnpackLimits`], so that an archive bomb is refused instead
//! of filling the memory or the disk. Entries are streamed to disk, never held whole.

use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::OnceLock;

use super::ImportError;

/// The most an FMU may unpack to. Real FMUs stay far below the defaults (the largest of ours
/// unpacks to a few MB); an archive bomb does not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnpackLimits {
    /// Total size of every entry, unpacked (bytes).
    pub max_bytes: u64,
    /// Entries, files and directories.
    pub max_entries: usize,
}

impl UnpackLimits {
    /// 4 GiB and 100,000 entries.
    pub const DEFAULT: Self = Self {
        max_bytes: 4 << 30,
        max_entries: 100_000,
    };
}

impl Default for UnpackLimits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The environment variable `cosim` reads [`UnpackLimits::max_bytes`] from, when its command
/// line does not set it; a sweep sets it for its runs.
pub const UNPACKED_BYTES_ENV: &str = "COSIM_MAX_UNPACKED_BYTES";

/// The environment variable for [`UnpackLimits::max_entries`], as [`UNPACKED_BYTES_ENV`].
pub const FMU_ENTRIES_ENV: &str = "COSIM_MAX_FMU_ENTRIES";

/// The process's limits, set once by the command line.
static LIMITS: OnceLock<UnpackLimits> = OnceLock::new();

/// Sets the limits [`unpack`] applies for the rest of the process; `false` when they were
/// already set (the first setting stays).
pub fn set_limits(limits: UnpackLimits) -> bool {
    LIMITS.set(limits).is_ok()
}

/// The limits [`unpack`] applies: those of [`set_limits`], else [`UnpackLimits::DEFAULT`].
pub fn limits() -> UnpackLimits {
    LIMITS.get().copied().unwrap_or_default()
}

/// Refuses entry names that could escape the target directory: absolute paths, drive
/// letters, `..` components and backslashes (which some tools treat as separators).
pub(crate) fn safe_relative_path(name: &str) -> Option<PathBuf> {
    if name.contains('\\') || name.contains('\0') {
        return None;
    }
    let path = Path::new(name);
    let mut clean = PathBuf::new();
    for component in path.components() {
        match component {
            Component::Normal(part) => {
                if part.to_string_lossy().contains(':') {
                    return None;
                }
                clean.push(part);
            }
            Component::CurDir => {}
            Component::ParentDir | Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    (!clean.as_os_str().is_empty()).then_some(clean)
}

/// One entry to write, checked.
struct Entry {
    /// Its path inside the unpack directory.
    relative: PathBuf,
    /// Whether it is a directory.
    is_dir: bool,
}

/// Unpacks `fmu` into a new temporary directory within the process's [`limits`].
pub fn unpack(fmu: &Path) -> Result<tempfile::TempDir, ImportError> {
    unpack_within(fmu, &limits())
}

/// Unpacks `fmu` into a new temporary directory, refusing it when it would unpack to more
/// than `limits` allow. Nothing is written unless every name is safe, the entries are few
/// enough and their declared sizes fit; the bytes actually inflated are counted as well,
/// since a declared size can lie.
pub fn unpack_within(fmu: &Path, limits: &UnpackLimits) -> Result<tempfile::TempDir, ImportError> {
    unpack_under(fmu, limits, &std::env::temp_dir())
}

/// [`unpack_within`] into a new directory under `parent`.
fn unpack_under(
    fmu: &Path,
    limits: &UnpackLimits,
    parent: &Path,
) -> Result<tempfile::TempDir, ImportError> {
    let file = std::fs::File::open(fmu).map_err(|e| ImportError::Io {
        path: fmu.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| ImportError::NotAZip {
        path: fmu.to_path_buf(),
        message: e.to_string(),
    })?;
    let bad = |message: String| ImportError::BadArchive {
        path: fmu.to_path_buf(),
        message,
    };
    if archive.len() > limits.max_entries {
        return Err(bad(format!(
            "{} entries, more than the limit of {} (cosim --max-fmu-entries raises it)",
            archive.len(),
            limits.max_entries
        )));
    }
    let too_large = || {
        bad(format!(
            "unpacks to more than the limit of {} bytes (cosim --max-unpacked-bytes raises it)",
            limits.max_bytes
        ))
    };
    let entries = check_entries(&mut archive, limits, &bad, &too_large)?;
    let dir = tempfile::Builder::new()
        .prefix("cosim-fmu-")
        .tempdir_in(parent)
        .map_err(|e| ImportError::Io {
            path: parent.to_path_buf(),
            message: e.to_string(),
        })?;
    let mut remaining = limits.max_bytes;
    for (index, entry) in entries.into_iter().enumerate() {
        let target = dir.path().join(&entry.relative);
        // Named by the FMU and the entry: the unpack directory is gone once this returns.
        let io = |e: std::io::Error| ImportError::Io {
            path: fmu.to_path_buf(),
            message: format!(
                "entry \"{}\": cannot write it: {e}",
                entry.relative.display()
            ),
        };
        if let Some(parent) = target.parent().filter(|p| !p.is_dir()) {
            if let Some(file) = first_file_on(dir.path(), parent) {
                return Err(bad(format!(
                    "entry \"{}\" lies under \"{}\", which the archive also holds as a file",
                    entry.relative.display(),
                    file.display()
                )));
            }
            std::fs::create_dir_all(parent).map_err(io)?;
        }
        // An earlier entry of the same name, of the other kind.
        if (entry.is_dir && target.is_file()) || (!entry.is_dir && target.is_dir()) {
            return Err(bad(format!(
                "entry \"{}\" is both a file and a directory",
                entry.relative.display()
            )));
        }
        if entry.is_dir {
            std::fs::create_dir_all(&target).map_err(io)?;
            continue;
        }
        let mut source = archive.by_index(index).map_err(|e| bad(e.to_string()))?;
        // Written as a plain file whatever the entry claims (no symlinks: see check_entries).
        let mut sink = std::fs::File::create(&target).map_err(io)?;
        let written = std::io::copy(&mut (&mut source).take(remaining + 1), &mut sink)
            .map_err(|e| bad(format!("entry \"{}\": {e}", entry.relative.display())))?;
        if written > remaining {
            return Err(too_large());
        }
        remaining -= written;
    }
    Ok(dir)
}

/// Every entry's checked name, before anything is written: names that stay inside the
/// directory, no symbolic links, and declared sizes within `limits`.
fn check_entries<R: Read + std::io::Seek>(
    archive: &mut zip::ZipArchive<R>,
    limits: &UnpackLimits,
    bad: &dyn Fn(String) -> ImportError,
    too_large: &dyn Fn() -> ImportError,
) -> Result<Vec<Entry>, ImportError> {
    let mut entries = Vec::with_capacity(archive.len());
    let mut declared: u64 = 0;
    for index in 0..archive.len() {
        let entry = archive
            .by_index_raw(index)
            .map_err(|e| bad(e.to_string()))?;
        let name = entry.name().map_err(|e| bad(e.to_string()))?.into_owned();
        let Some(relative) = safe_relative_path(&name) else {
            return Err(bad(format!(
                "entry \"{name}\" would be written outside the unpack directory"
            )));
        };
        if entry.is_symlink() {
            return Err(bad(format!(
                "entry \"{name}\" is a symbolic link, which an FMU must not contain"
            )));
        }
        declared = declared.saturating_add(entry.size());
        if declared > limits.max_bytes {
            return Err(too_large());
        }
        entries.push(Entry {
            relative,
            is_dir: entry.is_dir(),
        });
    }
    Ok(entries)
}

/// The first path from `root` down to `dir` (inclusive) that is a file, if any.
fn first_file_on(root: &Path, dir: &Path) -> Option<PathBuf> {
    let relative = dir.strip_prefix(root).ok()?;
    let mut path = root.to_path_buf();
    for component in relative.components() {
        path.push(component);
        if path.is_file() {
            return path.strip_prefix(root).ok().map(Path::to_path_buf);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use std::io::Write;
    use std::path::{Path, PathBuf};

    use super::{UnpackLimits, safe_relative_path, unpack_under, unpack_within};

    /// A zip at `dir/name` with `entries` (name, bytes; a name ending in `/` is a directory).
    fn zip_with(dir: &Path, name: &str, entries: &[(&str, Vec<u8>)]) -> PathBuf {
        let path = dir.join(name);
        let mut writer = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        for (entry, bytes) in entries {
            if let Some(directory) = entry.strip_suffix('/') {
                writer.add_directory(directory, options).unwrap();
            } else {
                writer.start_file(*entry, options).unwrap();
                writer.write_all(bytes).unwrap();
            }
        }
        writer.finish().unwrap();
        path
    }

    #[test]
    fn an_archive_above_the_size_limit_is_refused_and_leaves_no_directory() {
        let dir = tempfile::tempdir().unwrap();
        // 8 MiB of zeros deflate to a few kB: a small bomb.
        let bomb = zip_with(
            dir.path(),
            "bomb.fmu",
            &[("resources/zeros", vec![0; 8 << 20])],
        );
        let limits = UnpackLimits {
            max_bytes: 1 << 20,
            ..UnpackLimits::DEFAULT
        };
        let parent = dir.path().join("unpack");
        std::fs::create_dir(&parent).unwrap();
        let error = unpack_under(&bomb, &limits, &parent)
            .unwrap_err()
            .to_string();
        assert!(error.contains("bomb.fmu"), "{error}");
        assert!(error.contains("1048576 bytes"), "{error}");
        assert!(error.contains("--max-unpacked-bytes"), "{error}");
        let left = std::fs::read_dir(&parent).unwrap().count();
        assert_eq!(left, 0, "the unpack directory was left behind");
        let roomy = UnpackLimits {
            max_bytes: 8 << 20,
            ..UnpackLimits::DEFAULT
        };
        let unpacked = unpack_within(&bomb, &roomy).unwrap();
        let size = std::fs::metadata(unpacked.path().join("resources/zeros")).unwrap();
        assert_eq!(size.len(), 8 << 20);
    }

    #[test]
    fn the_size_limit_counts_every_entry_together() {
        let dir = tempfile::tempdir().unwrap();
        let entries: Vec<(String, Vec<u8>)> = (0..4)
            .map(|i| (format!("resources/{i}"), vec![1; 1000]))
            .collect();
        let entries: Vec<(&str, Vec<u8>)> = entries
            .iter()
            .map(|(n, b)| (n.as_str(), b.clone()))
            .collect();
        let fmu = zip_with(dir.path(), "four.fmu", &entries);
        let limits = |max_bytes| UnpackLimits {
            max_bytes,
            ..UnpackLimits::DEFAULT
        };
        assert!(unpack_within(&fmu, &limits(4000)).is_ok());
        assert!(unpack_within(&fmu, &limits(3999)).is_err());
    }

    #[test]
    fn an_archive_with_too_many_entries_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let names: Vec<String> = (0..50).map(|i| format!("resources/{i}")).collect();
        let entries: Vec<(&str, Vec<u8>)> = names.iter().map(|n| (n.as_str(), vec![])).collect();
        let fmu = zip_with(dir.path(), "many.fmu", &entries);
        let limits = UnpackLimits {
            max_entries: 49,
            ..UnpackLimits::DEFAULT
        };
        let error = unpack_within(&fmu, &limits).unwrap_err().to_string();
        assert!(error.contains("many.fmu: 50 entries"), "{error}");
        assert!(error.contains("limit of 49"), "{error}");
        assert!(error.contains("--max-fmu-entries"), "{error}");
    }

    #[test]
    fn symbolic_links_and_file_directory_clashes_get_their_own_message() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("link.fmu");
        let mut writer = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        writer.add_symlink("resources", "/etc", options).unwrap();
        writer.start_file("resources/a", options).unwrap();
        writer.finish().unwrap();
        let error = unpack_within(&path, &UnpackLimits::DEFAULT)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("\"resources\" is a symbolic link"),
            "{error}"
        );
        let clash = zip_with(
            dir.path(),
            "clash.fmu",
            &[("resources", vec![1]), ("resources/a", vec![2])],
        );
        let error = unpack_within(&clash, &UnpackLimits::DEFAULT)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("which the archive also holds as a file"),
            "{error}"
        );
    }

    #[test]
    fn only_names_inside_the_directory_pass() {
        assert!(safe_relative_path("modelDescription.xml").is_some());
        assert!(safe_relative_path("binaries/linux64/M.so").is_some());
        assert!(safe_relative_path("./resources/a.csv").is_some());
        for evil in [
            "../evil",
            "resources/../../evil",
            "/etc/passwd",
            "C:/evil",
            "c:evil",
            "..\\evil",
            "a\\..\\..\\evil",
            "",
            ".",
        ] {
            assert!(safe_relative_path(evil).is_none(), "{evil}");
        }
    }
}
