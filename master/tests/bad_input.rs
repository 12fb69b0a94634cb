//! Bad input gets one clear error line naming the file and the culprit, a non-zero exit,
//! and loses nothing already computed.

mod common;

use std::path::Path;

use common::{cosim, last_row, oscillator_fmu, repack, stderr, stdout, write_system};

const OSCILLATOR_SYSTEM: &str = r#"
stop_time = 1.0
step = 0.1
[[instance]]
name = "osc"
fmu = "FMU"
"#;

/// Runs `cosim check` on a one-instance system using `fmu`; returns stderr after asserting
/// failure.
fn check_fails(dir: &Path, fmu: &Path) -> String {
    let system = write_system(
        dir,
        &OSCILLATOR_SYSTEM.replace("FMU", &fmu.display().to_string()),
    );
    let output = cosim(&["check", system.to_str().unwrap()]);
    assert!(!output.status.success(), "check accepted {}", fmu.display());
    let text = stderr(&output);
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    assert!(text.starts_with("error: "), "{text}");
    assert!(
        text.contains("system.toml"),
        "names the system file: {text}"
    );
    text
}

#[test]
fn a_missing_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let text = check_fails(dir.path(), &dir.path().join("nowhere.fmu"));
    assert!(
        text.contains("instance \"osc\": FMU file") && text.contains("nowhere.fmu does not exist"),
        "{text}"
    );
    let output = cosim(&["info", dir.path().join("nowhere.fmu").to_str().unwrap()]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("nowhere.fmu"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn a_file_that_is_not_a_zip() {
    let dir = tempfile::tempdir().unwrap();
    let fake = dir.path().join("fake.fmu");
    std::fs::write(&fake, "this is not a zip archive").unwrap();
    let text = check_fails(dir.path(), &fake);
    assert!(
        text.contains("fake.fmu is not an FMU (not a zip archive"),
        "{text}"
    );
}

#[test]
fn a_zip_entry_that_escapes_the_unpack_directory_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let marker = format!("cosim-evil-{}", std::process::id());
    let evil = dir.path().join("deep/evil.fmu");
    std::fs::create_dir_all(evil.parent().unwrap()).unwrap();
    let entry = format!("../{marker}");
    repack(
        &oscillator_fmu(),
        &evil,
        |n, b| Some((n.to_owned(), b)),
        &[(entry.as_str(), b"gotcha")],
    );
    let text = check_fails(dir.path(), &evil);
    assert!(
        text.contains(&format!(
            "entry \"../{marker}\" would be written outside the unpack directory"
        )),
        "{text}"
    );
    for place in [
        std::env::temp_dir(),
        dir.path().to_path_buf(),
        dir.path().join("deep"),
    ] {
        assert!(
            !place.join(&marker).exists(),
            "{} was written",
            place.join(&marker).display()
        );
    }
}

fn with_model_description(
    dir: &Path,
    name: &str,
    edit: impl Fn(String) -> String,
) -> std::path::PathBuf {
    let target = dir.join(name);
    repack(
        &oscillator_fmu(),
        &target,
        |n, b| {
            if n == "modelDescription.xml" {
                Some((
                    n.to_owned(),
                    edit(String::from_utf8(b).unwrap()).into_bytes(),
                ))
            } else {
                Some((n.to_owned(), b))
            }
        },
        &[],
    );
    target
}

#[test]
fn a_model_description_that_is_not_xml() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = with_model_description(dir.path(), "garbage.fmu", |_| "<<< not xml".into());
    let text = check_fails(dir.path(), &fmu);
    assert!(
        text.contains("garbage.fmu: modelDescription.xml: not a valid FMI 2.0 modelDescription"),
        "{text}"
    );
}

#[test]
fn duplicate_value_references() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = with_model_description(dir.path(), "duplicate.fmu", |xml| {
        xml.replace(
            "name=\"k\" valueReference=\"1\"",
            "name=\"k\" valueReference=\"0\"",
        )
    });
    let text = check_fails(dir.path(), &fmu);
    assert!(
        text.contains("duplicate value reference 0 (Real): \"m\" and \"k\""),
        "{text}"
    );
}

