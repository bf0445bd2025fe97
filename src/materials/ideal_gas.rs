//! Ideal gas: p = (γ − 1) ρ e, and, given its specific heat at constant
//! volume c_v, the temperature T = e / c_v.

use super::{EosOutput, EosSpec, EquationOfState, MaterialState, Materials, Names};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The largest γ accepted: real gases lie between 1 and 5/3.
pub const MAX_GAMMA: f64 = 10.0;

/// An ideal gas, `eos = { kind = "ideal_gas", gamma = ... }`, optionally with `cv`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdealGas {
    /// γ, the adiabatic index (1 < γ ≤ `MAX_GAMMA`).
    pub gamma: f64,
    /// c_v, for the temperature (none: the gas has no temperature).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cv: Option<f64>,
}

impl IdealGas {
    /// p = (γ − 1) ρ e and c = √(γp/ρ), zero where p < 0.
    #[inline]
    pub fn evaluate(&self, state: &MaterialState) -> EosOutput {
        let p = (self.gamma - 1.0) * state.rho * state.e;
        EosOutput {
            p,
            c: (self.gamma * p.max(0.0) / state.rho).sqrt(),
        }
    }

    /// The specific internal energy that gives pressure `p` at density `rho`.
    pub fn energy_for_pressure(&self, rho: f64, p: f64) -> f64 {
        p / ((self.gamma - 1.0) * rho)
    }
}

// The inherent methods of the same names (one argument fewer) are the
// typed forms the exact solutions call; these are what a particle sees.
impl EquationOfState for IdealGas {
    #[inline]
    fn evaluate(&self, state: &MaterialState, _materials: &Materials) -> EosOutput {
        IdealGas::evaluate(self, state)
    }

    /// T = e / c_v, given c_v.
    fn temperature(&self, state: &MaterialState) -> Option<f64> {
        self.cv.map(|cv| state.e / cv)
    }

    fn energy_for_pressure(&self, rho: f64, p: f64) -> Option<f64> {
        Some(IdealGas::energy_for_pressure(self, rho, p))
    }
}

impl EosSpec for IdealGas {
    fn build(&self, _names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        Ok(Arc::new(*self))
    }

    fn validate(&self) -> Result<(), (String, String)> {
        if !(self.gamma > 1.0 && self.gamma.is_finite()) {
            return Err((
                "gamma".into(),
                format!("must be greater than 1 (got {})", self.gamma),
            ));
        }
        // a γ far above any gas's makes sound speeds, and so the step count, absurd
        if self.gamma > MAX_GAMMA {
            return Err((
                "gamma".into(),
                format!("must be at most {MAX_GAMMA} (got {:e})", self.gamma),
            ));
        }
        if let Some(cv) = self.cv {
            if !(cv > 0.0 && cv.is_finite()) {
                return Err(("cv".into(), format!("must be positive (got {cv})")));
            }
        }
        Ok(())
    }
}
