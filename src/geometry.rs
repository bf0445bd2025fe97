//! The symmetry a line of particles stands for: a planar slab, or the
//! radius of a cylinder or a sphere. A shell of a curvilinear line between
//! radii a and b holds the volume ∫ₐᵇ σ r^(j−1) dr (per unit length of a
//! cylinder), so its particles carry the mass of their shell.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Planar, cylindrical or spherical symmetry.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// Slabs: x is a Cartesian coordinate.
    #[default]
    Planar,
    /// Cylindrical shells, per unit length of the axis.
    Cylindrical,
    /// Spherical shells.
    Spherical,
}

impl Geometry {
    /// The geometry exponent `j`: 1, 2 or 3 (the dimension of the space
    /// the symmetry stands for).
    pub fn exponent(self) -> usize {
        match self {
            Geometry::Planar => 1,
            Geometry::Cylindrical => 2,
            Geometry::Spherical => 3,
        }
    }

    /// The geometry of a blast in `dim` space dimensions.
    pub fn from_dim(dim: usize) -> Option<Self> {
        match dim {
            1 => Some(Geometry::Planar),
            2 => Some(Geometry::Cylindrical),
            3 => Some(Geometry::Spherical),
            _ => None,
        }
    }

    /// `σ_j` in `dV = σ_j r^(j−1) dr`; 1 for a planar slab.
    pub fn measure(self) -> f64 {
        match self {
            Geometry::Planar => 1.0,
            Geometry::Cylindrical => 2.0 * PI,
            Geometry::Spherical => 4.0 * PI,
        }
    }

    /// Whether the line is a radius (the centre r = 0 a mirror).
    pub fn is_curvilinear(self) -> bool {
        self != Geometry::Planar
    }

    /// The volume between radii `a` ≤ `b` (a length for a slab).
    pub fn volume_between(self, a: f64, b: f64) -> f64 {
        let j = self.exponent() as i32;
        self.measure() * (b.powi(j) - a.powi(j)) / j as f64
    }
}
