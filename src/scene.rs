//! The scene file (TOML): what to simulate, validated on load so that a bad
//! scene is a clear error naming the file, the key and the reason.

use crate::domain::Boundary;
use crate::effects::{Context, EffectsSpec, FileError};
use crate::kernel::KernelKind;
use crate::materials::{Explosive, MaterialSpec, MaterialState, Materials};
use crate::solver::{StepMode, TimeStepControl};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

mod exact;
mod shape;
mod velocity;
pub use exact::ExactTable;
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
    /// `p`); "" for one that has none (a mass fraction).
    pub fn of(self, symbol: &str) -> &'static str {
        match (self, symbol) {
            (Units::Si, "x" | "y" | "z" | "r") => "m",
            (Units::Si, "t") => "s",
            (Units::Si, "rho") => "kg/m³",
            (Units::Si, "v") => "m/s",
            (Units::Si, "p") => "Pa",
            _ => "",
        }
    }
}

/// Energy deposited at a point, kernel-weighted over the particles within
/// `radius_in_h` ambient smoothing lengths of `center`: the deposit radius
/// shrinks with the particle spacing, as N^(-1/D).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Blast {
    pub energy: f64,
    pub center: Vec<f64>,
    pub radius_in_h: f64,
    /// With `ambient = "contrast"`, every other particle gets this fraction
    /// (in [0, 1)) of the largest particle's specific internal energy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contrast: Option<f64>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub ambient: Ambient,
}

