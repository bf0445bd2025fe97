//! The bare pair loop that the solver's force pass is measured against:
//! grad-h SPH pressure forces plus Monaghan's viscosity (α = 1, β = 2) in
//! 2D with the cubic spline, over a precomputed list of interacting pairs
//! (about 20 per particle), with nothing else. Two forms of the same
//! arithmetic: a plain scalar loop, and one laid out for the vector units
//! (each row's neighbours gathered into contiguous lanes, the kernel's two
//! pieces blended rather than branched, compiled for AVX-512 or AVX2 where
//! the processor has them). The vector form is the ceiling the report
//! quotes the force pass against.

use crate::domain::{Boundary, Domain};
use crate::kernel::{Kernel, KernelKind, SUPPORT};
use crate::neighbor_list::NeighborList;
use crate::particles::Particles;
use crate::scene::Scene;
use crate::simulation::RunError;
use crate::space::Vector;
use rayon::prelude::*;

/// Lanes of a gathered block: eight f64 fill an AVX-512 register.
const LANES: usize = 8;

/// The cubic spline's 2D normalisation, 10 / (7π).
const SIGMA_2D: f64 = 10.0 / (7.0 * std::f64::consts::PI);

const ALPHA: f64 = 1.0;
const BETA: f64 = 2.0;

/// A particle's acceleration and energy rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    pub a: [f64; 2],
    pub dedt: f64,
}

/// Particles of the periodic unit square with a converging, shearing
/// velocity field and a density and pressure that vary, and their
/// interacting pairs.
pub struct PairProblem {
    x: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    m: Vec<f64>,
    rho: Vec<f64>,
    c: Vec<f64>,
    /// p / (Ω ρ²).
    pressure: Vec<f64>,
    h: Vec<f64>,
    /// Row i is `index[start[i]..start[i + 1]]`: the j with r < 2 max(h_i, h_j).
    start: Vec<usize>,
    index: Vec<u32>,
}

impl PairProblem {
    /// Particles at `positions` in the unit square (in the order the solver
    /// would store them), h = 1.2 times the spacing where ρ = 1.
    pub fn new(positions: &[Vector<2>]) -> Self {
        let count = positions.len();
        let domain = Domain {
            lower: Vector([0.0, 0.0]),
            upper: Vector([1.0, 1.0]),
            boundary: [Boundary::Periodic; 2],
        };
        let x: Vec<[f64; 2]> = positions.iter().map(|p| p.0).collect();
        let spacing = (1.0 / count as f64).sqrt();
        let wave = |s: f64| (2.0 * std::f64::consts::PI * s).sin();
        let v = x
            .iter()
            .map(|&[x, y]| [0.3 * wave(x) + 0.1 * wave(y), 0.3 * wave(y) - 0.1 * wave(x)])
            .collect();
        let rho: Vec<f64> = x.iter().map(|&[x, y]| 1.0 + 0.2 * wave(x + y)).collect();
        let h: Vec<f64> = rho.iter().map(|&rho| 1.2 * spacing / rho.sqrt()).collect();
        let p: Vec<f64> = rho.iter().map(|&rho| rho.powf(5.0 / 3.0)).collect();
        let c = p
            .iter()
            .zip(&rho)
            .map(|(&p, &rho)| (5.0 / 3.0 * p / rho).sqrt())
            .collect();
        let pressure = p
            .iter()
            .zip(&rho)
            .map(|(&p, &rho)| p / (rho * rho))
            .collect();
        let list =
            NeighborList::build(positions, &domain, h.iter().map(|&h| SUPPORT * h).collect());
        let mut start = vec![0];
        let mut index = Vec::new();
        for i in 0..count {
            index.extend(
                list.row(i, positions, &domain)
                    .filter(|&(j, _, r)| r > 0.0 && r < SUPPORT * h[i].max(h[j]))
                    .map(|(j, ..)| j as u32),
            );
            start.push(index.len());
        }
        // the pair loop works on unwrapped separations: shift each
        // neighbour's image next to the particle once, here
        let images = Self::unwrapped(&x, &start, &index);
        let mut problem = Self {
            x,
            v,
            m: vec![1.0 / count as f64; count],
            rho,
            c,
            pressure,
            h,
            start,
            index,
        };
        problem.apply_images(images);
        problem
    }

    /// The problem on the particles that `scene` (2D, a unit square) sets
    /// up, in the solver's order.
    pub fn from_scene(scene: &Scene) -> Result<Self, RunError> {
        let solver = crate::simulation::set_up::<2>(scene)?;
        let lower = &scene.domain.lower;
        let positions: Vec<Vector<2>> = solver
            .particles()
            .x
            .iter()
            .map(|x| Vector([x[0] - lower[0], x[1] - lower[1]]))
            .collect();
        Ok(Self::new(&positions))
    }

