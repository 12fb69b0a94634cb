//! The `cosim` command line on the packaged Oscillator.

mod common;

use common::{cosim, last_row, oscillator_fmu, repack, stderr, stdout, write_system};

#[test]
fn info_prints_the_model_and_its_variables() {
    let output = cosim(&["info", oscillator_fmu().to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    for expected in [
        "model name        Oscillator",
        "FMI version       2.0",
        "canGetAndSetFMUstate",
        "Variables (9):",
    ] {
        assert!(text.contains(expected), "missing {expected:?} in\n{text}");
    }
    let force = text
        .lines()
        .find(|l| l.trim_start().starts_with("force "))
        .expect("a row for force");
    for cell in ["5", "Real", "input", "continuous", "0", "N"] {
        assert!(
            force.split_whitespace().any(|c| c == cell),
            "{cell:?} in {force}"
        );
    }
    assert!(
        text.lines().any(|l| l.trim_start().starts_with("a ")
            && l.contains("output")
            && l.contains("m/s2"))
    );
}

#[test]
fn a_foreign_defect_that_does_not_affect_a_run_loads_with_a_warning() {
    // pythonfmu's FMUs leave ModelStructure/InitialUnknowns empty.
    let dir = tempfile::tempdir().unwrap();
    let fmu = dir.path().join("sloppy.fmu");
    repack(
        &oscillator_fmu(),
        &fmu,
        |name, bytes| {
            if name != "modelDescription.xml" {
                return Some((name.to_owned(), bytes));
            }
            let xml = String::from_utf8(bytes).unwrap();
            let start = xml.find("<InitialUnknowns>").unwrap();
            let end = xml.find("</InitialUnknowns>").unwrap() + "</InitialUnknowns>".len();
            Some((
                name.to_owned(),
                format!("{}<InitialUnknowns/>{}", &xml[..start], &xml[end..]).into_bytes(),
            ))
        },
        &[],
    );
    let output = cosim(&["info", fmu.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("warning: ModelStructure/InitialUnknowns"),
        "{}",
        stdout(&output)
    );
    let system = write_system(
        dir.path(),
        &format!(
            "stop_time = 1.0\nstep = 0.1\n[[instance]]\nname = \"osc\"\nfmu = \"{}\"\n",
            fmu.display()
        ),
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
        stderr(&output).contains("warning:"),
        "the defect is reported: {}",
        stderr(&output)
    );
}

#[test]
fn run_writes_a_summary_results_and_a_record() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        r#"
stop_time = 1.0
step = 0.01
algorithm = "gauss-seidel"
order = ["b", "a"]
[[instance]]
name = "a"
fmu = "{oscillator}"
parameters = { x0 = 1.0, k = 4.0 }
[[instance]]
name = "b"
fmu = "{oscillator}"
[[connection]]
from = "a.x"
to = "b.force"
gain = 2.0
"#,
    );
    let out = dir.path().join("out");
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("100 steps of 0.01 s with gauss-seidel, completed at t = 1 s"),
        "{text}"
    );
    assert!(text.contains("doStep calls"), "{text}");
    assert!(
        stderr(&output).is_empty(),
        "nothing but the summary off a terminal: {}",
        stderr(&output)
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "time,a.x,a.v,a.a,b.force,b.x,b.v,b.a"
    );
    assert_eq!(csv.lines().count(), 102);
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["steps"], 100);
    assert_eq!(record["algorithm"], "gauss-seidel");
    assert_eq!(record["outcome"]["kind"], "completed");
    assert_eq!(record["fmus"][1]["do_step_calls"], 100);
    assert!(record["wall_time_s"].as_f64().unwrap() > 0.0);
    // Overrides from the command line.
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--stop-time",
        "0.5",
        "--step",
        "0.05",
        "--algorithm",
        "jacobi",
        "--quiet",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("10 steps of 0.05 s with jacobi"),
        "{}",
        stdout(&output)
    );
}

#[test]
fn check_prints_the_resolved_system() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        "stop_time = 2.0\nstep = 0.5\n[[instance]]\nname = \"a\"\nfmu = \"{oscillator}\"\nparameters = { m = 3.0 }\n",
    );
    let output = cosim(&["check", system.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert!(
        text.contains("a.m = 3 kg") && text.contains("ok: the system resolves"),
        "{text}"
    );
}

fn threads_chosen(parameters: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        &format!(
            "stop_time = 0.2\nstep = 0.001\n[[instance]]\nname = \"a\"\nfmu = \"{{injector}}\"\nparameters = {{ {parameters} }}\n[[instance]]\nname = \"b\"\nfmu = \"{{injector}}\"\nparameters = {{ {parameters} }}\n[[connection]]\nfrom = \"a.y\"\nto = \"b.u\"\n"
        ),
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
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    record["threads"].as_str().unwrap().to_owned()
}

#[test]
fn auto_threads_only_pay_for_expensive_steps() {
    assert_eq!(
        threads_chosen("u = 1.0"),
        "one",
        "cheap steps stay on one thread"
    );
    assert_eq!(
        threads_chosen("u = 1.0, step_cost = 5e-5"),
        "one per FMU",
        "50 us steps get threads"
    );
}

#[test]
fn preload_refuses_a_missing_library_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        "stop_time = 0.1\nstep = 0.05\n[[instance]]\nname = \"a\"\nfmu = \"{oscillator}\"\n",
    );
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--preload",
        "/nonexistent/libnothing.so",
        "--quiet",
    ]);
    assert!(!output.status.success());
    let text = stderr(&output);
    assert!(
        text.contains("/nonexistent/libnothing.so: cannot preload"),
        "{text}"
    );
}

