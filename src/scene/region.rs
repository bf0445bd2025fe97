//! A scene's regions: the initial state on a box or a round shape, and the
//! state each particle of it starts with.

use super::shape::Shape;
use super::{check_axes, within, DomainSpec, Scene, VelocityField};
use crate::effects::Context;
use crate::materials::Materials;
use serde::{Deserialize, Serialize};

/// An initial state on a box (`lower`, `upper`) or a round `shape`.
///
/// The particles are laid out on the box regions; those inside a round
/// region then take its state and material (keeping the box's spacing), or,
/// where the round region sets its own `count` or `spacing`, are replaced
/// by its own layout. By default the scene's `particles.count` is shared
/// out by mass (equal-mass particles); a region's `count` (particles in
/// it) or `spacing` sets its own, and then every box region must set one.
///
/// The velocity is uniform (`v = [..]`, zero if absent) or a field
/// (`velocity = { kind = .. }`, [`VelocityField`]), not both; `perturbation`
/// adds to either. The specific energy is computed per particle, from the
/// pressure at its position where the region gives `p`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// The box's corners; left out for a round region.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lower: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub upper: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// The region's material; may be left out when the scene has only one.
    #[serde(default)]
    pub material: Option<String>,
    pub rho: f64,
    /// The pressure, or else `e`, the specific internal energy (exactly one).
    #[serde(default)]
    pub p: Option<f64>,
    #[serde(default)]
    pub e: Option<f64>,
    #[serde(default)]
    pub v: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<VelocityField>,
    #[serde(default)]
    pub perturbation: Option<Perturbation>,
    /// The number of particles in the region (at most one of `count` and `spacing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// The particle spacing in the region (with `grading`: at its lower end).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// On a 1D line, each cell is this factor wider than the one below it,
    /// from `spacing` at the region's lower end: geometric growth outward
    /// from a charge (`graded_cells`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grading: Option<f64>,
}

/// The widest growth from one cell to the next a graded region may ask:
/// within a kernel's reach (2.4 cells each side at η = 1.2) the spacing
/// then changes by at most 12 %, and a uniform gas laid out so reads its
/// density to within 1e-4 (tests/suite/grading.rs).
pub const MAX_GRADING: f64 = 1.05;

/// The widest jump in spacing from a graded region to its neighbour.
pub const MAX_SPACING_JUMP: f64 = 1.5;

/// The most particles one graded region may hold.
const MAX_GRADED_CELLS: f64 = 1e7;

/// A particle's initial velocity and specific internal energy.
pub struct ParticleState {
    pub v: Vec<f64>,
    pub e: f64,
}

impl Region {
    /// The id of the region's material.
    pub fn material_id(&self, materials: &Materials) -> Option<usize> {
        match &self.material {
            Some(name) => materials.id(name),
            None => (materials.len() == 1).then_some(0),
        }
    }

    /// The specific internal energy of the region's state (at the centre
    /// of a vortex).
    pub fn energy(&self, materials: &Materials) -> f64 {
        self.energy_at_pressure(self.p, materials)
    }

    /// The specific internal energy from `e`, or else from the pressure `p`.
    fn energy_at_pressure(&self, p: Option<f64>, materials: &Materials) -> f64 {
        match (self.e, p) {
            (Some(e), _) => e,
            (None, Some(p)) => {
                let id = self
                    .material_id(materials)
                    .expect("validated: the material exists");
                materials
                    .energy_for_pressure(id, self.rho, p)
                    .expect("validated: a region giving p is of a gas or JWL")
            }
            (None, None) => unreachable!("validated: the region gives p or e"),
        }
    }

    /// The state a particle of this region at `x` starts with: the one
    /// mapping from position to state that the initial conditions use.
    pub fn state_at(&self, x: &[f64], domain: &DomainSpec, materials: &Materials) -> ParticleState {
        let mut v = match (&self.v, &self.velocity) {
            (_, Some(field)) => field.velocity(x),
            (Some(v), None) => v.clone(),
            (None, None) => vec![0.0; x.len()],
        };
        if let Some(perturbation) = &self.perturbation {
            for (k, v) in v.iter_mut().enumerate() {
                let (lo, hi) = (domain.lower[k], domain.upper[k]);
                let phase =
                    2.0 * std::f64::consts::PI * perturbation.modes[k] * (x[k] - lo) / (hi - lo);
                *v += perturbation.amplitude * phase.sin();
            }
        }
        let p = match (&self.velocity, self.p) {
            (Some(field), Some(p)) => Some(field.pressure(p, x)),
            (_, p) => p,
        };
        ParticleState {
            v,
            e: self.energy_at_pressure(p, materials),
        }
    }

