//! The scene file (TOML): what to simulate, validated on load so that a bad
//! scene is a clear error naming the file, the key and the reason.

use crate::density::DensityEstimate;
use crate::domain::Boundary;
use crate::effects::{Context, EffectSpec, EffectsSpec, FileError};
use crate::geometry::Geometry;
use crate::kernel::KernelKind;
use crate::materials::{Explosive, MaterialSpec, MaterialState, Materials};
use crate::solver::TimeStepControl;
use crate::table::{self, bounded, TableError};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

mod blast;
mod exact;
mod gauge;
mod region;
mod shape;
mod velocity;
pub use blast::{Ambient, Blast};
pub use exact::ExactTable;
pub use gauge::{Gauge, KingeryBulmash, MAX_GAUGES};
pub use region::{ParticleState, Perturbation, Region, MAX_GRADING, MAX_SPACING_JUMP};
pub use shape::Shape;
pub use velocity::{GreshoVortex, VelocityField};

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: cannot read the scene file: {reason}")]
    Unreadable { file: PathBuf, reason: String },
    #[error("{file}: {reason}")]
    Malformed { file: PathBuf, reason: String },
    #[error("{file}: key `{key}`: {reason}")]
    Invalid {
        file: PathBuf,
        key: String,
        reason: String,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    /// 1, 2 or 3.
    pub dim: usize,
    /// What a 1D line stands for: slabs (the default), or the radius of a
    /// cylinder or a sphere (`geometry::Geometry`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub geometry: Geometry,
    /// What the density sums weigh each particle by: `"mass"` (the
    /// default) or `"number"` (`density::DensityEstimate`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub density: DensityEstimate,
    pub end_time: f64,
    /// Times at which snapshots are taken; the end time is always one.
    #[serde(default)]
    pub output_times: Vec<f64>,
    pub domain: DomainSpec,
    pub particles: ParticleSpec,
    pub kernel: KernelSpec,
    /// The materials the regions are made of, by name.
    pub materials: Vec<MaterialSpec>,
    #[serde(default)]
    pub effects: EffectsSpec,
    pub time_step: TimeStepControl,
    /// Initial states, each on an axis-aligned box (together they tile the
    /// domain) or a round `shape` carved out of the boxes.
    pub regions: Vec<Region>,
    /// A point blast deposited on top of the regions' state.
    pub blast: Option<Blast>,
    /// The exact solution the particles are measured against (read and
    /// checked by `exact`).
    pub exact: Option<ExactTable>,
    /// The units the scene's numbers are in, for the plots' axes; none:
    /// dimensionless (as the Sod, Sedov and Noh scenes are).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
    /// Points at which a run records p, ρ and v at every step
    /// (`gauges.csv`) and derives the blast's arrival, peak and phases.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<Gauge>,
    /// The TNT charge the gauges' figures are compared with, by the
    /// Kingery–Bulmash free-air fits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kingery_bulmash: Option<KingeryBulmash>,
}

/// A system of units a scene may state its numbers in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Units {
    /// Metres, seconds, kilograms: ρ in kg/m³, v in m/s, p in Pa.
    Si,
}

