//! Candidate neighbours kept across time steps (a Verlet list): each
//! particle gathers everything within its reach, a skin beyond its support,
//! and the list serves until some particle could have moved or grown past
//! its skin. Rows are symmetric: j is in i's row when i is in j's, so a pair
//! that only the wider of the two supports covers is in both rows.

use crate::domain::Domain;
use crate::kernel::SUPPORT;
use crate::neighbors::CellGrid;
use crate::particles::SWEEP;
use crate::space::Vector;
use rayon::prelude::*;
use std::ops::Range;

/// Consecutive particles whose rows one task gathers into one buffer.
const BLOCK: usize = 256;

/// Each particle's candidate neighbours, in rows kept across time steps
/// while they still cover every support.
pub struct NeighborList<const D: usize> {
    /// Positions at the build, from which displacements are measured.
    anchor: Vec<Vector<D>>,
    /// The radius each particle gathered at the build.
    reach: Vec<f64>,
    /// How far each particle moved since the build, and the farthest any did.
    moved: Vec<f64>,
    farthest: f64,
    /// The first particle with a row: rows are kept for
    /// `first..first + start.len() - 1`, row i being
    /// `index[start[i - first]..start[i - first + 1]]`.
    first: usize,
    start: Vec<usize>,
    index: Vec<u32>,
}

impl<const D: usize> NeighborList<D> {
    /// Rows for every one of `positions`, each particle gathering within
    /// `reach[i]`.
    pub fn build(positions: &[Vector<D>], domain: &Domain<D>, reach: Vec<f64>) -> Self {
        let n = positions.len();
        Self::build_rows(positions, domain, reach, 0..n)
    }

    /// The rows of the particles in `rows` only, each as the list of every
    /// particle has it (same entries, same order), for a process that
    /// evaluates those particles alone.
    pub fn build_rows(
        positions: &[Vector<D>],
        domain: &Domain<D>,
        reach: Vec<f64>,
        rows: Range<usize>,
    ) -> Self {
        let n = positions.len();
        assert_eq!(reach.len(), n);
        assert!(rows.end <= n);
        let mut typical = reach.clone();
        let cell_size = if n == 0 {
            1.0
        } else {
            *typical.select_nth_unstable_by(n / 2, f64::total_cmp).1
        };
        let grid = CellGrid::build(positions, domain, cell_size);
        let first = rows.start;
        let blocks = rows.len().div_ceil(BLOCK);
        let block = |b: usize| first + b * BLOCK..(first + (b + 1) * BLOCK).min(rows.end);
        let gathered: Vec<Rows<u32>> = (0..blocks)
            .into_par_iter()
            .map(|b| {
                let mut filled = Rows::new();
                for i in block(b) {
                    grid.for_each_within(positions, domain, &positions[i], reach[i], |j, _, _| {
                        if j != i {
                            filled.entries.push(j as u32);
                        }
                    });
                    filled.end_row();
                }
                filled.finished()
            })
            .collect();
        let gathered_row = |i: usize| gathered[(i - first) / BLOCK].row((i - first) % BLOCK);
        // Pairs that only j's reach covers (reach_i ≤ r < reach_j) are handed
        // over from j's row; only a reach beyond the narrowest can have any.
        // r is worked out again as the grid did (the rows keep no distances:
        // in 3D they would treble the list's peak memory). A j whose row is
        // not built is gathered here, from the cells that hold the rows' particles.
        let narrowest = reach[rows.clone()]
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let held = grid.cells_holding(&positions[rows.clone()]);
        let mut handed_over: Vec<(u32, u32)> = (0..n)
            .into_par_iter()
            .with_min_len(BLOCK)
            .filter(|&j| reach[j] > narrowest)
            .fold(Vec::new, |mut pairs, j| {
                let mut hand_over = |i: usize, r: f64| {
                    if rows.contains(&i) && r >= reach[i] {
                        pairs.push((i as u32, j as u32));
                    }
                };
                let x_j = &positions[j];
                if rows.contains(&j) {
                    for &i in gathered_row(j) {
                        let i = i as usize;
                        let r = domain.separation(x_j, &positions[i]).norm_squared().sqrt();
                        hand_over(i, r);
                    }
                } else {
                    let sphere = (x_j, reach[j]);
                    grid.for_each_within_held(positions, domain, sphere, &held, |i, _, r| {
                        hand_over(i, r)
                    });
                }
                pairs
            })
            .flatten_iter()
            .collect();
        handed_over.par_sort_unstable();
        let completed: Vec<Rows<u32>> = (0..blocks)
            .into_par_iter()
            .map(|b| {
                let mut filled = Rows::new();
                let mut next = handed_over.partition_point(|&(i, _)| (i as usize) < block(b).start);
                for i in block(b) {
                    filled.entries.extend_from_slice(gathered_row(i));
                    while next < handed_over.len() && handed_over[next].0 as usize == i {
                        filled.entries.push(handed_over[next].1);
                        next += 1;
                    }
                    filled.end_row();
                }
                filled.finished()
            })
            .collect();
        drop(gathered); // before the rows are joined: the list's peak memory
        let mut start = Vec::with_capacity(rows.len() + 1);
        start.push(0);
        let mut index = Vec::with_capacity(completed.iter().map(|r| r.entries.len()).sum());
        for block in completed {
            let base = index.len();
            start.extend(block.ends[1..].iter().map(|&end| base + end as usize));
            index.extend(block.entries);
        }
        Self {
            anchor: positions.to_vec(),
            moved: vec![0.0; n],
            farthest: 0.0,
            reach,
            first,
            start,
            index,
        }
    }

