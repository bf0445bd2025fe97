//! Structure-of-arrays particle store: the state every run has. Fields that
//! only one effect needs are that effect's own (`effects/`).

use crate::space::{accumulate, Vector};

/// Particles per parallel task: small enough to balance two cores, large
/// enough that the per-step loops of a 1D run are not all scheduling.
pub const CHUNK: usize = 256;

/// Particles per parallel task in a sweep of a few flops each (a drift, a
/// kick, a minimum): below this, waking a second thread costs more than
/// the sweep (at 688 particles on individual steps two threads were 1.6
/// times slower than one with `CHUNK`).
pub const SWEEP: usize = 4096;

/// Of `n` particles, how many a parallel task of a pass over the
/// `evaluated` of them takes: about `CHUNK` evaluated particles each, so
/// that a tick of individual steps with a few active particles is not
/// split among threads.
pub fn particles_per_task(n: usize, evaluated: usize) -> usize {
    CHUNK * n / evaluated.max(1)
}

/// The per-particle state, one column per field in the particles' order
/// (wall mirrors appended during a rate evaluation).
#[derive(Clone, Debug, Default)]
pub struct Particles<const D: usize> {
    /// Positions.
    pub x: Vec<Vector<D>>,
    /// Velocities.
    pub v: Vec<Vector<D>>,
    /// Masses.
    pub m: Vec<f64>,
    /// Specific internal energy.
    pub e: Vec<f64>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Smoothing lengths.
    pub h: Vec<f64>,
    /// Pressures.
    pub p: Vec<f64>,
    /// Sound speed.
    pub c: Vec<f64>,
    /// Grad-h correction Ω = 1 + (h / (D ρ)) Σ m ∂W/∂h (1 for fixed h).
    pub omega: Vec<f64>,
    /// Accelerations.
    pub a: Vec<Vector<D>>,
    /// Rates of change of the specific internal energy, de/dt.
    pub dedt: Vec<f64>,
    /// Largest signal speed over the neighbours, for the Courant condition.
    pub signal: Vec<f64>,
    /// Index of the particle's material.
    pub material: Vec<u32>,
}

impl<const D: usize> Particles<D> {
    /// Particles of material 0 with the given state; derived fields start at zero.
    pub fn new(
        x: Vec<Vector<D>>,
        v: Vec<Vector<D>>,
        m: Vec<f64>,
        e: Vec<f64>,
        h: Vec<f64>,
    ) -> Self {
        let n = x.len();
        assert!(v.len() == n && m.len() == n && e.len() == n && h.len() == n);
        Self {
            x,
            v,
            m,
            e,
            h,
            rho: vec![0.0; n],
            p: vec![0.0; n],
            c: vec![0.0; n],
            omega: vec![1.0; n],
            a: vec![Vector::zero(); n],
            dedt: vec![0.0; n],
            signal: vec![0.0; n],
            material: vec![0; n],
        }
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Every per-particle scalar column, so that copying and truncating
    /// cannot forget a field.
    fn scalar_columns(&mut self) -> Vec<&mut Vec<f64>> {
        vec![
            &mut self.m,
            &mut self.e,
            &mut self.rho,
            &mut self.h,
            &mut self.p,
            &mut self.c,
            &mut self.omega,
            &mut self.dedt,
            &mut self.signal,
        ]
    }

    /// Appends a copy of particle `source` at `x` with velocity `v` (a mirror particle).
    pub fn push_copy(&mut self, source: usize, x: Vector<D>, v: Vector<D>) {
        self.x.push(x);
        self.v.push(v);
        self.a.push(self.a[source]);
        self.material.push(self.material[source]);
        for column in self.scalar_columns() {
            column.push(column[source]);
        }
    }

    /// Refreshes copies `first..` from their sources (after their sources changed).
    pub fn refresh_copies(&mut self, first: usize, sources: &[u32]) {
        for column in self.scalar_columns() {
            for (k, &s) in sources.iter().enumerate() {
                column[first + k] = column[s as usize];
            }
        }
    }

    /// Drops everything past the first `n` particles.
    pub fn truncate(&mut self, n: usize) {
        self.x.truncate(n);
        self.v.truncate(n);
        self.a.truncate(n);
        self.material.truncate(n);
        for column in self.scalar_columns() {
            column.truncate(n);
        }
    }

    /// Total kinetic plus internal energy of the first `n` particles, summed in index order.
    pub fn total_energy(&self, n: usize) -> f64 {
        (0..n)
            .map(|i| self.m[i] * (0.5 * self.v[i].norm_squared() + self.e[i]))
            .sum()
    }

    /// Total angular momentum Σ m (x − centre) × v of the first `n`
    /// particles, summed in index order (zero in 1D).
    pub fn total_angular_momentum(&self, n: usize, centre: Vector<D>) -> [f64; 3] {
        (0..n).fold([0.0; 3], |mut total, i| {
            accumulate(
                &mut total,
                (self.x[i] - centre).cross(&self.v[i]),
                self.m[i],
            );
            total
        })
    }

    /// Total momentum of the first `n` particles, summed in index order.
    pub fn total_momentum(&self, n: usize) -> Vector<D> {
        (0..n).fold(Vector::zero(), |acc, i| acc + self.v[i] * self.m[i])
    }
}
