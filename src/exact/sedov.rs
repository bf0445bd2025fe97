//! The Sedov–Taylor point-blast similarity solution (Sedov 1959, ch. IV;
//! Kamm 2000, LA-UR-00-6055; Kamm & Timmes 2007, LA-UR-07-2849) for planar,
//! cylindrical and spherical geometry, a uniform ambient density `ρ₀`, zero
//! ambient pressure and any `γ > 1`.
//!
//! # Conventions
//!
//! The shock radius is `R(t) = (E t² / (α ρ₀))^(1/(j+2))` with `j` = 1, 2, 3,
//! and `E` the energy behind the shock,
//!
//! ```text
//! E = ∫₀^R (½ ρ v² + p/(γ−1)) σ_j r^(j−1) dr,   σ = 1, 2π, 4π.
//! ```
//!
//! **Planar energy:** `σ₁ = 1`, so for `j = 1` the energy `E` is that of
//! *one* half space `0 ≤ x ≤ R` (per unit area). A slab that blasts both
//! ways from `x = 0` carries `2E` in total. This is the convention of Kamm &
//! Timmes (2007): their `α = ½ J₁ + J₂/(γ−1)` for `j = 1` against
//! `(j−1)π (J₁ + 2J₂/(γ−1))` otherwise, and their standard planar case
//! (`γ = 1.4`, `E = 0.0673185`, `α = 0.538548`) has its shock at `x = 0.5` at
//! `t = 1`; this module finds `α = 0.538743` for that case (see below).
//!
//! Beyond the shock the gas is at rest at `ρ₀` with zero pressure. Behind it
//! the strong-shock Rankine–Hugoniot conditions give `ρ₂ = ρ₀ (γ+1)/(γ−1)`,
//! `v₂ = 2Ṙ/(γ+1)` and `p₂ = 2ρ₀Ṙ²/(γ+1)`, with `Ṙ = 2R/((j+2)t)`.
//!
//! # Method
//!
//! With `ξ = r/R`, `v = Ṙ ξ V(ξ)`, `ρ = ρ₀ G(ξ)` and `p = ρ₀ Ṙ² P(ξ)` the
//! Euler equations become three ODEs in `s = ln ξ`. Sedov's energy integral
//! (exact for a uniform, cold ambient medium) ties the reduced sound speed
//! `Z = γP/(Gξ²)` to `V` algebraically,
//!
//! ```text
//! Z = γ(γ−1)(1−V)V² / (2(γV−1)),
//! ```
//!
//! which leaves one ODE for `x = γV − 1` and a quadrature for `ln G`. Using
//! the first integral is what makes the inward integration stable: in the
//! full system the centre `V → 1/γ` repels perturbations as `ξ^(−j)`, in
//! the reduced one it attracts them as `ξ^(2 + j/(γ−1))`. The unknowns are
//! `ln x` and `ln G`, so the power laws at the centre (`x ∝ ξ^(2+j/(γ−1))`,
//! `G ∝ ξ^(j/(γ−1))`) are resolved to full relative precision; nothing
//! is divided by `γV − 1`.
//!
//! The equations are integrated from the shock inwards with an adaptive
//! Dormand–Prince 5(4) scheme (tolerance 1e-12) together with the energy
//! integral. The integration stops once the energy left inside is below
//! 1e-15 of the total; that tail is added in closed form from the local power
//! laws, which also continue the profiles to `ξ = 0`. None of the closed-form
//! special cases of Kamm & Timmes is needed: `γ = 2` (their `denom3 = 0`) is
//! an ordinary case here, and so is the spherical singular case `γ = 7`
//! (`V` is then constant, `ρ ∝ ξ`, `p ∝ ξ³`).
//!
//! For spherical blasts with `γ > 7` (Kamm & Timmes' vacuum case) `V`
//! reaches 1 at a finite `ξᵥ`: the gas ends at a contact with an evacuated
//! core. There the integration switches to `q = −ln(1−V)` as independent
//! variable, in which the edge, `ρ ∝ (1−V)^(2/(γ−2))`, is regular. Inside
//! `ξᵥ` the state is vacuum, reported as `(0, 0, 0)`.
//!
//! The accepted steps, never further apart than 0.002 in `ln ξ` near the
//! shock, are the nodes of a table of `ln(ρ/ρ₂)`, `ln(v/v₂)` and `ln(p/p₂)`
//! against `ln ξ`, with the exact derivatives from the ODEs. A cubic Hermite
//! interpolant of the logarithms reproduces power laws exactly and is good
//! to a few 1e-9 relative between the nodes (about 1e-7 within 1e-4 of a
//! vacuum edge, whose position is uncertain by ~1e-10). About a thousand
//! nodes suffice; building a solution takes about a millisecond.
//!
//! For `γ = 1.4` this gives `α = 0.538743` (planar), `0.984074`
//! (cylindrical) and `0.851072` (spherical); Kamm & Timmes' Table 4 lists
//! `0.538548`, `0.984041` and `0.851060`. The kinetic parts agree with their
//! `J₁` to all six digits, the thermal parts differ from their `J₂` by
//! 4e-4, 4e-5 and 2e-5 relative (their `J₂` integrand is singular at the
//! inner end of their `V` range; ExactPack's Python port of it also misses
//! their planar `J₂` by 1e-3). Their energies `E = 0.0673185, 0.311357,
//! 0.851072` thus give shock radii `0.49994`, `0.749994` and `1.000000`
//! here rather than `0.5`, `0.75` and `1`. (The spherical standard energy
//! 0.851072, which predates their Table 4, is our α to seven digits.)
//! The profiles agree with Kamm's (2000) four-decimal tables to rounding.