    /// The number of particles (rows) the list was built for.
    pub fn len(&self) -> usize {
        self.anchor.len()
    }

    /// Whether the list was built for no particles.
    pub fn is_empty(&self) -> bool {
        self.anchor.is_empty()
    }

    /// Measures how far the particles moved since the build. Returns whether
    /// every particle still covers `needed(i)`; if not, the list must be rebuilt.
    pub fn update(
        &mut self,
        positions: &[Vector<D>],
        domain: &Domain<D>,
        needed: impl Fn(usize) -> f64 + Sync,
    ) -> bool {
        if positions.len() != self.len() {
            return false;
        }
        // needed(i) ≤ radius(i) for all i ⟺ farthest ≤ min_i (reach_i − moved_i − needed(i))
        // (up to rounding, which the density pass's own test of radius(i)
        // covers), so one pass finds both sides.
        let (farthest, slack) = (&mut self.moved, positions, &self.anchor, &self.reach)
            .into_par_iter()
            .enumerate()
            .with_min_len(SWEEP)
            .map(|(i, (moved, x, x0, &reach))| {
                *moved = domain.separation(x, x0).norm();
                (*moved, reach - *moved - needed(i))
            })
            .reduce(
                || (0.0, f64::INFINITY),
                |(far_a, slack_a), (far_b, slack_b)| (far_a.max(far_b), slack_a.min(slack_b)),
            );
        self.farthest = farthest;
        farthest <= slack
    }

    /// Every particle closer than this to i is in i's row: what is left of
    /// its reach after the motion since the build, since
    /// r(build) ≤ r(now) + moved_i + moved_j and moved_j ≤ the farthest.
    #[inline]
    pub fn radius(&self, i: usize) -> f64 {
        self.reach[i] - self.moved[i] - self.farthest
    }

    /// The particles whose support may cover `point` (a gauge's) while the
    /// list is kept: those whose reach covered it from where they were at
    /// the build. Any other j is farther than reach_j − moved_j ≥ its
    /// support, the cover that `update` keeps.
    pub fn reaching(&self, point: &Vector<D>, domain: &Domain<D>) -> Vec<u32> {
        (0..self.len())
            .filter(|&j| domain.separation(point, &self.anchor[j]).norm() < self.reach[j])
            .map(|j| j as u32)
            .collect()
    }

    /// Particle i's candidates: everything within its radius, and more.
    #[inline]
    pub fn candidates(&self, i: usize) -> &[u32] {
        let k = i - self.first;
        &self.index[self.start[k]..self.start[k + 1]]
    }

    /// The particles whose rows were built.
    pub fn rows(&self) -> Range<usize> {
        self.first..self.first + self.start.len() - 1
    }

