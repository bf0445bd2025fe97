//! Equations of state: pressure and sound speed from density and specific
//! internal energy.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Eos {
    /// p = (γ − 1) ρ e.
    IdealGas { gamma: f64 },
    /// Jones–Wilkins–Lee detonation products:
    /// p = A(1 − ω/(R₁V))e^(−R₁V) + B(1 − ω/(R₂V))e^(−R₂V) + ωρe, V = ρ₀/ρ.
    Jwl(Jwl),
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Jwl {
    pub a: f64,
    pub b: f64,
    pub r1: f64,
    pub r2: f64,
    pub omega: f64,
    /// Density of the unreacted explosive, the reference of V.
    pub rho0: f64,
}

impl Jwl {
    /// TNT as in the paper's Table 1 (SI units).
    pub const TNT: Jwl = Jwl {
        a: 3.7e11,
        b: 3.2e9,
        r1: 4.15,
        r2: 0.95,
        omega: 0.3,
        rho0: 1630.0,
    };

    /// The two exponential terms (the cold part of the pressure) and their
    /// derivative with respect to ρ at fixed e.
    #[inline]
    fn cold(&self, rho: f64) -> (f64, f64) {
        let v = self.rho0 / rho;
        let mut p = 0.0;
        let mut dp_dv = 0.0;
        for (coefficient, r) in [(self.a, self.r1), (self.b, self.r2)] {
            let decay = (-r * v).exp();
            p += coefficient * (1.0 - self.omega / (r * v)) * decay;
            dp_dv += coefficient * decay * (self.omega / (r * v * v) - r + self.omega / v);
        }
        // dV/dρ = −V/ρ
        (p, -dp_dv * v / rho)
    }

    #[inline]
    pub fn pressure(&self, rho: f64, e: f64) -> f64 {
        self.cold(rho).0 + self.omega * rho * e
    }

    /// c² = ∂p/∂ρ|_e + (p/ρ²) ∂p/∂e|_ρ, with ∂p/∂e|_ρ = ωρ.
    #[inline]
    pub fn sound_speed_squared(&self, rho: f64, e: f64) -> f64 {
        self.pressure_and_sound_speed_squared(rho, e).1
    }

    /// p and c² from one evaluation of the exponentials.
    #[inline]
    pub fn pressure_and_sound_speed_squared(&self, rho: f64, e: f64) -> (f64, f64) {
        let (cold, dcold_drho) = self.cold(rho);
        let p = cold + self.omega * rho * e;
        (p, dcold_drho + self.omega * e + p * self.omega / rho)
    }

    pub fn energy_for_pressure(&self, rho: f64, p: f64) -> f64 {
        (p - self.cold(rho).0) / (self.omega * rho)
    }
}

impl Eos {
    /// (p, c) at density `rho` and specific internal energy `e`.
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64, e: f64) -> (f64, f64) {
        match self {
            Eos::IdealGas { gamma } => {
                let p = (gamma - 1.0) * rho * e;
                (p, (gamma * p.max(0.0) / rho).sqrt())
            }
            Eos::Jwl(jwl) => {
                let (p, c2) = jwl.pressure_and_sound_speed_squared(rho, e);
                (p, c2.max(0.0).sqrt())
            }
        }
    }

    /// The specific internal energy that gives pressure `p` at density `rho`.
    pub fn energy_for_pressure(&self, rho: f64, p: f64) -> f64 {
        match self {
            Eos::IdealGas { gamma } => p / ((gamma - 1.0) * rho),
            Eos::Jwl(jwl) => jwl.energy_for_pressure(rho, p),
        }
    }
}
