//! Initial conditions: particles laid out region by region (equal-mass by
//! default), on a square or hexagonal lattice or as a relaxed glass
//! (`glass`), and the blast deposit. On a radius the spacing is shared out
//! as on a planar line, and each particle carries its shell's mass.

mod curve;
pub mod glass;

use crate::domain::Domain;
use crate::geometry::Geometry;
use crate::kernel::{Kernel, KernelKind, SUPPORT};
use crate::materials::Materials;
use crate::particles::Particles;
use crate::scene::{Ambient, Arrangement, Blast, Region, Scene};
use crate::space::Vector;
pub use glass::{glass_in_box, GlassReport, Glasses};

/// Why the initial particles cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InitError {
    #[error(
        "key `blast.radius_in_h`: the deposit radius {radius:e} around {center:?} reaches no \
         particle (the nearest lies {nearest:e} away)"
    )]
    EmptyDeposit {
        radius: f64,
        center: Vec<f64>,
        nearest: f64,
    },
    #[error(
        "key `regions[{region}]`: the region holds no particle at this resolution (carved \
         out by a round region, or a round region smaller than the spacing: give it a count \
         or spacing)"
    )]
    EmptyRegion { region: usize },
}

/// What [`initial_particles`] lays out.
pub struct Initial<const D: usize> {
    pub particles: Particles<D>,
    /// The index of the region each particle belongs to.
    pub owner: Vec<usize>,
    /// For each region laid out as a glass, its index and how its
    /// relaxation ended (a warning where `converged` is false).
    pub glass: Vec<(usize, GlassReport)>,
}

/// The scene's particles at t = 0 (densities are computed by the solver),
/// each of its region's material, the index of the region each one belongs
/// to, and how the glass relaxations ended; `glasses` gives the glasses.
///
/// By default every box region gets particles of (nearly) the same mass
/// m = M / N, on a lattice of spacing (m/ρ)^(1/D) fitted to the region's
/// box; a region's own `count` or `spacing` sets its lattice instead. Round
/// regions are then carved out: the box particles inside one take its
/// state (mass ∝ its density at the box's spacing), or are replaced by its
/// own layout where it sets one. A glass that did not relax is used all
/// the same: `glass` tells.
pub fn initial_particles<const D: usize>(
    scene: &Scene,
    materials: &Materials,
    glasses: &dyn Glasses,
) -> Result<Initial<D>, InitError> {
    let boxes = || {
        scene
            .regions
            .iter()
            .enumerate()
            .filter(|(_, region)| region.shape.is_none())
    };
    let total_mass: f64 = boxes().map(|(_, r)| r.rho * r.box_volume()).sum();
    let target_mass = total_mass / scene.particles.count as f64;
    let mut laid: Vec<Laid<D>> = Vec::new();
    let mut glass = Vec::new();
    for (r, region) in boxes() {
        let volume = region.box_volume();
        let spacing = region
            .own_spacing(volume, D)
            .unwrap_or_else(|| (target_mass / region.rho).powf(1.0 / D as f64));
        let layout = Layout {
            scene,
            glasses,
            spacing,
            region: r,
        };
        if let Some(cells) = region.graded_cells() {
            laid.extend(lay_graded(scene, region, &cells, r));
            continue;
        }
        let points = layout.points::<D>(&region.lower, &region.upper, &mut glass);
        let mass = region.rho * volume / points.len() as f64;
        let width = cell_width(&region.lower, &region.upper, points.len());
        laid.extend(lay(scene, points, (width, mass), region.rho, r));
    }
    for (r, region) in scene.regions.iter().enumerate() {
        let Some(shape) = &region.shape else {
            continue;
        };
        let inside = |x: &Vector<D>| shape.contains(&x.0);
        match region.own_spacing(shape.volume(D), D) {
            None => {
                for (_, mass, _, owner) in laid.iter_mut().filter(|(x, ..)| inside(x)) {
                    *mass *= region.rho / scene.regions[*owner].rho;
                    *owner = r;
                }
            }
            Some(spacing) => {
                laid.retain(|(x, ..)| !inside(x));
                let (lower, upper) = shape.bounds();
                let layout = Layout {
                    scene,
                    glasses,
                    spacing,
                    region: r,
                };
                let mut points = layout.points::<D>(&lower, &upper, &mut glass);
                let width = cell_width(&lower, &upper, points.len());
                points.retain(inside);
                let mass = region.rho * shape.volume(D) / points.len() as f64;
                laid.extend(lay(scene, points, (width, mass), region.rho, r));
            }
        }
    }
    // the masses are scaled per region by its median density later
    if let Some(region) = (0..scene.regions.len()).find(|&r| laid.iter().all(|p| p.3 != r)) {
        return Err(InitError::EmptyRegion { region });
    }
    let ids: Vec<u32> = scene
        .regions
        .iter()
        .map(|region| {
            region
                .material_id(materials)
                .expect("validated: the region's material exists") as u32
        })
        .collect();
    let (lower, upper) = (&scene.domain.lower, &scene.domain.upper);
    laid.sort_by_cached_key(|(x, ..)| curve::morton_key(&x.0, lower, upper));
    let (mut x, mut v, mut m, mut e, mut h) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut owner, mut material) = (Vec::new(), Vec::new());
    for (position, mass, width, r) in laid {
        let region = &scene.regions[r];
        let state = region.state_at(&position.0, &scene.domain, materials);
        x.push(position);
        v.push(Vector::from_slice(&state.v));
        m.push(mass);
        e.push(state.e);
        h.push(
            match scene.geometry.is_curvilinear() || region.grading.is_some() {
                true => scene.kernel.eta * width,
                false => scene.kernel.eta * (mass / region.rho).powf(1.0 / D as f64),
            },
        );
        owner.push(r);
        material.push(ids[r]);
    }
    let mut particles = Particles::new(x, v, m, e, h);
    particles.material = material;
    Ok(Initial {
        particles,
        owner,
        glass,
    })
}

