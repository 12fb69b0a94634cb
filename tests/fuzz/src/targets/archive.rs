//! The FMU archive unpacker: `master::import::archive::unpack`, on zips built with the `zip`
//! crate from random entries (files, directories, symlinks; safe, zip-slip and odd names;
//! stored and deflated; many entries; compressible data) and on byte-level and header-field
//! mutations of them.
//!
//! Properties: no panic; nothing is written outside the returned directory (every place an
//! entry name points to outside it is still absent afterwards, and the temporary directory
//! holds nothing once the result is dropped); an archive with a name that leads outside is
//! refused; what is unpacked holds no symlink, lies inside the directory, and each file
//! has its entry's bytes; a refused archive gets an error naming the file.

use std::collections::{HashMap, HashSet};
use std::io::{Cursor, Read, Write};
use std::path::{Component, Path, PathBuf};

use zip::write::SimpleFileOptions;

use crate::harness::{Target, Verdict};
use crate::rng::Rng;

/// Entry names: an FMU's layout, nesting, odd but safe spellings, and zip-slip attempts
/// (parent components, backslashes, drive letters). Absolute names are added at setup,
/// pointing into the work directory.
const NAMES: &[&str] = &[
    "modelDescription.xml",
    "binaries/linux64/M.so",
    "resources/a.csv",
    "resources/",
    "documentation/index.html",
    "a",
    "a/",
    "a/b",
    "a/b/c",
    "./a",
    "a//b",
    "a/./b",
    "a/../b",
    "../evil",
    "../../evil",
    "a/../../evil",
    "./../evil",
    "a/b/../../../evil",
    "C:/evil",
    "c:evil",
    "..\\evil",
    "a\\..\\..\\evil",
    "",
    ".",
    "..",
    "/",
    "a\u{0}b",
    "\u{e9}/\u{fc}",
    "con",
    " ",
];

/// Tokens for byte-level mutations: the zip signatures and length-like values.
const TOKENS: &[&str] = &[
    "PK\u{3}\u{4}",
    "PK\u{1}\u{2}",
    "PK\u{5}\u{6}",
    "PK\u{6}\u{6}",
    "PK\u{6}\u{7}",
    "\u{0}\u{0}\u{0}\u{0}",
    "../",
    "/",
];

/// A header field: its offset from the header's signature and its width (bytes).
type Field = (usize, usize);

/// Offsets (bytes after the signature's start) and widths of the length, count and offset
/// fields of the local header, the central directory header and the end record.
const FIELDS: &[(&[u8; 4], &[Field])] = &[
    (
        b"PK\x03\x04",
        &[(6, 2), (8, 2), (14, 4), (18, 4), (22, 4), (26, 2), (28, 2)],
    ),
    (
        b"PK\x01\x02",
        &[
            (10, 2),
            (16, 4),
            (20, 4),
            (24, 4),
            (28, 2),
            (30, 2),
            (32, 2),
            (38, 4),
            (42, 4),
        ],
    ),
    (
        b"PK\x05\x06",
        &[(4, 2), (6, 2), (8, 2), (10, 2), (12, 4), (16, 4), (20, 2)],
    ),
];

/// The archive unpacker target.
pub struct Archive {
    /// The archive each case unpacks.
    fmu: PathBuf,
    /// Entry names: [`NAMES`] and absolute ones into the work directory.
    names: Vec<String>,
}

impl Target for Archive {
    const NAME: &'static str = "archive";
    const EXTENSION: &'static str = "zip";

