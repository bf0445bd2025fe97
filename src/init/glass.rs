//! Glass initial conditions: random points relaxed in a periodic box until
//! their density is uniform. The initial conditions ask a [`Glasses`] for
//! them: [`Relaxed`] relaxes each anew, the harness keeps them in a cache
//! (`simulation::glass_cache`), so that sweeps relax each glass once.

use crate::domain::{Boundary, Domain};
use crate::kernel::{Kernel, KernelKind, SUPPORT};
use crate::neighbors::CellGrid;
use crate::space::Vector;
use rayon::prelude::*;

/// Relaxation stops once the rms density noise, measured with the cubic
/// spline at η = [`ETA`], is below this.
pub const NOISE_TARGET: f64 = 0.002;
/// Sweeps after which a relaxation that has not reached [`NOISE_TARGET`]
/// gives up.
pub const MAX_ITERATIONS: usize = 400;
/// h / spacing of the relaxation's kernel.
pub const ETA: f64 = 1.2;
/// A sweep moves a particle by at most this fraction of the mean spacing.
pub const STEP_CAP: f64 = 0.2;

/// How a relaxation ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlassReport {
    /// Sweeps that moved the points.
    pub iterations: usize,
    /// rms of C_i − 1 (C_i the concentration Σ_j V W_ij) over the returned points.
    pub noise: f64,
    /// Whether `noise` is below [`NOISE_TARGET`].
    pub converged: bool,
}

/// Where the initial conditions get their glasses: relaxed now, or kept
/// from an earlier relaxation (the harness keeps them; the core touches no
/// file).
pub trait Glasses: Sync {
    /// A glass of `count` points in the periodic box [0, L) of sides
    /// `lengths` (one per axis), relaxed from `seed` as [`relax`] does, and
    /// how its relaxation ended; the points' coordinates one point after
    /// another.
    fn glass(&self, lengths: &[f64], count: usize, seed: u64) -> (Vec<f64>, GlassReport);
}

/// Every glass relaxed anew.
pub struct Relaxed;

impl Glasses for Relaxed {
    fn glass(&self, lengths: &[f64], count: usize, seed: u64) -> (Vec<f64>, GlassReport) {
        fn flat<const D: usize>(
            (points, report): (Vec<Vector<D>>, GlassReport),
        ) -> (Vec<f64>, GlassReport) {
            (points.iter().flat_map(|p| p.0).collect(), report)
        }
        match lengths.len() {
            1 => flat(relax::<1>(lengths, count, seed)),
            2 => flat(relax::<2>(lengths, count, seed)),
            _ => flat(relax::<3>(lengths, count, seed)),
        }
    }
}

/// A glass of `count` points in the box [lower, upper] from `glasses`,
/// shifted from the relaxation's box at the origin.
pub fn glass_in_box<const D: usize>(
    glasses: &dyn Glasses,
    lower: &[f64],
    upper: &[f64],
    count: usize,
    seed: u64,
) -> (Vec<Vector<D>>, GlassReport) {
    let lengths: Vec<f64> = (0..D).map(|k| upper[k] - lower[k]).collect();
    let (coordinates, report) = glasses.glass(&lengths, count, seed);
    let points = coordinates
        .chunks_exact(D)
        .map(|p| {
            let mut point = Vector::from_slice(p);
            for k in 0..D {
                point[k] += lower[k];
            }
            point
        })
        .collect();
    (points, report)
}

/// splitmix64: a small, well-mixed generator, enough for initial positions.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Particle shifting towards uniform concentration C_i = Σ_j V W_ij in a
/// periodic box [0, L): each sweep moves every particle against ∇C by a
/// step ∝ h², capped at a fraction of the spacing, until the rms of C_i − 1
/// is below [`NOISE_TARGET`] or after [`MAX_ITERATIONS`] sweeps. Points lie
/// in [0, L).
pub fn relax<const D: usize>(
    lengths: &[f64],
    count: usize,
    seed: u64,
) -> (Vec<Vector<D>>, GlassReport) {
    let domain = Domain::<D> {
        lower: Vector::zero(),
        upper: Vector::from_slice(lengths),
        boundary: [Boundary::Periodic; D],
    };
    let volume = domain.volume() / count as f64;
    let spacing = volume.powf(1.0 / D as f64);
    let mut state = seed;
    let mut points: Vec<Vector<D>> = (0..count)
        .map(|_| {
            let mut p = Vector::zero();
            for k in 0..D {
                p[k] = lengths[k] * (splitmix64(&mut state) >> 11) as f64 / (1u64 << 53) as f64;
            }
            p
        })
        .collect();
    let h = ETA * spacing;
    let kernel = Kernel::<D>::new(KernelKind::Cubic).at(h);
    // Sweep `iteration` measures the points moved `iteration` times, and
    // moves them once more unless they are uniform enough or out of sweeps.
    let mut iteration = 0;
    loop {
        let grid = CellGrid::build(&points, &domain, SUPPORT * h);
        // the points visited cell by cell, their neighbours read from runs
        // of memory: the same sums, without a cache miss per neighbour
        let laid_out = grid.laid_out(&points);
        let measured: Vec<(Vector<D>, f64)> = (grid.order(), &laid_out)
            .into_par_iter()
            .map(|(&i, x)| {
                let i = i as usize;
                let mut concentration = volume * kernel.value(0.0);
                let mut gradient = Vector::zero();
                let search = (x, SUPPORT * h);
                grid.for_each_within_laid_out(&laid_out, &domain, search, |j, d, r| {
                    if j != i && r > 0.0 {
                        let (value, derivative) = kernel.value_and_derivative(r);
                        concentration += volume * value;
                        gradient += *d * (1.0 / r) * (volume * derivative);
                    }
                });
                let mut shift = gradient * (-0.5 * h * h);
                let limit = STEP_CAP * spacing;
                if shift.norm() > limit {
                    shift = shift * (limit / shift.norm());
                }
                (shift, (concentration - 1.0).powi(2))
            })
            .collect();
        let mut shifts = vec![Vector::zero(); count];
        let mut noise = vec![0.0; count];
        for (&i, (shift, squared)) in grid.order().iter().zip(measured) {
            (shifts[i as usize], noise[i as usize]) = (shift, squared);
        }
        let rms = (noise.iter().sum::<f64>() / count as f64).sqrt();
        let converged = rms < NOISE_TARGET && iteration > 0;
        if converged || iteration == MAX_ITERATIONS {
            let report = GlassReport {
                iterations: iteration,
                noise: rms,
                converged,
            };
            return (points, report);
        }
        for (point, shift) in points.iter_mut().zip(&shifts) {
            let mut unused = Vector::zero();
            *point += *shift;
            domain.confine(point, &mut unused);
        }
        iteration += 1;
    }
}