    /// Particle i's candidates j with x_i − x_j and |x_i − x_j| at `positions`.
    #[inline]
    pub fn row<'a>(
        &'a self,
        i: usize,
        positions: &'a [Vector<D>],
        domain: &'a Domain<D>,
    ) -> impl Iterator<Item = (usize, Vector<D>, f64)> + 'a {
        let x = positions[i];
        self.candidates(i).iter().map(move |&j| {
            let j = j as usize;
            let dx = domain.separation(&x, &positions[j]);
            (j, dx, dx.norm())
        })
    }

    /// The particles j of i's row that interact with it, r < 2 max(h_i, h_j),
    /// with x_i − x_j and r, for smoothing lengths `h`. Only those among
    /// `positions`: a mirror beyond them (read after its evaluation) is left
    /// out, and its source stands for it, being no farther from i.
    #[inline]
    pub fn interacting<'a>(
        &'a self,
        i: usize,
        positions: &'a [Vector<D>],
        h: &'a [f64],
        domain: &'a Domain<D>,
    ) -> impl Iterator<Item = (usize, Vector<D>, f64)> + 'a {
        let (x, h_i) = (positions[i], h[i]);
        self.candidates(i)
            .iter()
            .map(|&j| j as usize)
            .filter(move |&j| j < positions.len())
            .map(move |j| {
                let dx = domain.separation(&x, &positions[j]);
                (j, dx, dx.norm())
            })
            .filter(move |&(j, _, r)| interacts(r, h_i, h[j]))
    }

    /// `interacting`'s neighbours of i, in the same order, gathered into
    /// `buffer`. Without a branch per candidate: each is written at the end
    /// of what was kept, which advances only if it interacts. About a third
    /// of a row is its skin, in no pattern a branch predictor learns.
    #[inline]
    pub fn gather_interacting<'b>(
        &self,
        i: usize,
        (positions, h): (&[Vector<D>], &[f64]),
        domain: &Domain<D>,
        buffer: &'b mut Vec<Neighbour<D>>,
    ) -> &'b [Neighbour<D>] {
        let candidates = self.candidates(i);
        if buffer.len() < candidates.len() {
            buffer.resize(candidates.len(), Neighbour::default());
        }
        let (x, h_i) = (positions[i], h[i]);
        let mut kept = 0;
        for &j in candidates {
            let j = j as usize;
            let dx = domain.separation(&x, &positions[j]);
            let r = dx.norm();
            buffer[kept] = Neighbour { j, dx, r };
            kept += usize::from(interacts(r, h_i, h[j]));
        }
        &buffer[..kept]
    }
}

/// Whether particles at distance r with smoothing lengths h_i and h_j interact.
#[inline(always)]
fn interacts(r: f64, h_i: f64, h_j: f64) -> bool {
    r < SUPPORT * h_i.max(h_j)
}

/// A neighbour j of a particle i: x_i − x_j and r = |x_i − x_j|.
#[derive(Clone, Copy, Debug, Default)]
pub struct Neighbour<const D: usize> {
    /// The neighbour's index.
    pub j: usize,
    /// x_i − x_j.
    pub dx: Vector<D>,
    /// |x_i − x_j|.
    pub r: f64,
}

/// The rows of a block of consecutive particles, end to end: row k is
/// `entries[ends[k]..ends[k + 1]]`.
struct Rows<T> {
    ends: Vec<u32>,
    entries: Vec<T>,
}

impl<T> Rows<T> {
    fn new() -> Self {
        Self {
            ends: vec![0],
            entries: Vec::new(),
        }
    }

    /// Closes the row being filled.
    fn end_row(&mut self) {
        self.ends.push(self.entries.len() as u32);
    }

    /// The block as kept while the others are gathered: without the
    /// spare capacity of its growth (up to half of it), which all blocks
    /// together would add to the list's peak memory.
    fn finished(mut self) -> Self {
        self.entries.shrink_to_fit();
        self
    }

    fn row(&self, k: usize) -> &[T] {
        &self.entries[self.ends[k] as usize..self.ends[k + 1] as usize]
    }
}
