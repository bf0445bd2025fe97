//! SPH on a radius: a 1D line of cylindrical or spherical shells.
//!
//! The particles carry their shells' masses and the kernel sums run along
//! the line, as in 1D, with the centre a mirror (r → −r, v → −v). A sum
//! Σ m_j W(r − r_j, h) is then the line density λ, a smoothing of
//! g(|r|) ρ with g = σ r^(j−1) (2πr, 4πr²), not ρ itself. The density is
//! read as ρ = λ / ĝ(r, h), with ĝ the same smoothing of g alone (for a
//! sphere also a shell's own spread, its mass being 4π (r² + d²/12) d), so
//! that a uniform gas reads its own density up to the centre instead of
//! the overestimate λ / g there. The momentum and energy equations are the
//! 1D ones in λ and the line pressure P = ĝ p, plus the hoop terms
//!
//!   dv/dt += (ĝ'/ĝ) p/ρ,   de/dt −= (ĝ'/ĝ) p v/ρ,
//!
//! which balance −(1/λ) ∂P/∂r of a gas at rest and uniform pressure where
//! the neighbours' ĝ is their g (a few h from the centre), and add nothing
//! to the total energy (their work is the energy term's). The centre's
//! mirror particles are those of Omang, Børve & Trulsen 2006 (J. Comput.
//! Phys. 213, 391), whose kernels are made for the curvilinear coordinates;
//! here the 1D kernel is kept, the correction near the centre is the
//! smoothed measure alone, and the innermost shell keeps an error of a few
//! per cent (tests/suite/geometry.rs).

use crate::geometry::Geometry;
use crate::kernel::{Kernel, SUPPORT};
use std::f64::consts::PI;

/// Points of the cylinder's tables over the support [0, SUPPORT h].
const TABLE_POINTS: usize = 2048;

/// ĝ(r, h) and ∂ĝ/∂r of one geometry and kernel, from the 1D kernel.
#[derive(Clone, Debug)]
pub struct LineMeasure {
    geometry: Geometry,
    /// ∫ s² W(s, 1) ds + 1/(12 η²), which makes the spherical ĝ = 4π (r² +
    /// M₂ h²): the kernel's spread and a shell's own, whose mass is 4π (r²
    /// + d²/12) d for a cell of width d = h/η.
    second_moment: f64,
    /// The cylinder's ∫ |q − s| W(s, 1) ds and its slope ∫ sign(q − s) W(s, 1) ds
    /// at q = k SUPPORT / (TABLE_POINTS − 1).
    mean_distance: Vec<(f64, f64)>,
}

impl LineMeasure {
    /// The measure of `geometry` smoothed by the 1D `kernel`, over cells
    /// of width h/`eta`.
    pub fn new(geometry: Geometry, kernel: &Kernel<1>, eta: f64) -> Self {
        let w = |s: f64| kernel.value(s.abs(), 1.0);
        let second_moment =
            integrate(|s| s * s * w(s), -SUPPORT, SUPPORT) + 1.0 / (12.0 * eta * eta);
        let mean_distance = match geometry {
            Geometry::Cylindrical => (0..TABLE_POINTS)
                .map(|k| {
                    let q = k as f64 * SUPPORT / (TABLE_POINTS - 1) as f64;
                    let (below, above) = (integrate(w, -SUPPORT, q), integrate(w, q, SUPPORT));
                    let value = integrate(|s| (q - s) * w(s), -SUPPORT, q)
                        + integrate(|s| (s - q) * w(s), q, SUPPORT);
                    (value, below - above)
                })
                .collect(),
            _ => Vec::new(),
        };
        Self {
            geometry,
            second_moment,
            mean_distance,
        }
    }

    /// ĝ(r, h) and ∂ĝ/∂r at radius r ≥ 0 with smoothing length h.
    pub fn at(&self, r: f64, h: f64) -> Smoothed {
        match self.geometry {
            Geometry::Planar => Smoothed {
                value: 1.0,
                slope: 0.0,
            },
            Geometry::Spherical => Smoothed {
                value: 4.0 * PI * (r * r + self.second_moment * h * h),
                slope: 8.0 * PI * r,
            },
            Geometry::Cylindrical => {
                let q = r / h;
                if q >= SUPPORT {
                    return Smoothed {
                        value: 2.0 * PI * r,
                        slope: 2.0 * PI,
                    };
                }
                // cubic Hermite between the table's points, and its slope
                let step = SUPPORT / (TABLE_POINTS - 1) as f64;
                let k = ((q / step) as usize).min(TABLE_POINTS - 2);
                let ((a, da), (b, db)) = (self.mean_distance[k], self.mean_distance[k + 1]);
                let t = q / step - k as f64;
                let (t2, t3) = (t * t, t * t * t);
                let value = (2.0 * t3 - 3.0 * t2 + 1.0) * a
                    + (t3 - 2.0 * t2 + t) * step * da
                    + (-2.0 * t3 + 3.0 * t2) * b
                    + (t3 - t2) * step * db;
                let slope = (6.0 * t2 - 6.0 * t) * (a - b) / step
                    + (3.0 * t2 - 4.0 * t + 1.0) * da
                    + (3.0 * t2 - 2.0 * t) * db;
                Smoothed {
                    value: 2.0 * PI * h * value,
                    slope: 2.0 * PI * slope,
                }
            }
        }
    }
}

/// The smoothed measure at one radius and h.
#[derive(Clone, Copy, Debug)]
pub struct Smoothed {
    /// ĝ(r, h).
    pub value: f64,
    /// ∂ĝ/∂r.
    pub slope: f64,
}

/// ∫ f over [a, b] by composite Simpson on 2048 intervals: the kernels are
/// piecewise polynomials of low degree, so this is exact to round-off
/// but for the intervals their joints cut.
fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 2048;
    let step = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|k| f(a + k as f64 * step) * if k % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(a) + f(b) + inner) * step / 3.0
}