    /// For every pair slot, the offset that brings x_j next to x_i.
    fn unwrapped(x: &[[f64; 2]], start: &[usize], index: &[u32]) -> Vec<[f64; 2]> {
        let mut offsets = vec![[0.0; 2]; index.len()];
        for i in 0..x.len() {
            for slot in start[i]..start[i + 1] {
                let j = index[slot] as usize;
                for k in 0..2 {
                    let d = x[i][k] - x[j][k];
                    offsets[slot][k] = if d > 0.5 {
                        1.0
                    } else if d < -0.5 {
                        -1.0
                    } else {
                        0.0
                    };
                }
            }
        }
        offsets
    }

    /// Periodic images as extra particles, so that the loops read x_j plainly.
    fn apply_images(&mut self, offsets: Vec<[f64; 2]>) {
        for (slot, offset) in offsets.into_iter().enumerate() {
            if offset != [0.0, 0.0] {
                let j = self.index[slot] as usize;
                let image = [self.x[j][0] + offset[0], self.x[j][1] + offset[1]];
                self.x.push(image);
                self.v.push(self.v[j]);
                self.m.push(self.m[j]);
                self.rho.push(self.rho[j]);
                self.c.push(self.c[j]);
                self.pressure.push(self.pressure[j]);
                self.h.push(self.h[j]);
                self.index[slot] = (self.x.len() - 1) as u32;
            }
        }
    }