use super::dormand_prince::{
    dormand_prince, step_factor_after_acceptance, step_factor_after_rejection,
};
use std::sync::Arc;

pub use crate::geometry::Geometry;

/// Why a Sedov solution cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SedovError {
    #[error("ratio of specific heats gamma must be finite and greater than 1, got {value}")]
    InvalidGamma { value: f64 },
    #[error("blast energy must be positive and finite, got {value}")]
    InvalidEnergy { value: f64 },
    #[error("ambient density must be positive and finite, got {value}")]
    InvalidDensity { value: f64 },
    #[error(
        "the Sedov similarity equations could not be integrated for gamma = {gamma}: {reason}"
    )]
    Integration { gamma: f64, reason: &'static str },
}

/// The similarity solution for given γ and geometry, tabulated once.
#[derive(Clone, Debug)]
pub struct SedovSolution {
    gamma: f64,
    geometry: Geometry,
    energy: f64,
    rho0: f64,
    alpha: f64,
    profile: Arc<Profile>,
}

impl SedovSolution {
    /// Integrates and tabulates the similarity solution.
    ///
    /// `energy` is the blast energy in the convention of the module docs (for
    /// planar geometry, the energy of one half space).
    pub fn new(gamma: f64, geometry: Geometry, energy: f64, rho0: f64) -> Result<Self, SedovError> {
        if !(gamma > 1.0 && gamma.is_finite()) {
            return Err(SedovError::InvalidGamma { value: gamma });
        }
        if !(energy > 0.0 && energy.is_finite()) {
            return Err(SedovError::InvalidEnergy { value: energy });
        }
        if !(rho0 > 0.0 && rho0.is_finite()) {
            return Err(SedovError::InvalidDensity { value: rho0 });
        }
        let profile = Similarity::new(gamma, geometry.exponent()).solve()?;
        let delta = 2.0 / (geometry.exponent() as f64 + 2.0);
        let alpha = geometry.measure() * delta * delta * profile.energy_integral();
        Ok(Self {
            gamma,
            geometry,
            energy,
            rho0,
            alpha,
            profile: Arc::new(profile),
        })
    }

    /// α(γ, j) with r_shock = (E t² / (α ρ₀))^(1/(j+2)).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The shock radius at time `t` (0 for `t ≤ 0`).
    pub fn shock_radius(&self, t: f64) -> f64 {
        if !(t > 0.0) {
            return 0.0;
        }
        let j = self.geometry.exponent() as f64;
        (self.energy * t * t / (self.alpha * self.rho0)).powf(1.0 / (j + 2.0))
    }

