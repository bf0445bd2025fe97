//! The exact Riemann problem between two materials, each an ideal gas or
//! JWL detonation products (Toro, "Riemann Solvers and Numerical Methods
//! for Fluid Dynamics", 3rd ed., §4.2 and §4.7 on the general EOS; Menikoff
//! and Plohr, Rev. Mod. Phys. 61 (1989) 75–130, for the wave curves).
//!
//! Each side's wave curve f_K(p), the velocity change across the wave that
//! takes it to pressure p, is
//! - a shock for p > p_K: the Hugoniot e − e_K = ½ (p + p_K)(τ_K − τ)
//!   solved for τ = 1/ρ, then f_K = √((p − p_K)(τ_K − τ)) (Rankine–Hugoniot);
//! - a rarefaction for p < p_K: f_K = −∫_ρ^{ρ_K} c/ρ' dρ' along the
//!   isentrope through the side's state (de/dρ = p/ρ²), ρ where it reaches p.
//!
//! The star pressure is the root of f_L(p) + f_R(p) + (u_R − u_L), which
//! increases with p, bracketed and bisected. Two sides of one ideal gas (one
//! γ) are left to the closed-form solver of `riemann`, whose numbers the Sod
//! study is gated against.

use super::cj::{Isentrope, GAUSS_NODES, GAUSS_WEIGHTS};
use super::riemann::{Primitive, RiemannError, RiemannProblem, Side, StarRegion};
use crate::materials::{IdealGas, Jwl};

/// An equation of state of one side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fluid {
    IdealGas(IdealGas),
    Jwl(Jwl),
}

impl Fluid {
    pub fn pressure(&self, rho: f64, e: f64) -> f64 {
        match self {
            Fluid::IdealGas(gas) => (gas.gamma - 1.0) * rho * e,
            Fluid::Jwl(jwl) => jwl.pressure(rho, e),
        }
    }

    pub fn energy(&self, rho: f64, p: f64) -> f64 {
        match self {
            Fluid::IdealGas(gas) => gas.energy_for_pressure(rho, p),
            Fluid::Jwl(jwl) => jwl.energy_for_pressure(rho, p),
        }
    }

    pub fn sound_speed_squared(&self, rho: f64, e: f64) -> f64 {
        match self {
            Fluid::IdealGas(gas) => gas.gamma * self.pressure(rho, e) / rho,
            Fluid::Jwl(jwl) => jwl.sound_speed_squared(rho, e),
        }
    }

    /// Parses `ideal:GAMMA` or `jwl:tnt` (the TNT products of the paper's Table 1).
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.split_once(':') {
            Some(("ideal", gamma)) => gamma
                .trim()
                .parse()
                .map(|gamma| Fluid::IdealGas(IdealGas { gamma, cv: None }))
                .map_err(|e| format!("`{gamma}`: {e}")),
            Some(("jwl", "tnt")) => Ok(Fluid::Jwl(Jwl::TNT)),
            _ => Err(format!(
                "`{text}`: expected ideal:GAMMA (e.g. ideal:1.4) or jwl:tnt"
            )),
        }
    }
}

/// The isentrope through a state, in closed form for both fluids.
#[derive(Clone, Copy, Debug)]
enum Adiabat {
    /// e = e_K (ρ/ρ_K)^(γ − 1).
    Ideal {
        gamma: f64,
        rho: f64,
        e: f64,
    },
    Jwl(Isentrope),
}

impl Adiabat {
    fn through(fluid: &Fluid, rho: f64, e: f64) -> Self {
        match fluid {
            Fluid::IdealGas(gas) => Adiabat::Ideal {
                gamma: gas.gamma,
                rho,
                e,
            },
            Fluid::Jwl(jwl) => Adiabat::Jwl(Isentrope::through(jwl, rho, e)),
        }
    }

    /// (p, c) at density `rho`.
    fn state(&self, rho: f64) -> (f64, f64) {
        let (p, c2) = match *self {
            Adiabat::Ideal { gamma, rho: r, e } => {
                let p = (gamma - 1.0) * rho * e * (rho / r).powf(gamma - 1.0);
                (p, gamma * p / rho)
            }
            Adiabat::Jwl(isentrope) => {
                let (_, p, c2) = isentrope.state(rho);
                (p, c2)
            }
        };
        (p, c2.max(0.0).sqrt())
    }

    /// A density below which the isentrope is a polytrope p ∝ ρ^(1 + g),
    /// and that g: an ideal gas's everywhere; JWL products' once V = ρ₀/ρ
    /// exceeds 1000, where e^(−R V) has vanished and only ωρe is left.
    fn polytropic_below(&self) -> (f64, f64) {
        match *self {
            Adiabat::Ideal { gamma, rho, .. } => (rho, gamma - 1.0),
            Adiabat::Jwl(isentrope) => (1e-3 * isentrope.jwl.rho0, isentrope.jwl.omega),
        }
    }
}

