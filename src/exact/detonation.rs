//! `[exact] kind = "detonation"`: a planar detonation from `origin` through
//! the slab: the CJ front, the Taylor wave and the products at rest, from
//! the JWL products and the explosive's energy e (the detonation energy).
//! The explosive is the one the burn lights, or else the one the kinetics
//! drives; the origin is the burn's unless given (a kinetics-driven
//! detonation has no origin of its own: name where it is initiated, e.g. a
//! booster's centre). The detonation speed is fitted to the fronts measured
//! in the particles at the output times ≥ `fit_from` (by default half the
//! end time).

use super::checks::{fail, fit_from, unsuited};
use super::cj::TaylorWave;
use super::reference::{slope, weighted_l1, Level, Reference};
use super::riemann::Primitive;
use super::{ExactError, ExactKind, Runs};
use crate::effects::Context;
use crate::materials::Materials;
use crate::scene::{check_axes, Scene};
use crate::snapshot::Snapshot;
use serde::{Deserialize, Serialize};

/// The table of a planar detonation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetonationSpec {
    /// Where it is initiated; by default the burn's origin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Vec<f64>>,
    /// The detonation speed is fitted from this output time on (by default
    /// half the end time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit_from: Option<f64>,
}

impl ExactKind for DetonationSpec {
    fn describe(&self) -> &'static str {
        "CJ front and Taylor wave"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let context = Context {
            dim: scene.dim,
            geometry: scene.geometry,
            materials,
        };
        if !scene.is_planar_line() {
            return fail("exact.kind", "detonation needs a planar 1D scene");
        }
        let (explosive, id) = scene
            .detonation_explosive(&context)
            .map_err(|reason| ("exact.kind".to_string(), reason))?;
        for (r, region) in scene.regions.iter().enumerate() {
            if region.material_id(materials) == Some(id)
                && !(region.e == Some(explosive.e0) && region.rho == explosive.rho0)
            {
                return fail(
                    &format!("regions[{r}].e"),
                    format!(
                        "the detonation's explosive must be at rest at its initial state \
                         (rho = {}, e = e0 = {})",
                        explosive.rho0, explosive.e0
                    ),
                );
            }
        }
        match &self.origin {
            Some(origin) => {
                check_axes(origin, scene.dim, "exact.origin")?;
                if !scene.domain.contains(origin) {
                    return fail(
                        "exact.origin",
                        format!("must lie inside the domain (got {origin:?})"),
                    );
                }
            }
            None if scene.effects.burn.is_none() => {
                return fail(
                    "exact.origin",
                    "a detonation not lit by a burn needs its origin (where it is initiated)",
                );
            }
            None => {}
        }
        match self.fit_from {
            Some(from) => fit_from(scene, from),
            None => Ok(()),
        }
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let materials = scene.materials();
        let context = Context {
            dim: scene.dim,
            geometry: scene.geometry,
            materials: &materials,
        };
        let (explosive, _) = scene
            .detonation_explosive(&context)
            .map_err(|reason| unsuited("detonation", &reason))?;
        let origin = match (&self.origin, &scene.effects.burn) {
            (Some(origin), _) => origin[0],
            (None, Some(burn)) => burn.origin[0],
            (None, None) => return Err(unsuited("detonation", "an origin")),
        };
        // λ: the burn's reacted fraction, or the kinetics' product species
        let column = match (&scene.effects.burn, &scene.effects.kinetics) {
            (Some(_), _) => Some("burn_fraction".to_string()),
            (None, Some(kinetics)) => kinetics.product().map(str::to_string),
            (None, None) => None,
        };
        let wave = TaylorWave::new(&explosive.products, explosive.e0)?;
        Ok(Box::new(Detonation {
            wave,
            origin,
            lower: scene.domain.lower[0],
            upper: scene.domain.upper[0],
            fit_from: self.fit_from.unwrap_or(0.5 * scene.end_time),
            column,
        }))
    }
}

/// A planar detonation lit at `origin` running both ways through the slab
/// [lower, upper]: on each side the CJ front, the Taylor wave behind it and
/// the products at rest around the origin.
pub struct Detonation {
    pub wave: TaylorWave,
    pub origin: f64,
    pub lower: f64,
    pub upper: f64,
    /// The detonation speed is fitted to the fronts at the output times from this one on.
    pub fit_from: f64,
    /// The particles' column of the reacted fraction λ (the burn's, or the
    /// kinetics' product species), where the CJ point is measured.
    pub column: Option<String>,
}

/// Where ZND theory puts the CJ state: the end of the reaction zone, here
/// the first point behind the front where λ reaches this.
pub const CJ_POINT_LAMBDA: f64 = 0.9999;

/// One side of a two-sided detonation: the particles from the outer end
/// of the slab inward, as (distance from the origin, particle index).
fn outward(snapshot: &Snapshot, origin: f64, side: f64) -> Vec<(f64, usize)> {
    let x = &snapshot.x[0];
    let mut order: Vec<(f64, usize)> = (0..snapshot.len())
        .map(|i| ((x[i] - origin) * side, i))
        .filter(|&(d, _)| d > 0.0)
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0));
    order
}