    /// (ρ, v, p) at radius r, time t > 0: the ambient state (ρ₀, 0, 0) beyond the shock.
    ///
    /// `r` is the distance from the centre (plane, axis or point of the
    /// blast); a negative `r` is read as `|r|`. `v` is the outward radial
    /// velocity (for a planar blast at negative `x` the x-velocity is `−v`).
    /// A point exactly on the shock gets the post-shock state. For `t ≤ 0`
    /// the blast has not started and the ambient state is returned. Inside
    /// the evacuated core of a spherical blast with `γ > 7` the state is
    /// `(0, 0, 0)`.
    pub fn state(&self, r: f64, t: f64) -> (f64, f64, f64) {
        if !(t > 0.0) {
            return (self.rho0, 0.0, 0.0);
        }
        let radius = self.shock_radius(t);
        let xi = r.abs() / radius;
        if xi > 1.0 {
            return (self.rho0, 0.0, 0.0);
        }
        let (rho2, v2, p2) = self.behind(radius / t);
        let (f, g, h) = self.profile.at(xi);
        (rho2 * f, v2 * g, p2 * h)
    }

    /// Immediately behind the shock: (ρ₂, v₂, p₂) at time t > 0.
    pub fn post_shock(&self, t: f64) -> (f64, f64, f64) {
        self.behind(self.shock_radius(t) / t)
    }

    /// The post-shock state given R/t.
    fn behind(&self, radius_over_t: f64) -> (f64, f64, f64) {
        let gamma = self.gamma;
        let j = self.geometry.exponent() as f64;
        let speed = 2.0 / (j + 2.0) * radius_over_t;
        (
            self.rho0 * (gamma + 1.0) / (gamma - 1.0),
            2.0 * speed / (gamma + 1.0),
            2.0 * self.rho0 * speed * speed / (gamma + 1.0),
        )
    }

    /// The dimensionless profiles at ξ = r / r_shock in [0, 1]: (ρ/ρ₂, v/v₂, p/p₂),
    /// normalised by the post-shock state as in Kamm (2000).
    ///
    /// Note on names: the tuple is in the order of [`SedovSolution::state`]
    /// (density, velocity, pressure). Sedov (1959), Kamm (2000) and Kamm &
    /// Timmes (2007) call the velocity ratio `f` and the density ratio `g`,
    /// so in their letters this tuple is `(g, f, h)`.
    ///
    /// A negative `ξ` is read as `|ξ|`; beyond the shock (`ξ > 1`) the
    /// ambient gas gives `((γ−1)/(γ+1), 0, 0)`.
    pub fn profile(&self, xi: f64) -> (f64, f64, f64) {
        let xi = xi.abs();
        if xi > 1.0 {
            return ((self.gamma - 1.0) / (self.gamma + 1.0), 0.0, 0.0);
        }
        self.profile.at(xi)
    }

    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    pub fn energy(&self) -> f64 {
        self.energy
    }

    pub fn rho0(&self) -> f64 {
        self.rho0
    }
}

/// The tabulated profiles: logarithms of (ρ/ρ₂, v/v₂, p/p₂) and their
/// derivatives at nodes in s = ln ξ, ascending, the last at the shock.
#[derive(Debug)]
struct Profile {
    s: Vec<f64>,
    value: Vec<[f64; 3]>,
    slope: Vec<[f64; 3]>,
    /// What lies inside the innermost node.
    core: Core,
    /// ∫₀¹ ½ G U² ξ^(j−1) dξ and ∫₀¹ P/(γ−1) ξ^(j−1) dξ in the reduced
    /// variables, tails included.
    kinetic: f64,
    thermal: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Core {
    /// The local power laws of the innermost node continue to ξ = 0.
    PowerLaw,
    /// Vacuum inside the innermost node, the edge of the gas.
    Vacuum,
}

impl Profile {
    fn energy_integral(&self) -> f64 {
        self.kinetic + self.thermal
    }

