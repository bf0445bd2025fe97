//! The scene file (TOML): what to simulate, validated on load so that a bad
//! scene is a clear error naming the file, the key and the reason.

use crate::domain::Boundary;
use crate::effects::{AdaptiveSmoothing, Burn, BurnMode, Conduction, Effects, Viscosity};
use crate::eos::{Eos, Jwl};
use crate::exact::cj::{chapman_jouguet, CjState};
use crate::kernel::KernelKind;
use crate::solver::TimeStepControl;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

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
    pub eos: Eos,
    #[serde(default)]
    pub effects: EffectsSpec,
    pub time_step: TimeStepControl,
    /// Initial states, each on an axis-aligned box; together they tile the domain.
    pub regions: Vec<Region>,
    /// A point blast deposited on top of the regions' state.
    pub blast: Option<Blast>,
    /// The exact solution the particles are measured against.
    pub exact: Option<ExactSpec>,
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
    /// Every other particle gets this fraction of the largest particle's
    /// specific internal energy.
    pub contrast: f64,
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

/// The effects a scene switches on; an absent table is an effect not simulated.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectsSpec {
    pub viscosity: Option<Viscosity>,
    pub conduction: Option<Conduction>,
    pub adaptive_h: Option<AdaptiveSmoothing>,
    pub burn: Option<BurnSpec>,
}

/// Programmed burn from `origin` at `speed` (by default the CJ speed of the
/// products, so that the front runs with the exact solution's); `mode` is
/// `instant` or `ramp` (the reacted fraction grows over `ramp_width`
/// smoothing lengths of front travel).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BurnSpec {
    pub origin: Vec<f64>,
    #[serde(default)]
    pub speed: Option<f64>,
    pub mode: BurnMode,
    #[serde(default = "default_ramp_width")]
    pub ramp_width: f64,
}

fn default_ramp_width() -> f64 {
    3.0
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    pub rho: f64,
    /// The pressure, or else `e`, the specific internal energy (exactly one).
    #[serde(default)]
    pub p: Option<f64>,
    #[serde(default)]
    pub e: Option<f64>,
    #[serde(default)]
    pub v: Option<Vec<f64>>,
    #[serde(default)]
    pub perturbation: Option<Perturbation>,
}