#[test]
fn no_co_simulation_element_and_no_binary_for_this_platform() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = with_model_description(dir.path(), "me-only.fmu", |xml| {
        let start = xml.find("<CoSimulation").unwrap();
        let end = start + xml[start..].find("/>").unwrap() + 2;
        format!(
            "{}<ModelExchange modelIdentifier=\"Oscillator\"/>{}",
            &xml[..start],
            &xml[end..]
        )
    });
    let text = check_fails(dir.path(), &fmu);
    assert!(text.contains("no CoSimulation element"), "{text}");

    let windows = dir.path().join("windows.fmu");
    repack(
        &oscillator_fmu(),
        &windows,
        |n, b| Some((n.replace("linux64", "win64").replace(".so", ".dll"), b)),
        &[],
    );
    let text = check_fails(dir.path(), &windows);
    assert!(
        text.contains("no binary for linux64") && text.contains("binaries for: win64"),
        "{text}"
    );
}

#[test]
fn a_library_without_fmi2_do_step() {
    let dir = tempfile::tempdir().unwrap();
    let source = dir.path().join("stub.c");
    let stubs: String = fmi2::ffi::CO_SIMULATION_FUNCTIONS
        .iter()
        .filter(|f| **f != "fmi2DoStep")
        .map(|f| format!("int {f}(void) {{ return 0; }}\n"))
        .collect();
    std::fs::write(&source, stubs).unwrap();
    let library = dir.path().join("stub.so");
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = std::process::Command::new(&compiler)
        .args(["-shared", "-fPIC", "-o"])
        .arg(&library)
        .arg(&source)
        .status()
        .unwrap_or_else(|e| panic!("this test needs a C compiler ({compiler}): {e}"));
    assert!(status.success());
    let bytes = std::fs::read(&library).unwrap();
    let fmu = dir.path().join("no-do-step.fmu");
    repack(
        &oscillator_fmu(),
        &fmu,
        |n, b| {
            Some((
                n.to_owned(),
                if n.ends_with(".so") { bytes.clone() } else { b },
            ))
        },
        &[],
    );
    let text = check_fails(dir.path(), &fmu);
    assert!(
        text.contains("does not export the required function fmi2DoStep"),
        "{text}"
    );
}

#[test]
fn an_fmu_error_at_one_second_stops_the_run_and_keeps_the_results_so_far() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        r#"
stop_time = 2.0
step = 0.1
[[instance]]
name = "faulty"
fmu = "{injector}"
parameters = { error_at = 1.0, u = 1.0 }
"#,
    );
    let out = dir.path().join("out");
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(!output.status.success());
    let text = stderr(&output);
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    let error_line = text.lines().next().expect("an error line");
    for part in [
        "instance \"faulty\"",
        "fmi2DoStep returned fmi2Error",
        "t = 1 s",
        "injected error at t = 1 s",
    ] {
        assert!(
            error_line.contains(part),
            "missing {part:?} in {error_line}"
        );
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let times: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 11, "rows at 0, 0.1, ..., 1.0");
    assert!((times[10] - 1.0).abs() < 1e-12);
    let row = last_row(&out.join("results.csv"));
    assert!(
        row.iter().all(|cell| !cell.is_empty()),
        "the last row is complete: {row:?}"
    );
    let record = std::fs::read_to_string(out.join("run.json")).unwrap();
    assert!(record.contains("\"kind\": \"error\""), "{record}");
}

#[test]
fn an_fmu_that_ends_the_run_stops_it_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        r#"
stop_time = 2.0
step = 0.1
[[instance]]
name = "finisher"
fmu = "{injector}"
parameters = { terminate_at = 0.55, u = 2.0 }
"#,
    );
    let out = dir.path().join("out");
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("ended by \"finisher\" at t = 0.55 s"),
        "{}",
        stdout(&output)
    );
    let row = last_row(&out.join("results.csv"));
    assert_eq!(row[0], "0.55");
    let header = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let y_column = header
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "finisher.y")
        .unwrap();
    let y: f64 = row[y_column].parse().unwrap();
    assert!((y - 1.1).abs() < 1e-12, "{y}");
}

fn system_error(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(dir.path(), text);
    let output = cosim(&["check", system.to_str().unwrap()]);
    assert!(!output.status.success(), "accepted:\n{text}");
    let error = stderr(&output);
    assert_eq!(error.lines().count(), 1, "{error}");
    assert!(error.contains("system.toml: "), "{error}");
    error
}

