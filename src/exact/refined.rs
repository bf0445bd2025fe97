//! `[exact] kind = "refined"`: no closed form, so the same 1D scene run at
//! `particles` (many more than the sweep's) is the reference, measured
//! inside [`analysis_lower`, `analysis_upper`]: a self-convergence study.
//! The harness that runs scenes makes the refined run (`Runs`), and keeps
//! it so that a sweep pays for it once.

use super::checks::{analysis_inside, fail};
use super::reference::Reference;
use super::riemann::Primitive;
use super::sampled::{SampledLine, SampledRun};
use super::{ExactError, ExactKind, Runs};
use crate::materials::Materials;
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use serde::{Deserialize, Serialize};

/// The table of a refined run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefinedSpec {
    /// The refined run's particle count.
    pub particles: usize,
    /// The lower end of the analysis window.
    pub analysis_lower: f64,
    /// The upper end of the analysis window.
    pub analysis_upper: f64,
}

impl RefinedSpec {
    /// The scene as the refined run runs it: at `particles`, measured against nothing.
    pub fn refined_scene(&self, scene: &Scene) -> Scene {
        let mut refined = scene.clone();
        refined.set_particle_count(self.particles);
        refined.exact = None;
        refined
    }
}

impl ExactKind for RefinedSpec {
    fn describe(&self) -> &'static str {
        "refined run"
    }

    fn check(&self, scene: &Scene, _materials: &Materials) -> Result<(), (String, String)> {
        if scene.dim != 1 {
            return fail("exact.kind", "refined needs a 1D scene");
        }
        if self.particles < 2 * scene.particles.count {
            return fail(
                "exact.particles",
                format!(
                    "the refined run needs at least twice the scene's {} particles (got {})",
                    scene.particles.count, self.particles
                ),
            );
        }
        analysis_inside(scene, self.analysis_lower, self.analysis_upper)
    }

    fn runs(&self, scene: &Scene) -> Vec<(Scene, &'static str)> {
        vec![(self.refined_scene(scene), "exact.particles")]
    }

    fn build(&self, scene: &Scene, runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let snapshots = runs
            .snapshots(&self.refined_scene(scene))
            .map_err(ExactError::Refined)?;
        Ok(Box::new(SampledRun {
            lines: snapshots.iter().map(line_of).collect::<Vec<_>>().into(),
            lower: self.analysis_lower,
            upper: self.analysis_upper,
        }))
    }
}

/// One output time of the refined run: its particles' states along x.
fn line_of(snapshot: &Snapshot) -> SampledLine {
    let samples = (0..snapshot.len())
        .map(|i| {
            let state = Primitive {
                rho: snapshot.rho[i],
                v: snapshot.v[0][i],
                p: snapshot.p[i],
            };
            (snapshot.x[0][i], state)
        })
        .collect();
    SampledLine::new(snapshot.time, samples)
}
