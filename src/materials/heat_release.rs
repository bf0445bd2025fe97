//! A polytropic gas that releases heat as it reacts: with e the specific
//! internal energy including the chemical part, p = (γ − 1) ρ (e + λ q) for
//! reacted fraction λ and heat of reaction q. The reaction raises p at
//! constant e, so the total energy (internal, chemical and kinetic) stays
//! what the hydrodynamics conserves.

use super::{
    EosOutput, EosSpec, EquationOfState, IdealGas, MaterialState, Materials, Names,
    REACTED_FRACTION,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A heat-releasing gas, `eos = { kind = "heat_release", gamma = ..., q = ... }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatRelease {
    /// γ, the adiabatic index.
    pub gamma: f64,
    /// q, the heat of reaction per unit mass.
    pub q: f64,
}

impl HeatRelease {
    /// The ideal gas it is at the thermal energy e + λq.
    fn gas(&self) -> IdealGas {
        IdealGas {
            gamma: self.gamma,
            cv: None,
        }
    }
}

impl EquationOfState for HeatRelease {
    /// p and c of the ideal gas at the thermal energy e + λq.
    #[inline]
    fn evaluate(&self, state: &MaterialState, _materials: &Materials) -> EosOutput {
        let thermal = MaterialState {
            e: state.e + state.extra[0] * self.q,
            ..*state
        };
        self.gas().evaluate(&thermal)
    }

    /// λ, in slot 0.
    fn reads(&self) -> &'static [&'static str] {
        &[REACTED_FRACTION]
    }

    /// The energy of the unreacted gas (λ = 0) at pressure p.
    fn energy_for_pressure(&self, rho: f64, p: f64) -> Option<f64> {
        Some(self.gas().energy_for_pressure(rho, p))
    }
}

impl EosSpec for HeatRelease {
    fn build(&self, _names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        Ok(Arc::new(*self))
    }

    fn validate(&self) -> Result<(), (String, String)> {
        self.gas().validate()?;
        if !(self.q >= 0.0 && self.q.is_finite()) {
            return Err((
                "q".into(),
                format!("must be non-negative and finite (got {})", self.q),
            ));
        }
        Ok(())
    }
}
