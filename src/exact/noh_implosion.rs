//! `[exact] kind = "noh"`: Noh's implosion. The one region, of an ideal gas
//! (its γ) at ρ₀ and p₀ ≈ 0, streams at `speed` (|v|, by default 1) toward
//! `center` (a point in 3D, a line in 2D, a plane in 1D). Errors are
//! measured for `core_radius` ≤ r ≤ `analysis_radius`, both in shock radii
//! r_s = (γ − 1) |v| t / 2 (e.g. 0.5 and 1.5); the particles within the core
//! give the wall-heating figures `center_rho_error` and `center_e_error`.

use super::checks::{center, fail, gamma, unsuited};
use super::noh::NohSolution;
use super::reference::{shell_means, Reference};
use super::riemann::Primitive;
use super::{ExactError, ExactKind, Runs};
use crate::materials::Materials;
use crate::scene::{Scene, VelocityField};
use crate::snapshot::Snapshot;
use serde::{Deserialize, Serialize};

/// The table of Noh's implosion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NohSpec {
    /// The point, line or plane the gas streams toward.
    pub center: Vec<f64>,
    /// The inflow speed |v| (by default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// The outer end of the errors' window, in shock radii.
    pub analysis_radius: f64,
    /// The inner end of the errors' window, in shock radii.
    pub core_radius: f64,
}

impl ExactKind for NohSpec {
    fn describe(&self) -> &'static str {
        "Noh implosion"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let ideal_gas = scene.regions.first().and_then(|r| gamma(r, materials));
        if !(1..=3).contains(&scene.dim) || scene.regions.len() != 1 || ideal_gas.is_none() {
            return fail(
                "exact.kind",
                "noh needs a 1D, 2D or 3D scene with one region of an ideal gas",
            );
        }
        center(scene, &self.center)?;
        let inflow = match &scene.regions[0].velocity {
            Some(VelocityField::Radial {
                speed: region_speed,
                center: region_center,
            }) => *region_speed == -self.speed.unwrap_or(1.0) && *region_center == self.center,
            _ => false,
        };
        if !inflow {
            return fail(
                "regions[0].velocity",
                "noh needs the region to flow radially toward exact.center at exact.speed \
                 (velocity = { kind = \"radial\", speed = -speed, center = exact.center })",
            );
        }
        if let Some(speed) = self.speed {
            if !(speed > 0.0 && speed.is_finite()) {
                return fail("exact.speed", format!("must be positive (got {speed})"));
            }
        }
        let (core, outer) = (self.core_radius, self.analysis_radius);
        if !(core >= 0.0 && core < outer) {
            return fail(
                "exact.core_radius",
                format!(
                    "must be non-negative and below exact.analysis_radius \
                     (got {core} and {outer})"
                ),
            );
        }
        Ok(())
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let region = &scene.regions[0];
        let solution = NohSolution {
            gamma: gamma(region, &scene.materials())
                .ok_or_else(|| unsuited("Noh", "an ideal gas"))?,
            dim: scene.symmetry_dim(),
            rho0: region.rho,
            speed: self.speed.unwrap_or(1.0),
        };
        Ok(Box::new(NohImplosion {
            solution,
            center: self.center.clone(),
            analysis_radius: self.analysis_radius,
            core_radius: self.core_radius,
        }))
    }
}

/// Noh's implosion toward `center`, measured for `core_radius` ≤ r/r_s ≤
/// `analysis_radius` (both in shock radii r_s): inside the core the
/// particles carry the wall heating of artificial viscosity (Noh 1987,
/// §V: ρ too low, e too high at the centre), which the figures report
/// apart instead of letting it dominate the norms.
pub struct NohImplosion {
    pub solution: NohSolution,
    pub center: Vec<f64>,
    pub analysis_radius: f64,
    pub core_radius: f64,
}

impl NohImplosion {
    /// Where the shell-averaged density, coming from outside, first reaches
    /// halfway between the stagnated gas and the inflow just ahead of the
    /// shock, interpolated between the centres of shells holding particles
    /// (the outermost crossing, so the wall-heating dip at the centre does
    /// not count).
    fn particle_shock(&self, snapshot: &Snapshot) -> f64 {
        let exact = self.solution.shock_radius(snapshot.time);
        let r_max = self.analysis_radius * exact;
        let mean = shell_means(snapshot, self, r_max);
        let ahead = self
            .solution
            .state(exact * (1.0 + 1e-12), snapshot.time)
            .rho;
        let level = 0.5 * (self.solution.post_shock().rho + ahead);
        let width = r_max / mean.len() as f64;
        // (shell centre, mean) of the shells holding particles
        let shells: Vec<(f64, f64)> = (0..mean.len())
            .filter(|&k| mean[k] > 0.0)
            .map(|k| ((k as f64 + 0.5) * width, mean[k]))
            .collect();
        match shells.iter().rposition(|&(_, rho)| rho >= level) {
            Some(k) if k + 1 < shells.len() => {
                let ((r_in, a), (r_out, b)) = (shells[k], shells[k + 1]);
                r_in + (a - level) / (a - b) * (r_out - r_in)
            }
            Some(_) => r_max,
            None => f64::NAN,
        }
    }
}

impl Reference for NohImplosion {
    fn center(&self) -> Option<&[f64]> {
        Some(&self.center)
    }

    fn state(&self, s: f64, t: f64) -> Primitive {
        self.solution.state(s, t)
    }

    fn analysis(&self, t: f64) -> (f64, f64) {
        let r_s = self.solution.shock_radius(t);
        (self.core_radius * r_s, self.analysis_radius * r_s)
    }

    /// At the end time: the mean ρ and e of the particles within the core
    /// against the stagnated gas's (`center_rho_error`, `center_e_error`:
    /// mean / exact − 1, NaN for an empty core) and the shock radius seen in
    /// the particles against r_s.
    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let last = snapshots.last().expect("the end time is always a snapshot");
        let core = self.core_radius * self.solution.shock_radius(last.time);
        let (mut count, mut rho, mut e) = (0usize, 0.0, 0.0);
        for i in 0..last.len() {
            if self.coordinate(&last.position(i)) <= core {
                count += 1;
                rho += last.rho[i];
                e += last.e[i];
            }
        }
        let n = count as f64;
        let shock = self.particle_shock(last);
        let exact = self.solution.shock_radius(last.time);
        vec![
            (
                "center_rho_error".into(),
                rho / n / self.solution.post_shock().rho - 1.0,
            ),
            (
                "center_e_error".into(),
                e / n / self.solution.post_shock_energy() - 1.0,
            ),
            ("shock_radius".into(), shock),
            ("shock_radius_exact".into(), exact),
            ("shock_radius_error".into(), shock / exact - 1.0),
        ]
    }
}