const TWO: &str = r#"
stop_time = 1.0
step = 0.1
[[instance]]
name = "a"
fmu = "{oscillator}"
[[instance]]
name = "b"
fmu = "{oscillator}"
"#;

#[test]
fn user_errors_in_system_files_are_one_clear_line() {
    let cases = [
        (
            format!("{TWO}[[connection]]\nfrom = \"a.nope\"\nto = \"b.force\"\n"),
            "instance \"a\"",
        ),
        (
            format!("{TWO}[[connection]]\nfrom = \"a.nope\"\nto = \"b.force\"\n"),
            "has no variable \"nope\"",
        ),
        (
            format!("{TWO}[[connection]]\nfrom = \"c.x\"\nto = \"b.force\"\n"),
            "there is no instance \"c\"",
        ),
        (
            format!("{TWO}[[connection]]\nfrom = \"a.x\"\nto = \"b.force\"\n"),
            "unit mismatch, m -> N",
        ),
        (
            format!("{TWO}[[connection]]\nfrom = \"a.force\"\nto = \"b.force\"\n"),
            "a.force is not an output",
        ),
        (
            format!("{TWO}[[connection]]\nfrom = \"a.x\"\nto = \"b.m\"\n"),
            "b.m is not an input",
        ),
        (
            format!(
                "{TWO}[[connection]]\nfrom = \"a.x\"\nto = \"b.force\"\ngain = 1.0\n[[connection]]\nfrom = \"a.v\"\nto = \"b.force\"\ngain = 1.0\n"
            ),
            "b.force has two sources: a.x and a.v",
        ),
        (
            TWO.replace("name = \"b\"", "name = \"a\""),
            "instance name \"a\" is used twice",
        ),
        (
            TWO.replace("step = 0.1", "step = -0.1"),
            "step = -0.1 s must be > 0",
        ),
        (
            TWO.replace("step = 0.1", "step = 1e-300"),
            "makes 1.000e300 communication steps from 0 to 1 s, more than the limit of 1e9",
        ),
        (
            TWO.replace(
                "stop_time = 1.0",
                "start_time = 1e9\nstop_time = 1000000001.0",
            )
            .replace("step = 0.1", "step = 1e-7"),
            "step = 0.0000001 s is too small for times up to 1000000001 s",
        ),
        (
            TWO.replace("step = 0.1", "step = 0.1\nalgorithm = \"magic\""),
            "unknown algorithm \"magic\"",
        ),
        (
            TWO.replace("step = 0.1", "stepp = 0.1"),
            "not a valid system file: unknown field `stepp`",
        ),
        (
            TWO.replace("[[instance]]", "[[instance"),
            "not a valid system file",
        ),
        (
            format!("{TWO}parameters = {{ m = \"heavy\" }}\n"),
            "\"b.m\" is Real: expected a number",
        ),
        (
            format!("{TWO}parameters = {{ k = -3.0 }}\n"),
            "\"b.k\" = -3.0 is outside its range [0.0, inf]",
        ),
        (
            format!("{TWO}parameters = {{ x = 1.0 }}\n"),
            "\"b.x\" (Output, Continuous) cannot be given a value",
        ),
    ];
    for (text, expected) in cases {
        let error = system_error(&text);
        assert!(
            error.contains(expected),
            "expected {expected:?} in: {error}"
        );
    }
}

#[test]
fn bad_input_signal_files_are_one_clear_line() {
    let missing = system_error(&format!("{TWO}[[input]]\nfile = \"nowhere.csv\"\n"));
    assert!(
        missing.contains("input file") && missing.contains("nowhere.csv"),
        "{missing}"
    );
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("signals.csv");
    std::fs::write(&csv, "time,a.x\n0,1\n").unwrap();
    let not_input = system_error(&format!("{TWO}[[input]]\nfile = \"{}\"\n", csv.display()));
    assert!(
        not_input.contains("column a.x: not an input"),
        "{not_input}"
    );
    std::fs::write(&csv, "time,a.force\n0,1\n1,oops\n").unwrap();
    let bad_cell = system_error(&format!("{TWO}[[input]]\nfile = \"{}\"\n", csv.display()));
    assert!(
        bad_cell.contains("line 3, column a.force: \"oops\" is not a number"),
        "{bad_cell}"
    );
}
