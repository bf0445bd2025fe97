//! Noh's implosion (W. F. Noh, "Errors for calculations of strong shocks
//! using an artificial viscosity and an artificial heat flux", J. Comput.
//! Phys. 72 (1987) 78–120, §V): cold gas of density ρ₀ streaming at speed
//! |v| toward a point (3D), a line (2D) or a plane (1D) stagnates behind a
//! shock running outward at (γ − 1)|v|/2.
//!
//! Behind the shock the gas is at rest with all its kinetic energy turned
//! into internal energy, e = |v|²/2, and ρ = ρ₀ ((γ + 1)/(γ − 1))^d; ahead of
//! it the converging flow piles up as ρ = ρ₀ (1 + |v| t / r)^(d − 1) with
//! p = 0 (the limit p₀ → 0 of Noh's problem).

use super::riemann::Primitive;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NohSolution {
    pub gamma: f64,
    /// 1, 2 or 3.
    pub dim: usize,
    pub rho0: f64,
    /// The inflow speed |v| (positive).
    pub speed: f64,
}

impl NohSolution {
    pub fn shock_radius(&self, t: f64) -> f64 {
        0.5 * (self.gamma - 1.0) * self.speed * t
    }

    /// The stagnated gas behind the shock (ρ, v = 0, p).
    pub fn post_shock(&self) -> Primitive {
        let rho = self.rho0 * ((self.gamma + 1.0) / (self.gamma - 1.0)).powi(self.dim as i32);
        Primitive {
            rho,
            v: 0.0,
            p: (self.gamma - 1.0) * rho * self.post_shock_energy(),
        }
    }

    /// e behind the shock: the inflow's kinetic energy per unit mass.
    pub fn post_shock_energy(&self) -> f64 {
        0.5 * self.speed * self.speed
    }

    /// ρ, radial velocity and p at distance `r` from the centre at time `t`
    /// (the shock itself belongs to the stagnated gas).
    pub fn state(&self, r: f64, t: f64) -> Primitive {
        if r <= self.shock_radius(t) {
            return self.post_shock();
        }
        Primitive {
            rho: self.rho0 * (1.0 + self.speed * t / r).powi(self.dim as i32 - 1),
            v: -self.speed,
            p: 0.0,
        }
    }
}
