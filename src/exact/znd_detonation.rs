//! `[exact] kind = "znd"`: a steady ZND detonation running toward +x into
//! the region at the domain's upper end (the unshocked gas, of the
//! heat-releasing material the kinetics drives), against the exact ZND
//! solution of its γ and q, the kinetics' rate law and the unshocked state;
//! the lab frame of the solution is the unshocked gas's. The front is
//! measured in the particles at every output time; the detonation speed is
//! fitted to the front positions at the output times ≥ `fit_from`, and the
//! profile errors are measured over `window` half-reaction lengths behind
//! the front, with the exact profile aligned at it.

use super::checks::{fail, fit_from, unsuited};
use super::reference::{slope, Level, Reference};
use super::riemann::Primitive;
use super::znd::{ZndProblem, ZndSolution};
use super::{ExactError, ExactKind, Runs};
use crate::effects::{Context, EffectSpec};
use crate::materials::{Eos, HeatRelease, Materials};
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use serde::{Deserialize, Serialize};

/// The table of a steady ZND detonation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZndSpec {
    /// The errors' window behind the front, in half-reaction lengths.
    pub window: f64,
    /// The detonation speed is fitted from this output time on.
    pub fit_from: f64,
}

/// The heat-releasing gas of the unshocked region, if the kinetics drives
/// it by a one-step Arrhenius law.
fn driven_gas(scene: &Scene, materials: &Materials) -> Option<HeatRelease> {
    let context = Context {
        dim: scene.dim,
        geometry: scene.geometry,
        materials,
    };
    let kinetics = scene.effects.kinetics.as_ref()?;
    let id = scene.unshocked_region().material_id(materials)?;
    let gas = match materials.eos(id) {
        Eos::HeatRelease(gas) => *gas,
        _ => return None,
    };
    (kinetics.advances(id, &context) && kinetics.arrhenius().is_some()).then_some(gas)
}

/// The ZND problem of the scene's driven gas, its unshocked state and its
/// kinetics' rate law, if the scene has them.
fn problem(scene: &Scene, materials: &Materials) -> Option<ZndProblem> {
    let gas = driven_gas(scene, materials)?;
    let (k, order, activation) = scene.effects.kinetics.as_ref()?.arrhenius()?;
    let unshocked = scene.unshocked_region();
    Some(ZndProblem {
        gamma: gas.gamma,
        q: gas.q,
        rho0: unshocked.rho,
        p0: unshocked.p?,
        k,
        order,
        activation,
        overdrive: 1.0,
    })
}

impl ExactKind for ZndSpec {
    fn describe(&self) -> &'static str {
        "steady ZND profile at the measured front"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let unshocked = scene.unshocked_region();
        if !scene.is_planar_line()
            || driven_gas(scene, materials).is_none()
            || unshocked.p.is_none()
        {
            return fail(
                "exact.kind",
                "znd needs a planar 1D scene whose region at the upper end gives p and is of the \
                 heat-releasing gas that a one-step Arrhenius kinetics drives",
            );
        }
        if !(self.window > 0.0 && self.window.is_finite()) {
            return fail(
                "exact.window",
                format!("must be positive (got {})", self.window),
            );
        }
        fit_from(scene, self.fit_from)?;
        // the solution's own conditions, keyed by the gas they come from
        let id = unshocked.material_id(materials).expect("validated");
        let key = |field: &str| format!("materials[{id}].eos{field}");
        let problem = problem(scene, materials).expect("a driven gas, checked above");
        if !(problem.q > 0.0) {
            return fail(
                &key(".q"),
                format!(
                    "a detonation needs heat release: q must be positive (got {})",
                    problem.q
                ),
            );
        }
        ZndSolution::check(&problem).map_err(|e| (key(""), e.to_string()))?;
        Ok(())
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let materials = scene.materials();
        let unshocked = scene.unshocked_region();
        let what = "a heat-releasing gas at the upper end, driven by one-step Arrhenius kinetics";
        let problem = problem(scene, &materials).ok_or_else(|| unsuited("ZND", what))?;
        let product = (scene.effects.kinetics.as_ref())
            .and_then(|k| k.product())
            .ok_or_else(|| unsuited("ZND", what))?;
        let solution = ZndSolution::new(problem)?;
        Ok(Box::new(ZndDetonation::new(
            solution,
            unshocked.v.as_ref().map_or(0.0, |v| v[0]),
            scene.domain.lower[0],
            self.window,
            self.fit_from,
            product.to_string(),
        )))
    }
}