    /// The particles whose rates are computed (images excluded).
    pub fn len(&self) -> usize {
        self.start.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn pairs(&self) -> usize {
        self.index.len()
    }

    /// The plain loop: one pair at a time, the library's kernel, branches.
    pub fn scalar(&self, rates: &mut [Rates]) {
        let kernel = Kernel::<2>::new(KernelKind::Cubic);
        rates.par_iter_mut().enumerate().for_each(|(i, out)| {
            let kernel_i = kernel.at(self.h[i]);
            let (x_i, v_i) = (self.x[i], self.v[i]);
            let mut rates = Rates::default();
            for &j in &self.index[self.start[i]..self.start[i + 1]] {
                let j = j as usize;
                let dx = [x_i[0] - self.x[j][0], x_i[1] - self.x[j][1]];
                let r = (dx[0] * dx[0] + dx[1] * dx[1]).sqrt();
                let unit = [dx[0] / r, dx[1] / r];
                let f_i = kernel_i.derivative(r);
                let f_j = kernel.derivative(r, self.h[j]);
                let w = (v_i[0] - self.v[j][0]) * unit[0] + (v_i[1] - self.v[j][1]) * unit[1];
                let mut push = self.pressure[i] * f_i + self.pressure[j] * f_j;
                let mut heat = self.pressure[i] * f_i;
                if w < 0.0 {
                    let signal = self.c[i] + self.c[j] - BETA * w;
                    let pi = -ALPHA * signal * w / (self.rho[i] + self.rho[j]);
                    push += pi * 0.5 * (f_i + f_j);
                    heat += pi * 0.25 * (f_i + f_j);
                }
                rates.a[0] -= self.m[j] * push * unit[0];
                rates.a[1] -= self.m[j] * push * unit[1];
                rates.dedt += self.m[j] * heat * w;
            }
            *out = rates;
        });
    }

    /// The same sums with each row gathered into blocks of `LANES` and
    /// computed branch-free, for the widest vector unit the processor has.
    pub fn vectorised(&self, rates: &mut [Rates]) {
        rates.par_iter_mut().enumerate().for_each(|(i, out)| {
            *out = self.vector_row(i);
        });
    }

    fn vector_row(&self, i: usize) -> Rates {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor has the features the function is compiled for.
                return unsafe { self.row_avx512(i) };
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: as above.
                return unsafe { self.row_avx2(i) };
            }
        }
        self.row_lanes(i)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512dq,fma")]
    unsafe fn row_avx512(&self, i: usize) -> Rates {
        self.row_lanes(i)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn row_avx2(&self, i: usize) -> Rates {
        self.row_lanes(i)
    }

    /// One row, `LANES` neighbours at a time; a short last block is padded
    /// with copies of i itself three supports away (no force).
    #[inline(always)]
    fn row_lanes(&self, i: usize) -> Rates {
        let row = &self.index[self.start[i]..self.start[i + 1]];
        let (x_i, v_i, h_i) = (self.x[i], self.v[i], self.h[i]);
        let (pressure_i, c_i, rho_i) = (self.pressure[i], self.c[i], self.rho[i]);
        let (mut ax, mut ay, mut dedt) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for block in row.chunks(LANES) {
            let mut lanes = Lanes::default();
            for (k, &j) in block.iter().enumerate() {
                let j = j as usize;
                lanes.dx[k] = x_i[0] - self.x[j][0];
                lanes.dy[k] = x_i[1] - self.x[j][1];
                lanes.dvx[k] = v_i[0] - self.v[j][0];
                lanes.dvy[k] = v_i[1] - self.v[j][1];
                lanes.h[k] = self.h[j];
                lanes.m[k] = self.m[j];
                lanes.rho[k] = self.rho[j];
                lanes.c[k] = self.c[j];
                lanes.pressure[k] = self.pressure[j];
            }
            for k in block.len()..LANES {
                lanes.dx[k] = 3.0 * SUPPORT * h_i;
                lanes.h[k] = h_i;
                lanes.rho[k] = rho_i;
            }
            for k in 0..LANES {
                let r2 = lanes.dx[k] * lanes.dx[k] + lanes.dy[k] * lanes.dy[k];
                let inv_r = 1.0 / r2.sqrt();
                let r = r2 * inv_r;
                let f_i = cubic_derivative(r, h_i);
                let f_j = cubic_derivative(r, lanes.h[k]);
                let w = (lanes.dvx[k] * lanes.dx[k] + lanes.dvy[k] * lanes.dy[k]) * inv_r;
                let approach = w.min(0.0);
                let signal = c_i + lanes.c[k] - BETA * approach;
                let pi = -ALPHA * signal * approach / (rho_i + lanes.rho[k]);
                let f_mean = 0.5 * (f_i + f_j);
                let push = pressure_i * f_i + lanes.pressure[k] * f_j + pi * f_mean;
                let heat = pressure_i * f_i + 0.5 * pi * f_mean;
                let scale = lanes.m[k] * push * inv_r;
                ax[k] -= scale * lanes.dx[k];
                ay[k] -= scale * lanes.dy[k];
                dedt[k] += lanes.m[k] * heat * w;
            }
        }
        Rates {
            a: [ax.iter().sum(), ay.iter().sum()],
            dedt: dedt.iter().sum(),
        }
    }
}

/// The pairs j of each particle i with r < 2 max(h_i, h_j), summed over i:
/// what the force pass of `particles` computes (each pair from both sides).
pub fn interacting_pairs<const D: usize>(particles: &Particles<D>, domain: &Domain<D>) -> usize {
    let (x, h) = (&particles.x, &particles.h);
    let list = NeighborList::build(x, domain, h.iter().map(|&h| SUPPORT * h).collect());
    (0..x.len())
        .into_par_iter()
        .map(|i| {
            list.row(i, x, domain)
                .filter(|&(j, _, r)| r > 0.0 && r < SUPPORT * h[i].max(h[j]))
                .count()
        })
        .sum()
}

/// One block's neighbour data, lane k for neighbour k.
#[derive(Default)]
struct Lanes {
    dx: [f64; LANES],
    dy: [f64; LANES],
    dvx: [f64; LANES],
    dvy: [f64; LANES],
    h: [f64; LANES],
    m: [f64; LANES],
    rho: [f64; LANES],
    c: [f64; LANES],
    pressure: [f64; LANES],
}

/// ∂W/∂r of the 2D cubic spline without branches: both pieces computed,
/// the one that applies kept (zero beyond 2h).
#[inline(always)]
fn cubic_derivative(r: f64, h: f64) -> f64 {
    let inv_h = 1.0 / h;
    let q = r * inv_h;
    let s = (2.0 - q).max(0.0);
    let outer = -0.75 * s * s;
    let inner = -3.0 * q + 2.25 * q * q;
    let shape = if q < 1.0 { inner } else { outer };
    SIGMA_2D * inv_h * inv_h * inv_h * shape
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::init::glass;

    #[test]
    fn both_loops_compute_the_same_rates() {
        let (points, _) = glass::relax::<2>(&[1.0, 1.0], 1000, 1);
        let problem = PairProblem::new(&points);
        let per_particle = problem.pairs() as f64 / problem.len() as f64;
        assert!(
            (15.0..25.0).contains(&per_particle),
            "{per_particle} pairs per particle"
        );
        let mut scalar = vec![Rates::default(); problem.len()];
        let mut vector = scalar.clone();
        problem.scalar(&mut scalar);
        problem.vectorised(&mut vector);
        let scale = scalar
            .iter()
            .map(|r| r.a[0].abs().max(r.a[1].abs()))
            .fold(0.0, f64::max);
        assert!(scale > 0.0);
        for (s, v) in scalar.iter().zip(&vector) {
            for k in 0..2 {
                assert!((s.a[k] - v.a[k]).abs() <= 1e-12 * scale, "{s:?} {v:?}");
            }
            assert!((s.dedt - v.dedt).abs() <= 1e-12 * scale, "{s:?} {v:?}");
        }
    }

    #[test]
    fn the_branch_free_kernel_is_the_librarys() {
        let kernel = Kernel::<2>::new(KernelKind::Cubic);
        for k in 0..=50 {
            let r = 0.05 * k as f64;
            let (exact, blended) = (kernel.derivative(r, 1.1), cubic_derivative(r, 1.1));
            assert!(
                (exact - blended).abs() <= 1e-14,
                "r = {r}: {exact} {blended}"
            );
        }
    }
}
