//! Every packaged FMU loads on its platforms: the linux64 library needs no glibc newer than
//! the floor (RHEL 7 era) and the win64 DLL exports every FMI 2.0 Co-Simulation function,
//! read from the archives `cargo xtask fmus` wrote.

use std::io::Read;
use std::path::Path;

use e2e::artifacts::{fault_injector_fmu, flow_fmu, oscillator_fmu, vehicle_fmu};
use e2e::platform::{PLATFORMS, check_fmi_exports, check_glibc_floor, glibc_versions_needed};

/// The bytes of `binaries/<folder>/<id>.<extension>` in `fmu`.
fn binary(fmu: &Path, folder: &str, extension: &str) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let id = fmu.file_stem().unwrap().to_string_lossy();
    let name = format!("binaries/{folder}/{id}.{extension}");
    let mut entry = archive
        .by_name(&name)
        .unwrap_or_else(|e| panic!("{}: no {name}: {e}", fmu.display()));
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).unwrap();
    bytes
}

fn fmus() -> Vec<std::path::PathBuf> {
    vec![
        oscillator_fmu(),
        vehicle_fmu(),
        flow_fmu(),
        fault_injector_fmu(),
    ]
}

#[test]
fn every_fmu_carries_a_binary_for_every_platform() {
    for fmu in fmus() {
        let archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        let id = fmu.file_stem().unwrap().to_string_lossy().into_owned();
        let names: Vec<String> = archive
            .file_names()
            .map(|n| n.expect("a UTF-8 name").into_owned())
            .filter(|n| n.starts_with("binaries/") && !n.ends_with('/'))
            .collect();
        let expected: Vec<String> = PLATFORMS
            .iter()
            .map(|p| format!("binaries/{}/{id}.{}", p.folder, p.extension))
            .collect();
        assert_eq!(names, expected, "{}", fmu.display());
    }
}

#[test]
fn the_linux64_libraries_need_no_glibc_above_the_floor() {
    for fmu in fmus() {
        let library = binary(&fmu, "linux64", "so");
        let versions = glibc_versions_needed(&library).unwrap();
        assert!(!versions.is_empty(), "{}: no glibc versions", fmu.display());
        check_glibc_floor(&library).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
        println!(
            "{}: {} bytes, newest glibc needed {:?}",
            fmu.display(),
            library.len(),
            versions.last().unwrap()
        );
    }
}

#[test]
fn the_win64_dlls_export_every_fmi_function() {
    for fmu in fmus() {
        let library = binary(&fmu, "win64", "dll");
        check_fmi_exports(&library).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
        println!("{}: {} bytes win64", fmu.display(), library.len());
    }
}

#[test]
fn the_checks_catch_a_library_built_against_this_machines_glibc() {
    // The test binary itself links against the build machine's glibc (2.34 or newer for
    // `pthread_key_create` and friends), and exports no FMI function.
    let this = std::fs::read(std::env::current_exe().unwrap()).unwrap();
    let error = check_glibc_floor(&this).unwrap_err();
    assert!(error.contains("newer than the glibc 2.17 floor"), "{error}");
    let error = check_fmi_exports(&this).unwrap_err();
    assert!(error.contains("not a PE DLL"), "{error}");
}
