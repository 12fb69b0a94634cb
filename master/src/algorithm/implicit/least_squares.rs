//! The least-squares problem of IQN-ILS, `min |V a - b|` in a weighted norm, by a QR
//! factorization of `V` (Gram-Schmidt with one re-orthogonalization) that drops the
//! columns nearly dependent on the ones before: preCICE's QR2 filter (Haelterman et al.
//! 2016, "Improving the performance of the partitioned QN-ILS procedure for
//! fluid-structure interaction problems: filtering", Computers & Structures 171).

/// A factorization `W V = Q R` of the kept columns of `V` (`W` the row weights), kept
/// between calls so its storage is reused.
pub(super) struct FilteredQr {
    /// Rows of `V` (the coupled inputs).
    rows: usize,
    /// Orthonormal columns, one per kept column of `V`.
    q: Vec<Vec<f64>>,
    /// Column `k` of the upper-triangular `R`: its entries `0..=k`.
    r: Vec<Vec<f64>>,
}

impl FilteredQr {
    /// A factorization for columns of `rows` entries.
    pub fn new(rows: usize) -> Self {
        Self {
            rows,
            q: Vec::new(),
            r: Vec::new(),
        }
    }

    /// Factors the weighted `columns` in their order. A column whose part orthogonal to
    /// the columns kept before it is below `filter` times its own norm is dropped. Returns
    /// whether each column was kept.
    pub fn factor<'c>(
        &mut self,
        columns: impl Iterator<Item = &'c Vec<f64>>,
        weights: &[f64],
        filter: f64,
    ) -> Vec<bool> {
        self.q.clear();
        self.r.clear();
        let mut kept = Vec::new();
        for column in columns {
            let mut u: Vec<f64> = column.iter().zip(weights).map(|(v, w)| v * w).collect();
            let norm = dot(&u, &u).sqrt();
            let mut coefficients = vec![0.0; self.q.len() + 1];
            for _pass in 0..2 {
                for (q, coefficient) in self.q.iter().zip(coefficients.iter_mut()) {
                    let c = dot(q, &u);
                    for (u, q) in u.iter_mut().zip(q) {
                        *u -= c * q;
                    }
                    *coefficient += c;
                }
            }
            let orthogonal = dot(&u, &u).sqrt();
            let keep = norm > 0.0 && orthogonal > filter * norm && self.q.len() < self.rows;
            kept.push(keep);
            if keep {
                for u in &mut u {
                    *u /= orthogonal;
                }
                *coefficients.last_mut().expect("one entry at least") = orthogonal;
                self.q.push(u);
                self.r.push(coefficients);
            }
        }
        kept
    }

    /// The coefficients `a` of the kept columns that minimize `|W V a - b|`, with `b`
    /// already weighted.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut a: Vec<f64> = self.q.iter().map(|q| dot(q, b)).collect();
        for k in (0..a.len()).rev() {
            a[k] /= self.r[k][k];
            let ak = a[k];
            for (i, entry) in a.iter_mut().enumerate().take(k) {
                *entry -= self.r[k][i] * ak;
            }
        }
        a
    }
}

/// The dot product.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

#[cfg(test)]
mod tests {
    use super::FilteredQr;

    #[test]
    fn solves_a_full_rank_system_and_drops_a_dependent_column() {
        // V = [[1, 0], [1, 1], [0, 1]] with a third column = first + second.
        let columns = [
            vec![1.0, 1.0, 0.0],
            vec![0.0, 1.0, 1.0],
            vec![1.0, 2.0, 1.0],
        ];
        let weights = [1.0, 1.0, 1.0];
        let mut qr = FilteredQr::new(3);
        let kept = qr.factor(columns.iter(), &weights, 1e-2);
        assert_eq!(kept, [true, true, false]);
        // b = 2 v1 - 3 v2 exactly.
        let b = [2.0, -1.0, -3.0];
        let a = qr.solve(&b);
        assert!(
            (a[0] - 2.0).abs() < 1e-14 && (a[1] + 3.0).abs() < 1e-14,
            "{a:?}"
        );
    }

    #[test]
    fn least_squares_residual_is_orthogonal_to_the_columns() {
        let columns = [vec![1.0, 2.0, 0.5, -1.0], vec![0.3, -1.0, 2.0, 0.0]];
        let weights = [1.0, 0.5, 2.0, 1.0];
        let mut qr = FilteredQr::new(4);
        qr.factor(columns.iter(), &weights, 1e-2);
        let b = [1.0, 1.0, 1.0, 1.0];
        let a = qr.solve(&b);
        let fitted =
            |row: usize| weights[row] * (a[0] * columns[0][row] + a[1] * columns[1][row]) - b[row];
        for column in &columns {
            let projection: f64 = (0..4).map(|i| weights[i] * column[i] * fitted(i)).sum();
            assert!(projection.abs() < 1e-12, "{projection}");
        }
    }
}
