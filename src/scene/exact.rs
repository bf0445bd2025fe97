//! The `[exact]` table: which reference the particles are measured
//! against, and whether the scene is one that reference describes.

use super::{check_axes, Region, Scene, VelocityField};
use crate::domain::Boundary;
use crate::effects::{Context, EffectSpec};
use crate::materials::{Eos, Materials};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExactSpec {
    /// A shock tube: the two regions are the left and right states, split at
    /// their common face, each of an ideal gas or JWL products (two
    /// materials allowed); errors are measured inside [lower, upper].
    Riemann {
        analysis_lower: f64,
        analysis_upper: f64,
    },
    /// The Sedov–Taylor similarity solution of the scene's blast (planar,
    /// cylindrical or spherical by dimension) in the ambient region, measured
    /// for r ≤ `analysis_radius` × r_shock.
    Sedov { analysis_radius: f64 },
    /// Noh's implosion: the one region, of an ideal gas (its γ) at ρ₀ and
    /// p₀ ≈ 0, streams at `speed` (|v|, by default 1) toward `center` (a
    /// point in 3D, a line in 2D, a plane in 1D). Errors are measured for
    /// `core_radius` ≤ r ≤ `analysis_radius`, both in shock radii r_s =
    /// (γ − 1) |v| t / 2 (e.g. 0.5 and 1.5); the particles within the core
    /// give the wall-heating figures `center_rho_error` and `center_e_error`.
    Noh {
        center: Vec<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        speed: Option<f64>,
        analysis_radius: f64,
        core_radius: f64,
    },
    /// The steady Gresho–Chan vortex about `center` (2D): the one region,
    /// of an ideal gas at ρ = 1, with its pressure p on the axis; errors of
    /// ρ, the azimuthal velocity and p for r ≤ `analysis_radius` (absolute).
    Vortex {
        center: Vec<f64>,
        analysis_radius: f64,
    },
    /// A planar detonation from `origin` through the slab: the CJ front,
    /// the Taylor wave and the products at rest, from the JWL products and
    /// the explosive's energy e (the detonation energy). The explosive is
    /// the one the burn lights, or else the one the kinetics drives; the
    /// origin is the burn's unless given (a kinetics-driven detonation has
    /// no origin of its own: name where it is initiated, e.g. a booster's
    /// centre). The detonation speed is fitted to the fronts measured in
    /// the particles at the output times ≥ `fit_from` (by default half the
    /// end time).
    Detonation {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        origin: Option<Vec<f64>>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        fit_from: Option<f64>,
    },
    /// A steady ZND detonation running toward +x into the region at the
    /// domain's upper end (the unshocked gas, of the heat-releasing material
    /// the kinetics drives), against the exact ZND solution of its γ and q,
    /// the kinetics' rate law and the unshocked state; the lab frame of the
    /// solution is the unshocked gas's. The front is measured in the
    /// particles at every output time; the detonation speed is fitted to the
    /// front positions at the output times ≥ `fit_from`, and the profile
    /// errors are measured over `window` half-reaction lengths behind the
    /// front, with the exact profile aligned at it.
    Znd { window: f64, fit_from: f64 },
    /// A uniform periodic box at rest of the kinetics' material: every
    /// particle is a constant-volume reactor at the region's (ρ, e), whose
    /// composition is the `reference`'s.
    Reactor { reference: ReactorReference },
    /// No closed form: the same 1D scene run at `particles` (many more than
    /// the sweep's), made once and kept (`exact::refined`), measured inside
    /// [analysis_lower, analysis_upper] — a self-convergence study.
    Refined {
        particles: usize,
        analysis_lower: f64,
        analysis_upper: f64,
    },
}

/// What a reactor's composition is measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReactorReference {
    /// The closed form of a chain of first-order reactions without
    /// activation (`Mechanism::first_order_chain`).
    ClosedForm,
    /// The code's own integrator, one reactor integrated from t = 0 to each
    /// output time at a tolerance of 1e-10 (computed for every run, never stored).
    Integrator,
}

