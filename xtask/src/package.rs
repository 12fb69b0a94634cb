//! Building the FMU crates and packaging each into a deterministic `.fmu` zip:
//! `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.<so|dll>` for each
//! platform built ([`targets`]: linux64 against the glibc floor, win64), `resources/...`,
//! `documentation/index.html`. Entries are sorted, timestamps fixed at 1980-01-01 and
//! permissions fixed, so the same build gives byte-identical archives. Each binary is
//! checked before it is packed: no glibc above the floor for linux64, every FMI function
//! exported for win64.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use e2e::platform::{LINUX64, WIN64, check_fmi_exports, check_glibc_floor};
use zip::write::SimpleFileOptions;

use crate::FmuCrate;

mod documentation;
pub mod targets;
pub mod wine;

pub use targets::{TARGETS, Target, parse_platforms};

/// The target directory (`CARGO_TARGET_DIR`, else `target/`).
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Builds the crates in release for every target and writes `target/<out_dir>/<id>.fmu` for
/// each. Returns the archive paths.
pub fn build_and_package(root: &Path, fmus: &[FmuCrate], out_dir: &str) -> Result<Vec<PathBuf>> {
    build_and_package_for(root, fmus, out_dir, &TARGETS)
}

/// [`build_and_package`] for the `targets` given.
pub fn build_and_package_for(
    root: &Path,
    fmus: &[FmuCrate],
    out_dir: &str,
    targets: &[&Target],
) -> Result<Vec<PathBuf>> {
    if !cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        bail!("the FMUs are cross-built from linux64 only");
    }
    let packages: Vec<&str> = fmus.iter().map(|f| f.package).collect();
    for target in targets {
        targets::build(root, target, &packages, &[])?;
    }
    let target_dir = target_dir(root);
    let out = target_dir.join(out_dir);
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut written = Vec::new();
    for fmu in fmus {
        let libraries: Vec<(&Target, PathBuf)> = targets
            .iter()
            .map(|t| (*t, t.library(&target_dir, fmu.package)))
            .collect();
        let archive = out.join(format!("{}.fmu", fmu.model_identifier));
        package(root, fmu, &libraries, &archive)?;
        println!("packaged {}", archive.display());
        written.push(archive);
    }
    Ok(written)
}

/// Fails, naming the file, unless `binary` would load on `target`'s platform: the glibc
/// floor on linux64, the FMI exports on win64.
fn check_binary(target: &Target, path: &Path, binary: &[u8]) -> Result<()> {
    let checked = if target.platform == LINUX64 {
        check_glibc_floor(binary)
    } else {
        check_fmi_exports(binary)
    };
    checked.map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}

/// Sets a PE file's link time (the COFF header's `TimeDateStamp`) to 0, the one part of the
/// win64 DLL that changes from link to link, so the same sources give the same archive.
/// Windows reads the field only for bound imports, which these DLLs do not have.
fn clear_pe_timestamp(binary: &mut [u8]) -> Result<(), String> {
    let offset = binary
        .get(0x3c..0x40)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
        .ok_or("too short for a PE file")?;
    if binary.get(offset..offset + 4) != Some(b"PE\0\0") {
        return Err("no PE signature".into());
    }
    // The signature, then Machine (2 bytes) and NumberOfSections (2), then TimeDateStamp.
    let stamp = offset + 8;
    binary
        .get_mut(stamp..stamp + 4)
        .ok_or("too short for a COFF header")?
        .fill(0);
    Ok(())
}

/// One file of the archive: its name inside the zip and its bytes.
struct Entry {
    name: String,
    bytes: Vec<u8>,
    executable: bool,
}

fn package(
    root: &Path,
    fmu: &FmuCrate,
    libraries: &[(&Target, PathBuf)],
    archive: &Path,
) -> Result<()> {
    let xml_path = root.join(fmu.model_description);
    let xml = std::fs::read_to_string(&xml_path)
        .with_context(|| format!("cannot read {}", xml_path.display()))?;
    let description = fmi2::model_description::from_str(&xml)
        .with_context(|| format!("{} is not a valid model description", xml_path.display()))?;
    let identifier = description
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.as_str())
        .with_context(|| format!("{} has no CoSimulation element", xml_path.display()))?;
    if identifier != fmu.model_identifier {
        bail!(
            "{} declares modelIdentifier {identifier}, expected {}",
            xml_path.display(),
            fmu.model_identifier
        );
    }
    let mut entries = vec![
        Entry {
            name: "modelDescription.xml".into(),
            bytes: xml.clone().into_bytes(),
            executable: false,
        },
        Entry {
            name: "documentation/index.html".into(),
            bytes: documentation::index_html(&description).into_bytes(),
            executable: false,
        },
    ];
    for (target, library) in libraries {
        let mut binary =
            std::fs::read(library).with_context(|| format!("cannot read {}", library.display()))?;
        check_binary(target, library, &binary)?;
        if target.platform == WIN64 {
            clear_pe_timestamp(&mut binary)
                .map_err(|e| anyhow::anyhow!("{}: {e}", library.display()))?;
        }
        entries.push(Entry {
            name: format!(
                "binaries/{}/{identifier}.{}",
                target.platform.folder, target.platform.extension
            ),
            bytes: binary,
            executable: true,
        });
    }
    let crate_dir = xml_path
        .parent()
        .filter(|_| fmu.model_description.starts_with("tests/"))
        .map(Path::to_path_buf)
        .unwrap_or_else(|| root.join(fmu.package));
    collect_resources(&crate_dir.join("resources"), "resources", &mut entries)?;
    entries.sort_by(|a, b| a.name.cmp(&b.name));
    write_zip(archive, &entries)
}