    fn new(work: &Path) -> Result<Self, String> {
        let outside = work.join("outside");
        std::fs::create_dir_all(&outside).map_err(|e| format!("{}: {e}", outside.display()))?;
        let mut names: Vec<String> = NAMES.iter().map(|s| s.to_string()).collect();
        names.push(outside.join("absolute-evil").display().to_string());
        names.push(format!("{}/../outside/dotted-evil", outside.display()));
        let mut target = Self {
            fmu: work.join("case.fmu"),
            names,
        };
        let seed = build(
            &[
                (
                    "modelDescription.xml",
                    Kind::File(b"<fmiModelDescription/>".to_vec()),
                ),
                ("binaries/linux64/", Kind::Directory),
                ("binaries/linux64/M.so", Kind::File(vec![0x7f; 300])),
            ],
            false,
        );
        if target.check(&seed)? != Verdict::Accepted {
            return Err("an FMU-shaped seed archive is refused".into());
        }
        let slip = build(&[("../evil", Kind::File(b"x".to_vec()))], false);
        if target.check(&slip)? != Verdict::Refused {
            return Err("a zip-slip seed archive is not refused".into());
        }
        Ok(target)
    }

    fn generate(&mut self, rng: &mut Rng) -> Vec<u8> {
        if rng.one_in(40) {
            // Many small entries, as a crafted FMU might hold.
            let entries: Vec<(String, Kind)> = (0..rng.between(200, 1000))
                .map(|i| {
                    (
                        format!("resources/{}/{i}", i % 17),
                        Kind::File(vec![b'x'; i % 8]),
                    )
                })
                .collect();
            let borrowed: Vec<(&str, Kind)> = entries
                .iter()
                .map(|(n, k)| (n.as_str(), k.clone()))
                .collect();
            return build(&borrowed, false);
        }
        let mut entries: Vec<(String, Kind)> = Vec::new();
        let mut total = 0;
        for _ in 0..rng.between(0, 10) {
            let name = if rng.one_in(3) {
                random_path(rng)
            } else {
                rng.pick(&self.names).clone()
            };
            let kind = match rng.below(10) {
                0 | 1 => Kind::Directory,
                2 => Kind::Symlink(
                    rng.pick(&["../../../etc", "/etc/passwd", "a", ".."])
                        .to_string(),
                ),
                _ => {
                    let bytes = contents(rng, MAX_DATA - total);
                    total += bytes.len();
                    Kind::File(bytes)
                }
            };
            entries.push((name, kind));
        }
        let borrowed: Vec<(&str, Kind)> = entries
            .iter()
            .map(|(n, k)| (n.as_str(), k.clone()))
            .collect();
        let mut bytes = build(&borrowed, rng.one_in(2));
        match rng.below(4) {
            0 => crate::mutate::mutate(rng, &mut bytes, TOKENS, &[], 4),
            1 => mutate_field(rng, &mut bytes),
            _ => {}
        }
        bytes
    }

    fn check(&mut self, input: &[u8]) -> Result<Verdict, String> {
        std::fs::write(&self.fmu, input).map_err(|e| format!("{}: {e}", self.fmu.display()))?;
        let listed = list(input);
        let temp = std::env::temp_dir();
        let landings: Vec<(String, PathBuf, bool)> = listed
            .iter()
            .filter_map(|e| {
                let landing = landing_outside(&temp, &e.name)?;
                let existed = landing.symlink_metadata().is_ok();
                Some((e.name.clone(), landing, existed))
            })
            .collect();
        let result = master::import::archive::unpack(&self.fmu);
        for (name, landing, existed) in &landings {
            if !existed && landing.symlink_metadata().is_ok() {
                return Err(format!(
                    "entry \"{}\" was written outside the unpack directory, at {}",
                    name.escape_debug(),
                    landing.display()
                ));
            }
        }
        let dir = match result {
            Err(e) => {
                let message = e.to_string();
                return if message.contains(&self.fmu.display().to_string()) {
                    Ok(Verdict::Refused)
                } else {
                    Err(format!("the error does not name the FMU: {message}"))
                };
            }
            Ok(dir) => dir,
        };
        if let Some((name, _, _)) = landings.first() {
            return Err(format!(
                "an archive with the entry \"{}\", which leads outside, was unpacked",
                name.escape_debug()
            ));
        }
        check_tree(dir.path())?;
        check_contents(dir.path(), input, &listed)?;
        drop(dir);
        Ok(Verdict::Accepted)
    }
}

/// What an entry is.
#[derive(Clone, Debug)]
enum Kind {
    File(Vec<u8>),
    Directory,
    Symlink(String),
}

