//! The steady ZND detonation of a polytropic gas with one-step heat
//! release: a shock at speed D into gas at rest (ρ₀, p₀), then the reaction
//! zone, λ from 0 at the shock (the von Neumann state) to 1 (the CJ state
//! when D = D_CJ), with the rate r = k (1 − λ)^ν exp(−E_a ρ / p).
//!
//! **States.** In the shock's frame the flow is steady: ρu = ρ₀D,
//! p + ρu² = p₀ + ρ₀D², and, with g = γ/(γ − 1), g p/ρ + u²/2 − λq =
//! g p₀/ρ₀ + D²/2. With τ = ρ₀/ρ, P₀ = p₀/(ρ₀D²) and Q = q/D² the energy
//! equation is the quadratic (g − ½) τ² − g (1 + P₀) τ + g P₀ + ½ + λQ = 0,
//! whose smaller root is the compressed branch behind the shock; D_CJ is
//! the speed at which its discriminant vanishes at λ = 1.
//!
//! **Positions.** A particle crosses the zone at w = Dτ relative to the
//! shock, so the distance behind it is x(λ) = ∫₀^λ Dτ / r dλ'. The rate
//! vanishes as (1 − λ)^ν: with s = 1 − λ = t^m, m = 1/(1 − ν) for ν < 1 the
//! integrand is smooth in t (the reaction ends at a finite length); for
//! ν ≥ 1, s = e^(−y) makes it smooth in y and the reaction never ends.
//! Five-point Gauss–Legendre on a uniform grid in t (or y) integrates it.

/// The parameters of the one-step ZND problem (any consistent units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZndProblem {
    pub gamma: f64,
    /// Heat of reaction per unit mass.
    pub q: f64,
    pub rho0: f64,
    /// May be 0: the strong-detonation limit.
    pub p0: f64,
    /// Rate constant k, reaction order ν and activation energy E_a (in units of p/ρ).
    pub k: f64,
    pub order: f64,
    pub activation: f64,
    /// f = (D / D_CJ)² ≥ 1.
    pub overdrive: f64,
}

/// Why there is no ZND solution for the parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ZndError {
    #[error("{name} must be {requirement} (got {value})")]
    InvalidParameter {
        name: &'static str,
        requirement: &'static str,
        value: f64,
    },
}

/// One point of the profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZndState {
    pub lambda: f64,
    pub rho: f64,
    /// Lab-frame velocity, in the direction the shock runs.
    pub u: f64,
    pub p: f64,
}

/// The figures of a ZND solution.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ZndSummary {
    pub d_cj: f64,
    pub d: f64,
    pub rho_vn: f64,
    pub u_vn: f64,
    pub p_vn: f64,
    pub rho_cj: f64,
    pub u_cj: f64,
    pub p_cj: f64,
    pub half_reaction_length: f64,
    /// None where the reaction never completes (ν ≥ 1).
    pub reaction_length: Option<f64>,
}

/// Grid intervals of the position quadrature.
const INTERVALS: usize = 4096;
/// For ν ≥ 1: the table runs to 1 − λ = e^(−Y_END).
const Y_END: f64 = 40.0;

/// Five-point Gauss–Legendre nodes and weights on [−1, 1].
const GAUSS: [(f64, f64); 5] = [
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.0, 0.568_888_888_888_888_9),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// The solved ZND wave: its speed and x(λ) tabulated from the shock.
#[derive(Clone, Debug)]
pub struct ZndSolution {
    problem: ZndProblem,
    d_cj: f64,
    d: f64,
    /// (x, λ) from the shock (0, 0), increasing.
    table: Vec<(f64, f64)>,
}

