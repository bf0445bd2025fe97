//! An ideal-gas mixture whose species' properties are its mechanism's
//! (`effects::kinetics::mechanism`): with mass fractions Y_k, the gas
//! constant R Σ Y_k/W_k, the specific heat Σ Y_k c_v,k and the chemical
//! energy Σ Y_k e_k; T = (e − Σ Y_k e_k) / Σ Y_k c_v,k and p = ρ R_mix T.
//! The composition's properties reach the EOS through the material state,
//! which the kinetics fills in; e includes the chemical energy, so a
//! reaction at constant e heats the gas and keeps the total energy.

use super::{EosOutput, MaterialState};
use serde::{Deserialize, Serialize};

/// An ideal-gas mixture, `eos = { kind = "gas_mixture" }`: no parameters, the
/// state brings the composition.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasMixture {}

/// A particle's composition as its EOS reads it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MixtureProperties {
    /// R Σ Y_k / W_k.
    pub gas_constant: f64,
    /// Σ Y_k c_v,k.
    pub cv: f64,
    /// Σ Y_k e_k.
    pub chemical_energy: f64,
}

impl MixtureProperties {
    /// T = (e − Σ Y_k e_k) / Σ Y_k c_v,k at specific internal energy `e`.
    #[inline]
    pub fn temperature(&self, e: f64) -> f64 {
        (e - self.chemical_energy) / self.cv
    }
}

impl GasMixture {
    /// p = ρ R_mix T, and c with γ = 1 + R_mix / c_v, at the state's composition.
    #[inline]
    pub fn evaluate(&self, state: &MaterialState) -> EosOutput {
        let mixture = &state.mixture;
        let p = state.rho * mixture.gas_constant * mixture.temperature(state.e);
        let gamma = 1.0 + mixture.gas_constant / mixture.cv;
        EosOutput {
            p,
            c: (gamma * p.max(0.0) / state.rho).sqrt(),
        }
    }

    /// T at the state's energy and composition.
    pub fn temperature(&self, state: &MaterialState) -> f64 {
        state.mixture.temperature(state.e)
    }
}