    /// (ρ/ρ₂, v/v₂, p/p₂) at 0 ≤ ξ ≤ 1.
    fn at(&self, xi: f64) -> (f64, f64, f64) {
        if xi.is_nan() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        let s = xi.ln();
        let n = self.s.len();
        let logs = if s >= self.s[n - 1] {
            self.value[n - 1]
        } else if s <= self.s[0] {
            if self.core == Core::Vacuum {
                return (0.0, 0.0, 0.0);
            }
            let d = s - self.s[0];
            let (v, m) = (self.value[0], self.slope[0]);
            if d == f64::NEG_INFINITY {
                // ξ = 0: a positive power vanishes; the central pressure's
                // slope is zero up to rounding.
                return std::array::from_fn::<f64, 3, _>(|k| {
                    if m[k] > 1e-12 {
                        0.0
                    } else {
                        v[k].exp()
                    }
                })
                .into();
            }
            [v[0] + m[0] * d, v[1] + m[1] * d, v[2] + m[2] * d]
        } else {
            // s[i] <= s < s[i + 1]
            let i = self.s.partition_point(|&node| node <= s) - 1;
            let h = self.s[i + 1] - self.s[i];
            let u = (s - self.s[i]) / h;
            let u2 = u * u;
            let u3 = u2 * u;
            let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
            let h10 = (u3 - 2.0 * u2 + u) * h;
            let h01 = -2.0 * u3 + 3.0 * u2;
            let h11 = (u3 - u2) * h;
            let (a, b) = (self.value[i], self.value[i + 1]);
            let (ma, mb) = (self.slope[i], self.slope[i + 1]);
            std::array::from_fn(|k| h00 * a[k] + h10 * ma[k] + h01 * b[k] + h11 * mb[k])
        };
        (logs[0].exp(), logs[1].exp(), logs[2].exp())
    }
}

/// Stop once the energy still inside is below this fraction of the total.
const TAIL_FRACTION: f64 = 1e-15;
/// Always tabulate at least down to this ln ξ before stopping.
const S_TABLE: f64 = -3.0;
/// Below this ln ξ the remaining core is physically irrelevant (ξ^j ≈ 1e-300).
const S_FLOOR: f64 = -690.0;
/// −ln(1 − V) at which the vacuum edge is taken as reached: the gas left
/// out is a sliver ~1e-10 wide in ξ, and ln ξ still resolves the distance
/// to the edge to ~1e-6.
const Q_END: f64 = 23.0;
const MAX_STEPS: usize = 200_000;

/// Largest step in ln ξ at position s: nodes are dense near the shock.
fn max_step(s: f64) -> f64 {
    if s > -1.0 {
        0.002
    } else if s > -5.0 {
        0.01
    } else {
        0.1
    }
}

/// The reduced similarity equations for one γ and j.
struct Similarity {
    gamma: f64,
    j: f64,
}

/// Everything at one point of the solution, derivatives with respect to s.
struct Local {
    ln_g: f64,
    ln_u: f64,
    ln_p: f64,
    d_ln_g: f64,
    d_ln_u: f64,
    d_ln_p: f64,
    /// d ln x / ds.
    phi: f64,
    /// dV/ds.
    dv: f64,
    /// (½ G U² + P/(γ−1)) ξ^j, split into its kinetic and thermal parts.
    kinetic: f64,
    thermal: f64,
}

impl Similarity {
    fn new(gamma: f64, j: usize) -> Self {
        Self { gamma, j: j as f64 }
    }