    /// The cells of a graded region from its lower end: n widths growing by
    /// the grading from `spacing`, n the fewest that reach the upper end,
    /// all scaled down (by less than the last cell's share of the region)
    /// so that they end on it exactly.
    pub fn graded_cells(&self) -> Option<Vec<f64>> {
        let (q, first) = (self.grading?, self.spacing?);
        let length = self.upper[0] - self.lower[0];
        let count = graded_count(length, first, q) as usize;
        let widths: Vec<f64> = (0..count).map(|k| first * q.powi(k as i32)).collect();
        let scale = length / widths.iter().sum::<f64>();
        Some(widths.into_iter().map(|w| w * scale).collect())
    }

    /// The number of particles the region sets for itself in its `volume`:
    /// its `count`, its `volume / spacing^D`, or its graded cells.
    pub fn own_count(&self, volume: f64, dim: usize) -> Option<f64> {
        match (self.grading, self.spacing) {
            (Some(q), Some(first)) => Some(graded_count(volume, first, q)),
            _ => self
                .own_spacing(volume, dim)
                .map(|spacing| volume / spacing.powi(dim as i32)),
        }
    }

    /// The width of the region's first and last cells on a 1D line.
    pub fn end_cells(&self) -> Option<(f64, f64)> {
        let length = self.upper.first()? - self.lower.first()?;
        match self.graded_cells() {
            Some(cells) => Some((cells[0], cells[cells.len() - 1])),
            None => self
                .own_spacing(length, 1)
                .map(|spacing| length / (length / spacing).round().max(1.0))
                .map(|width| (width, width)),
        }
    }

    /// A round region's own layout, if it sets one: the points of the
    /// lattice in its bounding box, which the layout makes before it carves
    /// the shape, and the key (`count` or `spacing`) that sets it.
    pub fn own_round_layout(&self, dim: usize) -> Option<(f64, &'static str)> {
        let shape = self.shape.as_ref()?;
        let spacing = self.own_spacing(shape.volume(dim), dim)?;
        let side = 2.0 * shape.radii().1;
        let key = if self.count.is_some() {
            "count"
        } else {
            "spacing"
        };
        Some(((side / spacing).powi(dim as i32), key))
    }

    /// The region's own particle spacing (from `spacing`, or `count` in its
    /// `volume`), if it sets one.
    pub fn own_spacing(&self, volume: f64, dim: usize) -> Option<f64> {
        match (self.count, self.spacing) {
            (Some(count), _) => Some((volume / count as f64).powf(1.0 / dim as f64)),
            (None, spacing) => spacing,
        }
    }

    /// The box's volume (an area in 2D, a length in 1D).
    pub fn box_volume(&self) -> f64 {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| u - l)
            .product()
    }
}

/// A velocity perturbation v_k += A sin(2π n_k (x_k − lower_k) / L_k) along each axis k.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    pub amplitude: f64,
    /// Wave numbers n_k per axis (whole periods over the domain).
    pub modes: Vec<f64>,
}