/// A zip of `entries` (the writer's refusals, such as duplicate names, are skipped).
fn build(entries: &[(&str, Kind)], deflate: bool) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let method = if deflate {
        zip::CompressionMethod::Deflated
    } else {
        zip::CompressionMethod::Stored
    };
    let options = SimpleFileOptions::default().compression_method(method);
    for (name, kind) in entries {
        let _ = match kind {
            Kind::File(bytes) => zip
                .start_file(*name, options)
                .map_err(|e| e.to_string())
                .and_then(|_| zip.write_all(bytes).map_err(|e| e.to_string())),
            Kind::Directory => zip.add_directory(*name, options).map_err(|e| e.to_string()),
            Kind::Symlink(to) => zip
                .add_symlink(*name, to, options)
                .map_err(|e| e.to_string()),
        };
    }
    zip.finish().map(|c| c.into_inner()).unwrap_or_default()
}

/// A path of random components, some of them `..`.
fn random_path(rng: &mut Rng) -> String {
    let parts: Vec<String> = (0..rng.between(1, 6))
        .map(|_| match rng.below(8) {
            0 => "..".into(),
            1 => ".".into(),
            2 => "x".repeat(rng.between(1, 300)),
            _ => format!("d{}", rng.below(4)),
        })
        .collect();
    let mut path = parts.join("/");
    if rng.one_in(6) {
        path.push('/');
    }
    if rng.one_in(12) {
        path = "d/".repeat(rng.between(50, 400)) + "deep";
    }
    path
}

/// The most entry data one generated archive holds (bytes), so a case stays fast.
const MAX_DATA: usize = 1 << 20;

/// Entry data of at most `room` bytes: empty, short random bytes, or (rarely) up to a
/// megabyte of one byte, which deflates to almost nothing.
fn contents(rng: &mut Rng, room: usize) -> Vec<u8> {
    let bytes = match rng.below(100) {
        0 => vec![rng.next_u64() as u8; 1 << 20],
        1..=5 => vec![rng.next_u64() as u8; 1 << 16],
        6..=10 => Vec::new(),
        _ => (0..rng.between(1, 64))
            .map(|_| rng.next_u64() as u8)
            .collect(),
    };
    bytes[..bytes.len().min(room)].to_vec()
}

/// Sets one length, count or offset field of one zip header to an edge value.
fn mutate_field(rng: &mut Rng, bytes: &mut [u8]) {
    let (signature, fields) = *rng.pick(FIELDS);
    let starts: Vec<usize> = bytes
        .windows(4)
        .enumerate()
        .filter(|(_, w)| w == signature)
        .map(|(i, _)| i)
        .collect();
    if starts.is_empty() {
        return;
    }
    let start = *rng.pick(&starts);
    let (offset, width) = *rng.pick(fields);
    let at = start + offset;
    if at + width > bytes.len() {
        return;
    }
    let old = bytes[at..at + width]
        .iter()
        .rev()
        .fold(0u64, |acc, b| (acc << 8) | u64::from(*b));
    let value = match rng.below(6) {
        0 => 0,
        1 => u64::MAX,
        2 => old.wrapping_add(1),
        3 => old.wrapping_sub(1),
        4 => old.wrapping_mul(2),
        _ => rng.next_u64(),
    };
    for (i, byte) in bytes[at..at + width].iter_mut().enumerate() {
        *byte = (value >> (8 * i)) as u8;
    }
}

/// An entry as the zip crate lists it.
struct Listed {
    index: usize,
    name: String,
    is_dir: bool,
}

/// The entries the zip crate reads from `input` (none when it cannot open it).
fn list(input: &[u8]) -> Vec<Listed> {
    let Ok(mut archive) = zip::ZipArchive::new(Cursor::new(input)) else {
        return Vec::new();
    };
    (0..archive.len())
        .filter_map(|index| {
            let entry = archive.by_index_raw(index).ok()?;
            let name = entry.name().ok()?.into_owned();
            Some(Listed {
                index,
                name,
                is_dir: entry.is_dir(),
            })
        })
        .collect()
}

