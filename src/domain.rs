//! The simulation box: its bounds and what happens at each axis's ends.

use crate::space::Vector;
use serde::{Deserialize, Serialize};

/// What an axis of the box does at its two ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Boundary {
    /// The axis wraps around; distances use the minimum image.
    Periodic,
    /// Nothing there: particles may leave the box (free surface).
    Open,
    /// A reflecting wall at both ends, made of mirror particles.
    Wall,
}

/// The simulation box: its corners and each axis's boundary.
#[derive(Clone, Copy, Debug)]
pub struct Domain<const D: usize> {
    /// The corner with the lowest coordinates.
    pub lower: Vector<D>,
    /// The corner with the highest coordinates.
    pub upper: Vector<D>,
    /// The boundary of each axis.
    pub boundary: [Boundary; D],
}

impl<const D: usize> Domain<D> {
    /// The box's extent along `axis`.
    pub fn length(&self, axis: usize) -> f64 {
        self.upper[axis] - self.lower[axis]
    }

    /// The box's centre, about which angular momentum is measured.
    pub fn centre(&self) -> Vector<D> {
        (self.lower + self.upper) * 0.5
    }

    /// The box's volume (its length in 1D, its area in 2D).
    pub fn volume(&self) -> f64 {
        (0..D).map(|k| self.length(k)).product()
    }

    /// Whether `axis` wraps around.
    pub fn is_periodic(&self, axis: usize) -> bool {
        self.boundary[axis] == Boundary::Periodic
    }

    /// a − b, with the minimum image along periodic axes.
    #[inline]
    pub fn separation(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut d = *a - *b;
        for k in 0..D {
            if self.boundary[k] == Boundary::Periodic {
                // both points lie inside the box, so one shift is enough
                let l = self.length(k);
                if d[k] > 0.5 * l {
                    d[k] -= l;
                } else if d[k] < -0.5 * l {
                    d[k] += l;
                }
            }
        }
        d
    }

    /// Brings a moved particle back into the box: wrapped on periodic axes,
    /// mirrored (with its velocity) on walls; open axes leave it alone.
    pub fn confine(&self, x: &mut Vector<D>, v: &mut Vector<D>) {
        for k in 0..D {
            let (lo, hi) = (self.lower[k], self.upper[k]);
            match self.boundary[k] {
                Boundary::Periodic => {
                    let l = hi - lo;
                    x[k] = lo + (x[k] - lo).rem_euclid(l);
                    // rem_euclid may round up to exactly l
                    if x[k] >= hi {
                        x[k] = lo;
                    }
                }
                Boundary::Wall => {
                    if x[k] < lo {
                        x[k] = 2.0 * lo - x[k];
                        v[k] = -v[k];
                    } else if x[k] > hi {
                        x[k] = 2.0 * hi - x[k];
                        v[k] = -v[k];
                    }
                }
                Boundary::Open => {}
            }
        }
    }
}
