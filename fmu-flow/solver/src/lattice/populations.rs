//! The populations in one buffer, streamed in place: each step writes its rows two rows away
//! from those it reads, over source rows no cell needs any more.
//!
//! A step reads the post-collision populations of the last step and writes the new ones.
//! With two buffers, every line the step writes is first read from memory (the write-allocate
//! of a store to a line not in the cache), so the step moved 48 B per cell more than its
//! 84 B of reads and writes, 36 B of them for the populations. Here the buffer holds the lattice's rows of `9 nx` populations
//! plus a margin of two rows: the state occupies either the upper part (starting two rows
//! in) or the lower part. A step from the upper part walks the rows upward and writes row `y`
//! where source row `y - 2` lies, which the rows before `y` were the last to read; a step
//! from the lower part walks them downward and writes row `y` over source row `y + 2`. The
//! lines written were read one row earlier and are still in the cache, so no store waits on
//! memory, and the lattice holds one buffer instead of two. The state is always a plain
//! `9 nx ny` array in the usual layout, at one of two offsets ([`Populations::window`]).
//!
//! When rows are updated by several threads at once, a block of rows may overwrite source
//! rows that the block before it still has to read (and the periodic seam wraps the first
//! row's neighbours round to the last); those rows are copied aside before the step
//! ([`SavedRows`]) and read from the copy (`super::source::Source`).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Rows of margin: how far the rows a step writes lie from those it reads.
const SHIFT_ROWS: usize = 2;

/// The populations of a lattice, `9 nx ny` values (population `q` of cell `(x, y)` at
/// `(y * 9 + q) * nx + x` of [`Populations::window`]) in a buffer with two rows of margin.
#[derive(Clone, Debug, Default)]
pub(super) struct Populations {
    /// The state at `start..start + len`, the rest margin.
    buffer: Vec<f32>,
    /// Where the state begins: 0 (lower part) or the margin (upper part).
    start: usize,
    /// Values in the state, `9 nx ny`.
    len: usize,
}

/// Which way a step walks the rows, and where it reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Walk {
    /// From the upper part into the lower: rows in increasing order, row `y` written at
    /// area `y` (an area is a row's place in the buffer) over source row `y - 2`.
    Upward,
    /// From the lower part into the upper: rows in decreasing order, row `y` written at area
    /// `y + 2` over source row `y + 2`.
    Downward,
}

impl Walk {
    /// The area (row-sized place in the buffer, counted from its start) that source row `y`
    /// occupies.
    pub(super) fn source_area(self, y: usize) -> usize {
        match self {
            Walk::Upward => y + SHIFT_ROWS,
            Walk::Downward => y,
        }
    }

    /// The area that the step writes row `y` into.
    pub(super) fn destination_area(self, y: usize) -> usize {
        match self {
            Walk::Upward => y,
            Walk::Downward => y + SHIFT_ROWS,
        }
    }

    /// The `i`-th row of `rows` in the walk's order.
    pub(super) fn row(self, rows: &std::ops::Range<usize>, i: usize) -> usize {
        match self {
            Walk::Upward => rows.start + i,
            Walk::Downward => rows.end - 1 - i,
        }
    }
}

impl Populations {
    /// `len` populations of zero deviation (fluid at rest), in rows of `row` values.
    pub(super) fn new(len: usize, row: usize) -> Self {
        let margin = SHIFT_ROWS * row;
        Self {
            buffer: vec![0.0; len + margin],
            start: margin,
            len,
        }
    }

    /// The state: population `q` of cell `(x, y)` at `(y * 9 + q) * nx + x`.
    pub(super) fn window(&self) -> &[f32] {
        &self.buffer[self.start..self.start + self.len]
    }

    /// See [`Populations::window`].
    pub(super) fn window_mut(&mut self) -> &mut [f32] {
        &mut self.buffer[self.start..self.start + self.len]
    }

    /// Bytes held on the heap.
    pub(super) fn heap_bytes(&self) -> usize {
        self.buffer.capacity() * std::mem::size_of::<f32>()
    }

