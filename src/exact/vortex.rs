//! `[exact] kind = "vortex"`: the steady Gresho–Chan vortex about `center`
//! (2D). The one region, of an ideal gas at ρ = 1, gives the pressure on
//! the axis; errors of ρ, the azimuthal velocity and p are measured for
//! r ≤ `analysis_radius` (absolute).

use super::checks::{center, fail, gamma, unsuited};
use super::reference::Reference;
use super::riemann::Primitive;
use super::{ExactError, ExactKind, Runs};
use crate::materials::Materials;
use crate::scene::{GreshoVortex, Scene};
use serde::{Deserialize, Serialize};

/// The table of the Gresho–Chan vortex.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VortexSpec {
    /// The vortex's axis.
    pub center: Vec<f64>,
    /// How far out the errors are measured (absolute).
    pub analysis_radius: f64,
}

impl ExactKind for VortexSpec {
    fn describe(&self) -> &'static str {
        "Gresho–Chan vortex"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let ideal_gas = scene.regions.first().and_then(|r| gamma(r, materials));
        if scene.dim != 2 || scene.regions.len() != 1 || ideal_gas.is_none() {
            return fail(
                "exact.kind",
                "vortex needs a 2D scene with one region of an ideal gas",
            );
        }
        if scene.regions[0].rho != 1.0 {
            return fail(
                "regions[0].rho",
                "the Gresho–Chan vortex's pressure balances its velocity at rho = 1 only",
            );
        }
        center(scene, &self.center)?;
        if !(self.analysis_radius > 0.0) {
            return fail(
                "exact.analysis_radius",
                format!("must be positive (got {})", self.analysis_radius),
            );
        }
        Ok(())
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let materials = scene.materials();
        let region = &scene.regions[0];
        let gamma = gamma(region, &materials).ok_or_else(|| unsuited("vortex", "an ideal gas"))?;
        let p_center = (gamma - 1.0) * region.rho * region.energy(&materials);
        Ok(Box::new(Vortex {
            vortex: GreshoVortex { p_center },
            rho: region.rho,
            center: self.center.clone(),
            analysis_radius: self.analysis_radius,
        }))
    }
}

/// The Gresho–Chan vortex about `center` in gas of density `rho`, measured
/// for r ≤ `analysis_radius` (absolute); the flow velocity is the
/// azimuthal component, positive counter-clockwise.
pub struct Vortex {
    pub vortex: GreshoVortex,
    pub rho: f64,
    pub center: Vec<f64>,
    pub analysis_radius: f64,
}

impl Reference for Vortex {
    fn center(&self) -> Option<&[f64]> {
        Some(&self.center)
    }

    /// The azimuthal component, counter-clockwise.
    fn flow_velocity(&self, position: &[f64], velocity: &[f64]) -> f64 {
        let r = self.coordinate(position);
        if r == 0.0 {
            return 0.0;
        }
        let (dx, dy) = (position[0] - self.center[0], position[1] - self.center[1]);
        (dx * velocity[1] - dy * velocity[0]) / r
    }

    fn state(&self, s: f64, _t: f64) -> Primitive {
        Primitive {
            rho: self.rho,
            v: self.vortex.velocity(s),
            p: self.vortex.pressure(s),
        }
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (0.0, self.analysis_radius)
    }
}
