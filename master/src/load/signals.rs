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
            .map(|cell| cell.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| context(format!("line {line}: every cell must be a number")))?;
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