/// ∫ c/ρ dρ over [lo, hi] on an isentrope, as ∫ c d(ln ρ) by five-point
/// Gauss–Legendre on panels at most 1/8 wide in ln ρ (c is smooth in ln ρ).
fn fan_integral(adiabat: &Adiabat, lo: f64, hi: f64) -> f64 {
    let (a, b) = (lo.ln(), hi.ln());
    let panels = ((8.0 * (b - a)).ceil() as usize).clamp(1, 4096);
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let mid = a + (k as f64 + 0.5) * h;
        for (node, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            sum += weight * adiabat.state((mid + 0.5 * h * node).exp()).1;
        }
    }
    0.5 * h * sum
}

/// Bisection for the root of a decreasing `f` on [lo, hi], f(lo) ≥ 0 ≥
/// f(hi), halving in ln x (every unknown here is positive and may span
/// decades) to round-off.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if !(mid > lo && mid < hi) {
            break;
        }
        if f(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// One side: its fluid, state and isentrope.
#[derive(Clone, Copy, Debug)]
struct Flank {
    fluid: Fluid,
    state: Primitive,
    e: f64,
    c: f64,
    adiabat: Adiabat,
}

impl Flank {
    fn new(fluid: Fluid, state: Primitive, side: Side) -> Result<Self, RiemannError> {
        super::riemann::validate(&state, side)?;
        let e = fluid.energy(state.rho, state.p);
        let c2 = fluid.sound_speed_squared(state.rho, e);
        if !(c2 >= 0.0 && c2.is_finite()) {
            return Err(RiemannError::InvalidSoundSpeed { side, c2 });
        }
        Ok(Self {
            fluid,
            state,
            e,
            c: c2.sqrt(),
            adiabat: Adiabat::through(&fluid, state.rho, e),
        })
    }

    /// The speed the gas gains expanding to p = 0 (vacuum): ∫₀^{ρ_K} c/ρ dρ,
    /// with the polytropic tail 2c/g in closed form.
    fn escape_speed(&self) -> f64 {
        let (below, g) = self.adiabat.polytropic_below();
        let tail = below.min(self.state.rho);
        fan_integral(&self.adiabat, tail, self.state.rho) + 2.0 * self.adiabat.state(tail).1 / g
    }

    /// The density behind a shock to p > p_K: the root of
    /// H(ρ) = e(ρ, p) − e_K − ½ (p + p_K)(τ_K − τ), positive at ρ_K and
    /// falling with compression.
    fn shocked_density(&self, p: f64) -> f64 {
        let s = self.state;
        let hugoniot = |rho: f64| {
            self.fluid.energy(rho, p) - self.e - 0.5 * (p + s.p) * (1.0 / s.rho - 1.0 / rho)
        };
        let mut hi = 2.0 * s.rho;
        while hugoniot(hi) > 0.0 && hi < 1e6 * s.rho {
            hi *= 2.0;
        }
        bisect(s.rho, hi, hugoniot)
    }

    /// The density where the isentrope reaches p < p_K.
    fn rarefied_density(&self, p: f64) -> f64 {
        let mut lo = 0.5 * self.state.rho;
        while self.adiabat.state(lo).0 > p && lo > 1e-300 {
            lo *= 0.5;
        }
        bisect(lo, self.state.rho, |rho| p - self.adiabat.state(rho).0)
    }

    /// The density on this side of the contact at star pressure p.
    fn star_density(&self, p: f64) -> f64 {
        if p > self.state.p {
            self.shocked_density(p)
        } else if p < self.state.p {
            self.rarefied_density(p)
        } else {
            self.state.rho
        }
    }

    /// Toro's f_K(p).
    fn wave_curve(&self, p: f64) -> f64 {
        let s = self.state;
        if p > s.p {
            ((p - s.p) * (1.0 / s.rho - 1.0 / self.shocked_density(p))).sqrt()
        } else if p == 0.0 {
            -self.escape_speed()
        } else {
            -fan_integral(&self.adiabat, self.rarefied_density(p), s.rho)
        }
    }

    /// The side seen in a mirror (x → −x): a right side as a left one.
    fn mirrored(&self) -> Self {
        let mut flank = *self;
        flank.state.v = -flank.state.v;
        flank
    }

    /// The solution at ξ = (x − x0)/t left of the contact, this side being
    /// the left one and (p*, u*, ρ*) its star state.
    fn sample_left(&self, star: &Primitive, xi: f64) -> Primitive {
        let s = self.state;
        if star.p > s.p {
            // mass flux through the shock, ρ_K (u_K − S) = √((p* − p_K)/(τ_K − τ*))
            let m = ((star.p - s.p) / (1.0 / s.rho - 1.0 / star.rho)).sqrt();
            return if xi <= s.v - m / s.rho { s } else { *star };
        }
        let tail = star.v - self.adiabat.state(star.rho).1;
        if xi <= s.v - self.c || star.p == s.p {
            return s;
        }
        if xi >= tail {
            return *star;
        }
        // Inside the fan u − c = ξ, with u + ∫ c/ρ dρ that of the undisturbed
        // side (the Riemann invariant of a left-facing simple wave); u − c
        // falls as ρ rises.
        let velocity = |rho: f64| s.v + fan_integral(&self.adiabat, rho, s.rho);
        let rho = bisect(star.rho, s.rho, |rho| {
            velocity(rho) - self.adiabat.state(rho).1 - xi
        });
        Primitive {
            rho,
            v: velocity(rho),
            p: self.adiabat.state(rho).0,
        }
    }
}

/// A Riemann problem between two fluids, with its star region solved up front.
#[derive(Clone, Debug)]
pub struct EosRiemannProblem {
    pub left: Primitive,
    pub right: Primitive,
    /// Position of the initial discontinuity.
    pub x0: f64,
    solver: Solver,
}

#[derive(Clone, Debug)]
enum Solver {
    /// One ideal gas on both sides: the closed form.
    OneGas(RiemannProblem),
    /// The two sides boxed: a side is four times the closed form's size.
    TwoFluids {
        left: Box<Flank>,
        right: Box<Flank>,
        star: StarRegion,
    },
}

impl EosRiemannProblem {
    pub fn new(
        left: (Fluid, Primitive),
        right: (Fluid, Primitive),
        x0: f64,
    ) -> Result<Self, RiemannError> {
        let solver = match (left.0, right.0) {
            (Fluid::IdealGas(a), Fluid::IdealGas(b)) if a.gamma == b.gamma => {
                Solver::OneGas(RiemannProblem::new(left.1, right.1, a.gamma, x0)?)
            }
            _ => {
                for fluid in [left.0, right.0] {
                    if let Fluid::IdealGas(gas) = fluid {
                        if !(gas.gamma > 1.0 && gas.gamma.is_finite()) {
                            return Err(RiemannError::InvalidGamma { value: gas.gamma });
                        }
                    }
                }
                if !x0.is_finite() {
                    return Err(RiemannError::InvalidPosition { value: x0 });
                }
                let flank_left = Flank::new(left.0, left.1, Side::Left)?;
                let flank_right = Flank::new(right.0, right.1, Side::Right)?;
                let star = solve_star(&flank_left, &flank_right)?;
                Solver::TwoFluids {
                    left: Box::new(flank_left),
                    right: Box::new(flank_right),
                    star,
                }
            }
        };
        Ok(Self {
            left: left.1,
            right: right.1,
            x0,
            solver,
        })
    }

    pub fn star(&self) -> StarRegion {
        match &self.solver {
            Solver::OneGas(problem) => problem.star(),
            Solver::TwoFluids { star, .. } => *star,
        }
    }

    /// The exact solution at position `x` and time `t` (as
    /// [`RiemannProblem::sample`]: the initial state at t = 0, points on a
    /// wave belong to the state on its left).
    ///
    /// # Panics
    /// If `t` is negative or NaN.
    pub fn sample(&self, x: f64, t: f64) -> Primitive {
        let (left, right, star) = match &self.solver {
            Solver::OneGas(problem) => return problem.sample(x, t),
            Solver::TwoFluids { left, right, star } => (left, right, star),
        };
        assert!(t >= 0.0, "sample time must be non-negative, got {t}");
        if t == 0.0 {
            return if x <= self.x0 { self.left } else { self.right };
        }
        let xi = (x - self.x0) / t;
        if xi <= star.v {
            let inner = Primitive {
                rho: star.rho_left,
                v: star.v,
                p: star.p,
            };
            left.sample_left(&inner, xi)
        } else {
            let inner = Primitive {
                rho: star.rho_right,
                v: -star.v,
                p: star.p,
            };
            let w = right.mirrored().sample_left(&inner, -xi);
            Primitive { v: -w.v, ..w }
        }
    }
}

fn solve_star(left: &Flank, right: &Flank) -> Result<StarRegion, RiemannError> {
    let du = right.state.v - left.state.v;
    let pressure_function = |p: f64| left.wave_curve(p) + right.wave_curve(p) + du;
    // f(0) = du − the escape speeds: at or above zero the rarefactions
    // cannot meet above p = 0 (except for cold gas at rest: no waves).
    let critical = left.escape_speed() + right.escape_speed();
    let cold_at_rest = du == 0.0 && left.state.p == 0.0 && right.state.p == 0.0;
    let p = if cold_at_rest {
        0.0
    } else if du >= critical {
        return Err(RiemannError::Vacuum { du, critical });
    } else {
        let (l, r) = (left.state, right.state);
        let mut hi = l.p.max(r.p).max(0.5 * (l.rho + r.rho) * du * du);
        while pressure_function(hi) < 0.0 {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if !(mid > lo && mid < hi) {
                break;
            }
            if pressure_function(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    Ok(StarRegion {
        p,
        v: 0.5 * (left.state.v + right.state.v) + 0.5 * (right.wave_curve(p) - left.wave_curve(p)),
        rho_left: left.star_density(p),
        rho_right: right.star_density(p),
    })
}
