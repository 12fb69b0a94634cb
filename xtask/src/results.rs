//! Reading `cosim`'s `results.csv` for the studies.

use std::path::Path;

use anyhow::{Context, Result};

/// The named columns of a results CSV, one `Vec` per name in the order asked; the error
/// names the file and the missing column or the bad cell (its row and column).
pub fn read_columns(csv: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let mut reader = csv::Reader::from_path(csv)
        .with_context(|| format!("cannot read results {}", csv.display()))?;
    let header = reader.headers()?.clone();
    let index: Vec<usize> = names
        .iter()
        .map(|name| {
            header
                .iter()
                .position(|h| h == *name)
                .with_context(|| format!("{} has no column {name}", csv.display()))
        })
        .collect::<Result<_>>()?;
    let mut columns = vec![Vec::new(); names.len()];
    for (row, record) in reader.records().enumerate() {
        let record = record.with_context(|| format!("{}: row {}", csv.display(), row + 2))?;
        for ((column, &i), name) in columns.iter_mut().zip(&index).zip(names) {
            let cell = record.get(i).unwrap_or("");
            let value: f64 = cell.parse().with_context(|| {
                format!("{}: row {}, {name}: \"{cell}\"", csv.display(), row + 2)
            })?;
            column.push(value);
        }
    }
    Ok(columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_come_in_the_order_asked_and_a_bad_cell_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.csv");
        std::fs::write(&path, "time,a.x,a.v\n0,1,2\n0.1,3,4\n").unwrap();
        let columns = read_columns(&path, &["a.v", "time"]).unwrap();
        assert_eq!(columns, vec![vec![2.0, 4.0], vec![0.0, 0.1]]);
        let error = format!("{:#}", read_columns(&path, &["a.y"]).unwrap_err());
        assert!(error.contains("results.csv has no column a.y"), "{error}");
        std::fs::write(&path, "time,a.x\n0,1\n0.1,fast\n").unwrap();
        let error = format!("{:#}", read_columns(&path, &["a.x"]).unwrap_err());
        assert!(error.contains("row 3, a.x: \"fast\""), "{error}");
    }
}
