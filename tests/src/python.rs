//! Running the project's Python scripts and the venv's command-line tools (fmpy, fmucontainer)
//! in the venv that `cargo xtask test` creates.

use std::ffi::OsStr;
use std::path::Path;
use std::process::Command;

use crate::artifacts::{venv_python, workspace_root};

/// Runs `scripts/<script>` with `args` from the workspace root; returns whether it
/// succeeded and everything it printed (also echoed for the test log).
pub fn run_script(script: &str, args: &[&str]) -> (bool, String) {
    let python = venv_python();
    let output = Command::new(&python)
        .arg(workspace_root().join("scripts").join(script))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", python.display()));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    println!("{text}");
    (output.status.success(), text)
}

/// Runs the venv's command-line tool `tool` (`fmpy`, `fmucontainer`, ...) with `args` in
/// `dir`; returns whether it succeeded and everything it printed.
pub fn run_tool<S: AsRef<OsStr>>(tool: &str, args: &[S], dir: &Path) -> (bool, String) {
    let program = venv_python().with_file_name(tool);
    let output = Command::new(&program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", program.display()));
    let text = String::from_utf8_lossy(&output.stdout).into_owned()
        + &String::from_utf8_lossy(&output.stderr);
    (output.status.success(), text)
}

/// Runs `fmpy validate` on `fmu` from the venv and asserts that it found no problems.
pub fn assert_fmpy_validates(fmu: &Path) {
    let (success, text) = run_tool(
        "fmpy",
        &[OsStr::new("validate"), fmu.as_os_str()],
        &workspace_root(),
    );
    println!("fmpy validate {}: {}", fmu.display(), text.trim());
    assert!(success && text.contains("No problems found."), "{text}");
}
