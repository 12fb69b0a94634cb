//! The platforms the packaged FMUs carry binaries for, and the checks that a binary loads
//! there, read from the file itself (ELF and PE parsed with `object`, not this machine's
//! tools): a linux64 library needs no glibc symbol version above [`GLIBC_FLOOR`], so it
//! loads on RHEL 7, Ubuntu 14.04 and everything newer; a win64 DLL exports every FMI 2.0
//! Co-Simulation function.

use object::Object;
use object::read::elf::{FileHeader, SectionHeader};

/// The newest glibc a linux64 binary may need: that of RHEL 7 and CentOS 7, the oldest
/// systems FMI tools still run on (`cargo zigbuild --target x86_64-unknown-linux-gnu.2.17`).
pub const GLIBC_FLOOR: [u32; 2] = [2, 17];

/// An FMU binary platform: its FMI 2.0 folder, its library file names, and the Rust target
/// that builds for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` (FMI 2.0, section 2.3).
    pub folder: &'static str,
    /// The shared library's extension.
    pub extension: &'static str,
    /// The rustup target, also the directory under `target/` of its builds.
    pub rust_target: &'static str,
    /// The prefix of a cdylib's file name as cargo writes it (`lib` on Linux).
    pub library_prefix: &'static str,
    /// The suffix of an executable (`.exe` on Windows).
    pub executable_suffix: &'static str,
}

/// Linux on x86-64, built against glibc [`GLIBC_FLOOR`].
pub const LINUX64: Platform = Platform {
    folder: "linux64",
    extension: "so",
    rust_target: "x86_64-unknown-linux-gnu",
    library_prefix: "lib",
    executable_suffix: "",
};

/// Windows on x86-64, the GNU ABI (no MSVC needed to build).
pub const WIN64: Platform = Platform {
    folder: "win64",
    extension: "dll",
    rust_target: "x86_64-pc-windows-gnu",
    library_prefix: "",
    executable_suffix: ".exe",
};

/// Every platform the FMUs are built for.
pub const PLATFORMS: [Platform; 2] = [LINUX64, WIN64];

/// The `GLIBC_x.y[.z]` symbol versions an ELF shared library needs (from its
/// `.gnu.version_r` section), numerically sorted, each once.
pub fn glibc_versions_needed(library: &[u8]) -> Result<Vec<Vec<u32>>, String> {
    let header = object::elf::FileHeader64::<object::Endianness>::parse(library)
        .map_err(|e| format!("not a 64-bit ELF file: {e}"))?;
    let endian = header.endian().map_err(|e| e.to_string())?;
    let sections = header
        .sections(endian, library)
        .map_err(|e| format!("unreadable section table: {e}"))?;
    let mut versions = Vec::new();
    for section in sections.iter() {
        let Some((mut needs, link)) = section
            .gnu_verneed(endian, library)
            .map_err(|e| e.to_string())?
        else {
            continue;
        };
        let strings = sections
            .strings(endian, library, link)
            .map_err(|e| format!("unreadable version strings: {e}"))?;
        while let Some((_, mut aux)) = needs.next().map_err(|e| e.to_string())? {
            while let Some(entry) = aux.next().map_err(|e| e.to_string())? {
                let name = entry.name(endian, strings).map_err(|e| e.to_string())?;
                let name = String::from_utf8_lossy(name);
                if let Some(number) = name.strip_prefix("GLIBC_") {
                    // GLIBC_PRIVATE and the like are no release.
                    if let Ok(parts) = number
                        .split('.')
                        .map(str::parse)
                        .collect::<Result<Vec<u32>, _>>()
                    {
                        versions.push(parts);
                    }
                }
            }
        }
    }
    versions.sort();
    versions.dedup();
    Ok(versions)
}

/// Fails, naming them, when `library` needs a glibc newer than [`GLIBC_FLOOR`].
pub fn check_glibc_floor(library: &[u8]) -> Result<(), String> {
    let too_new: Vec<String> = glibc_versions_needed(library)?
        .into_iter()
        .filter(|version| version.as_slice() > GLIBC_FLOOR.as_slice())
        .map(|version| {
            let parts: Vec<String> = version.iter().map(u32::to_string).collect();
            format!("GLIBC_{}", parts.join("."))
        })
        .collect();
    if too_new.is_empty() {
        return Ok(());
    }
    Err(format!(
        "needs {}, newer than the glibc {}.{} floor",
        too_new.join(", "),
        GLIBC_FLOOR[0],
        GLIBC_FLOOR[1]
    ))
}

/// The names a PE (Windows) DLL exports.
pub fn pe_exports(library: &[u8]) -> Result<Vec<String>, String> {
    let file = object::File::parse(library).map_err(|e| format!("not an object file: {e}"))?;
    if file.format() != object::BinaryFormat::Pe {
        return Err(format!("a {:?} file, not a PE DLL", file.format()));
    }
    let exports = file
        .exports()
        .map_err(|e| format!("unreadable exports: {e}"))?;
    let mut names = Vec::new();
    for export in exports {
        let export = export.map_err(|e| format!("unreadable export: {e}"))?;
        // Exports by ordinal only have no name to look up.
        if let Some(name) = export.name().name() {
            names.push(String::from_utf8_lossy(name).into_owned());
        }
    }
    Ok(names)
}

/// Fails, naming them, when the DLL `library` does not export every FMI 2.0 Co-Simulation
/// function.
pub fn check_fmi_exports(library: &[u8]) -> Result<(), String> {
    let exports = pe_exports(library)?;
    let missing: Vec<&str> = fmi2::ffi::CO_SIMULATION_FUNCTIONS
        .iter()
        .copied()
        .filter(|f| !exports.iter().any(|e| e == f))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(format!(
        "does not export {} of the FMI 2.0 functions: {}",
        missing.len(),
        missing.join(", ")
    ))
}