    /// Prepares a step over rows of `row` values: gives the margin to a state restored
    /// without it, and returns the way the step walks with the whole buffer.
    pub(super) fn begin_step(&mut self, row: usize) -> (Walk, &mut [f32]) {
        let margin = SHIFT_ROWS * row;
        if self.buffer.len() != self.len + margin {
            let mut buffer = vec![0.0; self.len + margin];
            buffer[margin..].copy_from_slice(self.window());
            *self = Self {
                buffer,
                start: margin,
                len: self.len,
            };
        }
        let walk = if self.start == 0 {
            Walk::Downward
        } else {
            Walk::Upward
        };
        (walk, &mut self.buffer)
    }

    /// Ends the step that [`Populations::begin_step`] began: the state is where it wrote.
    pub(super) fn end_step(&mut self, walk: Walk) {
        self.start = match walk {
            Walk::Upward => 0,
            Walk::Downward => self.buffer.len() - self.len,
        };
    }
}

impl std::ops::Index<usize> for Populations {
    type Output = f32;

    #[inline(always)]
    fn index(&self, index: usize) -> &f32 {
        &self.window()[index]
    }
}

impl std::ops::IndexMut<usize> for Populations {
    #[inline(always)]
    fn index_mut(&mut self, index: usize) -> &mut f32 {
        &mut self.window_mut()[index]
    }
}

/// Saved as the state alone, a sequence of `9 nx ny` numbers: the format of the two-buffer
/// lattice before it, so that earlier saved states still load.
impl Serialize for Populations {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.window().serialize(serializer)
    }
}

/// Loaded without the margin, which the next step adds ([`Populations::begin_step`]).
impl<'de> Deserialize<'de> for Populations {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let buffer = Vec::<f32>::deserialize(deserializer)?;
        Ok(Self {
            len: buffer.len(),
            buffer,
            start: 0,
        })
    }
}

/// Copies of the source rows that some block of rows would overwrite before another has read
/// them, made before the step.
#[derive(Clone, Debug, Default)]
pub(super) struct SavedRows {
    /// The copies, one row of values after another.
    values: Vec<f32>,
    /// For each row of the lattice, its copy's place in `values` (in rows), if saved.
    slots: Vec<Option<u32>>,
}

impl SavedRows {
    /// Copies from `buffer` (walked by `walk`, rows of `row` values) the rows that the step
    /// of `ny` rows in blocks starting at `block_starts` (the first at 0) must read from a
    /// copy: the first and the last row, which the periodic seam reads across the lattice,
    /// and at each boundary `b` between blocks the three rows that one block overwrites before
    /// the other has read them (`b - 2` to `b` walking up, `b - 1` to `b + 1` walking down).
    pub(super) fn save(
        &mut self,
        buffer: &[f32],
        walk: Walk,
        row: usize,
        ny: usize,
        block_starts: &[usize],
    ) {
        self.slots.clear();
        self.slots.resize(ny, None);
        self.values.clear();
        let mut mark = |y: isize| {
            let y = y.rem_euclid(ny as isize) as usize;
            if self.slots[y].is_none() {
                let slot = self.values.len() / row;
                self.slots[y] = Some(slot as u32);
                let area = walk.source_area(y);
                self.values
                    .extend_from_slice(&buffer[area * row..(area + 1) * row]);
            }
        };
        mark(0);
        mark(-1);
        let first = match walk {
            Walk::Upward => -2,
            Walk::Downward => -1,
        };
        for &start in block_starts.iter().skip(1) {
            for offset in first..first + 3 {
                mark(start as isize + offset);
            }
        }
    }

    /// The copy of row `y`, if it was saved (`row` values).
    #[inline(always)]
    pub(super) fn row(&self, y: usize, row: usize) -> Option<&[f32]> {
        self.slots[y].map(|slot| {
            let first = slot as usize * row;
            &self.values[first..first + row]
        })
    }

    /// Bytes held on the heap.
    pub(super) fn heap_bytes(&self) -> usize {
        self.values.capacity() * std::mem::size_of::<f32>()
            + self.slots.capacity() * std::mem::size_of::<Option<u32>>()
    }
}
