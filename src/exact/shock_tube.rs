//! `[exact] kind = "riemann"`: a shock tube against the exact Riemann
//! solution. The scene's two regions are the left and right states, split
//! at their common face, each of an ideal gas or JWL products (two
//! materials allowed); the errors are measured inside
//! [`analysis_lower`, `analysis_upper`].

use super::checks::{analysis_width, fail, unsuited};
use super::reference::Reference;
use super::riemann::Primitive;
use super::riemann_eos::{EosRiemannProblem, Fluid};
use super::{ExactError, ExactKind, Runs};
use crate::materials::{Eos, Materials};
use crate::scene::{Region, Scene};
use serde::{Deserialize, Serialize};

/// The table of a shock tube.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShockTubeSpec {
    /// The lower end of the analysis window.
    pub analysis_lower: f64,
    /// The upper end of the analysis window.
    pub analysis_upper: f64,
}

/// The fluid of a region: an ideal gas or JWL products.
fn fluid(region: &Region, materials: &Materials) -> Option<Fluid> {
    match region.material_id(materials).map(|id| materials.eos(id)) {
        Some(Eos::IdealGas(gas)) => Some(Fluid::IdealGas(*gas)),
        Some(Eos::Jwl(jwl)) => Some(Fluid::Jwl(*jwl)),
        _ => None,
    }
}

impl ExactKind for ShockTubeSpec {
    fn describe(&self) -> &'static str {
        "exact Riemann solution"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let (lower, upper) = (self.analysis_lower, self.analysis_upper);
        if !scene.is_planar_line()
            || scene.regions.len() != 2
            || !scene.regions.iter().all(|r| fluid(r, materials).is_some())
        {
            return fail(
                "exact.kind",
                "riemann needs a planar 1D scene with exactly two regions, each of an ideal gas \
                 or JWL products",
            );
        }
        if !(lower < upper) {
            return fail("exact.analysis_upper", "must exceed exact.analysis_lower");
        }
        let d = &scene.domain;
        for (key, x) in [
            ("exact.analysis_lower", lower),
            ("exact.analysis_upper", upper),
        ] {
            if !(d.lower[0] <= x && x <= d.upper[0]) {
                return fail(
                    key,
                    format!(
                        "must lie inside the domain [{}, {}] (got {x})",
                        d.lower[0], d.upper[0]
                    ),
                );
            }
        }
        analysis_width(scene, upper - lower, "exact.analysis_upper")
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let materials = scene.materials();
        let mut sides = scene.regions.clone();
        sides.sort_by(|a, b| a.lower[0].total_cmp(&b.lower[0]));
        let side = |r: &Region| {
            let fluid = fluid(r, &materials)
                .ok_or_else(|| unsuited("Riemann", "an ideal gas or JWL products"))?;
            let state = Primitive {
                rho: r.rho,
                v: r.v.as_ref().map_or(0.0, |v| v[0]),
                p: fluid.pressure(r.rho, r.energy(&materials)),
            };
            Ok::<_, ExactError>((fluid, state))
        };
        let problem =
            EosRiemannProblem::new(side(&sides[0])?, side(&sides[1])?, sides[0].upper[0])?;
        Ok(Box::new(ShockTube {
            problem,
            lower: self.analysis_lower,
            upper: self.analysis_upper,
        }))
    }
}

/// A shock tube measured inside a window.
pub struct ShockTube {
    /// The Riemann problem of the two sides.
    pub problem: EosRiemannProblem,
    /// The analysis window's lower end.
    pub lower: f64,
    /// The analysis window's upper end.
    pub upper: f64,
}

impl Reference for ShockTube {
    fn state(&self, s: f64, t: f64) -> Primitive {
        self.problem.sample(s, t)
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }
}
