//! The candidate pairs of the spatial search: ball pairs from each ball's
//! 3×3 cell neighbourhood (wrapping in periodic directions) and ball–wall
//! pairs from the cells under each wall's enlarged bounding box. A pair is
//! kept when its gap is within the proximity distance `prox`.
//!
//! A new kind of piece (clump pebbles) gets its own finder here that pushes
//! pairs of its [`ContactKind`].

use super::grid::Grid;
use crate::math::Vec2;
use crate::model::contact::ContactKind;
use crate::model::domain::Domain;
use crate::model::wall::Wall;

/// A candidate pair: kind and the storage indices of the two ends.
pub type Pair = (ContactKind, u32, u32, u32);

/// Ball pairs (a < b) within `prox` of touching, each given to `out`.
pub fn ball_pairs(
    grid: &Grid,
    dom: &Domain,
    pos: &[Vec2],
    rad: &[f64],
    prox: f64,
    mut out: impl FnMut(Pair),
) {
    let (nx, ny) = (grid.nx, grid.ny);
    let per = [dom.periodic(0), dom.periodic(1)];
    for a in 0..pos.len() {
        let c = grid.ball_cell[a] as usize;
        let (i, j) = ((c % nx) as i64, (c / nx) as i64);
        // A narrow periodic grid maps several neighbours to one cell.
        let mut seen = [usize::MAX; 9];
        let mut k = 0;
        for dj in -1..=1i64 {
            for di in -1..=1i64 {
                let (mut ii, mut jj) = (i + di, j + dj);
                if per[0] {
                    ii = ii.rem_euclid(nx as i64);
                }
                if per[1] {
                    jj = jj.rem_euclid(ny as i64);
                }
                if ii < 0 || jj < 0 || ii >= nx as i64 || jj >= ny as i64 {
                    continue;
                }
                let cc = jj as usize * nx + ii as usize;
                if seen[..k].contains(&cc) {
                    continue;
                }
                seen[k] = cc;
                k += 1;
                for &bb in grid.balls_in(cc) {
                    let bb = bb as usize;
                    if bb <= a {
                        continue;
                    }
                    let d = dom.delta(pos[a], pos[bb]);
                    let reach = rad[a] + rad[bb] + prox;
                    if d.length_sq() <= reach * reach {
                        out((ContactKind::BallBall, a as u32, bb as u32, 0));
                    }
                }
            }
        }
    }
}

/// Ball–wall pairs within `prox` of touching, each given to `out`; `rmax`
/// is the largest radius.
pub fn wall_pairs(
    grid: &Grid,
    walls: &[Wall],
    pos: &[Vec2],
    rad: &[f64],
    rmax: f64,
    prox: f64,
    mut out: impl FnMut(Pair),
) {
    for (k, w) in walls.iter().enumerate() {
        if w.facets() == 0 {
            continue;
        }
        let (lo, hi) = w.bbox();
        let e = rmax + prox;
        let (i0, j0) = grid.cell_of(lo - Vec2::new(e, e));
        let (i1, j1) = grid.cell_of(hi + Vec2::new(e, e));
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &bb in grid.balls_in(j * grid.nx + i) {
                    let bb = bb as usize;
                    for f in 0..w.facets() {
                        let cp = crate::math::closest_on_segment(
                            pos[bb],
                            w.vertices[f],
                            w.vertices[f + 1],
                        );
                        if (cp - pos[bb]).length() - rad[bb] <= prox {
                            out((ContactKind::BallFacet, bb as u32, k as u32, f as u32));
                        }
                    }
                }
            }
        }
    }
}