impl ZndProblem {
    fn validate(&self) -> Result<(), ZndError> {
        let checks: [(&'static str, f64, bool, &'static str); 8] = [
            ("gamma", self.gamma, self.gamma > 1.0, "greater than 1"),
            ("q", self.q, self.q > 0.0, "positive"),
            ("rho0", self.rho0, self.rho0 > 0.0, "positive"),
            ("p0", self.p0, self.p0 >= 0.0, "non-negative"),
            ("k", self.k, self.k > 0.0, "positive"),
            ("order", self.order, self.order >= 0.0, "non-negative"),
            (
                "activation",
                self.activation,
                self.activation >= 0.0,
                "non-negative",
            ),
            (
                "overdrive",
                self.overdrive,
                self.overdrive >= 1.0,
                "at least 1",
            ),
        ];
        for (name, value, ok, requirement) in checks {
            if !(ok && value.is_finite()) {
                return Err(ZndError::InvalidParameter {
                    name,
                    requirement,
                    value,
                });
            }
        }
        Ok(())
    }

    /// D_CJ, the larger root of (g−1)² X² − (2g(g−1)a + (4g−2)q) X + g²a² = 0
    /// for X = D², a = p₀/ρ₀ (the discriminant of the state quadratic
    /// vanishing at λ = 1).
    pub fn cj_speed(&self) -> f64 {
        let g = self.gamma / (self.gamma - 1.0);
        let a = self.p0 / self.rho0;
        let (qa, qb, qc) = (
            (g - 1.0).powi(2),
            2.0 * g * (g - 1.0) * a + (4.0 * g - 2.0) * self.q,
            (g * a).powi(2),
        );
        let root = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        ((qb + root) / (2.0 * qa)).sqrt()
    }
}

impl ZndSolution {
    /// Checks that `problem` has a solution, without tabulating it (a
    /// scene's load-time check): its parameters, and a CJ speed finite in
    /// f64, which it returns.
    pub fn check(problem: &ZndProblem) -> Result<f64, ZndError> {
        problem.validate()?;
        let d_cj = problem.cj_speed();
        // the CJ quadratic's coefficients overflow for a q beyond f64
        if !d_cj.is_finite() {
            return Err(ZndError::InvalidParameter {
                name: "q",
                requirement: "small enough that the CJ speed is finite in f64",
                value: problem.q,
            });
        }
        Ok(d_cj)
    }

    pub fn new(problem: ZndProblem) -> Result<Self, ZndError> {
        let d_cj = Self::check(&problem)?;
        let mut solution = Self {
            problem,
            d_cj,
            d: d_cj * problem.overdrive.sqrt(),
            table: Vec::new(),
        };
        solution.table = solution.tabulate();
        Ok(solution)
    }

    pub fn problem(&self) -> &ZndProblem {
        &self.problem
    }

    pub fn d_cj(&self) -> f64 {
        self.d_cj
    }

    pub fn speed(&self) -> f64 {
        self.d
    }

    /// τ = ρ₀/ρ at reacted fraction λ, on the compressed branch.
    fn tau(&self, lambda: f64) -> f64 {
        let z = &self.problem;
        let g = z.gamma / (z.gamma - 1.0);
        let d2 = self.d * self.d;
        let p0 = z.p0 / (z.rho0 * d2);
        let (a, b, c) = (g - 0.5, g * (1.0 + p0), g * p0 + 0.5 + lambda * z.q / d2);
        // at the CJ point the discriminant is zero up to round-off
        let root = (b * b - 4.0 * a * c).max(0.0).sqrt();
        // the smaller root without cancellation: 2c / (b + root)
        2.0 * c / (b + root)
    }

    /// The state at reacted fraction λ.
    pub fn state_at(&self, lambda: f64) -> ZndState {
        let z = &self.problem;
        let tau = self.tau(lambda);
        let d2 = self.d * self.d;
        ZndState {
            lambda,
            rho: z.rho0 / tau,
            u: self.d * (1.0 - tau),
            p: z.p0 + z.rho0 * d2 * (1.0 - tau),
        }
    }

    /// dx/dλ = Dτ / r at λ = 1 − s (s given exactly, for the rate near the end).
    fn dx_dlambda(&self, s: f64) -> f64 {
        let z = &self.problem;
        let state = self.state_at(1.0 - s);
        let rate = z.k * s.powf(z.order) * (-z.activation * state.rho / state.p).exp();
        self.d * z.rho0 / state.rho / rate
    }