/// How one region's particles are laid out: the scene's arrangement at
/// `spacing`, glasses from `glasses`.
struct Layout<'a> {
    scene: &'a Scene,
    glasses: &'a dyn Glasses,
    spacing: f64,
    region: usize,
}

impl Layout<'_> {
    /// Points of about the layout's spacing in the box; a glass's report is
    /// kept under the layout's region.
    fn points<const D: usize>(
        &self,
        lower: &[f64],
        upper: &[f64],
        glass: &mut Vec<(usize, GlassReport)>,
    ) -> Vec<Vector<D>> {
        let spacing = self.spacing;
        match self.scene.particles.arrangement {
            Arrangement::Lattice => lattice_in_box::<D>(lower, upper, spacing),
            Arrangement::Hexagonal => hexagonal_in_box::<D>(lower, upper, spacing),
            Arrangement::Glass => {
                let volume: f64 = (0..D).map(|k| upper[k] - lower[k]).product();
                let count = (volume / spacing.powi(D as i32)).round().max(1.0) as usize;
                let seed = self.scene.particles.seed;
                let (points, report) = glass_in_box::<D>(self.glasses, lower, upper, count, seed);
                glass.push((self.region, report));
                points
            }
        }
    }
}

/// Deposits the blast: particle i within the deposit radius R (the minimum
/// image's distance on periodic axes) gets a share of the energy
/// ∝ m_i W(r_i, R/2) (the kernel's support is 2h). With `ambient =
/// "contrast"` that share replaces its energy and every other particle gets
/// `contrast` times the largest specific energy; with `"region"` the share
/// is added to the particle's own energy. The energy deposited sums to the
/// blast energy exactly.
pub fn deposit_blast<const D: usize>(
    particles: &mut Particles<D>,
    blast: &Blast,
    ambient_h: f64,
    domain: &Domain<D>,
) -> Result<(), InitError> {
    let kernel = Kernel::<D>::new(KernelKind::Cubic);
    let center = Vector::<D>::from_slice(&blast.center);
    let radius = blast.radius_in_h * ambient_h;
    let distances: Vec<f64> = particles
        .x
        .iter()
        .map(|x| domain.separation(x, &center).norm())
        .collect();
    let weights: Vec<f64> = distances
        .iter()
        .map(|&r| kernel.value(r, radius / SUPPORT))
        .collect();
    let total: f64 = weights.iter().zip(&particles.m).map(|(w, m)| w * m).sum();
    if !(total > 0.0) {
        return Err(InitError::EmptyDeposit {
            radius,
            center: blast.center.clone(),
            nearest: distances.iter().cloned().fold(f64::INFINITY, f64::min),
        });
    }
    let peak = weights.iter().cloned().fold(0.0, f64::max) * blast.energy / total;
    for (e, &w) in particles.e.iter_mut().zip(&weights) {
        let share = w * blast.energy / total;
        *e = match (blast.ambient, blast.contrast) {
            (Ambient::Region, _) => *e + share,
            (Ambient::Contrast, _) if w > 0.0 => share,
            (Ambient::Contrast, contrast) => contrast.expect("validated") * peak,
        };
    }
    Ok(())
}

