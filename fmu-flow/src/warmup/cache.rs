//! Developed initial flows on disk, so that a rerun with the same parameters starts from the
//! warmed-up flow at once instead of running the warm-up again.
//!
//! A cache entry is the whole [`FlowSimulation`] after its warm-up, in a file named by a
//! 64-bit FNV-1a hash of everything the warmed-up flow depends on: the settings (geometry,
//! grid, fluid, the parts' spans, Mach limit, subgrid model, turbulence), the initial
//! kinematics, the start time, the warm-up time, this crate's version and [`FORMAT`]. The
//! file repeats the hashed key, so a hash collision reads as a miss, not as a wrong flow.
//! Files are written to a temporary name and renamed, so a crashed or concurrent run never
//! leaves a half file under an entry's name.
//!
//! Bump [`FORMAT`] whenever a change to the solver changes its results: an old entry would
//! otherwise hand the new code the old code's flow.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use flow_solver::kinematics::Kinematics;
use flow_solver::simulation::{FlowSettings, FlowSimulation};

/// The cache format and solver revision; part of every key.
pub const FORMAT: u32 = 6;

/// The first bytes of every entry.
const MAGIC: &[u8; 8] = b"FLOWWARM";

/// What a warmed-up flow depends on.
#[derive(Serialize)]
struct Key<'a> {
    version: &'static str,
    format: u32,
    settings: &'a FlowSettings,
    kinematics: &'a Kinematics,
    start_time: f64,
    warmup_time: f64,
}

/// A directory of warmed-up flows.
#[derive(Clone, Debug, PartialEq)]
pub struct WarmupCache {
    dir: PathBuf,
}

/// Why an entry could not be stored.
#[derive(Debug, thiserror::Error)]
#[error("warm-up cache {}: {reason}", path.display())]
pub struct CacheError {
    /// The file or directory.
    pub path: PathBuf,
    /// What went wrong.
    pub reason: String,
}

impl WarmupCache {
    /// A cache in `dir` (created when the first entry is stored).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The user's cache directory for this crate: `$XDG_CACHE_HOME/fmu-flow`, else
    /// `$HOME/.cache/fmu-flow`; `None` when neither variable is set.
    pub fn default_dir() -> Option<PathBuf> {
        let base = match std::env::var_os("XDG_CACHE_HOME") {
            Some(dir) if !dir.is_empty() => PathBuf::from(dir),
            _ => PathBuf::from(std::env::var_os("HOME")?).join(".cache"),
        };
        Some(base.join("fmu-flow"))
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The key bytes and the entry's file for a flow warmed up from `kinematics` at
    /// `start_time` for `warmup_time` s with `settings`.
    fn entry(
        &self,
        settings: &FlowSettings,
        kinematics: &Kinematics,
        start_time: f64,
        warmup_time: f64,
    ) -> (Vec<u8>, PathBuf) {
        let key = Key {
            version: env!("CARGO_PKG_VERSION"),
            format: FORMAT,
            settings,
            kinematics,
            start_time,
            warmup_time,
        };
        // Serializing plain data into memory cannot fail.
        let bytes = postcard::to_allocvec(&key).unwrap_or_default();
        let name = format!("warmup-{:016x}.bin", fnv1a(&bytes));
        (bytes, self.dir.join(name))
    }

    /// The cached warmed-up flow for these inputs, if there is a readable entry for them.
    pub fn load(
        &self,
        settings: &FlowSettings,
        kinematics: &Kinematics,
        start_time: f64,
        warmup_time: f64,
    ) -> Option<FlowSimulation> {
        let (key, file) = self.entry(settings, kinematics, start_time, warmup_time);
        let bytes = std::fs::read(file).ok()?;
        let rest = bytes.strip_prefix(MAGIC.as_slice())?;
        let (length, rest) = rest.split_first_chunk::<8>()?;
        let length = usize::try_from(u64::from_le_bytes(*length)).ok()?;
        let (stored_key, payload) = rest.split_at_checked(length)?;
        if stored_key != key {
            return None;
        }
        postcard::from_bytes(payload).ok()
    }

    /// Stores `simulation`, just warmed up from these inputs.
    pub fn store(
        &self,
        settings: &FlowSettings,
        kinematics: &Kinematics,
        start_time: f64,
        warmup_time: f64,
        simulation: &FlowSimulation,
    ) -> Result<PathBuf, CacheError> {
        let (key, file) = self.entry(settings, kinematics, start_time, warmup_time);
        let fail = |path: &Path, e: &dyn std::fmt::Display| CacheError {
            path: path.to_owned(),
            reason: e.to_string(),
        };
        std::fs::create_dir_all(&self.dir).map_err(|e| fail(&self.dir, &e))?;
        let payload = postcard::to_allocvec(simulation).map_err(|e| fail(&file, &e))?;
        let temporary = file.with_extension(format!("tmp-{}", std::process::id()));
        let write = || -> std::io::Result<()> {
            let mut out = std::io::BufWriter::new(std::fs::File::create(&temporary)?);
            out.write_all(MAGIC)?;
            out.write_all(&(key.len() as u64).to_le_bytes())?;
            out.write_all(&key)?;
            out.write_all(&payload)?;
            out.into_inner().map_err(|e| e.into_error())?.sync_all()?;
            std::fs::rename(&temporary, &file)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&temporary);
            fail(&file, &e)
        })?;
        Ok(file)
    }
}

/// The 64-bit FNV-1a hash of `bytes`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &byte| {
        (hash ^ byte as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
