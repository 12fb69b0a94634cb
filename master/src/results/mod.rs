//! The results files of a run, in its output directory: their names ([`CSV_FILE`], the
//! table the CSV observer writes, and [`JSON_FILE`], the record the run-record observer
//! writes), and how writing them fails; [`lock`] keeps a second run out of a directory in use.

pub mod lock;

use std::path::{Path, PathBuf};

/// Name of the results table in the output directory.
pub const CSV_FILE: &str = "results.csv";
/// Name of the run record in the output directory.
pub const JSON_FILE: &str = "run.json";

/// A results file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {message}", path.display())]
pub struct WriteError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// The [`WriteError`] for an I/O error on `path`.
pub(crate) fn write_error(path: &Path) -> impl Fn(std::io::Error) -> WriteError + '_ {
    move |e| WriteError {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Appends `value` to `out` in its shortest form that reads back to the same bits: Rust's
/// shortest round-trip digits, with an exponent where that is shorter (`2.2e-308`, not 300
/// digits, and `1e-3`), the plain form where the two are as long (`0.01`, `100`); negative
/// zero is `-0.0`. Python's `float`, NumPy, pandas (with `float_precision="round_trip"`) and
/// FMPy read every form to the same bits, as does Rust's `parse::<f64>`.
pub fn push_real(out: &mut String, value: f64) {
    use std::fmt::Write as _;
    if value == 0.0 && value.is_sign_negative() {
        // Not `-0`, which readers that guess a column's type (pandas) take for the integer 0.
        out.push_str("-0.0");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{value}");
    let plain = out.len() - start;
    let _ = write!(out, "{value:e}");
    let exponent = out.len() - start - plain;
    if exponent < plain {
        out.replace_range(start..start + plain, "");
    } else {
        out.truncate(start + plain);
    }
}

/// [`push_real`] into a new string.
pub fn real_text(value: f64) -> String {
    let mut text = String::new();
    push_real(&mut text, value);
    text
}

/// Writes `value` as pretty JSON to `path`.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), WriteError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| WriteError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    std::fs::write(path, text + "\n").map_err(write_error(path))
}

#[cfg(test)]
mod tests {
    use super::real_text;

    #[test]
    fn reals_take_their_shortest_form_and_read_back_to_the_same_bits() {
        assert_eq!(real_text(2.2e-308), "2.2e-308");
        assert_eq!(real_text(1e300), "1e300");
        assert_eq!(real_text(10.0), "10");
        assert_eq!(real_text(0.001), "1e-3");
        assert_eq!(real_text(0.01), "0.01");
        assert_eq!(real_text(100.0), "100");
        assert_eq!(real_text(1234.5), "1234.5");
        assert_eq!(real_text(-0.0), "-0.0");
        assert_eq!(real_text(0.0), "0");
        assert_eq!(real_text(1.5e-7), "1.5e-7");
        for value in [
            2.2e-308,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            1.0 / 3.0,
            0.1,
            -0.0,
            123456789012345680.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let text = real_text(value);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), value.to_bits(), "{value:e} as {text}");
        }
        assert!(real_text(f64::NAN).parse::<f64>().unwrap().is_nan());
    }
}
