//! Where a step reads the populations it pulls: the source rows that are still unwritten in
//! the part of the buffer the row's block owns, or their copies (`super::populations`).

use super::populations::{SavedRows, Walk};

/// The post-collision populations of the last step, row by row, as one row of a step (or a
/// pass before the rows) may read them.
#[derive(Clone, Copy)]
pub(super) struct Source<'a> {
    /// Consecutive areas (row-sized places of the buffer) from `first_area` on.
    main: &'a [f32],
    /// The area of `main`'s first row.
    first_area: usize,
    /// How the rows lie in the areas: `None` for a whole state (row `y` in area `y`).
    walk: Option<Walk>,
    /// Copies of the rows read from outside `main`.
    saved: Option<&'a SavedRows>,
    /// Values per row, `9 nx`.
    row: usize,
}

impl<'a> Source<'a> {
    /// The whole state `window` (`9 nx ny` values, rows of `row`), before any row of the
    /// step is written: for the passes before the rows.
    pub(super) fn whole(window: &'a [f32], row: usize) -> Self {
        Self {
            main: window,
            first_area: 0,
            walk: None,
            saved: None,
            row,
        }
    }

    /// The areas `main` from area `first_area` on of a buffer walked by `walk`, and the
    /// copies `saved` of the rows outside them.
    pub(super) fn rows(
        main: &'a [f32],
        first_area: usize,
        walk: Walk,
        saved: &'a SavedRows,
        row: usize,
    ) -> Self {
        Self {
            main,
            first_area,
            walk: Some(walk),
            saved: Some(saved),
            row,
        }
    }

    /// Source row `y`: its `9 nx` populations, direction `q` of cell `x` at `q * nx + x`.
    #[inline(always)]
    pub(super) fn row(&self, y: usize) -> &'a [f32] {
        if let Some(copy) = self.saved.and_then(|saved| saved.row(y, self.row)) {
            return copy;
        }
        let area = self.walk.map_or(y, |walk| walk.source_area(y));
        let first = (area - self.first_area) * self.row;
        &self.main[first..first + self.row]
    }

    /// Population `index` (`q * nx + x`) of source row `y`.
    #[inline(always)]
    pub(super) fn at(&self, y: usize, index: usize) -> f32 {
        self.row(y)[index]
    }
}