impl Region {
    /// The specific internal energy of the region's state.
    pub fn energy(&self, eos: &Eos) -> f64 {
        match (self.e, self.p) {
            (Some(e), _) => e,
            (None, Some(p)) => eos.energy_for_pressure(self.rho, p),
            (None, None) => unreachable!("validated: the region gives p or e"),
        }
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

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExactSpec {
    /// A shock tube: the two regions are the left and right states, split at
    /// their common face; errors are measured inside [lower, upper].
    Riemann {
        analysis_lower: f64,
        analysis_upper: f64,
    },
    /// The Sedov–Taylor similarity solution of the scene's blast (planar,
    /// cylindrical or spherical by dimension) in the ambient region, measured
    /// for r ≤ `analysis_radius` × r_shock.
    Sedov { analysis_radius: f64 },
    /// A planar detonation from the burn's origin through the slab: the CJ
    /// front, the Taylor wave and the products at rest, from the JWL
    /// products and the explosive's energy e (the detonation energy).
    Detonation,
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
        let scene: Scene = serde_path_to_error::deserialize(toml::Deserializer::new(text))
            .map_err(|e| {
                let key = e.path().to_string();
                let reason = e.into_inner().to_string().trim_end().to_string();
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
            })?;
        scene
            .validate()
            .map_err(|(key, reason)| SceneError::Invalid {
                file: file.to_path_buf(),
                key,
                reason,
            })?;
        Ok(scene)
    }

    /// A fingerprint of everything that determines the run's numbers.
    pub fn hash(&self) -> String {
        let canonical = serde_json::to_string(self).expect("scenes serialise");
        let digest = Sha256::digest(canonical.as_bytes());
        digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
    }

    pub fn effects(&self) -> Effects {
        Effects {
            viscosity: self.effects.viscosity,
            conduction: self.effects.conduction,
            adaptive_h: self.effects.adaptive_h,
            burn: self.effects.burn.as_ref().map(|spec| {
                let mut origin = [0.0; 3];
                origin[..spec.origin.len()].copy_from_slice(&spec.origin);
                let (jwl, e0, cj) = self
                    .explosive()
                    .expect("validated: a burn has an explosive with a CJ state");
                Burn {
                    origin,
                    speed: spec.speed.unwrap_or(cj.detonation_speed),
                    mode: spec.mode,
                    ramp_width: spec.ramp_width,
                    rho0: jwl.rho0,
                    cj_volume: jwl.rho0 / cj.rho,
                    initial_pressure: jwl.pressure(jwl.rho0, e0),
                }
            }),
        }
    }

    /// The JWL products, the detonation energy e₀ (the first region's
    /// specific energy) and the CJ state of the explosive.
    pub fn explosive(&self) -> Result<(Jwl, f64, CjState), String> {
        let Eos::Jwl(jwl) = self.eos else {
            return Err("a detonation needs JWL products (eos.kind = \"jwl\")".into());
        };
        let e0 = self
            .regions
            .first()
            .and_then(|r| r.e)
            .ok_or("the explosive region must give its energy e")?;
        let cj = chapman_jouguet(&jwl, e0).map_err(|e| e.to_string())?;
        Ok((jwl, e0, cj))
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

    /// The first violated rule as (key, reason).
    fn validate(&self) -> Result<(), (String, String)> {
        let fail = |key: &str, reason: String| Err((key.to_string(), reason));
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
        let d = &self.domain;
        check_axes(&d.lower, self.dim, "domain.lower")?;
        check_axes(&d.upper, self.dim, "domain.upper")?;
        if d.boundary.len() != self.dim {
            return fail(
                "domain.boundary",
                format!(
                    "needs one entry per axis ({}), got {}",
                    self.dim,
                    d.boundary.len()
                ),
            );
        }
        if let Some(k) = (0..self.dim).find(|&k| d.lower[k] >= d.upper[k]) {
            return fail(
                "domain.upper",
                format!("must exceed domain.lower on axis {k}"),
            );
        }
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
        match self.eos {
            Eos::IdealGas { gamma } => {
                if !(gamma > 1.0 && gamma.is_finite()) {
                    return fail("eos.gamma", format!("must be greater than 1 (got {gamma})"));
                }
            }
            Eos::Jwl(jwl) => {
                for (key, value) in [("eos.a", jwl.a), ("eos.b", jwl.b)] {
                    if !(value >= 0.0 && value.is_finite()) {
                        return fail(key, format!("must be non-negative (got {value})"));
                    }
                }
                for (key, value) in [
                    ("eos.r1", jwl.r1),
                    ("eos.r2", jwl.r2),
                    ("eos.omega", jwl.omega),
                    ("eos.rho0", jwl.rho0),
                ] {
                    if !(value > 0.0 && value.is_finite()) {
                        return fail(key, format!("must be positive (got {value})"));
                    }
                }
            }
        }
        let ts = &self.time_step;
        for (key, value) in [
            ("time_step.courant", ts.courant),
            ("time_step.force", ts.force),
            ("time_step.energy", ts.energy),
        ] {
            if !(value > 0.0 && value <= 1.0) {
                return fail(key, format!("must lie in (0, 1] (got {value})"));
            }
        }
        if let Some(v) = &self.effects.viscosity {
            if !(v.alpha >= 0.0 && v.beta >= 0.0) {
                return fail(
                    "effects.viscosity",
                    format!(
                        "alpha and beta must be non-negative (got {}, {})",
                        v.alpha, v.beta
                    ),
                );
            }
        }
        if let Some(c) = &self.effects.conduction {
            if !(c.alpha >= 0.0) {
                return fail(
                    "effects.conduction.alpha",
                    format!("must be non-negative (got {})", c.alpha),
                );
            }
        }
        if let Some(a) = &self.effects.adaptive_h {
            if !(a.tolerance > 0.0 && a.tolerance < 0.1) {
                return fail(
                    "effects.adaptive_h.tolerance",
                    format!("must lie in (0, 0.1) (got {})", a.tolerance),
                );
            }
        }
        if let Some(burn) = &self.effects.burn {
            check_axes(&burn.origin, self.dim, "effects.burn.origin")?;
            if let Err(reason) = self.explosive() {
                return fail("effects.burn", reason);
            }
            // an absent speed is the CJ speed, positive by construction
            let speed = burn.speed.unwrap_or(1.0);
            for (key, value) in [
                ("effects.burn.speed", speed),
                ("effects.burn.ramp_width", burn.ramp_width),
            ] {
                if !(value > 0.0 && value.is_finite()) {
                    return fail(key, format!("must be positive (got {value})"));
                }
            }
        }
        self.validate_regions()?;
        if let Some(ExactSpec::Riemann {
            analysis_lower,
            analysis_upper,
        }) = &self.exact
        {
            if self.dim != 1 || self.regions.len() != 2 {
                return fail(
                    "exact.kind",
                    "riemann needs a 1D scene with exactly two regions".into(),
                );
            }
            if !(analysis_lower < analysis_upper) {
                return fail(
                    "exact.analysis_upper",
                    "must exceed exact.analysis_lower".into(),
                );
            }
        }
        if let Some(ExactSpec::Detonation) = &self.exact {
            let fits = self.dim == 1
                && self.regions.len() == 1
                && self.regions[0].e.is_some()
                && self.effects.burn.is_some()
                && matches!(self.eos, Eos::Jwl(_));
            if !fits {
                return fail(
                    "exact.kind",
                    "detonation needs a 1D scene, one region with its energy e, a burn and JWL products".into(),
                );
            }
        }
        if let Some(blast) = &self.blast {
            check_axes(&blast.center, self.dim, "blast.center")?;
            for (key, value) in [
                ("blast.energy", blast.energy),
                ("blast.radius_in_h", blast.radius_in_h),
            ] {
                if !(value > 0.0 && value.is_finite()) {
                    return fail(key, format!("must be positive (got {value})"));
                }
            }
            if !(blast.contrast > 0.0 && blast.contrast < 1.0) {
                return fail(
                    "blast.contrast",
                    format!("must lie in (0, 1) (got {})", blast.contrast),
                );
            }
        }
        if let Some(ExactSpec::Sedov { analysis_radius }) = &self.exact {
            if self.blast.is_none()
                || self.regions.len() != 1
                || !matches!(self.eos, Eos::IdealGas { .. })
            {
                return fail(
                    "exact.kind",
                    "sedov needs a blast, one ambient region and an ideal gas".into(),
                );
            }
            if !(*analysis_radius > 0.0) {
                return fail(
                    "exact.analysis_radius",
                    format!("must be positive (got {analysis_radius})"),
                );
            }
        }
        Ok(())
    }

    fn validate_regions(&self) -> Result<(), (String, String)> {
        if self.regions.is_empty() {
            return Err(("regions".into(), "at least one region is needed".into()));
        }
        let d = &self.domain;
        let mut covered = 0.0;
        for (r, region) in self.regions.iter().enumerate() {
            let key = |field: &str| format!("regions[{r}].{field}");
            let fail = |field: &str, reason: String| Err((key(field), reason));
            check_axes(&region.lower, self.dim, &key("lower"))?;
            check_axes(&region.upper, self.dim, &key("upper"))?;
            for k in 0..self.dim {
                if !(d.lower[k] <= region.lower[k]
                    && region.lower[k] < region.upper[k]
                    && region.upper[k] <= d.upper[k])
                {
                    return fail(
                        "upper",
                        format!("axis {k}: the region must be a non-empty box inside the domain"),
                    );
                }
            }
            if !(region.rho > 0.0 && region.rho.is_finite()) {
                return fail(
                    "rho",
                    format!("density must be positive (got {})", region.rho),
                );
            }
            match (region.p, region.e) {
                (Some(p), None) if !(p >= 0.0 && p.is_finite()) => {
                    return fail("p", format!("pressure must be non-negative (got {p})"));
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
            if let Some(v) = &region.v {
                check_axes(v, self.dim, &key("v"))?;
            }
            if let Some(perturbation) = &region.perturbation {
                check_axes(&perturbation.modes, self.dim, &key("perturbation.modes"))?;
                if !perturbation.amplitude.is_finite() {
                    return fail("perturbation.amplitude", "must be finite".into());
                }
            }
            for (s, other) in self.regions.iter().enumerate().take(r) {
                let overlap = (0..self.dim)
                    .all(|k| region.lower[k] < other.upper[k] && other.lower[k] < region.upper[k]);
                if overlap {
                    return fail("lower", format!("overlaps regions[{s}]"));
                }
            }
            covered += (0..self.dim)
                .map(|k| region.upper[k] - region.lower[k])
                .product::<f64>();
        }
        let volume: f64 = (0..self.dim).map(|k| d.upper[k] - d.lower[k]).product();
        if (covered - volume).abs() > 1e-9 * volume {
            return Err((
                "regions".into(),
                format!("must tile the domain: they cover {covered} of its volume {volume}"),
            ));
        }
        Ok(())
    }
}

/// A coordinate list must have one finite entry per axis.
fn check_axes(values: &[f64], dim: usize, key: &str) -> Result<(), (String, String)> {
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
