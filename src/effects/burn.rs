//! Programmed burn: the detonation front runs out from the origin at the
//! detonation speed D, and lights each particle at t_l = |x − origin| / D;
//! from then on its reacted fraction λ grows, and its reacting material
//! (`materials::reacting`) mixes the unreacted explosive and the products by it.
//!
//! The instantaneous switch sets λ = 1 at t_l. The ramp (after Wilkins) lets
//! λ grow as (t − t_l) D / (w h), over w smoothing lengths of front travel:
//! it spreads the pressure rise over a few particles, which keeps the front
//! from ringing at the cost of a slightly thicker reaction zone.
//!
//! Both modes also burn by compression (Wilkins' beta burn):
//! λ ≥ (1 − V)/(1 − V_CJ), V = ρ₀/ρ, so a particle squeezed towards the CJ
//! volume reacts instead of piling up. The smoothed front pushes on explosive
//! a kernel width ahead of it; without the stiff unreacted explosive
//! (`materials::unreacted`) the beta burn alone runs the front ahead
//! (over-driven at high N), and without the beta burn the stiff state alone
//! lets compressed particles light late with a pressure spike.

use super::{reacting_material, Context, Effect, EffectSpec, Evaluation};
use crate::materials::detonation::{chapman_jouguet, CjState};
use crate::materials::{Eos, Explosive, MaterialState};
use crate::particles::{Particles, SWEEP};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How λ grows once the front has lit a particle (`mode` of `[effects.burn]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BurnMode {
    /// λ = 1 from the light time on.
    Instant,
    /// λ grows as (t − t_l) D / (w h), over `ramp_width` smoothing lengths of front travel.
    Ramp,
}

/// `[effects.burn]`: a programmed burn from `origin` at `speed` (by default
/// the CJ speed of the products, so that the front runs with the exact
/// solution's); `mode` is `instant` or `ramp` (the reacted fraction grows
/// over `ramp_width` smoothing lengths of front travel). `material` names
/// the reacting material whose explosive it lights, needed only when the
/// scene has more than one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BurnSpec {
    /// The detonation point, one coordinate per axis.
    pub origin: Vec<f64>,
    /// The detonation speed D; absent: the CJ speed of the products.
    #[serde(default)]
    pub speed: Option<f64>,
    /// How λ grows once a particle is lit.
    pub mode: BurnMode,
    /// w, the ramp width in smoothing lengths (ramp mode only; 3 by default).
    #[serde(default = "default_ramp_width")]
    pub ramp_width: f64,
    /// The reacting material to light; needed only when the scene has more than one.
    #[serde(default)]
    pub material: Option<String>,
}

fn default_ramp_width() -> f64 {
    3.0
}

impl BurnSpec {
    /// The id of the material the front lights.
    fn material(&self, context: &Context) -> Result<usize, (String, String)> {
        reacting_material(self.material.as_deref(), context, "reacting", |id| {
            matches!(context.materials.eos(id), Eos::Reacting(_))
        })
    }

    /// The explosive the front lights, its material id and its CJ state.
    pub fn explosive(
        &self,
        context: &Context,
    ) -> Result<(Explosive, usize, CjState), (String, String)> {
        let id = self.material(context)?;
        let key = if self.material.is_some() {
            "material"
        } else {
            ""
        };
        let explosive = context
            .materials
            .explosive(id)
            .map_err(|reason| (key.to_string(), reason))?;
        let cj = chapman_jouguet(&explosive.products, explosive.e0)
            .map_err(|e| (key.to_string(), format!("no CJ state: {e}")))?;
        Ok((explosive, id, cj))
    }
}

impl EffectSpec for BurnSpec {
    type Effect = Burn;

    fn validate(&self, context: &Context) -> Result<(), (String, String)> {
        if self.origin.len() != context.dim || self.origin.iter().any(|x| !x.is_finite()) {
            return Err((
                "origin".into(),
                format!("needs {} finite entries (one per axis)", context.dim),
            ));
        }
        self.explosive(context)?;
        // an absent speed is the CJ speed, positive by construction
        for (key, value) in [
            ("speed", self.speed.unwrap_or(1.0)),
            ("ramp_width", self.ramp_width),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err((key.into(), format!("must be positive (got {value})")));
            }
        }
        Ok(())
    }

    fn advances(&self, material: usize, context: &Context) -> bool {
        self.material(context) == Ok(material)
    }

    fn build(&self, context: &Context) -> Burn {
        let (explosive, material, cj) = self
            .explosive(context)
            .expect("validated: the burn has an explosive with a CJ state");
        let mut origin = [0.0; 3];
        origin[..self.origin.len()].copy_from_slice(&self.origin);
        Burn {
            material: material as u32,
            front: Front {
                origin,
                speed: self.speed.unwrap_or(cj.detonation_speed),
                mode: self.mode,
                ramp_width: self.ramp_width,
                rho0: explosive.rho0,
                cj_volume: explosive.rho0 / cj.rho,
            },
            light_time: Vec::new(),
            fraction: Vec::new(),
            updates: 0,
        }
    }
}

/// The programmed burn: each particle's light time and reacted fraction λ.
#[derive(Clone, Debug, PartialEq)]
pub struct Burn {
    /// The material whose particles it lights (the others keep λ = 0).
    material: u32,
    /// The front that lights the particles.
    pub front: Front,
    /// Per particle: when the front lights it, and its reacted fraction λ.
    light_time: Vec<f64>,
    fraction: Vec<f64>,
    /// Reacted-fraction updates, one per particle and evaluation.
    updates: u64,
}

/// Where and how fast the front runs, and how it lights a particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Front {
    /// The detonation point, padded with zeros beyond the scene's dimension.
    pub origin: [f64; 3],
    /// D, the speed the front runs out at.
    pub speed: f64,
    /// How λ grows once a particle is lit.
    pub mode: BurnMode,
    /// w, the ramp width in smoothing lengths (ramp mode only).
    pub ramp_width: f64,
    /// ρ₀ and V_CJ = ρ₀/ρ_CJ of the compression burn.
    pub rho0: f64,
    /// V_CJ = ρ₀/ρ_CJ, the volume V = ρ₀/ρ at which the compression burn reaches λ = 1.
    pub cj_volume: f64,
}

impl Front {
    /// t_l = |x − origin| / D, when the front reaches `position`.
    pub fn light_time(&self, position: &[f64]) -> f64 {
        let distance2: f64 = position
            .iter()
            .zip(&self.origin)
            .map(|(x, o)| (x - o).powi(2))
            .sum();
        distance2.sqrt() / self.speed
    }

    /// The reacted fraction at time t of a particle lit at `light_time`, at density ρ.
    #[inline]
    pub fn fraction(&self, t: f64, light_time: f64, h: f64, rho: f64) -> f64 {
        let compression = ((1.0 - self.rho0 / rho) / (1.0 - self.cj_volume)).clamp(0.0, 1.0);
        let programmed = match self.mode {
            BurnMode::Instant => {
                if t >= light_time {
                    1.0
                } else {
                    0.0
                }
            }
            BurnMode::Ramp => {
                ((t - light_time) * self.speed / (self.ramp_width * h)).clamp(0.0, 1.0)
            }
        };
        programmed.max(compression)
    }
}

impl Effect for Burn {
    type PairSum = ();

    fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        self.light_time = particles
            .x
            .iter()
            .map(|x| self.front.light_time(&x.0))
            .collect();
        self.fraction = vec![0.0; particles.len()];
    }

    /// The reaction advances once per evaluation, with the density of the
    /// one before (a retried density pass must not advance it twice).
    fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        let (t, front, explosive) = (evaluation.t, self.front, self.material);
        let p = particles;
        let updates: u64 = (
            &mut self.fraction,
            &self.light_time,
            &p.h,
            &p.rho,
            &p.material,
        )
            .into_par_iter()
            .with_min_len(SWEEP)
            .map(|(f, &lit, &h, &rho, &material)| {
                let lit_here = material == explosive;
                if lit_here {
                    *f = f.max(front.fraction(t, lit, h, rho));
                }
                lit_here as u64
            })
            .sum();
        self.updates += updates;
    }

    #[inline]
    fn material_state(&self, i: usize, material: u32, state: &mut MaterialState) {
        // a reacting material reads λ alone
        if material == self.material {
            state.extra[0] = self.fraction[i];
        }
    }

    fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        out.push(("light_time".into(), self.light_time.clone()));
        out.push(("burn_fraction".into(), self.fraction.clone()));
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        out.push(("burn", self.updates));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tnt_front() -> Front {
        Front {
            origin: [0.0; 3],
            speed: 6918.0,
            mode: BurnMode::Ramp,
            ramp_width: 3.0,
            rho0: 1630.0,
            cj_volume: 1630.0 / 2228.0,
        }
    }

    #[test]
    fn fraction_ramps_after_lighting_and_burns_on_compression() {
        let front = tnt_front();
        let h = 1e-4;
        let lit = 1e-6;
        assert_eq!(front.fraction(0.5e-6, lit, h, 1630.0), 0.0);
        // a third of the ramp: one smoothing length of front travel
        let third = lit + h / front.speed;
        assert!((front.fraction(third, lit, h, 1630.0) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(front.fraction(lit + 1e-6, lit, h, 1630.0), 1.0);
        // squeezed halfway to the CJ volume before lighting: half reacted
        let rho = 1630.0 / (1.0 - 0.5 * (1.0 - front.cj_volume));
        assert!((front.fraction(0.0, lit, h, rho) - 0.5).abs() < 1e-12);
        let instant = Front {
            mode: BurnMode::Instant,
            ..front
        };
        assert_eq!(instant.fraction(lit, lit, h, 1630.0), 1.0);
        assert_eq!(instant.fraction(0.99 * lit, lit, h, 1630.0), 0.0);
    }
}