impl ExactSpec {
    /// What the errors are measured against, in words.
    pub fn describe(&self) -> &'static str {
        match self {
            ExactSpec::Riemann { .. } => "exact Riemann solution",
            ExactSpec::Sedov { .. } => "Sedov–Taylor similarity solution",
            ExactSpec::Refined { .. } => "refined run",
            ExactSpec::Noh { .. } => "Noh implosion",
            ExactSpec::Vortex { .. } => "Gresho–Chan vortex",
            ExactSpec::Detonation { .. } => "CJ front and Taylor wave",
            ExactSpec::Znd { .. } => "steady ZND profile at the measured front",
            ExactSpec::Reactor {
                reference: ReactorReference::ClosedForm,
            } => "closed form",
            ExactSpec::Reactor {
                reference: ReactorReference::Integrator,
            } => "integrator at tolerance 1e-10",
        }
    }
}

/// The fewest particle spacings an analysis window may span: fewer give an
/// L1 error of a handful of particles, or of none.
const MIN_ANALYSIS_SPACINGS: f64 = 4.0;

/// An analysis window of `width` must span `MIN_ANALYSIS_SPACINGS` spacings.
fn check_analysis_width(scene: &Scene, width: f64, key: &str) -> Result<(), (String, String)> {
    let spacing = scene.spacing();
    if !(width >= MIN_ANALYSIS_SPACINGS * spacing) {
        return Err((
            key.into(),
            format!(
                "the analysis window ({width:e} wide) spans fewer than {MIN_ANALYSIS_SPACINGS} \
                 particle spacings ({spacing:e} at {} particles)",
                scene.particles.count
            ),
        ));
    }
    Ok(())
}

/// A detonation speed fitted over the output times from `fit_from` needs two of them.
fn check_fit_from(scene: &Scene, fit_from: f64) -> Result<(), (String, String)> {
    let fitted = scene
        .snapshot_times()
        .into_iter()
        .filter(|&t| t >= fit_from)
        .count();
    if !(fit_from >= 0.0) || fitted < 2 {
        return Err((
            "exact.fit_from".into(),
            format!(
                "the speed is fitted over the output times from it: at least two \
                 must lie in [fit_from, end_time] (got fit_from = {fit_from}, {fitted} times)"
            ),
        ));
    }
    Ok(())
}

