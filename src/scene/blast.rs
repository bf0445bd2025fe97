//! A scene's point blast: energy deposited on top of the regions' state.

use super::{is_default, Scene};
use serde::{Deserialize, Serialize};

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

impl Blast {
    pub(super) fn validate(&self, scene: &Scene) -> Result<(), (String, String)> {
        scene.check_center(&self.center, "blast.center")?;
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
