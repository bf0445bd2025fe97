//! Jones–Wilkins–Lee detonation products:
//! p = A(1 − ω/(R₁V))e^(−R₁V) + B(1 − ω/(R₂V))e^(−R₂V) + ωρe, V = ρ₀/ρ.
//!
//! Given c_v it has a temperature, in the form of Tarver's ignition-and-growth
//! papers and LS-DYNA's: p = A e^(−R₁V) + B e^(−R₂V) + ωρc_vT with
//! e = A/(R₁ρ₀) e^(−R₁V) + B/(R₂ρ₀) e^(−R₂V) + c_vT. Eliminating T gives the
//! form above, so c_v changes no pressure: the two exponentials are the
//! isotherm T = 0, and T = (e − e_iso(ρ))/c_v. The same form fits an
//! unreacted explosive, with B < 0 (Menikoff, "JWL equation of state",
//! LA-UR-15-29536: A > B > 0 for products, A > −B > 0 for reactants).

use super::{EosOutput, EosSpec, EquationOfState, MaterialState, Materials, Names};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Jones–Wilkins–Lee parameters (`kind = "jwl"`) of the module's formula, in
/// SI units as in `TNT`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Jwl {
    /// A, the coefficient of the e^(−R₁V) term (Pa).
    pub a: f64,
    /// B, the coefficient of the e^(−R₂V) term (Pa); negative in an unreacted fit.
    pub b: f64,
    /// R₁, the decay rate of the A term in V (dimensionless).
    pub r1: f64,
    /// R₂, the decay rate of the B term in V (dimensionless).
    pub r2: f64,
    /// ω, the Grüneisen coefficient of the ωρe term (dimensionless).
    pub omega: f64,
    /// Density of the unreacted explosive, the reference of V.
    pub rho0: f64,
    /// c_v per unit mass, for the temperature (none: no temperature).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cv: Option<f64>,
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
        cv: None,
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

    /// p at density ρ and specific internal energy e.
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

    /// The specific internal energy that gives pressure `p` at density `rho`.
    pub fn energy_for_pressure(&self, rho: f64, p: f64) -> f64 {
        (p - self.cold(rho).0) / (self.omega * rho)
    }

    /// The isotherm T = 0 at ρ: its pressure A e^(−R₁V) + B e^(−R₂V) and
    /// its energy A/(R₁ρ₀) e^(−R₁V) + B/(R₂ρ₀) e^(−R₂V).
    #[inline]
    pub fn isotherm(&self, rho: f64) -> (f64, f64) {
        let v = self.rho0 / rho;
        let (a, b) = (self.a * (-self.r1 * v).exp(), self.b * (-self.r2 * v).exp());
        (a + b, (a / self.r1 + b / self.r2) / self.rho0)
    }

    /// T at (ρ, e), given c_v.
    pub fn temperature(&self, rho: f64, e: f64) -> Option<f64> {
        self.cv.map(|cv| (e - self.isotherm(rho).1) / cv)
    }

    /// e at (ρ, T), given c_v.
    pub fn energy_at_temperature(&self, rho: f64, t: f64) -> Option<f64> {
        self.cv.map(|cv| self.isotherm(rho).1 + cv * t)
    }

    /// p at (ρ, T) from the temperature form, given c_v.
    pub fn pressure_at_temperature(&self, rho: f64, t: f64) -> Option<f64> {
        self.cv
            .map(|cv| self.isotherm(rho).0 + self.omega * rho * cv * t)
    }
}

impl Jwl {
    /// p and c at the state's (ρ, e); c is zero where c² < 0.
    #[inline]
    pub fn evaluate(&self, state: &MaterialState) -> EosOutput {
        let (p, c2) = self.pressure_and_sound_speed_squared(state.rho, state.e);
        EosOutput {
            p,
            c: c2.max(0.0).sqrt(),
        }
    }

    /// The first parameter that is out of range, as (key, reason).
    pub fn validate(&self) -> Result<(), (String, String)> {
        if !(self.a >= 0.0 && self.a.is_finite()) {
            return Err(("a".into(), format!("must be non-negative (got {})", self.a)));
        }
        // an unreacted explosive's fit has B < 0, but A > −B
        if !(self.b >= -self.a && self.b.is_finite()) {
            return Err((
                "b".into(),
                format!("must be finite and no less than -a (got {})", self.b),
            ));
        }
        for (key, value) in [
            ("r1", self.r1),
            ("r2", self.r2),
            ("omega", self.omega),
            ("rho0", self.rho0),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err((key.into(), format!("must be positive (got {value})")));
            }
        }
        if let Some(cv) = self.cv {
            if !(cv > 0.0 && cv.is_finite()) {
                return Err(("cv".into(), format!("must be positive (got {cv})")));
            }
        }
        Ok(())
    }
}

// The inherent methods of the same names are the typed forms the exact
// solutions call; these are what a particle sees.
impl EquationOfState for Jwl {
    #[inline]
    fn evaluate(&self, state: &MaterialState, _materials: &Materials) -> EosOutput {
        Jwl::evaluate(self, state)
    }

    fn temperature(&self, state: &MaterialState) -> Option<f64> {
        Jwl::temperature(self, state.rho, state.e)
    }

    fn energy_for_pressure(&self, rho: f64, p: f64) -> Option<f64> {
        Some(Jwl::energy_for_pressure(self, rho, p))
    }
}

impl EosSpec for Jwl {
    fn validate(&self) -> Result<(), (String, String)> {
        Jwl::validate(self)
    }

    fn build(&self, _names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        Ok(Arc::new(*self))
    }
}
