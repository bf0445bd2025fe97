//! A condensed explosive as it reacts, its unreacted phase and its products
//! in pressure and temperature equilibrium (the closure of Lee–Tarver
//! ignition and growth). Both phases are JWL in the temperature form
//! (`jwl.rs`, with c_v). Given (ρ, e, λ) the phases' specific volumes and
//! energies satisfy
//!   (1 − λ) v_u + λ v_p = v = 1/ρ,   (1 − λ) e_u + λ e_p = e,
//!   p_u(v_u, T) = p_p(v_p, T),       one temperature T.
//! Energies are in the products' frame, where the explosive at rest holds
//! its detonation energy (as in `reacting`): e_u is the unreacted JWL's
//! energy plus q, the heat of reaction (LS-DYNA's ENQ). Without q, reacting
//! at constant e would release nothing.
//!
//! For a trial volume x of the phase with the smaller mass fraction, the
//! volume constraint gives the other's and the energy constraint gives T
//! linearly, which leaves one equation in x. Newton runs on
//! x v_j (p_m − p_j) (the volumes take out the poles of ωc_vT/v, and an
//! expanded phase's residual is then nearly linear) from v_u = v_p = v,
//! a step at most a factor 4, inside a bracket that every evaluation
//! narrows and that is bisected once both ends are known and Newton leaves
//! it. Iterating on the minor phase keeps the major phase's volume free of
//! cancellation as λ → 0 or 1. It stops at a step of 1e-12 of x, or at a
//! pressure difference down to the round-off of its terms. Where T ≤ 0 the
//! residual takes T = 0 (the isotherms' pressures), which still points at
//! the root of positive temperature; a state without one, or an iteration
//! that does not settle, gives no pressure (NaN), which the solver reports
//! as a non-converged equilibrium. Typically 4 to 8 evaluations.
//!
//! The sound speed is the frozen mixture's (Wood's): the phases at one
//! pressure, each compressed along its own isentrope without exchanging
//! heat, v²/c² = (1 − λ) v_u²/c_u² + λ v_p²/c_p². It is the pure phase's at
//! λ = 0 and 1 and continuous between, and no slower than the speed of
//! phases that also keep one temperature, so the Courant step is never too
//! long for this EOS. Ahead of the front the step is already the one of the
//! burnt particles behind it, which set the minimum over the particles.

use super::{
    Eos, EosOutput, EosSpec, EquationOfState, Jwl, MaterialState, Materials, Names,
    REACTED_FRACTION,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Newton (or bisection) steps before the equilibrium counts as not found.
const MAX_ITERATIONS: u32 = 100;

/// Relative change of the iterated volume at which the root is taken.
const TOLERANCE: f64 = 1e-12;

/// The audit's reason for a particle whose equilibrium has no pressure.
pub const NOT_CONVERGED: &str = "the pressure-temperature equilibrium of its unreacted and \
     products phases did not converge (no root at a positive temperature)";

/// `eos = { kind = "equilibrium", unreacted = "...", products = "...", q = ... }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Equilibrium {
    /// The materials of the two phases, by name: JWL, each with c_v.
    pub unreacted: String,
    /// The products' material, by name.
    pub products: String,
    /// q, the heat of reaction per unit mass: e_u = e_JWL,u(v_u, T) + q.
    pub q: f64,
}

impl EosSpec for Equilibrium {
    fn validate(&self) -> Result<(), (String, String)> {
        if !self.q.is_finite() {
            return Err(("q".into(), format!("must be finite (got {})", self.q)));
        }
        Ok(())
    }

    /// Both phases need a temperature: JWL with c_v.
    fn build(&self, names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        let phase = |field: &str, name: &str| -> Result<Jwl, (String, String)> {
            match names.material(field, name)? {
                (_, Eos::Jwl(jwl)) if jwl.cv.is_some() => Ok(*jwl),
                (_, Eos::Jwl(_)) => Err((
                    field.into(),
                    format!("`{name}` has no cv: the p-T equilibrium needs its temperature"),
                )),
                _ => Err((
                    field.into(),
                    format!("`{name}` must be a JWL material with cv"),
                )),
            }
        };
        Ok(Arc::new(Mixture {
            unreacted: phase("unreacted", &self.unreacted)?,
            products: phase("products", &self.products)?,
            q: self.q,
        }))
    }
}

/// The mixture with its phases resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixture {
    /// The unreacted phase's JWL (with c_v).
    pub unreacted: Jwl,
    /// The products' JWL (with c_v).
    pub products: Jwl,
    /// The heat of reaction per unit mass.
    pub q: f64,
}

/// The phases in equilibrium. Energies per unit mass in the products' frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phases {
    /// Specific volume of the unreacted phase.
    pub v_unreacted: f64,
    /// Specific volume of the products.
    pub v_products: f64,
    /// Specific internal energy of the unreacted phase, q included.
    pub e_unreacted: f64,
    /// Specific internal energy of the products.
    pub e_products: f64,
    /// The common temperature.
    pub t: f64,
    /// The phases' pressures, equal to round-off, averaged by mass fraction.
    pub p: f64,
    /// The frozen mixture's sound speed.
    pub c: f64,
    /// Newton or bisection steps taken.
    pub iterations: u32,
}

