//! A scene's pressure gauges: named points at which a run records the
//! pressure, density and velocity at every step.

use super::{check_axes, check_name, Scene};
use serde::{Deserialize, Serialize};

/// The most gauges a scene may place: each is sampled over every particle
/// at every step, and each sample is kept for `gauges.csv`.
pub const MAX_GAUGES: usize = 16;

/// A gauge, `[[gauges]] name = "...", position = [...]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gauge {
    /// Its name in `gauges.csv` and `summary.json` (a plain name).
    pub name: String,
    /// Where it sits, one coordinate per axis, inside the domain.
    pub position: Vec<f64>,
}

/// Every gauge named once, placed inside the domain.
pub(super) fn validate(gauges: &[Gauge], scene: &Scene) -> Result<(), (String, String)> {
    if gauges.len() > MAX_GAUGES {
        return Err((
            "gauges".into(),
            format!("at most {MAX_GAUGES} gauges, got {}", gauges.len()),
        ));
    }
    for (g, gauge) in gauges.iter().enumerate() {
        check_name(&gauge.name).map_err(|reason| (format!("gauges[{g}].name"), reason))?;
        if gauges[..g].iter().any(|other| other.name == gauge.name) {
            return Err((
                format!("gauges[{g}].name"),
                format!("`{}` names an earlier gauge too", gauge.name),
            ));
        }
        let key = format!("gauges[{g}].position");
        check_axes(&gauge.position, scene.dim, &key)?;
        if !scene.domain.contains(&gauge.position) {
            return Err((
                key,
                format!("must lie inside the domain (got {:?})", gauge.position),
            ));
        }
    }
    Ok(())
}