    /// s = 1 − λ and dλ/dσ at σ ∈ [0, 1], the variable the integrand is
    /// smooth in (σ = 0 at the shock).
    fn map(&self, sigma: f64) -> (f64, f64) {
        let nu = self.problem.order;
        if nu < 1.0 {
            let m = 1.0 / (1.0 - nu);
            let t = 1.0 - sigma;
            (t.powf(m), m * t.powf(m - 1.0))
        } else {
            let s = (-Y_END * sigma).exp();
            (s, Y_END * s)
        }
    }

    /// σ of reacted fraction λ (the inverse of `map`).
    fn sigma_of(&self, lambda: f64) -> f64 {
        let nu = self.problem.order;
        let s = 1.0 - lambda;
        if nu < 1.0 {
            1.0 - s.powf(1.0 - nu)
        } else {
            -s.ln() / Y_END
        }
    }

    /// ∫ dx over σ ∈ [a, b] by five-point Gauss–Legendre.
    fn segment(&self, a: f64, b: f64) -> f64 {
        GAUSS
            .iter()
            .map(|&(node, weight)| {
                let (s, dl) = self.map(0.5 * (a + b) + 0.5 * (b - a) * node);
                0.5 * (b - a) * weight * self.dx_dlambda(s) * dl
            })
            .sum()
    }

    /// (x, λ) at σ = k / INTERVALS, from the shock.
    fn tabulate(&self) -> Vec<(f64, f64)> {
        let h = 1.0 / INTERVALS as f64;
        let mut table = Vec::with_capacity(INTERVALS + 1);
        table.push((0.0, 0.0));
        let mut x = 0.0;
        for k in 0..INTERVALS {
            x += self.segment(k as f64 * h, (k + 1) as f64 * h);
            table.push((x, 1.0 - self.map((k + 1) as f64 * h).0));
        }
        table
    }

    /// λ at distance x behind the shock (its last tabulated value beyond).
    pub fn lambda_at(&self, x: f64) -> f64 {
        let k = self.table.partition_point(|&(xk, _)| xk < x);
        match k {
            0 => 0.0,
            k if k == self.table.len() => self.table[k - 1].1,
            k => {
                let ((x0, l0), (x1, l1)) = (self.table[k - 1], self.table[k]);
                l0 + (l1 - l0) * (x - x0) / (x1 - x0)
            }
        }
    }

    /// x at reacted fraction λ: the table's node below it plus the rest of
    /// the integral to it.
    pub fn position_of(&self, lambda: f64) -> f64 {
        let last = self.table.len() - 1;
        if lambda >= self.table[last].1 {
            // the end of a finite zone, or never (ν ≥ 1)
            return match self.problem.order < 1.0 {
                true => self.table[last].0,
                false => f64::INFINITY,
            };
        }
        let sigma = self.sigma_of(lambda.max(0.0));
        let k = ((sigma * INTERVALS as f64) as usize).min(last - 1);
        let node = k as f64 / INTERVALS as f64;
        self.table[k].0 + self.segment(node, sigma)
    }

    /// The profile from the shock to `length` behind it at `points` evenly
    /// spaced distances (the reaction's length when finite, else ten
    /// half-reaction lengths, by default).
    pub fn profile(&self, points: usize, length: Option<f64>) -> Vec<(f64, ZndState)> {
        let summary = self.summary();
        let length = length
            .or(summary.reaction_length)
            .unwrap_or(10.0 * summary.half_reaction_length);
        (0..points)
            .map(|k| {
                let x = length * k as f64 / (points.max(2) - 1) as f64;
                (x, self.state_at(self.lambda_at(x)))
            })
            .collect()
    }

    pub fn summary(&self) -> ZndSummary {
        let (vn, end) = (self.state_at(0.0), self.state_at(1.0));
        ZndSummary {
            d_cj: self.d_cj,
            d: self.d,
            rho_vn: vn.rho,
            u_vn: vn.u,
            p_vn: vn.p,
            rho_cj: end.rho,
            u_cj: end.u,
            p_cj: end.p,
            half_reaction_length: self.position_of(0.5),
            reaction_length: (self.problem.order < 1.0)
                .then(|| self.table.last().expect("tabulated").0),
        }
    }
}
