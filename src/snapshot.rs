//! The particles at one output time, with the dimension erased: what the
//! norms, the plots and the CSV files see of a run.

/// The particles at one output time, with the dimension erased.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The output time.
    pub time: f64,
    /// The number of spatial dimensions (axes of `x` and `v`).
    pub dim: usize,
    /// Coordinates and velocity components per axis.
    pub x: Vec<Vec<f64>>,
    /// Velocity components per axis, like `x`.
    pub v: Vec<Vec<f64>>,
    /// Masses.
    pub m: Vec<f64>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Pressures.
    pub p: Vec<f64>,
    /// Specific internal energies.
    pub e: Vec<f64>,
    /// Smoothing lengths.
    pub h: Vec<f64>,
    /// Fields of the effects the scene switched on, by column name.
    pub extra: Vec<(String, Vec<f64>)>,
}

impl Snapshot {
    /// No particles yet, at `time` in `dim` dimensions.
    pub fn empty(time: f64, dim: usize) -> Self {
        Self {
            time,
            dim,
            x: vec![Vec::new(); dim],
            v: vec![Vec::new(); dim],
            m: Vec::new(),
            rho: Vec::new(),
            p: Vec::new(),
            e: Vec::new(),
            h: Vec::new(),
            extra: Vec::new(),
        }
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.m.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }

    /// Particle i's coordinates, one per axis.
    pub fn position(&self, i: usize) -> Vec<f64> {
        self.x.iter().map(|axis| axis[i]).collect()
    }

    /// Particle i's velocity components, one per axis.
    pub fn velocity(&self, i: usize) -> Vec<f64> {
        self.v.iter().map(|axis| axis[i]).collect()
    }
}