impl Region {
    /// The first violated rule, with keys inside the region's table.
    pub(super) fn validate(
        &self,
        scene: &Scene,
        materials: &Materials,
    ) -> Result<(), (String, String)> {
        let fail = |field: &str, reason: String| Err((field.to_string(), reason));
        let (dim, d) = (scene.dim, &scene.domain);
        match &self.shape {
            Some(_) if !(self.lower.is_empty() && self.upper.is_empty()) => {
                return fail(
                    "shape",
                    "a round region has no lower and upper: give either a box or a shape".into(),
                );
            }
            Some(shape) => shape.validate(dim, d).map_err(within("shape"))?,
            None => self.validate_box(d, dim)?,
        }
        match (self.count, self.spacing) {
            (Some(_), Some(_)) => {
                return fail("count", "give at most one of count and spacing".into());
            }
            (Some(0), None) => return fail("count", "must be at least 1 (got 0)".into()),
            (None, Some(s)) if !(s > 0.0 && s.is_finite()) => {
                return fail("spacing", format!("must be positive (got {s})"));
            }
            _ => {}
        }
        self.validate_grading(dim)?;
        let Some(material) = self.material_id(materials) else {
            return fail(
                "material",
                match &self.material {
                    Some(name) => format!("no material named `{name}`"),
                    None => "the scene has several materials: name the region's".into(),
                },
            );
        };
        let context = Context {
            dim,
            geometry: scene.geometry,
            materials,
        };
        if materials.reacts(material) && !scene.effects.advances(material, &context) {
            return fail(
                "material",
                format!(
                    "`{}` reacts, but no effect of the scene advances its reaction (e.g. effects.burn)",
                    materials.name(material)
                ),
            );
        }
        if !(self.rho > 0.0 && self.rho.is_finite()) {
            return fail(
                "rho",
                format!("density must be positive (got {})", self.rho),
            );
        }
        match (self.p, self.e) {
            (Some(p), None) if !(p >= 0.0 && p.is_finite()) => {
                return fail("p", format!("pressure must be non-negative (got {p})"));
            }
            (Some(_), None)
                if materials
                    .energy_for_pressure(material, self.rho, 0.0)
                    .is_none() =>
            {
                return fail(
                    "p",
                    format!(
                        "a region of `{}` gives its energy e, not p",
                        materials.name(material)
                    ),
                );
            }
            (None, Some(e)) if !(e >= 0.0 && e.is_finite()) => {
                return fail(
                    "e",
                    format!("internal energy must be non-negative (got {e})"),
                );
            }
            (Some(_), None) | (None, Some(_)) => {}
            _ => {
                return fail(
                    "p",
                    "give exactly one of the pressure p and the internal energy e".into(),
                )
            }
        }
        if let Some(v) = &self.v {
            check_axes(v, dim, "v")?;
        }
        if let Some(field) = &self.velocity {
            if self.v.is_some() {
                return fail(
                    "velocity",
                    "give either a uniform v or a velocity field, not both".into(),
                );
            }
            field
                .validate(dim, self.rho, self.p)
                .map_err(within("velocity"))?;
        }
        if let Some(perturbation) = &self.perturbation {
            check_axes(&perturbation.modes, dim, "perturbation.modes")?;
            if !perturbation.amplitude.is_finite() {
                return fail("perturbation.amplitude", "must be finite".into());
            }
        }
        Ok(())
    }

    /// A grading asks a 1D box with its spacing at the lower end, a growth
    /// in [1, MAX_GRADING] and at most MAX_GRADED_CELLS cells.
    fn validate_grading(&self, dim: usize) -> Result<(), (String, String)> {
        let Some(q) = self.grading else {
            return Ok(());
        };
        let fail = |reason: String| Err(("grading".to_string(), reason));
        if dim != 1 || self.shape.is_some() {
            return fail(format!(
                "grades the spacing along a 1D line's box region (dim = {dim})"
            ));
        }
        if !(1.0..=MAX_GRADING).contains(&q) {
            return fail(format!(
                "each cell may grow by a factor in [1, {MAX_GRADING}] over the one below it, \
                 or the kernel sees a spacing jump it does not tolerate (got {q})"
            ));
        }
        let (Some(first), None) = (self.spacing, self.count) else {
            return fail(
                "needs `spacing` (the width at the region's lower end) and no `count`".into(),
            );
        };
        let cells = graded_count(self.upper[0] - self.lower[0], first, q);
        if cells > MAX_GRADED_CELLS {
            return fail(format!(
                "spacing {first} graded by {q} gives {cells:.3e} particles, over the \
                 {MAX_GRADED_CELLS:e} a region may hold"
            ));
        }
        Ok(())
    }

    fn validate_box(&self, d: &DomainSpec, dim: usize) -> Result<(), (String, String)> {
        check_axes(&self.lower, dim, "lower")?;
        check_axes(&self.upper, dim, "upper")?;
        for k in 0..dim {
            if !(d.lower[k] <= self.lower[k]
                && self.lower[k] < self.upper[k]
                && self.upper[k] <= d.upper[k])
            {
                return Err((
                    "upper".into(),
                    format!("axis {k}: the region must be a non-empty box inside the domain"),
                ));
            }
        }
        Ok(())
    }
}

/// The fewest cells growing by `q` from `first` that span `length` (a
/// count within 1e-9 of a whole number is that number, not the next).
fn graded_count(length: f64, first: f64, q: f64) -> f64 {
    let exact = match q == 1.0 {
        true => length / first,
        false => (1.0 + length * (q - 1.0) / first).ln() / q.ln(),
    };
    (exact - 1e-9).ceil().max(1.0)
}
