//! A reference without a closed form: the same scene run with many more
//! particles, for self-convergence. The refined run is made by the code
//! the first time a scene asks for it and kept under `reports/references/`
//! (by its scene hash, reused only while the code that ran it is the same),
//! so a sweep pays for it once. It runs the solver, so it belongs to the
//! harness: `reference_for` makes it, `exact` the others.

use super::case_store;
use crate::exact::{Primitive, Reference};
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use std::path::Path;

/// Where refined runs are kept, relative to the working directory (as
/// `reports/runs/` is).
pub const CACHE: &str = "reports/references";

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

impl RefinedRun {
    /// The scene's refined run at `particles` (run now, or read from the cache).
    pub fn new(scene: &Scene, particles: usize, lower: f64, upper: f64) -> Result<Self, String> {
        let mut refined = scene.clone();
        refined.set_particle_count(particles);
        refined.exact = None;
        let snapshots = cached_or_run(&refined, &Path::new(CACHE).join(refined.hash()))?;
        let lines = snapshots.iter().map(Line::of).collect();
        Ok(Self {
            lines,
            lower,
            upper,
        })
    }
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

/// The snapshots of `scene` kept in `folder`, or else of a run now (then kept).
fn cached_or_run(scene: &Scene, folder: &Path) -> Result<Vec<Snapshot>, String> {
    if let Some(kept) = case_store::read(folder, scene) {
        return Ok(kept.snapshots);
    }
    let outcome = super::run(scene, |_, _| {}).map_err(|e| {
        format!(
            "the refined run at {} particles: {e}",
            scene.particles.count
        )
    })?;
    case_store::write(folder, &outcome)
        .map_err(|e| format!("keeping the refined run in {}: {e}", folder.display()))?;
    Ok(outcome.snapshots)
}
