//! The packaged FMUs: layout, binary name, deterministic entries, the committed model
//! description inside, and every FMI 2.0 Co-Simulation symbol exported.

use std::io::Read;

use e2e::artifacts::{fault_injector_fmu, oscillator_fmu, workspace_root};
use e2e::fmu::LoadedFmu;

fn entries(fmu: &std::path::Path) -> zip::ZipArchive<std::fs::File> {
    zip::ZipArchive::new(std::fs::File::open(fmu).expect("the FMU opens"))
        .expect("the FMU is a zip")
}

#[test]
fn the_oscillator_archive_has_the_standard_layout() {
    let mut archive = entries(&oscillator_fmu());
    let names: Vec<String> = archive
        .file_names()
        .map(|n| n.expect("a UTF-8 name").into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "binaries/",
            "binaries/linux64/",
            "binaries/linux64/Oscillator.so",
            "binaries/win64/",
            "binaries/win64/Oscillator.dll",
            "documentation/",
            "documentation/index.html",
            "modelDescription.xml",
            "resources/",
        ],
        "sorted, no lib prefix on the binary"
    );
    for index in 0..archive.len() {
        let entry = archive.by_index(index).expect("entry");
        let name = entry.name().expect("a UTF-8 name").into_owned();
        let time = entry.last_modified().expect("a timestamp");
        assert_eq!(
            (time.year(), time.month(), time.day()),
            (1980, 1, 1),
            "{name}"
        );
        assert!(!name.contains('\\') && !name.starts_with('/'));
    }
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .expect("xml")
        .read_to_string(&mut xml)
        .expect("utf-8");
    let committed =
        std::fs::read_to_string(workspace_root().join("modelDescriptions/Oscillator.xml"))
            .expect("committed XML");
    assert_eq!(
        xml, committed,
        "the packaged modelDescription.xml is the committed one"
    );
    let mut html = String::new();
    archive
        .by_name("documentation/index.html")
        .expect("docs")
        .read_to_string(&mut html)
        .expect("utf-8");
    assert!(html.contains("<code>force</code>") && html.contains("Oscillator"));
}

#[test]
fn every_co_simulation_function_is_exported() {
    for fmu in [oscillator_fmu(), fault_injector_fmu()] {
        let loaded = LoadedFmu::load(&fmu);
        let so = loaded.dir.join(format!(
            "binaries/linux64/{}.so",
            loaded
                .description
                .co_simulation
                .as_ref()
                .expect("CS")
                .model_identifier
        ));
        let library = unsafe { libloading::Library::new(&so) }.expect("loads");
        for name in fmi2::ffi::CO_SIMULATION_FUNCTIONS {
            let symbol = format!("{name}\0");
            let found = unsafe { library.get::<unsafe extern "C" fn()>(symbol.as_bytes()) };
            assert!(found.is_ok(), "{} does not export {name}", so.display());
        }
    }
}
