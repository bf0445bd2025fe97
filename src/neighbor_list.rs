//! Candidate neighbours kept across time steps (a Verlet list): each
//! particle gathers everything within its reach, a skin beyond its support,
//! and the list serves until some particle could have moved or grown past
//! its skin. Rows are symmetric: j is in i's row when i is in j's, so a pair
//! that only the wider of the two supports covers is in both rows.

use crate::domain::Domain;
use crate::neighbors::CellGrid;
use crate::space::Vector;
use rayon::prelude::*;

/// Particles per parallel task.
const CHUNK: usize = 1024;

pub struct NeighborList<const D: usize> {
    /// Positions at the build, from which displacements are measured.
    anchor: Vec<Vector<D>>,
    /// The radius each particle gathered at the build.
    reach: Vec<f64>,
    /// How far each particle moved since the build, and the farthest any did.
    moved: Vec<f64>,
    farthest: f64,
    /// Row i is `index[start[i]..start[i + 1]]`.
    start: Vec<usize>,
    index: Vec<u32>,
}

impl<const D: usize> NeighborList<D> {
    /// Rows for `positions`, each particle gathering within `reach[i]`.
    pub fn build(positions: &[Vector<D>], domain: &Domain<D>, reach: Vec<f64>) -> Self {
        let n = positions.len();
        assert_eq!(reach.len(), n);
        let mut typical = reach.clone();
        let cell_size = if n == 0 {
            1.0
        } else {
            *typical.select_nth_unstable_by(n / 2, f64::total_cmp).1
        };
        let grid = CellGrid::build(positions, domain, cell_size);
        let gathered: Vec<Vec<(u32, f64)>> = (0..n)
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                let mut found = Vec::new();
                grid.for_each_within(positions, domain, &positions[i], reach[i], |j, r| {
                    if j != i {
                        found.push((j as u32, r));
                    }
                });
                found
            })
            .collect();
        // Pairs that only j's reach covers (reach_i ≤ r < reach_j) are handed
        // over from j's row; only a reach beyond the narrowest can have any.
        let narrowest = reach.iter().cloned().fold(f64::INFINITY, f64::min);
        let mut handed_over: Vec<(u32, u32)> = (0..n)
            .into_par_iter()
            .with_min_len(256)
            .filter(|&j| reach[j] > narrowest)
            .flat_map_iter(|j| {
                let (gathered, reach) = (&gathered, &reach);
                gathered[j]
                    .iter()
                    .filter(move |&&(i, r)| r >= reach[i as usize])
                    .map(move |&(i, _)| (i, j as u32))
            })
            .collect();
        handed_over.par_sort_unstable();
        let rows: Vec<Vec<u32>> = gathered
            .into_par_iter()
            .enumerate()
            .with_min_len(256)
            .map(|(i, row)| {
                let first = handed_over.partition_point(|&(a, _)| (a as usize) < i);
                let handed = handed_over[first..]
                    .iter()
                    .take_while(|&&(a, _)| a as usize == i)
                    .map(|&(_, j)| j);
                row.into_iter().map(|(j, _)| j).chain(handed).collect()
            })
            .collect();
        let mut start = Vec::with_capacity(n + 1);
        start.push(0);
        for row in &rows {
            start.push(start.last().unwrap() + row.len());
        }
        Self {
            anchor: positions.to_vec(),
            moved: vec![0.0; n],
            farthest: 0.0,
            reach,
            start,
            index: rows.concat(),
        }
    }

    pub fn len(&self) -> usize {
        self.anchor.len()
    }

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
        // needed(i) ≤ radius(i) for all i ⟺ farthest ≤ min_i (reach_i − moved_i − needed(i)),
        // so one pass finds both sides.
        let (farthest, slack) = (&mut self.moved, positions, &self.anchor, &self.reach)
            .into_par_iter()
            .enumerate()
            .with_min_len(CHUNK)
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

    /// Particle i's candidates j with x_i − x_j and |x_i − x_j| at `positions`.
    #[inline]
    pub fn row<'a>(
        &'a self,
        i: usize,
        positions: &'a [Vector<D>],
        domain: &'a Domain<D>,
    ) -> impl Iterator<Item = (usize, Vector<D>, f64)> + 'a {
        let x = positions[i];
        self.index[self.start[i]..self.start[i + 1]]
            .iter()
            .map(move |&j| {
                let j = j as usize;
                let dx = domain.separation(&x, &positions[j]);
                (j, dx, dx.norm())
            })
    }
}
