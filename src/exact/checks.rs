//! What the references' checks of a scene share: the analysis window, the
//! fit of a detonation speed, a radial solution's centre, an ideal gas.

use super::ExactError;
use crate::materials::{Eos, Materials};
use crate::scene::{Region, Scene};

/// The fewest particle spacings an analysis window may span: fewer give an
/// L1 error of a handful of particles, or of none.
pub const MIN_ANALYSIS_SPACINGS: f64 = 4.0;

/// An error of the scene's `key`.
pub fn fail<T>(key: &str, reason: impl Into<String>) -> Result<T, (String, String)> {
    Err((key.to_string(), reason.into()))
}

/// The scene lacks what the `solution` describes.
pub fn unsuited(solution: &'static str, what: &str) -> ExactError {
    ExactError::Unsuited {
        solution,
        what: what.to_string(),
    }
}

/// An analysis window of `width` must span `MIN_ANALYSIS_SPACINGS` spacings.
pub fn analysis_width(scene: &Scene, width: f64, key: &str) -> Result<(), (String, String)> {
    let spacing = scene.spacing();
    if !(width >= MIN_ANALYSIS_SPACINGS * spacing) {
        return fail(
            key,
            format!(
                "the analysis window ({width:e} wide) spans fewer than {MIN_ANALYSIS_SPACINGS} \
                 particle spacings ({spacing:e} at {} particles)",
                scene.particles.count
            ),
        );
    }
    Ok(())
}

/// An analysis window [lower, upper] along x must be non-empty and inside
/// the domain.
pub fn analysis_inside(scene: &Scene, lower: f64, upper: f64) -> Result<(), (String, String)> {
    let (lo, hi) = (scene.domain.lower[0], scene.domain.upper[0]);
    if !(lo <= lower && lower < upper && upper <= hi) {
        return fail(
            "exact.analysis_upper",
            "the analysis interval must be non-empty and inside the domain",
        );
    }
    Ok(())
}

/// A detonation speed fitted over the output times from `fit_from` needs two of them.
pub fn fit_from(scene: &Scene, fit_from: f64) -> Result<(), (String, String)> {
    let fitted = scene
        .snapshot_times()
        .into_iter()
        .filter(|&t| t >= fit_from)
        .count();
    if !(fit_from >= 0.0) || fitted < 2 {
        return fail(
            "exact.fit_from",
            format!(
                "the speed is fitted over the output times from it: at least two \
                 must lie in [fit_from, end_time] (got fit_from = {fit_from}, {fitted} times)"
            ),
        );
    }
    Ok(())
}

/// The centre of a radial solution: one finite entry per axis, inside the
/// domain, r = 0 on a radius.
pub fn center(scene: &Scene, center: &[f64]) -> Result<(), (String, String)> {
    scene.check_center(center, "exact.center")
}

/// γ of the region's material, if it is an ideal gas.
pub fn gamma(region: &Region, materials: &Materials) -> Option<f64> {
    match materials.eos(region.material_id(materials)?) {
        Eos::IdealGas(gas) => Some(gas.gamma),
        _ => None,
    }
}