/// A steady ZND detonation running toward +x into gas at rest in its own
/// frame, (ρ₀, p₀) moving at `v0` (the solution's lab frame is the unshocked
/// gas's, so D is the front's speed relative to it). Where the front is
/// depends on how the detonation started, so every snapshot places the
/// exact profile at the front its particles show ([`ZndFrame`]); left
/// unplaced, the front is where one lit at `origin` at t = 0 would be.
pub struct ZndDetonation {
    pub solution: ZndSolution,
    /// The unshocked gas's velocity along x.
    pub v0: f64,
    pub origin: f64,
    /// The analysis window behind the front (its length).
    pub window: f64,
    /// The speed is fitted to the front positions at the output times from this one on.
    pub fit_from: f64,
    /// The front is where the pressure, coming from the unshocked side,
    /// first exceeds this: halfway between p₀ and p_CJ, which only the
    /// shock crosses (the exact pressure falls from p_vN to p_CJ behind it,
    /// and a smeared shock rises through p_CJ at any resolution).
    pub threshold: f64,
    /// The particles' column of λ.
    pub column: String,
    half_length: f64,
}

impl ZndDetonation {
    /// `window` in half-reaction lengths.
    pub fn new(
        solution: ZndSolution,
        v0: f64,
        origin: f64,
        window: f64,
        fit_from: f64,
        column: String,
    ) -> Self {
        let summary = solution.summary();
        let p0 = solution.problem().p0;
        Self {
            v0,
            origin,
            window: window * summary.half_reaction_length,
            fit_from,
            threshold: 0.5 * (p0 + summary.p_cj),
            column,
            half_length: summary.half_reaction_length,
            solution,
        }
    }

    /// The state and λ at distance ξ behind the shock (ξ < 0: ahead of it).
    fn behind(&self, xi: f64) -> (Primitive, f64) {
        let z = self.solution.problem();
        if xi < 0.0 {
            let state = Primitive {
                rho: z.rho0,
                v: self.v0,
                p: z.p0,
            };
            return (state, 0.0);
        }
        let s = self.solution.state_at(self.solution.lambda_at(xi));
        let state = Primitive {
            rho: s.rho,
            v: self.v0 + s.u,
            p: s.p,
        };
        (state, s.lambda)
    }

    /// Where the pressure, coming from the unshocked side (+x), first
    /// exceeds the threshold, interpolated linearly between that particle
    /// and its neighbour ahead; None if no particle exceeds it.
    pub fn front(&self, snapshot: &Snapshot) -> Option<f64> {
        let x = &snapshot.x[0];
        let mut order: Vec<usize> = (0..snapshot.len()).collect();
        order.sort_by(|&a, &b| x[b].total_cmp(&x[a]));
        let p = &snapshot.p;
        let k = order.iter().position(|&i| p[i] > self.threshold)?;
        let behind = order[k];
        let Some(&ahead) = k.checked_sub(1).and_then(|j| order.get(j)) else {
            return Some(x[behind]);
        };
        let fraction = (p[behind] - self.threshold) / (p[behind] - p[ahead]);
        Some(x[behind] + fraction * (x[ahead] - x[behind]))
    }

    /// Where a front lit at `origin` at t = 0 would be.
    fn unplaced_front(&self, t: f64) -> f64 {
        self.origin + (self.solution.speed() + self.v0) * t
    }
}

/// A ZND detonation placed at a measured front: the coordinate is the
/// distance behind it, ξ = x_front − x.
pub struct ZndFrame<'a> {
    pub wave: &'a ZndDetonation,
    pub front: f64,
}

impl Reference for ZndFrame<'_> {
    fn coordinate_name(&self) -> &'static str {
        "distance behind the front"
    }

    fn coordinate(&self, position: &[f64]) -> f64 {
        self.front - position[0]
    }

    fn state(&self, s: f64, _t: f64) -> Primitive {
        self.wave.behind(s).0
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (0.0, self.wave.window)
    }

    fn levels(&self) -> Vec<Level> {
        self.wave.levels()
    }

    fn reacted_fraction(&self, s: f64, _t: f64) -> Option<f64> {
        Some(self.wave.behind(s).1)
    }

    fn reacted_column(&self) -> Option<&str> {
        Some(&self.wave.column)
    }
}

