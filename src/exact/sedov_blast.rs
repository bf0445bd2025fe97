//! `[exact] kind = "sedov"`: the scene's point blast against the
//! Sedov–Taylor similarity solution (planar, cylindrical or spherical by
//! dimension) in the ambient region, measured for r ≤ `analysis_radius` ×
//! r_shock.

use super::checks::{analysis_width, fail, gamma, unsuited};
use super::reference::{shell_means, Reference};
use super::riemann::Primitive;
use super::sedov::{Geometry, SedovSolution};
use super::{ExactError, ExactKind, Runs};
use crate::materials::Materials;
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use serde::{Deserialize, Serialize};

/// The table of a Sedov blast.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SedovSpec {
    /// How far out the errors are measured, in shock radii.
    pub analysis_radius: f64,
}

impl ExactKind for SedovSpec {
    fn describe(&self) -> &'static str {
        "Sedov–Taylor similarity solution"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let analysis_radius = self.analysis_radius;
        let ambient = scene.regions.first();
        let Some(blast) = scene.blast.as_ref().filter(|_| {
            scene.regions.len() == 1 && ambient.and_then(|r| gamma(r, materials)).is_some()
        }) else {
            return fail(
                "exact.kind",
                "sedov needs a blast and one ambient region of an ideal gas",
            );
        };
        if !(analysis_radius > 0.0 && analysis_radius.is_finite()) {
            return fail(
                "exact.analysis_radius",
                format!("must be positive and finite (got {analysis_radius})"),
            );
        }
        // r_shock ≈ (E t² / ρ)^(1/(D+2)): the similarity scaling, with α ≈ 1
        let rho = scene.regions[0].rho;
        let r_shock = (blast.energy * scene.end_time.powi(2) / rho)
            .powf(1.0 / (scene.symmetry_dim() + 2) as f64);
        analysis_width(scene, analysis_radius * r_shock, "exact.analysis_radius")
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let materials = scene.materials();
        let gamma = gamma(&scene.regions[0], &materials)
            .ok_or_else(|| unsuited("Sedov", "an ideal gas"))?;
        let blast = scene
            .blast
            .as_ref()
            .ok_or_else(|| unsuited("Sedov", "a blast"))?;
        let geometry = Geometry::from_dim(scene.symmetry_dim())
            .ok_or_else(|| unsuited("Sedov", "a dimension of 1, 2 or 3"))?;
        // A planar 1D blast drives two waves; the planar solution's E is one half space's.
        let energy = if scene.is_planar_line() {
            0.5 * blast.energy
        } else {
            blast.energy
        };
        let solution = SedovSolution::new(gamma, geometry, energy, scene.regions[0].rho)?;
        Ok(Box::new(SedovBlast {
            solution,
            center: blast.center.clone(),
            analysis_radius: self.analysis_radius,
        }))
    }
}

/// A point blast against the Sedov–Taylor solution, measured for
/// r ≤ `analysis_radius` r_shock(t).
pub struct SedovBlast {
    /// The similarity solution of the blast.
    pub solution: SedovSolution,
    /// The blast's centre.
    pub center: Vec<f64>,
    /// How far out the errors are measured, in shock radii.
    pub analysis_radius: f64,
}

impl SedovBlast {
    /// The peak of the particles' density averaged in shells one spacing
    /// thick (a single particle's maximum is dominated by noise), and the
    /// shock radius seen in them: where that average falls, outside its
    /// peak, to halfway between the peak and the ambient density.
    fn particle_shock(&self, snapshot: &Snapshot) -> (f64, f64) {
        let r_max = self.analysis_radius * self.solution.shock_radius(snapshot.time);
        let mean = shell_means(snapshot, self, r_max);
        let bins = mean.len();
        let peak = (0..bins)
            .max_by(|&a, &b| mean[a].total_cmp(&mean[b]))
            .expect("bins");
        let half = 0.5 * (mean[peak] + self.solution.rho0());
        let width = r_max / bins as f64;
        let radius = (peak..bins - 1)
            .find(|&k| mean[k + 1] <= half)
            .map(|k| {
                // linear interpolation between the centres of bins k and k + 1
                let fraction = (mean[k] - half) / (mean[k] - mean[k + 1]);
                (k as f64 + 0.5 + fraction) * width
            })
            .unwrap_or(r_max);
        (mean[peak], radius)
    }
}

impl Reference for SedovBlast {
    fn center(&self) -> Option<&[f64]> {
        Some(&self.center)
    }

    fn state(&self, s: f64, t: f64) -> Primitive {
        let (rho, v, p) = self.solution.state(s, t);
        Primitive { rho, v, p }
    }

    fn analysis(&self, t: f64) -> (f64, f64) {
        (0.0, self.analysis_radius * self.solution.shock_radius(t))
    }

    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let last = snapshots.last().expect("the end time is always a snapshot");
        let (peak, shock) = self.particle_shock(last);
        let (rho2, _, _) = self.solution.post_shock(last.time);
        let exact = self.solution.shock_radius(last.time);
        let densest = last.rho.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        vec![
            ("peak_rho".into(), peak),
            ("peak_rho_ratio".into(), peak / rho2),
            // a single particle's, against the strong-shock limit: an overshoot is ringing
            ("max_particle_rho_ratio".into(), densest / rho2),
            ("shock_radius".into(), shock),
            ("shock_radius_exact".into(), exact),
            ("shock_radius_ratio".into(), shock / exact),
        ]
    }
}