    /// The solution at s = ln ξ given x = γV − 1 (and its logarithm, as x
    /// may underflow at the centre), w = 1 − V, V and ln G; x and w are
    /// passed separately so that neither loses precision when it is small.
    fn local(&self, s: f64, ln_x: f64, w: f64, v: f64, ln_g: f64) -> Local {
        let x = ln_x.exp();
        let (gamma, j) = (self.gamma, self.j);
        let gm1 = gamma - 1.0;
        // (V−1)² / Z − 1 < 0: the flow behind the shock is subsonic relative
        // to the self-similar frame.
        let den = 2.0 * x * w / (gamma * gm1 * v * v) - 1.0;
        let phi = (j - 2.0 * (0.5 * j + 1.0 - v) / (gm1 * v)) / den;
        let dv = x * phi / gamma;
        let d_ln_g = (j * v + dv) / w;
        let ln_u = s + v.ln();
        let d_ln_u = 1.0 + dv / v;
        // P = Z G ξ² / γ with Sedov's energy integral for Z.
        let ln_p = ln_g + 2.0 * s + (0.5 * gm1 * w * v * v).ln() - ln_x;
        let d_ln_p = d_ln_g + 2.0 - dv / w + 2.0 * dv / v - phi;
        let volume = j * s;
        Local {
            ln_g,
            ln_u,
            ln_p,
            d_ln_g,
            d_ln_u,
            d_ln_p,
            phi,
            dv,
            kinetic: 0.5 * (ln_g + 2.0 * ln_u + volume).exp(),
            thermal: (ln_p + volume).exp() / gm1,
        }
    }

    fn solve(&self) -> Result<Profile, SedovError> {
        self.solve_with(1.0)
    }

    /// Integrates with the node spacing caps of [`max_step`] scaled by
    /// `refine`.
    fn solve_with(&self, refine: f64) -> Result<Profile, SedovError> {
        let shock = ShockState::of(self.gamma);
        let mut nodes = Nodes::default();
        let mut steps = 0;
        let out = self.shock_branch(&shock, refine, &mut nodes, &mut steps)?;
        let (core, kinetic, thermal) =
            if -out.tau >= S_FLOOR && (shock.gm1 - out.y[0].exp()) / self.gamma < 0.5 * shock.w2 {
                let (kinetic, thermal) =
                    self.vacuum_branch(&shock, refine, &mut nodes, &mut steps, &out)?;
                (Core::Vacuum, kinetic, thermal)
            } else {
                (
                    Core::PowerLaw,
                    out.y[2] + out.tail[0],
                    out.y[3] + out.tail[1],
                )
            };
        let fail = |reason| SedovError::Integration {
            gamma: self.gamma,
            reason,
        };
        if !(kinetic.is_finite() && thermal.is_finite() && kinetic + thermal > 0.0) {
            return Err(fail("the energy integral is not finite"));
        }
        let Nodes {
            mut s,
            mut value,
            mut slope,
        } = nodes;
        s.reverse();
        value.reverse();
        slope.reverse();
        // The shock node is the normalisation itself.
        if let Some(last) = value.last_mut() {
            *last = [0.0; 3];
        }
        if s.windows(2).any(|p| !(p[0] < p[1])) {
            return Err(fail("the tabulation nodes are not monotone in radius"));
        }
        Ok(Profile {
            s,
            value,
            slope,
            core,
            kinetic,
            thermal,
        })
    }