impl Reference for ZndDetonation {
    fn state(&self, s: f64, t: f64) -> Primitive {
        self.behind(self.unplaced_front(t) - s).0
    }

    fn analysis(&self, t: f64) -> (f64, f64) {
        let front = self.unplaced_front(t);
        (front - self.window, front)
    }

    fn reacted_fraction(&self, s: f64, t: f64) -> Option<f64> {
        Some(self.behind(self.unplaced_front(t) - s).1)
    }

    fn reacted_column(&self) -> Option<&str> {
        Some(&self.column)
    }

    fn placed(&self, snapshot: &Snapshot) -> Option<Box<dyn Reference + '_>> {
        let front = self.front(snapshot)?;
        Some(Box::new(ZndFrame { wave: self, front }))
    }

    /// The front at every output time; the detonation speed D fitted to
    /// the fronts from `fit_from` on, relative to the unshocked gas, and its
    /// error against D_CJ; at the end time the L1 error of λ over the
    /// window, the pressure peak against p_vN, and the resolution in
    /// particles per half-reaction length of the unshocked gas.
    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let mut figures = Vec::new();
        let mut fitted = (Vec::new(), Vec::new());
        for snapshot in snapshots {
            let front = self.front(snapshot).unwrap_or(f64::NAN);
            figures.push((format!("front_{}", time_label(snapshot.time)), front));
            if snapshot.time >= self.fit_from {
                fitted.0.push(snapshot.time);
                fitted.1.push(front);
            }
        }
        let d = slope(&fitted.0, &fitted.1) - self.v0;
        let d_cj = self.solution.d_cj();
        let summary = self.solution.summary();
        let last = snapshots.last().expect("the end time is always a snapshot");
        let (l1_lambda, peak) = match self.placed(last) {
            Some(frame) => {
                let (lower, upper) = frame.analysis(last.time);
                let reacted = last
                    .extra
                    .iter()
                    .find(|(name, _)| *name == self.column)
                    .map(|(_, values)| values);
                let (mut volume, mut error, mut peak) = (0.0, 0.0, 0.0_f64);
                for i in 0..last.len() {
                    let s = frame.coordinate(&last.position(i));
                    if !(lower..=upper).contains(&s) {
                        continue;
                    }
                    let weight = last.m[i] / last.rho[i];
                    volume += weight;
                    let exact = frame.reacted_fraction(s, last.time).unwrap_or(f64::NAN);
                    error += weight * reacted.map_or(f64::NAN, |l| (l[i] - exact).abs());
                    peak = peak.max(last.p[i]);
                }
                (error / volume, peak)
            }
            None => (f64::NAN, f64::NAN),
        };
        // the unshocked gas's particles are the ones at the upper end
        let ahead = (0..last.len())
            .max_by(|&a, &b| last.x[0][a].total_cmp(&last.x[0][b]))
            .expect("particles");
        let spacing = last.m[ahead] / self.solution.problem().rho0;
        figures.extend([
            ("detonation_speed".into(), d),
            ("detonation_speed_cj".into(), d_cj),
            ("d_error".into(), d / d_cj - 1.0),
            ("l1_lambda".into(), l1_lambda),
            ("peak_p_ratio".into(), peak / summary.p_vn),
            (
                "particles_per_half_length".into(),
                self.half_length / spacing,
            ),
        ]);
        figures
    }

    /// The von Neumann and CJ states, in the lab frame.
    fn levels(&self) -> Vec<Level> {
        let s = self.solution.summary();
        let mut levels = Vec::new();
        for (name, rho, u, p) in [
            ("von Neumann state", s.rho_vn, s.u_vn, s.p_vn),
            ("CJ state", s.rho_cj, s.u_cj, s.p_cj),
        ] {
            for (panel, value) in [(0, rho), (1, self.v0 + u), (2, p)] {
                levels.push(Level {
                    name: name.into(),
                    panel,
                    value,
                });
            }
        }
        levels
    }
}

/// A time as a label, e.g. `t04` (whole times) or `t2p5`.
fn time_label(t: f64) -> String {
    if (t - t.round()).abs() < 1e-9 * t.abs().max(1.0) {
        format!("t{:02}", t.round() as i64)
    } else {
        format!("t{t}").replace('.', "p")
    }
}