/// One phase's JWL in the temperature form, in specific volume v.
#[derive(Clone, Copy)]
struct Phase {
    a: f64,
    b: f64,
    /// R₁ρ₀ and R₂ρ₀: e^(−R₁V) = e^(−R₁ρ₀v).
    k1: f64,
    k2: f64,
    omega: f64,
    cv: f64,
}

/// A phase's isotherm T = 0 at a volume: pressure, energy and dp_iso/dv,
/// and the size of the pressure's terms (its round-off is theirs).
#[derive(Clone, Copy)]
struct Isotherm {
    p_iso: f64,
    e_iso: f64,
    dp_iso: f64,
    p_terms: f64,
}

/// A phase at its trial volume v and pressure p.
#[derive(Clone, Copy)]
struct Trial {
    phase: Phase,
    iso: Isotherm,
    v: f64,
    p: f64,
}

impl Phase {
    fn new(jwl: &Jwl, cv: f64) -> Self {
        Self {
            a: jwl.a,
            b: jwl.b,
            k1: jwl.r1 * jwl.rho0,
            k2: jwl.r2 * jwl.rho0,
            omega: jwl.omega,
            cv,
        }
    }

    #[inline]
    fn at(&self, v: f64) -> Isotherm {
        let a = self.a * (-self.k1 * v).exp();
        let b = self.b * (-self.k2 * v).exp();
        Isotherm {
            p_iso: a + b,
            e_iso: a / self.k1 + b / self.k2,
            dp_iso: -(self.k1 * a + self.k2 * b),
            p_terms: a.abs() + b.abs(),
        }
    }

    /// p = p_iso + ω c_v T / v.
    #[inline]
    fn pressure(&self, state: &Isotherm, v: f64, t: f64) -> f64 {
        state.p_iso + self.omega * self.cv * t / v
    }

    /// c² along the phase's isentrope, on which dT/dv = −ωT/v:
    /// c² = −v² dp_iso/dv + ω(1 + ω) c_v T.
    #[inline]
    fn sound_speed_squared(&self, state: &Isotherm, v: f64, t: f64) -> f64 {
        -v * v * state.dp_iso + self.omega * (1.0 + self.omega) * self.cv * t
    }
}

// The inherent methods of the same names are the typed forms the tests
// call; these are what a particle sees.
impl EquationOfState for Mixture {
    #[inline]
    fn evaluate(&self, state: &MaterialState, _materials: &Materials) -> EosOutput {
        Mixture::evaluate(self, state)
    }

    /// λ, in slot 0.
    fn reads(&self) -> &'static [&'static str] {
        &[REACTED_FRACTION]
    }

    fn temperature(&self, state: &MaterialState) -> Option<f64> {
        Mixture::temperature(self, state)
    }

    /// The unreacted mixture's energy (λ = 0), q included.
    fn energy_for_pressure(&self, rho: f64, p: f64) -> Option<f64> {
        Some(self.unreacted.energy_for_pressure(rho, p) + self.q)
    }

    fn pressure_fault(&self, p: f64) -> &'static str {
        if p.is_nan() {
            NOT_CONVERGED
        } else {
            "negative or non-finite pressure"
        }
    }
}

impl Mixture {
    /// p and c at (ρ, e, λ), λ in slot 0; no pressure (NaN) where no
    /// equilibrium is found.
    #[inline]
    pub fn evaluate(&self, state: &MaterialState) -> EosOutput {
        let lambda = state.extra[0];
        if lambda <= 0.0 {
            self.unreacted.evaluate(&MaterialState {
                e: state.e - self.q,
                ..*state
            })
        } else if lambda >= 1.0 {
            self.products.evaluate(state)
        } else {
            match self.solve(state.rho, state.e, lambda) {
                Some(phases) => EosOutput {
                    p: phases.p,
                    c: phases.c,
                },
                None => EosOutput {
                    p: f64::NAN,
                    c: f64::NAN,
                },
            }
        }
    }

    /// The common temperature, λ in slot 0.
    pub fn temperature(&self, state: &MaterialState) -> Option<f64> {
        let lambda = state.extra[0];
        if lambda <= 0.0 {
            self.unreacted.temperature(state.rho, state.e - self.q)
        } else if lambda >= 1.0 {
            self.products.temperature(state.rho, state.e)
        } else {
            self.solve(state.rho, state.e, lambda)
                .map(|phases| phases.t)
        }
    }

