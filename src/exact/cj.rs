//! The Taylor wave behind a planar Chapman–Jouguet front of a JWL explosive
//! started at a wall (or symmetry plane); the CJ state itself is the
//! material's (`materials::detonation`).
//!
//! **Taylor wave.** Behind the front the products expand along the CJ
//! isentrope in a centred simple wave of the C+ family: the C+
//! characteristics are straight, `x/t = u + c`, and the C− invariant
//! `u − ∫ c/ρ dρ` is uniform, so `du = (c/ρ) dρ` and u falls with ρ from
//! u_CJ to 0, where the wave meets the products at rest against the wall.
//! Every isentrope of the JWL form is known in closed form,
//! `ρ₀ e_s(V) = (A/R₁) e^(−R₁V) + (B/R₂) e^(−R₂V) + K V^(−ω)` (V = ρ₀/ρ), which
//! satisfies `de = (p/ρ²) dρ` exactly; K is fixed by the CJ state. Only
//! `u(ρ)` needs quadrature: five-point Gauss–Legendre on a fine uniform grid
//! in ρ, with cubic Hermite interpolation between nodes (du/dρ = c/ρ is
//! known at each). A state at `ξ = x/t` is the root of `u(ρ) + c(ρ) = ξ` in
//! its grid interval.

pub use crate::materials::detonation::{chapman_jouguet, CjError, CjState};
use crate::materials::jwl::Jwl;

/// Grid intervals per ρ_CJ in the tabulated isentrope.
const ISENTROPE_STEPS: usize = 4096;
/// How far past D, in units of round-off, x/t still counts as the front.
const FRONT_ULPS: f64 = 4.0;
/// The expansion (ρ/ρ_CJ) below which the wave is declared plateau-less.
const RHO_FLOOR: f64 = 1e-3;

/// Five-point Gauss–Legendre nodes and weights on [−1, 1].
pub(crate) const GAUSS_NODES: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
pub(crate) const GAUSS_WEIGHTS: [f64; 5] = [
    0.236_926_885_056_189_1,
    0.478_628_670_499_366_5,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
];

/// The isentrope of the JWL products through a given state, in closed form.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Isentrope {
    pub(crate) jwl: Jwl,
    /// K in ρ₀ e_s = (A/R₁) e^(−R₁V) + (B/R₂) e^(−R₂V) + K V^(−ω).
    k: f64,
}

impl Isentrope {
    fn exponential_part(jwl: &Jwl, v: f64) -> f64 {
        jwl.a / jwl.r1 * (-jwl.r1 * v).exp() + jwl.b / jwl.r2 * (-jwl.r2 * v).exp()
    }

    pub(crate) fn through(jwl: &Jwl, rho: f64, e: f64) -> Self {
        let v = jwl.rho0 / rho;
        let k = (jwl.rho0 * e - Self::exponential_part(jwl, v)) * v.powf(jwl.omega);
        Self { jwl: *jwl, k }
    }

    fn energy(&self, rho: f64) -> f64 {
        let v = self.jwl.rho0 / rho;
        (Self::exponential_part(&self.jwl, v) + self.k * v.powf(-self.jwl.omega)) / self.jwl.rho0
    }

    /// (e, p, c²) on the isentrope at density `rho`.
    pub(crate) fn state(&self, rho: f64) -> (f64, f64, f64) {
        let e = self.energy(rho);
        (
            e,
            self.jwl.pressure(rho, e),
            self.jwl.sound_speed_squared(rho, e),
        )
    }

    /// c at `rho`, if real.
    fn sound_speed(&self, rho: f64) -> Option<f64> {
        let c2 = self.state(rho).2;
        (c2 > 0.0 && c2.is_finite()).then(|| c2.sqrt())
    }

    /// ∫ c/ρ dρ over [lo, hi] by five-point Gauss–Legendre.
    fn riemann_increment(&self, lo: f64, hi: f64) -> Option<f64> {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let mut sum = 0.0;
        for (node, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            let rho = mid + half * node;
            sum += weight * self.sound_speed(rho)? / rho;
        }
        Some(sum * half)
    }
}

/// One tabulated point of the fan.
#[derive(Clone, Copy, Debug)]
struct Node {
    rho: f64,
    u: f64,
    c: f64,
    /// u + c, the x/t of its C+ characteristic.
    xi: f64,
}

