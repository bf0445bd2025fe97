//! Reference solutions the particles are measured against.

pub mod cj;
pub mod noh;
pub mod reactor;
pub mod reference;
pub mod riemann;
pub mod riemann_eos;
pub mod sedov;
pub mod znd;

use crate::effects::{Context, EffectSpec};
use crate::materials::Eos;
use crate::scene::{ExactSpec, GreshoVortex, Region, Scene};
pub use reference::{
    Detonation, NohImplosion, Reference, SedovBlast, ShockTube, Vortex, ZndDetonation,
};
pub use riemann::Primitive;
use riemann_eos::{EosRiemannProblem, Fluid};

/// Why a scene's exact solution cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum ExactError {
    /// The scene lacks what the solution describes (validated scenes do not).
    #[error("the {solution} solution needs {what}")]
    Unsuited {
        solution: &'static str,
        what: String,
    },
    #[error(transparent)]
    Riemann(#[from] riemann::RiemannError),
    #[error(transparent)]
    Sedov(#[from] sedov::SedovError),
    #[error(transparent)]
    Detonation(#[from] cj::CjError),
    #[error(transparent)]
    Znd(#[from] znd::ZndError),
    #[error("refined reference: {0}")]
    Refined(String),
}

/// The reference a scene names, if any.
pub fn for_scene(scene: &Scene) -> Result<Option<Box<dyn Reference>>, ExactError> {
    let Some(spec) = &scene.exact else {
        return Ok(None);
    };
    let materials = scene.materials();
    let unsuited = |solution, what: &str| ExactError::Unsuited {
        solution,
        what: what.to_string(),
    };
    let gamma = |solution, region: &Region| {
        region
            .material_id(&materials)
            .and_then(|id| materials.gamma(id))
            .ok_or_else(|| unsuited(solution, "an ideal gas"))
    };
    match spec {
        ExactSpec::Riemann {
            analysis_lower,
            analysis_upper,
        } => {
            let mut sides = scene.regions.clone();
            sides.sort_by(|a, b| a.lower[0].total_cmp(&b.lower[0]));
            let side = |r: &Region| {
                let fluid = match r.material_id(&materials).map(|id| materials.eos(id)) {
                    Some(Eos::IdealGas(gas)) => Fluid::IdealGas(*gas),
                    Some(Eos::Jwl(jwl)) => Fluid::Jwl(*jwl),
                    _ => return Err(unsuited("Riemann", "an ideal gas or JWL products")),
                };
                let state = Primitive {
                    rho: r.rho,
                    v: r.v.as_ref().map_or(0.0, |v| v[0]),
                    p: fluid.pressure(r.rho, r.energy(&materials)),
                };
                Ok((fluid, state))
            };
            let problem =
                EosRiemannProblem::new(side(&sides[0])?, side(&sides[1])?, sides[0].upper[0])?;
            Ok(Some(Box::new(ShockTube {
                problem,
                lower: *analysis_lower,
                upper: *analysis_upper,
            })))
        }
        ExactSpec::Sedov { analysis_radius } => {
            let gamma = gamma("Sedov", &scene.regions[0])?;
            let blast = scene
                .blast
                .as_ref()
                .ok_or_else(|| unsuited("Sedov", "a blast"))?;
            let geometry = sedov::Geometry::from_dim(scene.dim)
                .ok_or_else(|| unsuited("Sedov", "a dimension of 1, 2 or 3"))?;
            // A 1D blast drives two planar waves; the planar solution's E is one half space's.
            let energy = if scene.dim == 1 {
                0.5 * blast.energy
            } else {
                blast.energy
            };
            let solution =
                sedov::SedovSolution::new(gamma, geometry, energy, scene.regions[0].rho)?;
            Ok(Some(Box::new(SedovBlast {
                solution,
                center: blast.center.clone(),
                analysis_radius: *analysis_radius,
            })))
        }
        ExactSpec::Noh {
            center,
            speed,
            analysis_radius,
            core_radius,
        } => {
            let solution = noh::NohSolution {
                gamma: gamma("Noh", &scene.regions[0])?,
                dim: scene.dim,
                rho0: scene.regions[0].rho,
                speed: speed.unwrap_or(1.0),
            };
            Ok(Some(Box::new(NohImplosion {
                solution,
                center: center.clone(),
                analysis_radius: *analysis_radius,
                core_radius: *core_radius,
            })))
        }
        ExactSpec::Vortex {
            center,
            analysis_radius,
        } => {
            let region = &scene.regions[0];
            let gamma = gamma("vortex", region)?;
            let p_center = (gamma - 1.0) * region.rho * region.energy(&materials);
            Ok(Some(Box::new(Vortex {
                vortex: GreshoVortex { p_center },
                rho: region.rho,
                center: center.clone(),
                analysis_radius: *analysis_radius,
            })))
        }
        ExactSpec::Znd { window, fit_from } => {
            let context = Context {
                dim: scene.dim,
                materials: &materials,
            };
            let unshocked = scene.unshocked_region();
            let what =
                "a heat-releasing gas at the upper end, driven by one-step Arrhenius kinetics";
            let gas = unshocked
                .material_id(&materials)
                .filter(|&id| {
                    scene
                        .effects
                        .kinetics
                        .as_ref()
                        .is_some_and(|k| k.advances(id, &context))
                })
                .and_then(|id| materials.heat_release(id))
                .ok_or_else(|| unsuited("ZND", what))?;
            let kinetics = scene.effects.kinetics.as_ref();
            let (k, order, activation) = kinetics
                .and_then(|k| k.arrhenius())
                .ok_or_else(|| unsuited("ZND", what))?;
            let product = kinetics
                .and_then(|k| k.product())
                .ok_or_else(|| unsuited("ZND", what))?;
            let p0 = unshocked
                .p
                .ok_or_else(|| unsuited("ZND", "the unshocked pressure p"))?;
            let solution = znd::ZndSolution::new(znd::ZndProblem {
                gamma: gas.gamma,
                q: gas.q,
                rho0: unshocked.rho,
                p0,
                k,
                order,
                activation,
                overdrive: 1.0,
            })?;
            Ok(Some(Box::new(ZndDetonation::new(
                solution,
                unshocked.v.as_ref().map_or(0.0, |v| v[0]),
                scene.domain.lower[0],
                *window,
                *fit_from,
                product.to_string(),
            ))))
        }
        // it runs the scene: the harness makes it (`simulation::reference_for`)
        ExactSpec::Refined { .. } => Err(unsuited(
            "refined",
            "a run of the scene, which `simulation::reference_for` makes",
        )),
        ExactSpec::Reactor { reference } => {
            let reactor = reactor::Reactor::new(scene, *reference).ok_or_else(|| {
                unsuited("reactor", "kinetics with a closed form or the integrator")
            })?;
            Ok(Some(Box::new(reactor)))
        }
        ExactSpec::Detonation { origin, fit_from } => {
            let context = Context {
                dim: scene.dim,
                materials: &materials,
            };
            let (explosive, _) = scene
                .detonation_explosive(&context)
                .map_err(|reason| unsuited("detonation", &reason))?;
            let origin = match (origin, &scene.effects.burn) {
                (Some(origin), _) => origin[0],
                (None, Some(burn)) => burn.origin[0],
                (None, None) => return Err(unsuited("detonation", "an origin")),
            };
            // λ: the burn's reacted fraction, or the kinetics' product species
            let column = match (&scene.effects.burn, &scene.effects.kinetics) {
                (Some(_), _) => Some("burn_fraction".to_string()),
                (None, Some(kinetics)) => kinetics.product().map(str::to_string),
                (None, None) => None,
            };
            let wave = cj::TaylorWave::new(&explosive.products, explosive.e0)?;
            Ok(Some(Box::new(Detonation {
                wave,
                origin,
                lower: scene.domain.lower[0],
                upper: scene.domain.upper[0],
                fit_from: fit_from.unwrap_or(0.5 * scene.end_time),
                column,
            })))
        }
    }
}