fn collect_resources(dir: &Path, prefix: &str, entries: &mut Vec<Entry>) -> Result<()> {
    if !dir.is_dir() {
        return Ok(());
    }
    let mut children: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .collect::<Result<_, _>>()?;
    children.sort_by_key(|e| e.file_name());
    for child in children {
        let name = format!("{prefix}/{}", child.file_name().to_string_lossy());
        let path = child.path();
        if path.is_dir() {
            collect_resources(&path, &name, entries)?;
        } else {
            let bytes =
                std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
            entries.push(Entry {
                name,
                bytes,
                executable: false,
            });
        }
    }
    Ok(())
}

/// Every directory that holds an entry, plus `resources/`, which FMI hosts expect.
fn directories(entries: &[Entry]) -> Vec<String> {
    let mut dirs = vec!["resources/".to_owned()];
    for entry in entries {
        let mut end = 0;
        while let Some(slash) = entry.name[end..].find('/') {
            end += slash + 1;
            dirs.push(entry.name[..end].to_owned());
        }
    }
    dirs.sort();
    dirs.dedup();
    dirs
}

fn write_zip(archive: &Path, entries: &[Entry]) -> Result<()> {
    let partial = archive.with_extension("fmu.partial");
    let file = std::fs::File::create(&partial)
        .with_context(|| format!("cannot create {}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let fixed = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let mut names: Vec<(String, Option<&Entry>)> = directories(entries)
        .into_iter()
        .map(|d| (d, None))
        .collect();
    names.extend(entries.iter().map(|e| (e.name.clone(), Some(e))));
    names.sort_by(|a, b| a.0.cmp(&b.0));
    for (name, entry) in names {
        match entry {
            None => zip.add_directory(name.as_str(), fixed.unix_permissions(0o755))?,
            Some(entry) => {
                let mode = if entry.executable { 0o755 } else { 0o644 };
                zip.start_file(name.as_str(), fixed.unix_permissions(mode))?;
                zip.write_all(&entry.bytes)?;
            }
        }
    }
    zip.finish()?;
    std::fs::rename(&partial, archive)
        .with_context(|| format!("cannot write {}", archive.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(name: &str, bytes: &[u8]) -> Entry {
        Entry {
            name: name.into(),
            bytes: bytes.to_vec(),
            executable: name.ends_with(".so") || name.ends_with(".dll"),
        }
    }

    #[test]
    fn a_pe_files_link_time_is_cleared_and_nothing_else() {
        let mut pe = vec![0u8; 0x100];
        pe[0x3c] = 0x80;
        pe[0x80..0x84].copy_from_slice(b"PE\0\0");
        pe[0x84..0x88].copy_from_slice(&[0x64, 0x86, 6, 0]);
        pe[0x88..0x8c].copy_from_slice(&[0x90, 0xad, 0x29, 0x6b]);
        pe[0x8c] = 0xaa;
        let mut cleared = pe.clone();
        clear_pe_timestamp(&mut cleared).unwrap();
        assert_eq!(&cleared[0x88..0x8c], &[0, 0, 0, 0]);
        cleared[0x88..0x8c].copy_from_slice(&pe[0x88..0x8c]);
        assert_eq!(cleared, pe);
        assert!(clear_pe_timestamp(&mut [0u8; 0x40]).is_err());
        let mut elf = b"\x7fELF".repeat(64);
        assert!(clear_pe_timestamp(&mut elf).is_err());
    }

    #[test]
    fn the_same_entries_give_byte_identical_archives() {
        let dir = tempfile::tempdir().unwrap();
        let entries = [
            entry("binaries/linux64/M.so", b"\x7fELF..."),
            entry("documentation/index.html", b"<html/>"),
            entry("modelDescription.xml", b"<fmiModelDescription/>"),
            entry("resources/geometry/car.csv", b"x,z\n0,0\n"),
        ];
        let (first, second) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
        write_zip(&first, &entries).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1100));
        write_zip(&second, &entries).unwrap();
        assert_eq!(
            std::fs::read(&first).unwrap(),
            std::fs::read(&second).unwrap()
        );
        let archive = zip::ZipArchive::new(std::fs::File::open(&first).unwrap()).unwrap();
        let names: Vec<String> = archive
            .file_names()
            .map(|n| n.unwrap().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "binaries/",
                "binaries/linux64/",
                "binaries/linux64/M.so",
                "documentation/",
                "documentation/index.html",
                "modelDescription.xml",
                "resources/",
                "resources/geometry/",
                "resources/geometry/car.csv",
            ]
        );
    }
}