impl Node {
    fn new(rho: f64, u: f64, c: f64) -> Self {
        Self {
            rho,
            u,
            c,
            xi: u + c,
        }
    }
}

/// The exact planar detonation started at x = 0, t = 0 against a wall or
/// symmetry plane: the CJ front at x = D t, the Taylor rarefaction behind it
/// and the products at rest for x ≤ c_plateau t.
#[derive(Clone, Debug)]
pub struct TaylorWave {
    cj: CjState,
    rho0: f64,
    isentrope: Isentrope,
    /// From the CJ state (first) down to the plateau (last, u = 0); ρ, u
    /// and u + c strictly decreasing.
    nodes: Vec<Node>,
    plateau_p: f64,
}

impl TaylorWave {
    pub fn new(jwl: &Jwl, e0: f64) -> Result<Self, CjError> {
        let cj = chapman_jouguet(jwl, e0)?;
        let isentrope = Isentrope::through(jwl, cj.rho, cj.e);
        let h = cj.rho / ISENTROPE_STEPS as f64;
        let mut nodes = vec![Node::new(cj.rho, cj.u, cj.c)];
        loop {
            let a = *nodes.last().expect("the CJ node is always there");
            let rho = a.rho - h;
            if rho < RHO_FLOOR * cj.rho {
                return Err(CjError::NoPlateau { rho });
            }
            let bad = || CjError::BadIsentrope { rho };
            let u = a.u - isentrope.riemann_increment(rho, a.rho).ok_or_else(bad)?;
            if u > 0.0 {
                let node = Node::new(rho, u, isentrope.sound_speed(rho).ok_or_else(bad)?);
                if !(node.xi < a.xi) {
                    return Err(bad());
                }
                nodes.push(node);
                continue;
            }
            // u crosses zero inside [rho, a.rho]: Newton on
            // u(r) = a.u − ∫_r^{a.rho} c/ρ, kept inside the bracket.
            let (mut lo, mut hi) = (rho, a.rho);
            let mut r = a.rho - a.u / (a.u - u) * h;
            for _ in 0..60 {
                let ur = a.u - isentrope.riemann_increment(r, a.rho).ok_or_else(bad)?;
                if ur < 0.0 {
                    lo = r;
                } else {
                    hi = r;
                }
                let c = isentrope.sound_speed(r).ok_or_else(bad)?;
                let mut next = r - ur * r / c;
                if !(next > lo && next < hi) {
                    next = 0.5 * (lo + hi);
                }
                let converged = (next - r).abs() <= 4.0 * f64::EPSILON * r;
                r = next;
                if converged || hi - lo <= 4.0 * f64::EPSILON * r {
                    break;
                }
            }
            let c = isentrope
                .sound_speed(r)
                .ok_or(CjError::BadIsentrope { rho: r })?;
            let node = Node::new(r, 0.0, c);
            // A plateau within round-off of the last node replaces it rather
            // than leave a degenerate interval.
            if nodes.len() > 1 && a.rho - r < 1e-6 * h {
                nodes.pop();
            } else if !(node.xi < a.xi) {
                return Err(CjError::BadIsentrope { rho: r });
            }
            nodes.push(node);
            break;
        }
        let plateau_rho = nodes.last().expect("just pushed").rho;
        let plateau_p = isentrope.state(plateau_rho).1;
        Ok(Self {
            cj,
            rho0: jwl.rho0,
            isentrope,
            nodes,
            plateau_p,
        })
    }

    pub fn cj(&self) -> CjState {
        self.cj
    }

    /// The products at rest behind the wave: (ρ, p) and the speed c of its
    /// edge (x = c t).
    pub fn plateau(&self) -> (f64, f64, f64) {
        let last = self.nodes.last().expect("the table ends at the plateau");
        (last.rho, self.plateau_p, last.c)
    }

