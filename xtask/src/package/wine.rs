//! What the Wine test needs beside the win64 build: Wine 8.0 (Debian 12's) lacks
//! `bcryptprimitives.dll`, whose `ProcessPrng` Rust's standard library imports on Windows,
//! so the test puts a small stand-in (`tests/wine/bcryptprimitives.c`, on advapi32's
//! `RtlGenRandom`) next to `cosim.exe`. It is built with the venv's zig, never shipped.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::{python, run};

/// The stand-in's source, relative to the workspace root.
pub const SHIM_SOURCE: &str = "tests/wine/bcryptprimitives.c";

/// Builds the stand-in into `<target>/wine/bcryptprimitives.dll`; returns its path.
pub fn build_shim(root: &Path) -> Result<PathBuf> {
    let python = python::ensure_venv(root)?;
    let dir = super::target_dir(root).join("wine");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let dll = dir.join("bcryptprimitives.dll");
    let out = dll.to_string_lossy().into_owned();
    run(
        root,
        &python.to_string_lossy(),
        &[
            "-m",
            "ziglang",
            "cc",
            "-shared",
            "-target",
            "x86_64-windows-gnu",
            "-O2",
            SHIM_SOURCE,
            "-o",
            &out,
            "-ladvapi32",
        ],
        &[],
    )
    .context("cannot build the Wine stand-in for bcryptprimitives.dll with zig cc")?;
    Ok(dll)
}