/// The first entry, coming from the outer end, whose `value` reaches
/// `level`, interpolated linearly against its outer neighbour: its
/// position (distance from the origin) and the interpolation (outer
/// index, inner index, fraction of the way to the inner one).
fn crossing(
    order: &[(f64, usize)],
    value: impl Fn(usize) -> f64,
    level: f64,
) -> Option<(f64, usize, usize, f64)> {
    let k = order.iter().position(|&(_, i)| value(i) >= level)?;
    let (d_in, inner) = order[k];
    let Some(&(d_out, outer)) = k.checked_sub(1).and_then(|j| order.get(j)) else {
        return Some((d_in, inner, inner, 1.0));
    };
    let (a, b) = (value(outer), value(inner));
    let fraction = if b > a { (level - a) / (b - a) } else { 1.0 };
    Some((d_out + fraction * (d_in - d_out), outer, inner, fraction))
}

impl Detonation {
    /// The front's distance from the origin, averaged over the two sides:
    /// on each, the outermost point where p, coming from the unreacted
    /// explosive, reaches p_CJ/2 (which only the front crosses),
    /// interpolated between particles; NaN where no particle reaches it.
    pub fn front(&self, snapshot: &Snapshot) -> f64 {
        let level = 0.5 * self.wave.cj().p;
        let fronts: Vec<f64> = [1.0, -1.0]
            .into_iter()
            .filter_map(|side| {
                let order = outward(snapshot, self.origin, side);
                crossing(&order, |i| snapshot.p[i], level).map(|c| c.0)
            })
            .collect();
        if fronts.is_empty() {
            return f64::NAN;
        }
        fronts.iter().sum::<f64>() / fronts.len() as f64
    }

    /// ρ, outward flow speed and p at the end of the reaction zone (the
    /// first point behind the front where λ reaches [`CJ_POINT_LAMBDA`],
    /// interpolated), averaged over the two sides; None without λ.
    pub fn cj_point(&self, snapshot: &Snapshot) -> Option<[f64; 3]> {
        let column = self.column.as_deref()?;
        let lambda = &snapshot.extra.iter().find(|(name, _)| name == column)?.1;
        let mut sum = [0.0; 3];
        let mut sides = 0;
        for side in [1.0, -1.0] {
            let order = outward(snapshot, self.origin, side);
            let Some((_, outer, inner, f)) = crossing(&order, |i| lambda[i], CJ_POINT_LAMBDA)
            else {
                continue;
            };
            let at = |q: &dyn Fn(usize) -> f64| q(outer) + f * (q(inner) - q(outer));
            sum[0] += at(&|i| snapshot.rho[i]);
            sum[1] += at(&|i| snapshot.v[0][i] * side);
            sum[2] += at(&|i| snapshot.p[i]);
            sides += 1;
        }
        (sides > 0).then(|| sum.map(|q| q / sides as f64))
    }
}

impl Reference for Detonation {
    fn state(&self, s: f64, t: f64) -> Primitive {
        let (rho, u, p) = self.wave.state((s - self.origin).abs(), t);
        Primitive {
            rho,
            v: u * (s - self.origin).signum(),
            p,
        }
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// At every output time: the peaks of ρ, p and |v| relative to the CJ
    /// state, the profile L1 errors, the front's distance from the origin
    /// and, where the particles carry λ, the state at the end of the
    /// reaction zone relative to CJ (`cj_*_error`); the detonation speed D
    /// fitted to the fronts from `fit_from` on and its error against D_CJ.
    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let cj = self.wave.cj();
        let mut figures = Vec::new();
        let mut fitted = (Vec::new(), Vec::new());
        for snapshot in snapshots {
            let label = microseconds(snapshot.time);
            let front = self.front(snapshot);
            figures.push((format!("front_{label}"), front));
            if snapshot.time >= self.fit_from {
                fitted.0.push(snapshot.time);
                fitted.1.push(front);
            }
            if let Some([rho, v, p]) = self.cj_point(snapshot) {
                figures.extend([
                    (format!("cj_rho_error_{label}"), rho / cj.rho - 1.0),
                    (format!("cj_v_error_{label}"), v / cj.u - 1.0),
                    (format!("cj_p_error_{label}"), p / cj.p - 1.0),
                ]);
            }
            let peak = |values: &[f64]| values.iter().fold(0.0, |acc: f64, v| acc.max(v.abs()));
            let speed = peak(&snapshot.v[0]);
            let [l1_rho, l1_v, l1_p] = weighted_l1(snapshot, self);
            figures.extend([
                (
                    format!("peak_rho_error_{label}"),
                    peak(&snapshot.rho) / cj.rho - 1.0,
                ),
                (
                    format!("peak_p_error_{label}"),
                    peak(&snapshot.p) / cj.p - 1.0,
                ),
                (format!("peak_v_error_{label}"), speed / cj.u - 1.0),
                (format!("l1_rho_{label}"), l1_rho),
                (format!("l1_v_{label}"), l1_v),
                (format!("l1_p_{label}"), l1_p),
            ]);
        }
        let d = slope(&fitted.0, &fitted.1);
        figures.extend([
            ("detonation_speed".into(), d),
            ("detonation_speed_cj".into(), cj.detonation_speed),
            ("d_error".into(), d / cj.detonation_speed - 1.0),
        ]);
        figures
    }

    fn levels(&self) -> Vec<Level> {
        let cj = self.wave.cj();
        [(0, cj.rho), (1, cj.u), (2, cj.p)]
            .into_iter()
            .map(|(panel, value)| Level {
                name: "CJ state".into(),
                panel,
                value,
            })
            .collect()
    }
}

/// A time as a label in whole microseconds, e.g. `t10us`.
fn microseconds(t: f64) -> String {
    format!("t{:02}us", (t * 1e6).round() as i64)
}