/// A particle laid out before its state is set: its position, mass, cell
/// width (on a line) and region.
type Laid<const D: usize> = (Vector<D>, f64, f64, usize);

/// Region `r`'s `points` at density `rho`, each of the region's uniform
/// `mass`, or on a radius its shell's, in cells of `width`.
fn lay<const D: usize>(
    scene: &Scene,
    points: Vec<Vector<D>>,
    (width, mass): (f64, f64),
    rho: f64,
    r: usize,
) -> impl Iterator<Item = Laid<D>> + '_ {
    points.into_iter().map(move |x| {
        let mass = shell_mass(scene.geometry, &x, width, rho).unwrap_or(mass);
        (x, mass, width, r)
    })
}

/// A graded line's particles: each cell's at its centre, its mass the cell's.
fn lay_graded<const D: usize>(
    scene: &Scene,
    region: &Region,
    cells: &[f64],
    r: usize,
) -> Vec<Laid<D>> {
    let mut edge = region.lower[0];
    cells
        .iter()
        .map(|&width| {
            let x = Vector::from_slice(&vec![edge + 0.5 * width; D]);
            edge += width;
            let mass =
                shell_mass(scene.geometry, &x, width, region.rho).unwrap_or(region.rho * width);
            (x, mass, width, r)
        })
        .collect()
}

/// The width of a line's cells when `count` points share [lower, upper]
/// (in 2D and 3D: unused, NaN).
fn cell_width(lower: &[f64], upper: &[f64], count: usize) -> f64 {
    match lower.len() {
        1 => (upper[0] - lower[0]) / count as f64,
        _ => f64::NAN,
    }
}

/// On a radius, the mass of the shell a point's cell of `width` spans at
/// density `rho`; none where the line is planar (every point of a region
/// has the same mass).
fn shell_mass<const D: usize>(
    geometry: Geometry,
    x: &Vector<D>,
    width: f64,
    rho: f64,
) -> Option<f64> {
    geometry.is_curvilinear().then(|| {
        let inner = (x[0] - 0.5 * width).max(0.0);
        rho * geometry.volume_between(inner, x[0] + 0.5 * width)
    })
}

/// Cell-centred square lattice with about `spacing` between points.
fn lattice_in_box<const D: usize>(lower: &[f64], upper: &[f64], spacing: f64) -> Vec<Vector<D>> {
    let mut counts = [1usize; D];
    let mut step = [0.0; D];
    for k in 0..D {
        let length = upper[k] - lower[k];
        counts[k] = ((length / spacing).round() as usize).max(1);
        step[k] = length / counts[k] as f64;
    }
    let total: usize = counts.iter().product();
    (0..total)
        .map(|mut index| {
            let mut point = Vector::zero();
            for k in 0..D {
                let c = index % counts[k];
                index /= counts[k];
                point[k] = lower[k] + (c as f64 + 0.5) * step[k];
            }
            point
        })
        .collect()
}

/// Hexagonal (triangular) lattice in 2D with about `spacing` between
/// neighbours, with an even number of rows so that it tiles periodically.
/// The scene validation admits it in 2D only.
fn hexagonal_in_box<const D: usize>(lower: &[f64], upper: &[f64], spacing: f64) -> Vec<Vector<D>> {
    assert_eq!(D, 2, "hexagonal lattices are 2D");
    // Area per point a²√3/2 must equal spacing², the area of a square cell.
    let a = spacing * (2.0 / 3.0_f64.sqrt()).sqrt();
    let (lx, ly) = (upper[0] - lower[0], upper[1] - lower[1]);
    let columns = ((lx / a).round() as usize).max(1);
    let rows = (((ly / (a * 3.0_f64.sqrt() / 2.0)) / 2.0).round() as usize).max(1) * 2;
    let (dx, dy) = (lx / columns as f64, ly / rows as f64);
    let mut points = Vec::with_capacity(columns * rows);
    for row in 0..rows {
        let shift = if row % 2 == 0 { 0.25 } else { 0.75 };
        for column in 0..columns {
            let mut point = Vector::zero();
            point[0] = lower[0] + (column as f64 + shift) * dx;
            point[1] = lower[1] + (row as f64 + 0.5) * dy;
            points.push(point);
        }
    }
    points
}