impl Units {
    /// The unit of a quantity by its symbol (`x`, `y`, `r`, `t`, `rho`, `v`,
    /// `p`, `impulse`); "" for one that has none (a mass fraction).
    pub fn of(self, symbol: &str) -> &'static str {
        match (self, symbol) {
            (Units::Si, "x" | "y" | "z" | "r") => "m",
            (Units::Si, "t") => "s",
            (Units::Si, "rho") => "kg/m³",
            (Units::Si, "v") => "m/s",
            (Units::Si, "p") => "Pa",
            (Units::Si, "impulse") => "Pa·s",
            _ => "",
        }
    }
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// One per axis.
    pub boundary: Vec<Boundary>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Arrangement {
    /// Square (cubic) lattice.
    #[default]
    Lattice,
    /// Hexagonal (triangular) lattice, 2D only.
    Hexagonal,
    /// A settled glass: random points relaxed to uniform density (seeded).
    Glass,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSpec {
    /// Target number of equal-mass particles (lattices round it per region).
    pub count: usize,
    #[serde(default)]
    pub arrangement: Arrangement,
    /// Seed of the glass's random start.
    #[serde(default)]
    pub seed: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelSpec {
    pub kind: KernelKind,
    /// h = η (m/ρ)^(1/D).
    pub eta: f64,
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = table::read_input(path).map_err(|e| SceneError::Unreadable {
            file: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates scene text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, SceneError> {
        let scene = table::parse(text).map_err(|e| read_error(e, file))?;
        Self::finish(scene, file)
    }

    /// Validates a scene given as a TOML value (a study variant's rewrite
    /// of a scene file); `file` names it in errors.
    pub fn from_value(value: toml::Value, file: &Path) -> Result<Self, SceneError> {
        let scene = table::from_value(value).map_err(|e| read_error(e, file))?;
        Self::finish(scene, file)
    }

    /// Loads the files the effects name (relative to `file`) and validates.
    fn finish(mut scene: Scene, file: &Path) -> Result<Self, SceneError> {
        let folder = file.parent().unwrap_or(Path::new(""));
        let read = |relative: &Path| {
            let path = folder.join(relative);
            match table::read_input(&path) {
                Ok(text) => Ok((path, text)),
                Err(e) => Err(FileError {
                    file: path,
                    key: String::new(),
                    reason: e.to_string(),
                }),
            }
        };
        scene.effects.load_files(&read).map_err(|e| {
            let at_fault = match e.file.as_os_str().is_empty() {
                true => file.to_path_buf(),
                false => e.file,
            };
            match e.key.as_str() {
                "" => SceneError::Malformed {
                    file: at_fault,
                    reason: e.reason,
                },
                _ => SceneError::Invalid {
                    file: at_fault,
                    key: e.key,
                    reason: e.reason,
                },
            }
        })?;
        scene.revalidate(file)?;
        Ok(scene)
    }

    /// Validates the scene again after a change (such as its particle
    /// count, set by the command line or a study); `file` names it in errors.
    pub fn revalidate(&self, file: &Path) -> Result<(), SceneError> {
        self.validate()
            .map_err(|(key, reason)| SceneError::Invalid {
                file: file.to_path_buf(),
                key,
                reason,
            })
    }

    /// A fingerprint of everything that determines the run's numbers.
    pub fn hash(&self) -> String {
        let canonical = serde_json::to_string(self).expect("scenes serialise");
        let digest = Sha256::digest(canonical.as_bytes());
        digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
    }

    /// The scene's materials, resolved (the scene is validated).
    pub fn materials(&self) -> Materials {
        Materials::new(&self.materials).expect("validated materials")
    }

    /// Sets the particle count to `n`, scaling the regions' own counts and
    /// spacings with it so that a sweep refines every region alike.
    pub fn set_particle_count(&mut self, n: usize) {
        let ratio = n as f64 / self.particles.count as f64;
        let dim = self.dim as f64;
        for region in &mut self.regions {
            if let Some(count) = &mut region.count {
                *count = ((*count as f64 * ratio).round() as usize).max(1);
            }
            if let Some(spacing) = &mut region.spacing {
                *spacing /= ratio.powf(1.0 / dim);
            }
            // the same growth per unit length, over `ratio` times the cells
            if let Some(grading) = &mut region.grading {
                *grading = grading.powf(1.0 / ratio);
            }
        }
        self.particles.count = n;
    }

    /// Output times in order, ending with the end time.
    pub fn snapshot_times(&self) -> Vec<f64> {
        let mut times: Vec<f64> = self
            .output_times
            .iter()
            .copied()
            .filter(|&t| t < self.end_time)
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        times.push(self.end_time);
        times
    }

    /// The region at the domain's upper end along x (where a ZND detonation
    /// runs into).
    pub fn unshocked_region(&self) -> &Region {
        self.regions
            .iter()
            .filter(|r| r.shape.is_none())
            .max_by(|a, b| a.upper[0].total_cmp(&b.upper[0]))
            .expect("validated: at least one region")
    }

    /// The explosive a `detonation` reference describes and its material
    /// id: the one the burn lights, or else the one the kinetics drives.
    pub fn detonation_explosive(&self, context: &Context) -> Result<(Explosive, usize), String> {
        if let Some(burn) = &self.effects.burn {
            return burn
                .explosive(context)
                .map(|(explosive, id, _)| (explosive, id))
                .map_err(|(_, reason)| format!("detonation: the burn's explosive: {reason}"));
        }
        if let Some(kinetics) = &self.effects.kinetics {
            return kinetics
                .explosive(context)
                .map_err(|(_, reason)| format!("detonation: the kinetics' explosive: {reason}"));
        }
        Err("detonation needs a burn or a kinetics that drives a reacting explosive".into())
    }

    /// The first violated rule as (key, reason).
    fn validate(&self) -> Result<(), (String, String)> {
        let fail = |key: &str, reason: String| Err((key.to_string(), reason));
        check_name(&self.name).map_err(|reason| ("name".to_string(), reason))?;
        if !(1..=3).contains(&self.dim) {
            return fail("dim", format!("must be 1, 2 or 3 (got {})", self.dim));
        }
        if !(self.end_time > 0.0 && self.end_time.is_finite()) {
            return fail(
                "end_time",
                format!("must be positive and finite (got {})", self.end_time),
            );
        }
        if let Some(t) = self
            .output_times
            .iter()
            .find(|&&t| !(t > 0.0 && t <= self.end_time))
        {
            return fail(
                "output_times",
                format!(
                    "every time must lie in (0, end_time = {}] (got {t})",
                    self.end_time
                ),
            );
        }
        if self.output_times.len() > MAX_OUTPUT_TIMES {
            return fail(
                "output_times",
                format!(
                    "at most {MAX_OUTPUT_TIMES} times (each is a snapshot kept and written), got {}",
                    self.output_times.len()
                ),
            );
        }
        self.domain.validate(self.dim)?;
        self.validate_geometry()?;
        if self.particles.count == 0 {
            return fail("particles.count", "must be at least 1 (got 0)".into());
        }
        if self.particles.arrangement == Arrangement::Hexagonal && self.dim != 2 {
            return fail(
                "particles.arrangement",
                format!("hexagonal lattices are 2D only (dim = {})", self.dim),
            );
        }
        if !(self.kernel.eta > 0.0 && self.kernel.eta.is_finite()) {
            return fail(
                "kernel.eta",
                format!("must be positive (got {})", self.kernel.eta),
            );
        }
        let materials = Materials::new(&self.materials)?;
        self.time_step.validate().map_err(within("time_step"))?;
        let context = Context {
            dim: self.dim,
            geometry: self.geometry,
            materials: &materials,
        };
        self.effects.validate(&context)?;
        self.validate_regions(&materials)?;
        self.validate_initial_states(&context)?;
        if let Some(burn) = &self.effects.burn {
            if !self.domain.contains(&burn.origin) {
                return fail(
                    "effects.burn.origin",
                    format!(
                        "must lie inside the domain, or nothing burns (got {:?})",
                        burn.origin
                    ),
                );
            }
        }
        if let Some(blast) = &self.blast {
            blast.validate(self)?;
        }
        gauge::validate(&self.gauges, self)?;
        if let Some(fit) = &self.kingery_bulmash {
            fit.validate(self)?;
        }
        Ok(())
    }

    /// The dimension of the space the scene stands for: its own, or that
    /// of a 1D line's cylinder or sphere.
    pub fn symmetry_dim(&self) -> usize {
        match self.geometry {
            Geometry::Planar => self.dim,
            curvilinear => curvilinear.exponent(),
        }
    }

    /// Whether the scene is a planar 1D line (a slab), as the shock-tube
    /// and detonation references describe.
    pub fn is_planar_line(&self) -> bool {
        self.dim == 1 && self.geometry == Geometry::Planar
    }

    /// A cylinder's or a sphere's radius: 1D, from r = 0 (the centre, a
    /// mirror) to an outer end that is open or a wall.
    fn validate_geometry(&self) -> Result<(), (String, String)> {
        if !self.geometry.is_curvilinear() {
            return Ok(());
        }
        let fail = |key: &str, reason: String| Err((key.to_string(), reason));
        if self.dim != 1 {
            return fail(
                "geometry",
                format!(
                    "cylindrical and spherical symmetry are for 1D scenes, whose x is the \
                     radius (dim = {})",
                    self.dim
                ),
            );
        }
        if self.domain.lower[0] != 0.0 {
            return fail(
                "domain.lower",
                format!(
                    "a cylindrical or spherical line is a radius and starts at r = 0 (got {})",
                    self.domain.lower[0]
                ),
            );
        }
        if self.domain.boundary[0] == Boundary::Periodic {
            return fail(
                "domain.boundary",
                "the centre of a radius is a mirror; its outer end may be \"open\" or a \
                 \"wall\", not periodic"
                    .into(),
            );
        }
        if self.particles.arrangement == Arrangement::Glass {
            return fail(
                "particles.arrangement",
                "a radius is laid out as a lattice: its shells are evenly spaced".into(),
            );
        }
        Ok(())
    }

    /// The mean particle spacing (V/N)^(1/D) of the domain.
    pub fn spacing(&self) -> f64 {
        let d = &self.domain;
        let volume: f64 = (0..self.dim).map(|k| d.upper[k] - d.lower[k]).product();
        (volume / self.particles.count as f64).powf(1.0 / self.dim as f64)
    }

    /// Every region's initial state has a finite pressure ≥ 0 and sound speed
    /// under its material's EOS, read with the composition the kinetics
    /// start it at (a gas mixture's energy below its chemical energy has
    /// none): refused here rather than at step 0.
    fn validate_initial_states(&self, context: &Context) -> Result<(), (String, String)> {
        let kinetics =
            (self.effects.kinetics.as_ref()).map(|spec| EffectSpec::build(spec, context));
        for (r, region) in self.regions.iter().enumerate() {
            let id = region.material_id(context.materials).expect("validated");
            let e = region.energy(context.materials);
            let state = match &kinetics {
                Some(kinetics) if kinetics.material() == id => {
                    kinetics.initial_state(region.rho, e)
                }
                _ => MaterialState::new(region.rho, e),
            };
            let out = context.materials.evaluate(id, &state);
            // the solver stops on a negative pressure at step 0 too
            if !(out.p >= 0.0 && out.p.is_finite() && out.c.is_finite()) {
                let key = if region.e.is_some() { "e" } else { "p" };
                return Err((
                    format!("regions[{r}].{key}"),
                    format!(
                        "`{}` at ρ = {}, e = {e} has p = {}, c = {}: no state the solver runs \
                         (a gas mixture's e must exceed the chemical energy of the \
                         composition it starts at)",
                        context.materials.name(id),
                        region.rho,
                        out.p,
                        out.c
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_regions(&self, materials: &Materials) -> Result<(), (String, String)> {
        if self.regions.is_empty() {
            return Err(("regions".into(), "at least one region is needed".into()));
        }
        let mut covered = 0.0;
        for (r, region) in self.regions.iter().enumerate() {
            region
                .validate(self, materials)
                .map_err(within(&format!("regions[{r}]")))?;
            for (s, other) in self.regions.iter().enumerate().take(r) {
                let overlap = match (&region.shape, &other.shape) {
                    (None, None) => (0..self.dim).all(|k| {
                        region.lower[k] < other.upper[k] && other.lower[k] < region.upper[k]
                    }),
                    (Some(a), Some(b)) => a.overlaps(b),
                    // a round region is carved out of the boxes it lies in
                    _ => false,
                };
                if overlap {
                    let key = if region.shape.is_some() {
                        "shape"
                    } else {
                        "lower"
                    };
                    return Err((
                        format!("regions[{r}].{key}"),
                        format!("overlaps regions[{s}]"),
                    ));
                }
            }
            if region.shape.is_none() {
                covered += region.box_volume();
            }
        }
        let d = &self.domain;
        let volume: f64 = (0..self.dim).map(|k| d.upper[k] - d.lower[k]).product();
        if (covered - volume).abs() > 1e-9 * volume {
            return Err((
                "regions".into(),
                format!(
                    "the box regions must tile the domain: they cover {covered} of its volume {volume}"
                ),
            ));
        }
        self.validate_layouts()
    }

    /// Either no box region sets its own `count` or `spacing` (the scene's
    /// `particles.count` is shared out by mass) or every one does, and then
    /// their total must be `particles.count` to within 10 % (what a summary
    /// reports and a sweep sets).
    fn validate_layouts(&self) -> Result<(), (String, String)> {
        let boxes: Vec<(usize, &Region)> = self
            .regions
            .iter()
            .enumerate()
            .filter(|(_, region)| region.shape.is_none())
            .collect();
        let own = |region: &Region| region.count.is_some() || region.spacing.is_some();
        let Some(&(first, _)) = boxes.iter().find(|(_, region)| own(region)) else {
            return Ok(());
        };
        if let Some((r, _)) = boxes.iter().find(|(_, region)| !own(region)) {
            return Err((
                format!("regions[{r}].count"),
                format!(
                    "regions[{first}] sets its own count or spacing: every box region must \
                     (or none, to share particles.count out by mass)"
                ),
            ));
        }
        let total: f64 = boxes
            .iter()
            .map(|(_, region)| {
                let volume = region.box_volume();
                region.own_count(volume, self.dim).expect("set")
            })
            .sum();
        self.validate_spacing_jumps(&boxes)?;
        let count = self.particles.count as f64;
        if !((total - count).abs() <= 0.1 * count) {
            return Err((
                "particles.count".into(),
                format!(
                    "the box regions' own counts and spacings give {total:.0} particles: \
                     particles.count must be their total (got {count})"
                ),
            ));
        }
        Ok(())
    }
}

impl Scene {
    /// Whether `center` (the scene's key `key`) is a centre of the scene:
    /// one finite entry per axis, inside the domain, and r = 0 on a radius.
    pub fn check_center(&self, center: &[f64], key: &str) -> Result<(), (String, String)> {
        check_axes(center, self.dim, key)?;
        if self.geometry.is_curvilinear() && center[0] != 0.0 {
            return Err((
                key.into(),
                format!("on a radius the centre is r = 0 (got {center:?})"),
            ));
        }
        if !self.domain.contains(center) {
            return Err((
                key.into(),
                format!("must lie inside the domain (got {center:?})"),
            ));
        }
        Ok(())
    }

    /// On a 1D line, a graded region's end cells within MAX_SPACING_JUMP of
    /// its neighbours' (`boxes`: every one sets its own spacing).
    fn validate_spacing_jumps(&self, boxes: &[(usize, &Region)]) -> Result<(), (String, String)> {
        if self.dim != 1 {
            return Ok(());
        }
        let mut sorted = boxes.to_vec();
        sorted.sort_by(|a, b| a.1.lower[0].total_cmp(&b.1.lower[0]));
        for pair in sorted.windows(2) {
            let ((r, below), (s, above)) = (pair[0], pair[1]);
            if below.grading.is_none() && above.grading.is_none() {
                continue;
            }
            let (Some((_, last)), Some((first, _))) = (below.end_cells(), above.end_cells()) else {
                continue;
            };
            let jump = (last / first).max(first / last);
            if jump > MAX_SPACING_JUMP {
                let graded = if below.grading.is_some() { r } else { s };
                return Err((
                    format!("regions[{graded}].grading"),
                    format!(
                        "regions[{r}] ends with cells {last:.3e} wide and regions[{s}] starts \
                         with {first:.3e}: a jump of {jump:.2}, over the {MAX_SPACING_JUMP} \
                         the kernel tolerates"
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl DomainSpec {
    fn validate(&self, dim: usize) -> Result<(), (String, String)> {
        check_axes(&self.lower, dim, "domain.lower")?;
        check_axes(&self.upper, dim, "domain.upper")?;
        if self.boundary.len() != dim {
            return Err((
                "domain.boundary".into(),
                format!(
                    "needs one entry per axis ({dim}), got {}",
                    self.boundary.len()
                ),
            ));
        }
        if let Some(k) = (0..dim).find(|&k| self.lower[k] >= self.upper[k]) {
            return Err((
                "domain.upper".into(),
                format!("must exceed domain.lower on axis {k}"),
            ));
        }
        Ok(())
    }

    /// Whether a point lies inside the domain (its faces included).
    pub fn contains(&self, point: &[f64]) -> bool {
        point
            .iter()
            .enumerate()
            .all(|(k, &x)| self.lower[k] <= x && x <= self.upper[k])
    }
}

/// The most output times a scene may ask for.
const MAX_OUTPUT_TIMES: usize = 10_000;

/// Prefixes the key of an error found inside a table with the table's key.
fn within(table: &str) -> impl Fn((String, String)) -> (String, String) + '_ {
    move |(key, reason)| (format!("{table}.{key}"), reason)
}

/// The Euclidean distance between two points.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt()
}

/// A coordinate list must have one finite entry per axis.
pub fn check_axes(values: &[f64], dim: usize, key: &str) -> Result<(), (String, String)> {
    if values.len() != dim {
        return Err((
            key.into(),
            format!("needs {dim} entries (one per axis), got {}", values.len()),
        ));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err((key.into(), format!("entries must be finite (got {v})")));
    }
    Ok(())
}

/// The error of a scene that does not read, with its key.
fn read_error(error: TableError, file: &Path) -> SceneError {
    match error.key.as_str() {
        "" => SceneError::Malformed {
            file: file.to_path_buf(),
            reason: error.reason,
        },
        _ => SceneError::Invalid {
            file: file.to_path_buf(),
            key: error.key,
            reason: error.reason,
        },
    }
}

/// The longest name accepted for a scene, study or variant.
const MAX_NAME: usize = 64;

/// Names become folder names under reports/: only a plain file name is
/// safe (letters, digits, `_`, `-` and `.`, not `.` or `..`), non-empty
/// and at most `MAX_NAME` characters.
pub fn check_name(name: &str) -> Result<(), String> {
    let plain = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if name.is_empty() || name.len() > MAX_NAME || !plain || name == "." || name == ".." {
        return Err(format!(
            "`{}` is not a safe file name: use 1 to {MAX_NAME} letters, digits, `_`, `-` or `.` (not `.` or `..`)",
            bounded(name)
        ));
    }
    Ok(())
}