/// Where `name` would land, unpacked into some directory directly inside `temp`, when
/// that is outside the directory: an absolute name, or one whose `..` climb out of it.
fn landing_outside(temp: &Path, name: &str) -> Option<PathBuf> {
    let inside = temp.join("unpack-dir");
    let mut path = inside.clone();
    for component in Path::new(name).components() {
        match component {
            Component::RootDir => path = PathBuf::from("/"),
            Component::ParentDir => {
                path.pop();
            }
            Component::Normal(part) => path.push(part),
            Component::CurDir | Component::Prefix(_) => {}
        }
    }
    (!path.starts_with(&inside)).then_some(path)
}

/// The unpacked tree: no symlinks, and every path inside `dir`.
fn check_tree(dir: &Path) -> Result<(), String> {
    let root = dir
        .canonicalize()
        .map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut pending = vec![dir.to_path_buf()];
    while let Some(current) = pending.pop() {
        let entries =
            std::fs::read_dir(&current).map_err(|e| format!("{}: {e}", current.display()))?;
        for entry in entries {
            let path = entry.map_err(|e| e.to_string())?.path();
            let meta = path
                .symlink_metadata()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if meta.file_type().is_symlink() {
                return Err(format!("{} is a symlink", path.display()));
            }
            let real = path
                .canonicalize()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if !real.starts_with(&root) {
                return Err(format!(
                    "{} lies outside {}",
                    real.display(),
                    root.display()
                ));
            }
            if meta.is_dir() {
                pending.push(path);
            }
        }
    }
    Ok(())
}

/// The entry name without `.` components and empty parts (`a/./b` and `a//b` are `a/b`).
fn normalized(name: &str) -> Option<PathBuf> {
    let mut path = PathBuf::new();
    for component in Path::new(name).components() {
        match component {
            Component::Normal(part) => path.push(part),
            Component::CurDir => {}
            _ => return None,
        }
    }
    (!path.as_os_str().is_empty()).then_some(path)
}

/// Each file entry whose path no other entry shares, contains or extends holds its
/// entry's bytes, and each directory entry is a directory.
fn check_contents(dir: &Path, input: &[u8], listed: &[Listed]) -> Result<(), String> {
    let paths: Vec<Option<PathBuf>> = listed.iter().map(|e| normalized(&e.name)).collect();
    let mut uses: HashMap<&Path, usize> = HashMap::new();
    for path in paths.iter().flatten() {
        for ancestor in path.ancestors().filter(|a| !a.as_os_str().is_empty()) {
            *uses.entry(ancestor).or_default() += 1;
        }
    }
    let files: HashSet<&Path> = listed
        .iter()
        .zip(&paths)
        .filter(|(e, _)| !e.is_dir)
        .filter_map(|(_, p)| p.as_deref())
        .collect();
    let mut archive = zip::ZipArchive::new(Cursor::new(input))
        .map_err(|e| format!("the unpacker opened an archive the zip crate cannot: {e}"))?;
    for (entry, path) in listed.iter().zip(&paths) {
        let Some(path) = path else { continue };
        let target = dir.join(path);
        if entry.is_dir {
            let under_a_file = path.ancestors().any(|a| files.contains(a));
            if !under_a_file && !target.is_dir() {
                return Err(format!(
                    "directory entry \"{}\" is not a directory",
                    entry.name
                ));
            }
            continue;
        }
        if uses.get(path.as_path()) != Some(&1) {
            continue;
        }
        let mut expected = Vec::new();
        let readable = archive
            .by_index(entry.index)
            .map_err(|e| e.to_string())
            .and_then(|mut f| f.read_to_end(&mut expected).map_err(|e| e.to_string()));
        if let Err(e) = readable {
            return Err(format!(
                "entry \"{}\" was unpacked but cannot be read: {e}",
                entry.name
            ));
        }
        let found = std::fs::read(&target).map_err(|e| format!("{}: {e}", target.display()))?;
        if found != expected {
            return Err(format!(
                "{} holds {} bytes, not the entry's {}",
                target.display(),
                found.len(),
                expected.len()
            ));
        }
    }
    Ok(())
}