    /// Branch 1, inward from the shock: independent variable τ = −s,
    /// unknowns (ln x, ln G, E_kin, E_th), until the energy left inside is
    /// a small tail of the local power laws, or V heads for 1 (a vacuum
    /// core), or s reaches its floor.
    fn shock_branch(
        &self,
        shock: &ShockState,
        refine: f64,
        nodes: &mut Nodes,
        steps: &mut usize,
    ) -> Result<BranchEnd, SedovError> {
        let gamma = self.gamma;
        let fail = |reason| SedovError::Integration { gamma, reason };
        let (gm1, v2, x2, w2, ln_g2) = (shock.gm1, shock.v2, shock.x2, shock.w2, shock.ln_g2);
        let from_x = |x: f64| ((1.0 + x) / gamma, (gm1 - x) / gamma);
        let rhs_s = |tau: f64, y: &[f64; 4]| -> [f64; 4] {
            let s = -tau;
            let x = y[0].exp();
            let (v, w) = from_x(x);
            if !(w > 0.0) {
                return [f64::NAN; 4];
            }
            let l = self.local(s, y[0], w, v, y[1]);
            [-l.phi, -l.d_ln_g, l.kinetic, l.thermal]
        };
        let mut tau = 0.0;
        let mut y = [x2.ln(), ln_g2, 0.0, 0.0];
        let mut k1 = rhs_s(tau, &y);
        let mut h: f64 = 1e-4;
        nodes.record(shock, 0.0, &self.local(0.0, x2.ln(), w2, v2, ln_g2));
        let mut tail = [0.0, 0.0];
        loop {
            *steps += 1;
            if *steps > MAX_STEPS {
                return Err(fail("too many steps"));
            }
            h = h.min(refine * max_step(-tau));
            let (y_new, k7, err) = dormand_prince(&rhs_s, tau, &y, &k1, h);
            let (v_new, w_new) = from_x(y_new[0].exp());
            if !(err <= 1.0) || !(w_new > 0.25 * w2) {
                if h < 1e-300 {
                    return Err(fail("step size underflow"));
                }
                h *= step_factor_after_rejection(err);
                continue;
            }
            tau += h;
            y = y_new;
            k1 = k7;
            h *= step_factor_after_acceptance(err);
            let s = -tau;
            let l = self.local(s, y[0], w_new, v_new, y[1]);
            nodes.record(shock, s, &l);
            if w_new < 0.5 * w2 {
                // V is heading for 1: a vacuum core (spherical, γ > 7).
                break;
            }
            // The energy left inside, from the local power laws.
            let kin_rate = l.d_ln_g + 2.0 * l.d_ln_u + self.j;
            let th_rate = l.d_ln_p + self.j;
            if s < S_TABLE && kin_rate > 0.5 && th_rate > 0.5 {
                let rest = [l.kinetic / kin_rate, l.thermal / th_rate];
                if rest[0] + rest[1] < TAIL_FRACTION * (y[2] + y[3]) {
                    tail = rest;
                    break;
                }
            }
            if s < S_FLOOR {
                break;
            }
        }
        Ok(BranchEnd { tau, y, tail })
    }

