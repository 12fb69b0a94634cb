//! Reading input signals from CSV files: `time` (s) first, then one `instance.variable`
//! column per input (see [`InputSignal`] for how a signal's value at a time is found).

use std::path::Path;

use fmi2::model_description::BaseType;

use crate::system::{InputSignal, VariableRef};

/// Reads `file` (resolved against `base`): `time` then one column per input; `resolve`
/// turns a column name into the variable it drives, or says why it cannot.
pub fn read(
    base: &Path,
    file: &Path,
    resolve: &mut dyn FnMut(&str) -> Result<VariableRef, String>,
) -> Result<Vec<InputSignal>, String> {
    let path = base.join(file);
    let context = |message: String| format!("input file {}: {message}", path.display());
    let mut reader = csv::Reader::from_path(&path).map_err(|e| context(e.to_string()))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| context(e.to_string()))?
        .iter()
        .map(|h| h.trim().to_owned())
        .collect();
    if header.first().map(String::as_str) != Some("time") || header.len() < 2 {
        return Err(context(
            "the header must be `time` followed by instance.variable columns".into(),
        ));
    }
    let mut variables = Vec::with_capacity(header.len() - 1);
    for name in &header[1..] {
        let variable = resolve(name).map_err(context)?;
        if variable.kind == BaseType::String {
            return Err(context(format!(
                "column {name}: String inputs cannot come from a CSV"
            )));
        }
        variables.push(variable);
    }
    let mut times = Vec::new();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); variables.len()];
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| context(format!("line {line}: {e}")))?;
        let numbers: Vec<f64> = record
            .iter()
            .enumerate()
            .map(|(column, cell)| {
                let kind = column
                    .checked_sub(1)
                    .map(|c| variables.get(c).map(|v| v.kind));
                cell_value(cell, kind.flatten()).ok_or_else(|| {
                    context(format!(
                        "line {line}, column {}: \"{}\" is not {}",
                        header.get(column).map_or("?", String::as_str),
                        cell.trim(),
                        if kind.flatten() == Some(BaseType::Boolean) {
                            "a number, true or false"
                        } else {
                            "a number"
                        }
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        if numbers.len() != header.len() || numbers.iter().any(|n| !n.is_finite()) {
            return Err(context(format!(
                "line {line}: {} finite numbers expected",
                header.len()
            )));
        }
        if times.last().is_some_and(|&last| numbers[0] < last) {
            return Err(context(format!(
                "line {line}: time {} goes backwards",
                numbers[0]
            )));
        }
        times.push(numbers[0]);
        for (column, value) in columns.iter_mut().zip(&numbers[1..]) {
            column.push(*value);
        }
    }
    if times.is_empty() {
        return Err(context("no rows".into()));
    }
    Ok(variables
        .into_iter()
        .zip(columns)
        .map(|(variable, values)| InputSignal::new(path.clone(), variable, times.clone(), values))
        .collect())
}

/// The value of `cell` in a column of `kind` (`None` for the time): a number, or for a
/// Boolean `true` or `false` in any case, as pandas and FMPy write them.
fn cell_value(cell: &str, kind: Option<BaseType>) -> Option<f64> {
    let cell = cell.trim();
    if let Ok(number) = cell.parse::<f64>() {
        return Some(number);
    }
    match kind {
        Some(BaseType::Boolean) if cell.eq_ignore_ascii_case("true") => Some(1.0),
        Some(BaseType::Boolean) if cell.eq_ignore_ascii_case("false") => Some(0.0),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use fmi2::model_description::BaseType;

    use super::{cell_value, read};
    use crate::system::VariableRef;

    #[test]
    fn a_boolean_column_of_true_and_false_drives_its_input() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.csv"), "time,a.on\n0,false\n1,True\n").unwrap();
        let mut resolve = |path: &str| {
            Ok(VariableRef {
                instance: 0,
                path: path.to_owned(),
                value_reference: 3,
                kind: BaseType::Boolean,
                variability: fmi2::model_description::Variability::Discrete,
                unit: None,
            })
        };
        let signals = read(dir.path(), std::path::Path::new("s.csv"), &mut resolve).unwrap();
        assert_eq!(signals[0].value_at(0.5), 0.0);
        assert_eq!(signals[0].value_at(1.0), 1.0);
    }

    #[test]
    fn booleans_read_true_and_false_as_well_as_numbers() {
        let boolean = Some(BaseType::Boolean);
        assert_eq!(cell_value(" true", boolean), Some(1.0));
        assert_eq!(cell_value("False ", boolean), Some(0.0));
        assert_eq!(cell_value("TRUE", boolean), Some(1.0));
        assert_eq!(cell_value("1", boolean), Some(1.0));
        assert_eq!(cell_value("yes", boolean), None);
        assert_eq!(cell_value("true", Some(BaseType::Real)), None);
        assert_eq!(cell_value("true", None), None);
        assert_eq!(cell_value("2.5e-3", Some(BaseType::Real)), Some(2.5e-3));
    }
}
