//! The cell grid of the spatial search: balls binned by counting sort into
//! uniform cells at least one proximity diameter wide, so that every pair
//! within reach lies in neighbouring cells.
//!
//! The grid never has more than a few cells per ball: a few small balls in
//! a large domain get larger cells instead of a huge, empty grid. A
//! different binning (a hierarchical grid for wide size ranges) replaces
//! [`Grid::build`] and [`Grid::cell_of`]; the pair finders only ask for a
//! cell's balls and its neighbours.

use crate::math::Vec2;
use crate::model::domain::Domain;

/// Reused buffers and dimensions of the grid.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    /// Cells in x and in y.
    pub nx: usize,
    /// Cells in y.
    pub ny: usize,
    cx: f64,
    cy: f64,
    lo: Vec2,
    /// Start of each cell's run in `items` (one more than the cells).
    start: Vec<u32>,
    /// Ball indices, grouped by cell.
    items: Vec<u32>,
    /// Cell of each ball.
    pub ball_cell: Vec<u32>,
    fill: Vec<u32>,
}

impl Grid {
    /// Bins the balls at `pos` into cells of at least `cell` width over the
    /// domain.
    pub fn build(&mut self, dom: &Domain, pos: &[Vec2], cell: f64) {
        let n = pos.len();
        let size = dom.size();
        let mut cell = cell.max(f64::MIN_POSITIVE);
        let max_cells = (4 * n).max(1024) as f64;
        if (size.x / cell) * (size.y / cell) > max_cells {
            cell = (size.x * size.y / max_cells).sqrt();
        }
        self.nx = ((size.x / cell).floor() as usize).clamp(1, 1 << 15);
        self.ny = ((size.y / cell).floor() as usize).clamp(1, 1 << 15);
        self.cx = size.x / self.nx as f64;
        self.cy = size.y / self.ny as f64;
        self.lo = dom.lo;
        let ncell = self.nx * self.ny;
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        self.ball_cell.clear();
        for p in pos {
            let (i, j) = self.cell_of(*p);
            let c = j * self.nx + i;
            self.ball_cell.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.items.clear();
        self.items.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..ncell]);
        for (b, &c) in self.ball_cell.iter().enumerate() {
            self.items[self.fill[c as usize] as usize] = b as u32;
            self.fill[c as usize] += 1;
        }
    }

    /// The cell (i, j) holding point `p`, clamped to the grid (points
    /// outside the domain fall in its border cells).
    pub fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let clamp = |x: f64, n: usize| {
            if x.is_finite() {
                (x.max(0.0) as usize).min(n - 1)
            } else {
                0
            }
        };
        (
            clamp(((p.x - self.lo.x) / self.cx).floor(), self.nx),
            clamp(((p.y - self.lo.y) / self.cy).floor(), self.ny),
        )
    }

    /// The balls binned in cell `c` (= j·nx + i).
    #[inline]
    pub fn balls_in(&self, c: usize) -> &[u32] {
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}