impl ExactSpec {
    /// Whether the scene is one the exact solution describes.
    pub(super) fn validate(
        &self,
        scene: &Scene,
        materials: &Materials,
    ) -> Result<(), (String, String)> {
        let fail = |key: &str, reason: &str| Err((key.to_string(), reason.to_string()));
        let gamma = |r: usize| {
            let id = scene.regions[r].material_id(materials)?;
            materials.gamma(id)
        };
        match self {
            ExactSpec::Riemann {
                analysis_lower,
                analysis_upper,
            } => {
                let gas_or_jwl = |region: &Region| {
                    region.material_id(materials).is_some_and(|id| {
                        matches!(materials.eos(id), Eos::IdealGas(_) | Eos::Jwl(_))
                    })
                };
                if scene.dim != 1
                    || scene.regions.len() != 2
                    || !scene.regions.iter().all(gas_or_jwl)
                {
                    return fail(
                        "exact.kind",
                        "riemann needs a 1D scene with exactly two regions, each of an ideal gas \
                         or JWL products",
                    );
                }
                if !(analysis_lower < analysis_upper) {
                    return fail("exact.analysis_upper", "must exceed exact.analysis_lower");
                }
                let d = &scene.domain;
                for (key, x) in [
                    ("exact.analysis_lower", analysis_lower),
                    ("exact.analysis_upper", analysis_upper),
                ] {
                    if !(d.lower[0] <= *x && *x <= d.upper[0]) {
                        return Err((
                            key.into(),
                            format!(
                                "must lie inside the domain [{}, {}] (got {x})",
                                d.lower[0], d.upper[0]
                            ),
                        ));
                    }
                }
                check_analysis_width(
                    scene,
                    analysis_upper - analysis_lower,
                    "exact.analysis_upper",
                )?;
            }
            ExactSpec::Detonation { origin, fit_from } => {
                let context = Context {
                    dim: scene.dim,
                    materials,
                };
                if scene.dim != 1 {
                    return fail("exact.kind", "detonation needs a 1D scene");
                }
                let (explosive, id) = scene
                    .detonation_explosive(&context)
                    .map_err(|reason| ("exact.kind".to_string(), reason))?;
                for (r, region) in scene.regions.iter().enumerate() {
                    if region.material_id(materials) == Some(id)
                        && !(region.e == Some(explosive.e0) && region.rho == explosive.rho0)
                    {
                        return Err((
                            format!("regions[{r}].e"),
                            format!(
                                "the detonation's explosive must be at rest at its initial state                                  (rho = {}, e = e0 = {})",
                                explosive.rho0, explosive.e0
                            ),
                        ));
                    }
                }
                match origin {
                    Some(origin) => {
                        check_axes(origin, scene.dim, "exact.origin")?;
                        if !scene.domain.contains(origin) {
                            return Err((
                                "exact.origin".into(),
                                format!("must lie inside the domain (got {origin:?})"),
                            ));
                        }
                    }
                    None if scene.effects.burn.is_none() => {
                        return fail(
                            "exact.origin",
                            "a detonation not lit by a burn needs its origin (where it is initiated)",
                        );
                    }
                    None => {}
                }
                if let Some(fit_from) = fit_from {
                    check_fit_from(scene, *fit_from)?;
                }
            }
            ExactSpec::Znd { window, fit_from } => {
                let unshocked = scene.unshocked_region();
                let reacts = unshocked
                    .material_id(materials)
                    .filter(|&id| materials.heat_release(id).is_some())
                    .zip(scene.effects.kinetics.as_ref())
                    .is_some_and(|(id, kinetics)| {
                        let context = Context {
                            dim: scene.dim,
                            materials,
                        };
                        kinetics.advances(id, &context) && kinetics.arrhenius().is_some()
                    });
                if scene.dim != 1 || !reacts || unshocked.p.is_none() {
                    return fail(
                        "exact.kind",
                        "znd needs a 1D scene whose region at the upper end gives p and is of the \
                         heat-releasing gas that a one-step Arrhenius kinetics drives",
                    );
                }
                if !(*window > 0.0 && window.is_finite()) {
                    return Err((
                        "exact.window".into(),
                        format!("must be positive (got {window})"),
                    ));
                }
                check_fit_from(scene, *fit_from)?;
            }
            ExactSpec::Reactor { reference } => {
                let context = Context {
                    dim: scene.dim,
                    materials,
                };
                let kinetics = scene.effects.kinetics.as_ref();
                let region = &scene.regions[0];
                let at_rest = region
                    .v
                    .as_ref()
                    .is_none_or(|v| v.iter().all(|&v| v == 0.0))
                    && region.velocity.is_none()
                    && region.perturbation.is_none()
                    && scene.blast.is_none();
                let reacting = region
                    .material_id(materials)
                    .zip(kinetics)
                    .is_some_and(|(id, kinetics)| kinetics.advances(id, &context));
                let periodic = scene
                    .domain
                    .boundary
                    .iter()
                    .all(|&b| b == Boundary::Periodic);
                if !(scene.regions.len() == 1 && at_rest && reacting && periodic) {
                    return fail(
                        "exact.kind",
                        "reactor needs kinetics and one region of its material at rest (no v, perturbation or blast) in a periodic box",
                    );
                }
                let chain = kinetics
                    .and_then(|k| k.mechanism())
                    .and_then(|m| m.first_order_chain());
                if *reference == ReactorReference::ClosedForm && chain.is_none() {
                    return fail(
                        "exact.reference",
                        "closed_form needs a chain of first-order reactions without activation (species k → k + 1, distinct rates): use \"integrator\"",
                    );
                }
            }
            ExactSpec::Refined {
                particles,
                analysis_lower,
                analysis_upper,
            } => {
                if scene.dim != 1 {
                    return fail("exact.kind", "refined needs a 1D scene");
                }
                if *particles < 2 * scene.particles.count {
                    return Err((
                        "exact.particles".into(),
                        format!(
                            "the refined run needs at least twice the scene's {} particles (got {particles})",
                            scene.particles.count
                        ),
                    ));
                }
                let (lo, hi) = (scene.domain.lower[0], scene.domain.upper[0]);
                if !(lo <= *analysis_lower
                    && analysis_lower < analysis_upper
                    && *analysis_upper <= hi)
                {
                    return fail(
                        "exact.analysis_upper",
                        "the analysis interval must be non-empty and inside the domain",
                    );
                }
            }
            ExactSpec::Noh {
                center,
                speed,
                analysis_radius,
                core_radius,
            } => {
                if !(1..=3).contains(&scene.dim) || scene.regions.len() != 1 || gamma(0).is_none() {
                    return fail(
                        "exact.kind",
                        "noh needs a 1D, 2D or 3D scene with one region of an ideal gas",
                    );
                }
                check_center(scene, center)?;
                let inflow = match &scene.regions[0].velocity {
                    Some(VelocityField::Radial {
                        speed: region_speed,
                        center: region_center,
                    }) => *region_speed == -speed.unwrap_or(1.0) && region_center == center,
                    _ => false,
                };
                if !inflow {
                    return fail(
                        "regions[0].velocity",
                        "noh needs the region to flow radially toward exact.center at exact.speed \
                         (velocity = { kind = \"radial\", speed = -speed, center = exact.center })",
                    );
                }
                if let Some(speed) = speed {
                    if !(*speed > 0.0 && speed.is_finite()) {
                        return Err((
                            "exact.speed".into(),
                            format!("must be positive (got {speed})"),
                        ));
                    }
                }
                if !(*core_radius >= 0.0 && core_radius < analysis_radius) {
                    return Err((
                        "exact.core_radius".into(),
                        format!(
                            "must be non-negative and below exact.analysis_radius \
                             (got {core_radius} and {analysis_radius})"
                        ),
                    ));
                }
            }
            ExactSpec::Vortex {
                center,
                analysis_radius,
            } => {
                let unit_density = scene.regions.first().is_some_and(|r| r.rho == 1.0);
                if scene.dim != 2 || scene.regions.len() != 1 || gamma(0).is_none() {
                    return fail(
                        "exact.kind",
                        "vortex needs a 2D scene with one region of an ideal gas",
                    );
                }
                if !unit_density {
                    return fail(
                        "regions[0].rho",
                        "the Gresho–Chan vortex's pressure balances its velocity at rho = 1 only",
                    );
                }
                check_center(scene, center)?;
                if !(*analysis_radius > 0.0) {
                    return Err((
                        "exact.analysis_radius".into(),
                        format!("must be positive (got {analysis_radius})"),
                    ));
                }
            }
            ExactSpec::Sedov { analysis_radius } => {
                if scene.blast.is_none() || scene.regions.len() != 1 || gamma(0).is_none() {
                    return fail(
                        "exact.kind",
                        "sedov needs a blast and one ambient region of an ideal gas",
                    );
                }
                if !(*analysis_radius > 0.0 && analysis_radius.is_finite()) {
                    return Err((
                        "exact.analysis_radius".into(),
                        format!("must be positive and finite (got {analysis_radius})"),
                    ));
                }
                // r_shock ≈ (E t² / ρ)^(1/(D+2)): the similarity scaling, with α ≈ 1
                let blast = scene.blast.as_ref().expect("checked above");
                let rho = scene.regions[0].rho;
                let r_shock = (blast.energy * scene.end_time.powi(2) / rho)
                    .powf(1.0 / (scene.dim + 2) as f64);
                check_analysis_width(scene, analysis_radius * r_shock, "exact.analysis_radius")?;
            }
        }
        Ok(())
    }
}

/// The centre of a radial solution: one finite entry per axis, inside the domain.
fn check_center(scene: &Scene, center: &[f64]) -> Result<(), (String, String)> {
    check_axes(center, scene.dim, "exact.center")?;
    if !scene.domain.contains(center) {
        return Err((
            "exact.center".into(),
            format!("must lie inside the domain (got {center:?})"),
        ));
    }
    Ok(())
}