    /// (ρ, u, p) at distance x ≥ 0 from the detonation plane at time t > 0:
    /// the plateau for x ≤ c_plateau t, the fan up to the front x = D t (the
    /// CJ state there), the unreacted explosive (ρ₀, 0, 0) ahead of it.
    ///
    /// Points on the front (to a few ulps of x/t) get the CJ state. Negative
    /// x is the mirror image across the symmetry plane (u changes
    /// sign). At t = 0 nothing has detonated yet: (ρ₀, 0, 0). A NaN x gives
    /// NaNs.
    ///
    /// # Panics
    /// If `t` is negative or NaN.
    pub fn state(&self, x: f64, t: f64) -> (f64, f64, f64) {
        assert!(t >= 0.0, "sample time must be non-negative, got {t}");
        let unreacted = (self.rho0, 0.0, 0.0);
        if t == 0.0 {
            return unreacted;
        }
        if x.is_nan() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        let sign = if x < 0.0 { -1.0 } else { 1.0 };
        let xi = x.abs() / t;
        let cj = self.cj;
        // x = D t is on the front even when x/t rounds an ulp above D.
        if xi > cj.detonation_speed * (1.0 + FRONT_ULPS * f64::EPSILON) {
            return unreacted;
        }
        // u_CJ + c_CJ equals D only to round-off; the front itself is CJ.
        if xi >= self.nodes[0].xi.min(cj.detonation_speed) {
            return (cj.rho, sign * cj.u, cj.p);
        }
        let last = *self.nodes.last().expect("the table ends at the plateau");
        if xi <= last.xi {
            return (last.rho, 0.0, self.plateau_p);
        }
        // xi descends along the table: nodes[i].xi ≥ xi > nodes[i + 1].xi.
        let i = self.nodes.partition_point(|node| node.xi >= xi) - 1;
        let (rho, u, p) = self.fan_state(i, xi);
        (rho, sign * u, p)
    }

    /// The fan state with u + c = ξ between nodes i and i + 1.
    fn fan_state(&self, i: usize, xi: f64) -> (f64, f64, f64) {
        let (a, b) = (self.nodes[i + 1], self.nodes[i]);
        let hermite = Hermite::new(&a, &b);
        let residual = |rho: f64| {
            let c = self.isentrope.state(rho).2.max(0.0).sqrt();
            hermite.value(rho) + c - xi
        };
        let (mut lo, mut hi) = (a.rho, b.rho);
        let (f_lo, f_hi) = (a.xi - xi, b.xi - xi);
        let mut slope = (f_hi - f_lo) / (hi - lo);
        let mut r = lo - f_lo / slope;
        let mut previous: Option<(f64, f64)> = None;
        for _ in 0..30 {
            let f = residual(r);
            if f == 0.0 {
                break;
            }
            if f < 0.0 {
                lo = r;
            } else {
                hi = r;
            }
            if let Some((r_prev, f_prev)) = previous {
                let secant = (f - f_prev) / (r - r_prev);
                if secant.is_finite() && secant > 0.0 {
                    slope = secant;
                }
            }
            previous = Some((r, f));
            let mut next = r - f / slope;
            if !(next >= lo && next <= hi) {
                next = 0.5 * (lo + hi);
            }
            let converged = (next - r).abs() <= 2.0 * f64::EPSILON * r;
            r = next;
            if converged {
                break;
            }
        }
        let (_, p, _) = self.isentrope.state(r);
        (r, hermite.value(r).max(0.0), p)
    }
}

/// The cubic Hermite interpolant of u(ρ) on one interval, with du/dρ = c/ρ.
struct Hermite {
    lo: f64,
    h: f64,
    u: [f64; 2],
    /// du/dρ · h at both ends.
    m: [f64; 2],
}

impl Hermite {
    fn new(a: &Node, b: &Node) -> Self {
        let h = b.rho - a.rho;
        Self {
            lo: a.rho,
            h,
            u: [a.u, b.u],
            m: [a.c / a.rho * h, b.c / b.rho * h],
        }
    }

    fn value(&self, rho: f64) -> f64 {
        let s = (rho - self.lo) / self.h;
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * self.u[0]
            + (s3 - 2.0 * s2 + s) * self.m[0]
            + (-2.0 * s3 + 3.0 * s2) * self.u[1]
            + (s3 - s2) * self.m[1]
    }
}

/// Plateau summary for printing.
pub fn plateau_summary(wave: &TaylorWave) -> serde_json::Value {
    let (rho, p, edge) = wave.plateau();
    serde_json::json!({
        "plateau_rho": rho,
        "plateau_p": p,
        "plateau_edge_speed": edge,
    })
}