    /// Branch 2, to the vacuum edge: τ = q = −ln(1 − V), unknowns (s, ln G,
    /// E_kin, E_th), from where branch 1 ended; the energies inside.
    fn vacuum_branch(
        &self,
        shock: &ShockState,
        refine: f64,
        nodes: &mut Nodes,
        steps: &mut usize,
        from: &BranchEnd,
    ) -> Result<(f64, f64), SedovError> {
        let gamma = self.gamma;
        let fail = |reason| SedovError::Integration { gamma, reason };
        let gm1 = shock.gm1;
        let from_q = |q: f64| {
            let w = (-q).exp();
            (1.0 - w, w, gm1 - gamma * w)
        };
        let rhs_q = |q: f64, z: &[f64; 4]| -> [f64; 4] {
            let (v, w, x) = from_q(q);
            let l = self.local(z[0], x.ln(), w, v, z[1]);
            // ds/dq = w / (dV/ds) < 0.
            let ds = w / l.dv;
            [ds, l.d_ln_g * ds, -l.kinetic * ds, -l.thermal * ds]
        };
        let (tau, y) = (from.tau, from.y);
        let w_start = (gm1 - y[0].exp()) / gamma;
        let mut q = -w_start.ln();
        let mut z = [-tau, y[1], y[2], y[3]];
        let mut k1 = rhs_q(q, &z);
        let mut h: f64 = 1e-3;
        loop {
            *steps += 1;
            if *steps > MAX_STEPS {
                return Err(fail("too many steps near the vacuum edge"));
            }
            // Keep the nodes as dense in s as in the first branch.
            let ds_dq = k1[0].abs().max(f64::MIN_POSITIVE);
            h = h
                .min(0.05 * refine)
                .min(refine * max_step(z[0]) / ds_dq)
                .min(Q_END - q);
            let (z_new, k7, err) = dormand_prince(&rhs_q, q, &z, &k1, h);
            if !(err <= 1.0) {
                if h < 1e-300 {
                    return Err(fail("step size underflow near the vacuum edge"));
                }
                h *= step_factor_after_rejection(err);
                continue;
            }
            q += h;
            z = z_new;
            k1 = k7;
            h *= step_factor_after_acceptance(err);
            let (v, w, x) = from_q(q);
            nodes.record(shock, z[0], &self.local(z[0], x.ln(), w, v, z[1]));
            if q >= Q_END * (1.0 - 1e-12) {
                break;
            }
        }
        Ok((z[2], z[3]))
    }
}

/// The strong-shock state at ξ = 1 in the reduced variables, and the
/// logarithms of the physical state there that the tabulation is
/// normalised by.
struct ShockState {
    gm1: f64,
    v2: f64,
    x2: f64,
    w2: f64,
    ln_g2: f64,
    reference: [f64; 3],
}

impl ShockState {
    fn of(gamma: f64) -> Self {
        let gp1 = gamma + 1.0;
        let gm1 = gamma - 1.0;
        let v2 = 2.0 / gp1;
        let ln_g2 = (gp1 / gm1).ln();
        Self {
            gm1,
            v2,
            x2: gm1 / gp1,
            w2: gm1 / gp1,
            ln_g2,
            reference: [ln_g2, v2.ln(), (2.0 / gp1).ln()],
        }
    }
}

/// Where branch 1 ended: its τ, its unknowns, and the energy tail inside.
struct BranchEnd {
    tau: f64,
    y: [f64; 4],
    tail: [f64; 2],
}

#[derive(Default)]
struct Nodes {
    s: Vec<f64>,
    value: Vec<[f64; 3]>,
    slope: Vec<[f64; 3]>,
}

impl Nodes {
    /// The state `l` at s, normalised by the shock's.
    fn record(&mut self, shock: &ShockState, s: f64, l: &Local) {
        let reference = shock.reference;
        self.s.push(s);
        self.value.push([
            l.ln_g - reference[0],
            l.ln_u - reference[1],
            l.ln_p - reference[2],
        ]);
        self.slope.push([l.d_ln_g, l.d_ln_u, l.d_ln_p]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solution(gamma: f64, geometry: Geometry) -> SedovSolution {
        SedovSolution::new(gamma, geometry, 1.0, 1.0).unwrap()
    }

    /// Kamm & Timmes (2007), Table 4, γ = 1.4: J₁ and J₂ with
    /// J₁ = δ² ∫ G U² ξ^(j−1) dξ and J₂ = δ² ∫ P ξ^(j−1) dξ in our variables.
    #[test]
    fn energy_integrals_match_kamm_timmes_table_4() {
        let cases = [
            (Geometry::Planar, 0.197928, 0.175834),
            (Geometry::Cylindrical, 6.54053e-2, 4.95650e-2),
            (Geometry::Spherical, 2.96269e-2, 2.11647e-2),
        ];
        for (geometry, j1, j2) in cases {
            let sol = solution(1.4, geometry);
            let delta = 2.0 / (geometry.exponent() as f64 + 2.0);
            let ours_j1 = 2.0 * delta * delta * sol.profile.kinetic;
            let ours_j2 = 0.4 * delta * delta * sol.profile.thermal;
            eprintln!("{geometry:?}: J1 {ours_j1:.7e} vs {j1:e}, J2 {ours_j2:.7e} vs {j2:e}");
            assert!(
                (ours_j1 / j1 - 1.0).abs() < 5e-6,
                "{geometry:?} J1 {ours_j1}"
            );
            assert!(
                (ours_j2 / j2 - 1.0).abs() < 5e-4,
                "{geometry:?} J2 {ours_j2}"
            );
        }
    }

    /// The tabulated profile stays on Sedov's energy integral and satisfies
    /// the pressure equation of the full (unreduced) system, which the
    /// reduced integration never uses.
    #[test]
    fn table_satisfies_the_full_system() {
        for &gamma in &[1.1, 1.4, 5.0 / 3.0, 2.0, 3.0, 7.0, 8.0] {
            for geometry in [Geometry::Planar, Geometry::Cylindrical, Geometry::Spherical] {
                let sol = solution(gamma, geometry);
                let j = geometry.exponent() as f64;
                let p = &sol.profile;
                let (g2, u2, p2) = (
                    (gamma + 1.0) / (gamma - 1.0),
                    2.0 / (gamma + 1.0),
                    u2p(gamma),
                );
                for i in (0..p.s.len()).step_by(7) {
                    let s = p.s[i];
                    let [lg, lu, lp] = p.value[i];
                    let [dg, du, dp] = p.slope[i];
                    let (gg, uu, pp) = (g2 * lg.exp(), u2 * lu.exp(), p2 * lp.exp());
                    // Near the centre dlnP/ds ~ ξ^(2+j/(γ−1)) is resolved
                    // only absolutely.
                    if !(gg > 1e-200) || dp.abs() < 1e-6 {
                        continue;
                    }
                    let xi = s.exp();
                    let v = uu / xi;
                    // 1 − V comes out of the table only to ~1e-16 absolute
                    if 1.0 - v < 1e-6 {
                        continue;
                    }
                    // Entropy equation: (U − ξ)(P'/P − γ G'/G) = j, with
                    // ξ d/dξ = d/ds.
                    let lhs = (v - 1.0) * (dp - gamma * dg);
                    let scale = (1.0 - v) * (dp.abs() + gamma * dg.abs());
                    assert!(
                        (lhs - j).abs() < 1e-9 * scale,
                        "γ={gamma} {geometry:?} ξ={xi}: entropy {lhs}"
                    );
                    // Momentum: (U−ξ)U' + P'/G = jU/2.
                    let u_prime = uu * du / xi;
                    let p_prime = pp * dp / xi;
                    let mom = (uu - xi) * u_prime + p_prime / gg - 0.5 * j * uu;
                    let scale =
                        ((uu - xi) * u_prime).abs() + (p_prime / gg).abs() + (0.5 * j * uu).abs();
                    assert!(
                        mom.abs() < 1e-8 * scale.max(1e-300),
                        "γ={gamma} {geometry:?} ξ={xi}: momentum residual {mom} of {scale}"
                    );
                }
            }
        }
    }

    fn u2p(gamma: f64) -> f64 {
        2.0 / (gamma + 1.0)
    }

    /// The interpolant of the default table at the nodes of a table built
    /// with four times denser nodes, which are fresh integration values.
    #[test]
    fn interpolation_between_nodes_is_accurate() {
        for &(gamma, geometry) in &[
            (1.4, Geometry::Spherical),
            (1.4, Geometry::Planar),
            (1.1, Geometry::Spherical),
            (5.0 / 3.0, Geometry::Cylindrical),
            (3.0, Geometry::Planar),
            (7.0, Geometry::Spherical),
            (8.0, Geometry::Spherical),
        ] {
            let sim = Similarity::new(gamma, geometry.exponent());
            let coarse = sim.solve().unwrap();
            let fine = sim.solve_with(0.25).unwrap();
            let mut worst = 0.0_f64;
            for (s, value) in fine.s.iter().zip(&fine.value) {
                // The vacuum edge itself is only located to ~1e-10 in ln ξ,
                // and ρ ∝ (ξ − ξᵥ)^(2/(γ−2)) there.
                if *s < coarse.s[0] + 1e-4 {
                    continue;
                }
                let (a, b, c) = coarse.at(s.exp());
                for (got, want) in [a, b, c].iter().zip(value) {
                    let want = want.exp();
                    if want > 1e-30 {
                        let e = (got / want - 1.0).abs();
                        worst = worst.max(e);
                    }
                }
            }
            eprintln!(
                "γ={gamma} {geometry:?}: {} nodes, worst relative {worst:e}",
                coarse.s.len()
            );
            // the vacuum edge position is uncertain by ~1e-10
            let bound = if gamma > 7.0 { 1e-6 } else { 1e-8 };
            assert!(worst < bound, "γ={gamma} {geometry:?}: {worst}");
        }
    }

    #[test]
    fn vacuum_core_for_spherical_gamma_above_7() {
        let sol = solution(8.0, Geometry::Spherical);
        assert_eq!(sol.profile.core, Core::Vacuum);
        let edge = sol.profile.s[0].exp();
        assert!(edge > 0.0 && edge < 1.0, "edge {edge}");
        assert_eq!(sol.profile(0.5 * edge), (0.0, 0.0, 0.0));
        let sol = solution(7.0, Geometry::Spherical);
        assert_eq!(sol.profile.core, Core::PowerLaw);
    }
}