    /// The phases in equilibrium at density ρ, energy e and reacted
    /// fraction 0 < λ < 1, if there is one at a positive temperature.
    pub fn solve(&self, rho: f64, e: f64, lambda: f64) -> Option<Phases> {
        let (cv_u, cv_p) = (self.unreacted.cv?, self.products.cv?);
        let (unreacted, products) = (
            Phase::new(&self.unreacted, cv_u),
            Phase::new(&self.products, cv_p),
        );
        let v = 1.0 / rho;
        // the phases' own energies, without the heat of reaction
        let e_phases = e - (1.0 - lambda) * self.q;
        // m is the minor phase (its volume iterated), j the major one
        let products_minor = lambda < 0.5;
        let (m, j, y_m, y_j) = if products_minor {
            (products, unreacted, lambda, 1.0 - lambda)
        } else {
            (unreacted, products, 1.0 - lambda, lambda)
        };
        let ratio = y_m / y_j;
        let heat_capacity = y_m * m.cv + y_j * j.cv;
        // the root lies in (lo, hi); an end is known once a trial has landed there
        let (mut lo, mut hi) = (0.0, v / y_m);
        let (mut lo_tried, mut hi_tried) = (false, false);
        let mut x = v;
        let mut settled = false;
        for iterations in 1..=MAX_ITERATIONS {
            let v_j = (v - y_m * x) / y_j;
            let (sm, sj) = (m.at(x), j.at(v_j));
            let t = (e_phases - y_m * sm.e_iso - y_j * sj.e_iso) / heat_capacity;
            // below T = 0 the isotherms decide which way the root lies
            let (t_plus, dt_dx) = if t > 0.0 {
                (t, y_m * (sm.p_iso - sj.p_iso) / heat_capacity)
            } else {
                (0.0, 0.0)
            };
            let (p_m, p_j) = (m.pressure(&sm, x, t_plus), j.pressure(&sj, v_j, t_plus));
            let g = p_m - p_j;
            // p_m − p_j below its round-off: near p = 0 the terms cancel and
            // the volume is known to less than TOLERANCE
            let noise = 8.0 * f64::EPSILON * (sm.p_terms + sj.p_terms + p_m.abs() + p_j.abs());
            let dg =
                sm.dp_iso + ratio * sj.dp_iso + m.omega * m.cv * (dt_dx / x - t_plus / (x * x))
                    - j.omega * j.cv * (dt_dx / v_j + ratio * t_plus / (v_j * v_j));
            // Newton on x v_j (p_m − p_j): the volumes take out the poles of
            // ωc_vT/v, and an expanded phase's residual is nearly linear
            let r = x * v_j * g;
            let dr = g * (v_j - ratio * x) + x * v_j * dg;
            let newton = x - r / dr;
            if settled || g.abs() <= noise {
                // a bracket that closed on a jump of the residual is no root
                let root = g.abs() <= noise || (newton - x).abs() <= 1e3 * TOLERANCE * x;
                if !(t > 0.0 && root) {
                    return None;
                }
                let minor = Trial {
                    phase: m,
                    iso: sm,
                    v: x,
                    p: p_m,
                };
                let major = Trial {
                    phase: j,
                    iso: sj,
                    v: v_j,
                    p: p_j,
                };
                let (unreacted, products) = if products_minor {
                    (major, minor)
                } else {
                    (minor, major)
                };
                return Some(self.phases(&unreacted, &products, lambda, t, iterations));
            }
            // p_m − p_j falls as the minor phase expands
            if g > 0.0 {
                (lo, lo_tried) = (x, true);
            } else if g < 0.0 {
                (hi, hi_tried) = (x, true);
            } else {
                return None;
            }
            // converged by the step, taken even onto the bracket's end
            if (newton - x).abs() <= TOLERANCE * x {
                (x, settled) = (newton, true);
                continue;
            }
            x = if newton > lo && newton < hi {
                // at most a factor 4, so a first step cannot fly off
                newton.clamp(0.25 * x, 4.0 * x)
            } else if lo_tried && hi_tried {
                0.5 * (lo + hi)
            } else if g > 0.0 {
                (4.0 * x).min(0.5 * (x + hi))
            } else {
                (0.25 * x).max(0.5 * (x + lo))
            };
        }
        None
    }

    /// The solved state from the phases at the common temperature t.
    fn phases(&self, u: &Trial, p: &Trial, lambda: f64, t: f64, iterations: u32) -> Phases {
        let (c2_u, c2_p) = (
            u.phase.sound_speed_squared(&u.iso, u.v, t),
            p.phase.sound_speed_squared(&p.iso, p.v, t),
        );
        let v = (1.0 - lambda) * u.v + lambda * p.v;
        // a phase without a real sound speed gives the mixture none
        let c = if c2_u > 0.0 && c2_p > 0.0 {
            v / ((1.0 - lambda) * u.v * u.v / c2_u + lambda * p.v * p.v / c2_p).sqrt()
        } else {
            0.0
        };
        Phases {
            v_unreacted: u.v,
            v_products: p.v,
            e_unreacted: u.iso.e_iso + u.phase.cv * t + self.q,
            e_products: p.iso.e_iso + p.phase.cv * t,
            t,
            p: (1.0 - lambda) * u.p + lambda * p.p,
            c,
            iterations,
        }
    }
}