#[test]
fn an_exported_ssp_runs_to_the_same_bits_as_its_toml() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        r#"
stop_time = 1.0
step = 0.01
algorithm = "gauss-seidel"
order = ["b", "a"]
[[instance]]
name = "a"
fmu = "{oscillator}"
parameters = { x0 = 1.0, k = 4.0, c = 0.3 }
[[instance]]
name = "b"
fmu = "{oscillator}"
parameters = { m = 2.0 }
[[connection]]
from = "a.x"
to = "b.force"
gain = 2.0
offset = 0.5
[[connection]]
from = "b.v"
to = "a.force"
gain = -1.0
"#,
    );
    let package = dir.path().join("system.ssp");
    let output = cosim(&[
        "export-ssp",
        system.to_str().unwrap(),
        package.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let run = |file: &std::path::Path, out: &str| {
        let out = dir.path().join(out);
        let output = cosim(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
        std::fs::read(out.join("results.csv")).unwrap()
    };
    assert_eq!(
        run(&system, "toml"),
        run(&package, "ssp"),
        "the SSP run differs from the TOML run"
    );
    let check = cosim(&["check", package.to_str().unwrap()]);
    assert!(
        stdout(&check).contains("b.v -> a.force  (x -1 + 0)"),
        "{}",
        stdout(&check)
    );
}

#[test]
fn a_package_reexports_and_aliases_of_one_value_load() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        "stop_time = 0.5\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \"{oscillator}\"\nparameters = { x0 = 1.0 }\n",
    );
    // An SSP loaded from a package can be exported again (its FMUs stay available).
    let (first, second) = (dir.path().join("one.ssp"), dir.path().join("two.ssp"));
    assert!(
        cosim(&[
            "export-ssp",
            system.to_str().unwrap(),
            first.to_str().unwrap()
        ])
        .status
        .success()
    );
    let output = cosim(&[
        "export-ssp",
        first.to_str().unwrap(),
        second.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    // An output that aliases another (same value reference) is legal FMI 2.0.
    let fmu = dir.path().join("alias.fmu");
    repack(
        &oscillator_fmu(),
        &fmu,
        |name, bytes| {
            if name != "modelDescription.xml" {
                return Some((name.to_owned(), bytes));
            }
            let xml = String::from_utf8(bytes).unwrap();
            Some((
                name.to_owned(),
                xml.replace(
                    "name=\"a\" valueReference=\"8\"",
                    "name=\"a\" valueReference=\"7\"",
                )
                .into_bytes(),
            ))
        },
        &[],
    );
    let output = cosim(&["info", fmu.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
}

#[test]
fn set_replaces_a_parameter_of_the_file_and_names_a_bad_one() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        r#"
stop_time = 0.5
step = 0.1
[[instance]]
name = "a"
fmu = "{oscillator}"
parameters = { x0 = 1.0, k = 0.0 }
"#,
    );
    let out = dir.path().join("out");
    let run_with = |set: &[&str]| {
        let mut args = vec![
            "run",
            system.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        for s in set {
            args.extend(["--set", s]);
        }
        cosim(&args)
    };
    // k = 0 and no damping: the mass stays at x0, which --set moves.
    let output = run_with(&["a.x0=2.5", "a.v0 = 0"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let last = last_row(&out.join("results.csv"));
    assert_eq!(last[1].parse::<f64>().unwrap(), 2.5, "{last:?}");

    let output = run_with(&["b.x0=1"]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains("--set b.x0: no instance \"b\""),
        "{}",
        stderr(&output)
    );
    let output = run_with(&["a.mass=1"]);
    assert!(stderr(&output).contains("mass"), "{}", stderr(&output));
    let output = run_with(&["a.x0"]);
    assert!(
        stderr(&output).contains("is not instance.variable=value"),
        "{}",
        stderr(&output)
    );
    let output = run_with(&["a.x0=fast"]);
    assert!(
        stderr(&output).contains("expected a number"),
        "{}",
        stderr(&output)
    );
}
