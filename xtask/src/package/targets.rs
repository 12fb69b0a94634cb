//! How each FMU platform is built: with cargo-zigbuild (pinned in the venv, with its zig),
//! linux64 against the glibc floor so the libraries load on old systems, win64 for the GNU
//! ABI (no MSVC needed). The rustup target is added when it is missing.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use e2e::platform::{GLIBC_FLOOR, LINUX64, PLATFORMS, Platform, WIN64};

use crate::{cargo, python};

/// A platform and the cross-build that makes its binaries.
#[derive(Debug)]
pub struct Target {
    /// The FMI platform, with its Rust target and file names.
    pub platform: Platform,
}

/// linux64, built against glibc [`GLIBC_FLOOR`].
pub const LINUX64_TARGET: Target = Target { platform: LINUX64 };

/// win64, the GNU ABI.
pub const WIN64_TARGET: Target = Target { platform: WIN64 };

/// Every target, in [`PLATFORMS`] order.
pub const TARGETS: [&Target; 2] = [&LINUX64_TARGET, &WIN64_TARGET];

impl Target {
    /// The target cargo-zigbuild takes: linux64 with its glibc version suffix.
    pub fn zig_target(&self) -> String {
        let rust_target = self.platform.rust_target;
        if self.platform == LINUX64 {
            format!("{rust_target}.{}.{}", GLIBC_FLOOR[0], GLIBC_FLOOR[1])
        } else {
            rust_target.to_owned()
        }
    }

    /// Where cargo puts this target's release artifacts.
    pub fn release_dir(&self, target_dir: &Path) -> PathBuf {
        target_dir.join(self.platform.rust_target).join("release")
    }

    /// The release library of the cdylib crate `package`.
    pub fn library(&self, target_dir: &Path, package: &str) -> PathBuf {
        self.release_dir(target_dir).join(format!(
            "{}{}.{}",
            self.platform.library_prefix,
            package.replace('-', "_"),
            self.platform.extension
        ))
    }

    /// The release executable `name`.
    pub fn executable(&self, target_dir: &Path, name: &str) -> PathBuf {
        self.release_dir(target_dir)
            .join(format!("{name}{}", self.platform.executable_suffix))
    }
}

/// The targets named by `--platforms a,b` among `args` (every target without it); the
/// remaining arguments.
pub fn parse_platforms(args: &[String]) -> Result<(Vec<&'static Target>, Vec<String>)> {
    let mut rest = Vec::new();
    let mut chosen = None;
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let list = if let Some(list) = arg.strip_prefix("--platforms=") {
            list.to_owned()
        } else if arg == "--platforms" {
            args.next()
                .context("--platforms needs a list, for example --platforms linux64")?
                .clone()
        } else {
            rest.push(arg.clone());
            continue;
        };
        let mut targets = Vec::new();
        for name in list.split(',') {
            let Some(target) = TARGETS.iter().find(|t| t.platform.folder == name) else {
                let known: Vec<&str> = PLATFORMS.iter().map(|p| p.folder).collect();
                bail!(
                    "unknown platform \"{name}\" (the FMUs are built for {})",
                    known.join(", ")
                );
            };
            targets.push(*target);
        }
        chosen = Some(targets);
    }
    Ok((chosen.unwrap_or_else(|| TARGETS.to_vec()), rest))
}

/// Builds `packages` (and `binaries`, executables of them) in release for `target` with
/// cargo-zigbuild from the venv, adding the rustup target first if it is missing.
pub fn build(root: &Path, target: &Target, packages: &[&str], binaries: &[&str]) -> Result<()> {
    ensure_rust_target(target.platform.rust_target)?;
    let python = python::ensure_venv(root)?;
    let venv_bin = python
        .parent()
        .context("the venv's python has a directory")?;
    let mut path = OsString::from(venv_bin);
    if let Some(existing) = std::env::var_os("PATH") {
        path.push(":");
        path.push(existing);
    }
    let zig_target = target.zig_target();
    let mut command = Command::new(cargo());
    command.current_dir(root).env("PATH", &path).args([
        "zigbuild",
        "--release",
        "--quiet",
        "--target",
        &zig_target,
    ]);
    for package in packages {
        command.args(["-p", package]);
    }
    for binary in binaries {
        command.args(["--bin", binary]);
    }
    let status = command
        .status()
        .context("cannot start `cargo zigbuild` (the venv's cargo-zigbuild)")?;
    if !status.success() {
        bail!(
            "`cargo zigbuild --release --target {zig_target} -p {}` failed ({status})",
            packages.join(" -p ")
        );
    }
    Ok(())
}

/// Adds the rustup target `name` unless the toolchain has it; a toolchain without rustup
/// must have it already.
fn ensure_rust_target(name: &str) -> Result<()> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output();
    match installed {
        Ok(output) if output.status.success() => {
            if String::from_utf8_lossy(&output.stdout)
                .lines()
                .any(|line| line.trim() == name)
            {
                return Ok(());
            }
            println!("adding the Rust target {name} (rustup target add {name})");
            let status = Command::new("rustup")
                .args(["target", "add", name])
                .status()
                .context("cannot run rustup")?;
            if !status.success() {
                bail!("`rustup target add {name}` failed ({status})");
            }
            Ok(())
        }
        _ => {
            // No rustup: the build itself says whether the standard library is there.
            println!("rustup not found: building for {name} with the toolchain as installed");
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn platforms_default_to_all_and_take_a_list() {
        let (all, rest) = parse_platforms(&strings(&["--quiet"])).unwrap();
        assert_eq!(all.len(), 2);
        assert_eq!(rest, ["--quiet"]);
        let (one, rest) = parse_platforms(&strings(&["--platforms", "linux64", "x"])).unwrap();
        assert_eq!(one.len(), 1);
        assert_eq!(one[0].platform, LINUX64);
        assert_eq!(rest, ["x"]);
        let (both, _) = parse_platforms(&strings(&["--platforms=win64,linux64"])).unwrap();
        assert_eq!(both[0].platform, WIN64);
        let error = parse_platforms(&strings(&["--platforms", "darwin64"])).unwrap_err();
        assert!(error.to_string().contains("unknown platform \"darwin64\""));
    }

    #[test]
    fn linux64_carries_the_glibc_floor_in_its_zig_target() {
        assert_eq!(LINUX64_TARGET.zig_target(), "x86_64-unknown-linux-gnu.2.17");
        assert_eq!(WIN64_TARGET.zig_target(), "x86_64-pc-windows-gnu");
        let dir = Path::new("/t");
        assert_eq!(
            LINUX64_TARGET.library(dir, "fmu-flow"),
            Path::new("/t/x86_64-unknown-linux-gnu/release/libfmu_flow.so")
        );
        assert_eq!(
            WIN64_TARGET.library(dir, "fmu-flow"),
            Path::new("/t/x86_64-pc-windows-gnu/release/fmu_flow.dll")
        );
        assert_eq!(
            WIN64_TARGET.executable(dir, "cosim"),
            Path::new("/t/x86_64-pc-windows-gnu/release/cosim.exe")
        );
    }
}
