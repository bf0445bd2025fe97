//! `[exact] kind = "refined"`: no closed form, so the same 1D scene run at
//! `particles` (many more than the sweep's) is the reference, measured
//! inside [`analysis_lower`, `analysis_upper`]: a self-convergence study.
//! The harness that runs scenes makes the refined run (`Runs`), and keeps
//! it so that a sweep pays for it once.

use super::checks::fail;
use super::reference::Reference;
use super::riemann::Primitive;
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
        let (lo, hi) = (scene.domain.lower[0], scene.domain.upper[0]);
        let (lower, upper) = (self.analysis_lower, self.analysis_upper);
        if !(lo <= lower && lower < upper && upper <= hi) {
            return fail(
                "exact.analysis_upper",
                "the analysis interval must be non-empty and inside the domain",
            );
        }
        Ok(())
    }

    fn runs(&self, scene: &Scene) -> Vec<(Scene, &'static str)> {
        vec![(self.refined_scene(scene), "exact.particles")]
    }

    fn build(&self, scene: &Scene, runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let snapshots = runs
            .snapshots(&self.refined_scene(scene))
            .map_err(ExactError::Refined)?;
        Ok(Box::new(RefinedRun {
            lines: snapshots.iter().map(Line::of).collect(),
            lower: self.analysis_lower,
            upper: self.analysis_upper,
        }))
    }
}

/// One output time of the refined run: the particles sorted along x.
struct Line {
    time: f64,
    x: Vec<f64>,
    state: Vec<Primitive>,
}

/// The refined run of a 1D scene, measured inside [lower, upper].
pub struct RefinedRun {
    lines: Vec<Line>,
    lower: f64,
    upper: f64,
}

impl Line {
    fn of(snapshot: &Snapshot) -> Self {
        let mut order: Vec<usize> = (0..snapshot.len()).collect();
        order.sort_by(|&a, &b| snapshot.x[0][a].total_cmp(&snapshot.x[0][b]));
        Self {
            time: snapshot.time,
            x: order.iter().map(|&i| snapshot.x[0][i]).collect(),
            state: order
                .iter()
                .map(|&i| Primitive {
                    rho: snapshot.rho[i],
                    v: snapshot.v[0][i],
                    p: snapshot.p[i],
                })
                .collect(),
        }
    }

    /// The state at x, linear between the neighbouring particles.
    fn at(&self, x: f64) -> Primitive {
        let k = self.x.partition_point(|&xk| xk < x);
        if k == 0 {
            return self.state[0];
        }
        if k == self.x.len() {
            return self.state[k - 1];
        }
        let (x0, x1) = (self.x[k - 1], self.x[k]);
        let w = (x - x0) / (x1 - x0);
        let (a, b) = (self.state[k - 1], self.state[k]);
        Primitive {
            rho: a.rho + w * (b.rho - a.rho),
            v: a.v + w * (b.v - a.v),
            p: a.p + w * (b.p - a.p),
        }
    }
}

impl Reference for RefinedRun {
    fn state(&self, s: f64, t: f64) -> Primitive {
        let line = self
            .lines
            .iter()
            .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
            .expect("a run has its end-time snapshot");
        line.at(s)
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }
}
