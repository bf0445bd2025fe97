//! Cell-list neighbour search: O(N) to build (a counting sort into cells),
//! O(1) cells per query, with periodic wrap and open ends.

use crate::domain::Domain;
use crate::space::Vector;

/// Upper bound on cells per particle, so that a few stray particles of an
/// open domain cannot blow up the grid.
const MAX_CELLS_PER_PARTICLE: usize = 4;

/// A uniform grid of cells over the particles, each cell listing the particles in it.
pub struct CellGrid<const D: usize> {
    origin: Vector<D>,
    width: [f64; D],
    dims: [usize; D],
    periodic: [bool; D],
    /// Particles of cell c are `sorted[cell_start[c]..cell_start[c + 1]]`, in index order.
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    /// Bins `positions` into cells at least `cell_size` wide.
    pub fn build(positions: &[Vector<D>], domain: &Domain<D>, cell_size: f64) -> Self {
        assert!(cell_size > 0.0 && cell_size.is_finite());
        let mut origin = Vector::zero();
        let mut extent = [0.0; D];
        let mut periodic = [false; D];
        for k in 0..D {
            periodic[k] = domain.is_periodic(k);
            if periodic[k] {
                origin[k] = domain.lower[k];
                extent[k] = domain.length(k);
            } else {
                let (lo, hi) = positions
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                        (lo.min(x[k]), hi.max(x[k]))
                    });
                origin[k] = if lo.is_finite() { lo } else { 0.0 };
                extent[k] = (hi - lo).max(0.0);
            }
        }
        let max_cells = MAX_CELLS_PER_PARTICLE * positions.len() + 64;
        let mut size = cell_size;
        let (dims, width) = loop {
            let mut dims = [1usize; D];
            let mut width = [size; D];
            for k in 0..D {
                dims[k] = ((extent[k] / size).floor() as usize).max(1);
                if periodic[k] {
                    // cells tile the period exactly
                    width[k] = extent[k] / dims[k] as f64;
                } else {
                    dims[k] = (extent[k] / size).floor() as usize + 1;
                }
            }
            // counted in f64: a huge open extent must not overflow the product
            if dims.iter().map(|&d| d as f64).product::<f64>() <= max_cells as f64 {
                break (dims, width);
            }
            size *= 2.0;
        };
        let mut grid = Self {
            origin,
            width,
            dims,
            periodic,
            cell_start: Vec::new(),
            sorted: Vec::new(),
        };
        let cells: Vec<usize> = positions.iter().map(|x| grid.cell_of(x)).collect();
        let ncells: usize = dims.iter().product();
        let mut start = vec![0u32; ncells + 1];
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 0..ncells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut sorted = vec![0u32; positions.len()];
        for (i, &c) in cells.iter().enumerate() {
            sorted[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid.cell_start = start;
        grid.sorted = sorted;
        grid
    }

    fn axis_cell(&self, k: usize, coordinate: f64) -> isize {
        ((coordinate - self.origin[k]) / self.width[k]).floor() as isize
    }

    fn cell_of(&self, x: &Vector<D>) -> usize {
        let mut index = 0;
        for k in (0..D).rev() {
            let c = self.axis_cell(k, x[k]).clamp(0, self.dims[k] as isize - 1) as usize;
            index = index * self.dims[k] + c;
        }
        index
    }

    /// Calls `found(j, d, r)` for every particle j with r = |d| < radius,
    /// d = center − x_j (minimum image on periodic axes), in a fixed order.
    pub fn for_each_within(
        &self,
        positions: &[Vector<D>],
        domain: &Domain<D>,
        center: &Vector<D>,
        radius: f64,
        found: impl FnMut(usize, &Vector<D>, f64),
    ) {
        let position = |_, j: usize| positions[j];
        self.for_each_within_cells(position, domain, (center, radius), |_| true, found);
    }

    /// The particles in the grid's order: cell by cell, each cell's in
    /// index order.
    pub fn order(&self) -> &[u32] {
        &self.sorted
    }

    /// The positions of the particles in the grid's order (`order`), for
    /// `for_each_within_laid_out`.
    pub fn laid_out(&self, positions: &[Vector<D>]) -> Vec<Vector<D>> {
        self.sorted.iter().map(|&j| positions[j as usize]).collect()
    }

    /// `for_each_within`, reading the positions from `laid_out` (of
    /// `laid_out`): the same particles in the same order, each cell's from
    /// one run of memory rather than from wherever their indices put them.
    pub fn for_each_within_laid_out(
        &self,
        laid_out: &[Vector<D>],
        domain: &Domain<D>,
        (center, radius): (&Vector<D>, f64),
        found: impl FnMut(usize, &Vector<D>, f64),
    ) {
        let position = |slot: usize, _| laid_out[slot];
        self.for_each_within_cells(position, domain, (center, radius), |_| true, found);
    }

    /// `for_each_within`, among the particles of the cells marked in
    /// `cells` (one of `cells_holding`) alone.
    pub fn for_each_within_held(
        &self,
        positions: &[Vector<D>],
        domain: &Domain<D>,
        (center, radius): (&Vector<D>, f64),
        cells: &[bool],
        found: impl FnMut(usize, &Vector<D>, f64),
    ) {
        let position = |_, j: usize| positions[j];
        self.for_each_within_cells(position, domain, (center, radius), |c| cells[c], found);
    }

    /// The search itself, over the cells `searched` marks, reading
    /// particle j's position as `position(slot, j)` (its slot in `sorted`).
    fn for_each_within_cells(
        &self,
        position: impl Fn(usize, usize) -> Vector<D>,
        domain: &Domain<D>,
        (center, radius): (&Vector<D>, f64),
        searched: impl Fn(usize) -> bool,
        mut found: impl FnMut(usize, &Vector<D>, f64),
    ) {
        let radius2 = radius * radius;
        self.for_each_cell_near(center, radius, |cell| {
            if !searched(cell) {
                return;
            }
            let slots = self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize;
            for (slot, &j) in slots.clone().zip(&self.sorted[slots]) {
                let d = domain.separation(center, &position(slot, j as usize));
                let r2 = d.norm_squared();
                if r2 < radius2 {
                    found(j as usize, &d, r2.sqrt());
                }
            }
        });
    }

    /// Which cells hold any of `positions`.
    pub fn cells_holding(&self, positions: &[Vector<D>]) -> Vec<bool> {
        let mut held = vec![false; self.cell_start.len() - 1];
        for x in positions {
            held[self.cell_of(x)] = true;
        }
        held
    }

    /// Calls `visit(cell)` once for every cell that may hold a point within
    /// `radius` of `center`.
    fn for_each_cell_near(&self, center: &Vector<D>, radius: f64, mut visit: impl FnMut(usize)) {
        // Per axis: first cell (possibly negative before wrapping) and how many.
        let mut first = [0isize; D];
        let mut count = [0usize; D];
        for k in 0..D {
            let lo = self.axis_cell(k, center[k] - radius);
            let hi = self.axis_cell(k, center[k] + radius);
            let n = self.dims[k] as isize;
            if self.periodic[k] {
                if hi - lo + 1 >= n {
                    first[k] = 0;
                    count[k] = n as usize;
                } else {
                    first[k] = lo;
                    count[k] = (hi - lo + 1) as usize;
                }
            } else {
                let (lo, hi) = (lo.max(0), hi.min(n - 1));
                if hi < lo {
                    return;
                }
                first[k] = lo;
                count[k] = (hi - lo + 1) as usize;
            }
        }
        let mut offset = [0usize; D];
        loop {
            let mut cell = 0;
            for k in (0..D).rev() {
                let n = self.dims[k] as isize;
                let c = (first[k] + offset[k] as isize).rem_euclid(n) as usize;
                cell = cell * self.dims[k] + c;
            }
            visit(cell);
            // odometer over the block of cells
            let mut k = 0;
            loop {
                if k == D {
                    return;
                }
                offset[k] += 1;
                if offset[k] < count[k] {
                    break;
                }
                offset[k] = 0;
                k += 1;
            }
        }
    }
}