/// What the particles' own energy becomes under a blast.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ambient {
    /// Replaced: the deposit's particles get their share, every other one
    /// `contrast` times the largest specific energy (a cold ambient gas).
    #[default]
    Contrast,
    /// Kept: the deposit is added on top of the regions' energy (a warm
    /// ambient gas); `contrast` is not used.
    Region,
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
    /// The particle spacing in the region.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
}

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

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Unreadable {
            file: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates scene text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Self, SceneError> {
        let scene = serde_path_to_error::deserialize(toml::Deserializer::new(text))
            .map_err(|e| deserialize_error(e, file))?;
        Self::finish(scene, file)
    }

    /// Validates a scene given as a TOML value (a study variant's rewrite
    /// of a scene file); `file` names it in errors.
    pub fn from_value(value: toml::Value, file: &Path) -> Result<Self, SceneError> {
        let scene =
            serde_path_to_error::deserialize(value).map_err(|e| deserialize_error(e, file))?;
        Self::finish(scene, file)
    }

    /// Loads the files the effects name (relative to `file`) and validates.
    fn finish(mut scene: Scene, file: &Path) -> Result<Self, SceneError> {
        let folder = file.parent().unwrap_or(Path::new(""));
        let read = |relative: &Path| {
            let path = folder.join(relative);
            match std::fs::read_to_string(&path) {
                Ok(text) => Ok((path, text)),
                Err(e) => Err(FileError {
                    file: path,
                    key: String::new(),
                    reason: e.to_string(),
                }),
            }
        };
        scene
            .effects
            .load_files(&read)
            .map_err(|e| match e.key.as_str() {
                "" => SceneError::Malformed {
                    file: e.file,
                    reason: e.reason,
                },
                _ => SceneError::Invalid {
                    file: e.file,
                    key: e.key,
                    reason: e.reason,
                },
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
        if self.particles.count == 0 {
            return fail("particles.count", "must be at least 1 (got 0)".into());
        }
        self.check_memory()?;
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
        if self.time_step.mode == StepMode::Individual
            && self.domain.boundary.contains(&Boundary::Wall)
        {
            return fail(
                "time_step.mode",
                "individual steps need periodic or open boundaries: a wall's mirrors \
                 are made for every particle at once"
                    .into(),
            );
        }
        self.effects.validate(&Context {
            dim: self.dim,
            materials: &materials,
        })?;
        self.validate_regions(&materials)?;
        self.check_step_count(&materials)?;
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
        Ok(())
    }

    /// The mean particle spacing (V/N)^(1/D) of the domain.
    pub fn spacing(&self) -> f64 {
        let d = &self.domain;
        let volume: f64 = (0..self.dim).map(|k| d.upper[k] - d.lower[k]).product();
        (volume / self.particles.count as f64).powf(1.0 / self.dim as f64)
    }

    /// Refuses a run whose particles, with the snapshots kept of them,
    /// would not fit in the machine's available memory.
    fn check_memory(&self) -> Result<(), (String, String)> {
        let available = available_memory();
        let n = self.particles.count as f64;
        let solver = n * BYTES_PER_PARTICLE;
        let snapshots = self.snapshot_times().len() as f64 * n * SNAPSHOT_BYTES_PER_PARTICLE;
        let gib = |bytes: f64| bytes / (1u64 << 30) as f64;
        if solver > available {
            return Err((
                "particles.count".into(),
                format!(
                    "{} particles need about {:.1} GiB, more than the {:.1} GiB available",
                    self.particles.count,
                    gib(solver),
                    gib(available)
                ),
            ));
        }
        if solver + snapshots > available {
            return Err((
                "output_times".into(),
                format!(
                    "{} snapshots of {} particles need about {:.1} GiB with the run, more than the {:.1} GiB available",
                    self.snapshot_times().len(),
                    self.particles.count,
                    gib(solver + snapshots),
                    gib(available)
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a scene whose initial signal speeds (sound speed, flow and
    /// perturbation) would need an absurd number of Courant steps.
    fn check_step_count(&self, materials: &Materials) -> Result<(), (String, String)> {
        let h = self.kernel.eta * self.spacing();
        for (r, region) in self.regions.iter().enumerate() {
            let id = region.material_id(materials).expect("validated material");
            let state = MaterialState::new(region.rho, region.energy(materials));
            let c = materials.evaluate(id, &state).c;
            let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let flow = region.v.as_deref().map_or(0.0, norm);
            let wiggle = region
                .perturbation
                .as_ref()
                .map_or(0.0, |p| p.amplitude.abs() * (self.dim as f64).sqrt());
            let steps = self.end_time * (c + flow + wiggle) / (self.time_step.courant * h);
            // NaN (a material without a sound speed at rest) is not refused here
            if steps > MAX_ESTIMATED_STEPS {
                let key = if wiggle > c.max(flow) {
                    "perturbation.amplitude"
                } else if flow > c {
                    "v"
                } else {
                    "rho"
                };
                return Err((
                    format!("regions[{r}].{key}"),
                    format!(
                        "signal speed {:e} (sound speed {c:e}) needs about {steps:.1e} time steps \
                         to reach end_time, more than {MAX_ESTIMATED_STEPS:e}",
                        c + flow + wiggle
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
                let spacing = region.own_spacing(volume, self.dim).expect("set");
                volume / spacing.powi(self.dim as i32)
            })
            .sum();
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

impl Region {
    /// The first violated rule, with keys inside the region's table.
    fn validate(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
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
        let Some(material) = self.material_id(materials) else {
            return fail(
                "material",
                match &self.material {
                    Some(name) => format!("no material named `{name}`"),
                    None => "the scene has several materials: name the region's".into(),
                },
            );
        };
        let context = Context { dim, materials };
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

impl Blast {
    fn validate(&self, scene: &Scene) -> Result<(), (String, String)> {
        check_axes(&self.center, scene.dim, "blast.center")?;
        if !scene.domain.contains(&self.center) {
            return Err((
                "blast.center".into(),
                format!("must lie inside the domain (got {:?})", self.center),
            ));
        }
        for (key, value) in [
            ("blast.energy", self.energy),
            ("blast.radius_in_h", self.radius_in_h),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err((key.into(), format!("must be positive (got {value})")));
            }
        }
        match (self.ambient, self.contrast) {
            (Ambient::Contrast, Some(contrast)) if !(0.0..1.0).contains(&contrast) => {
                return Err((
                    "blast.contrast".into(),
                    format!("must lie in [0, 1) (got {contrast})"),
                ));
            }
            (Ambient::Contrast, None) => {
                return Err((
                    "blast.contrast".into(),
                    "needed with ambient = \"contrast\" (the default)".into(),
                ));
            }
            (Ambient::Region, Some(_)) => {
                return Err((
                    "blast.contrast".into(),
                    "not used with ambient = \"region\": leave it out".into(),
                ));
            }
            _ => {}
        }
        // the deposit must cover a few particles, and not the whole box
        let in_spacings = self.radius_in_h * scene.kernel.eta;
        if in_spacings < 1.0 {
            return Err((
                "blast.radius_in_h".into(),
                format!(
                    "the deposit radius ({} h = {in_spacings} particle spacings) must span at least one spacing",
                    self.radius_in_h
                ),
            ));
        }
        let d = &scene.domain;
        let radius = in_spacings * scene.spacing();
        let half_box = (0..scene.dim)
            .map(|k| 0.5 * (d.upper[k] - d.lower[k]))
            .fold(f64::INFINITY, f64::min);
        if radius >= half_box {
            return Err((
                "blast.radius_in_h".into(),
                format!(
                    "the deposit radius {radius:e} at {} particles covers the domain (half its \
                     smallest extent is {half_box:e}): use more particles or a smaller radius",
                    scene.particles.count
                ),
            ));
        }
        Ok(())
    }
}

/// The most output times a scene may ask for.
const MAX_OUTPUT_TIMES: usize = 10_000;

/// The most time steps a scene's initial state may need (estimated from
/// its signal speeds): beyond it a run takes days, or never ends.
const MAX_ESTIMATED_STEPS: f64 = 1e8;

/// Memory a particle takes while a scene runs: its fields, the solver's
/// per-particle state and its share of the neighbour list (generous).
const BYTES_PER_PARTICLE: f64 = 2048.0;

/// Memory a particle takes in one kept snapshot (its fields and a few extra columns).
const SNAPSHOT_BYTES_PER_PARTICLE: f64 = 160.0;

/// The machine's available memory (MemAvailable in /proc/meminfo), or
/// 16 GiB where it cannot be read.
fn available_memory() -> f64 {
    static AVAILABLE: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *AVAILABLE.get_or_init(|| {
        let kib = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|text| {
                let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
                line.split_whitespace().nth(1)?.parse::<f64>().ok()
            });
        kib.map_or(16.0 * (1u64 << 30) as f64, |kib| kib * 1024.0)
    })
}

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

/// The error of a scene that does not deserialize, with its key and a
/// reason whose echoed source lines are cut short (a deeply nested or
/// minified input would echo all of itself).
fn deserialize_error<E: std::fmt::Display>(
    error: serde_path_to_error::Error<E>,
    file: &Path,
) -> SceneError {
    let key = error.path().to_string();
    let reason = bounded(error.into_inner().to_string().trim_end());
    match key.as_str() {
        "." => SceneError::Malformed {
            file: file.to_path_buf(),
            reason,
        },
        _ => SceneError::Invalid {
            file: file.to_path_buf(),
            key,
            reason,
        },
    }
}

/// The longest line of a message's echoed input, in characters.
const MAX_ECHO: usize = 200;

/// `text` with every line longer than `MAX_ECHO` characters cut there.
pub fn bounded(text: &str) -> String {
    text.lines()
        .map(|line| match line.char_indices().nth(MAX_ECHO) {
            Some((cut, _)) => format!("{}… (cut)", &line[..cut]),
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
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
