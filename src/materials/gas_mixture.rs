//! An ideal-gas mixture whose species' properties are its mechanism's
//! (`effects::kinetics::mechanism`): with mass fractions Y_k, the gas
//! constant R Σ Y_k/W_k, the specific heat Σ Y_k c_v,k and the chemical
//! energy Σ Y_k e_k; T = (e − Σ Y_k e_k) / Σ Y_k c_v,k and p = ρ R_mix T.
//! The composition's properties reach the EOS through the material state
//! (the three it `reads`), which the kinetics fills in; e includes the
//! chemical energy, so a reaction at constant e heats the gas and keeps the
//! total energy.

use super::{EosOutput, EosSpec, EquationOfState, MaterialState, Materials, Names};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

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
    /// The names a gas mixture reads its properties by, in the order of
    /// `values`.
    pub const NAMES: [&'static str; 3] = ["gas_constant", "cv", "chemical_energy"];

    /// The properties in the order of [`Self::NAMES`].
    pub fn values(&self) -> [f64; 3] {
        [self.gas_constant, self.cv, self.chemical_energy]
    }

    /// The properties a state's first three slots hold.
    fn of(state: &MaterialState) -> Self {
        let [gas_constant, cv, chemical_energy] = [0, 1, 2].map(|k| state.extra[k]);
        Self {
            gas_constant,
            cv,
            chemical_energy,
        }
    }

    /// T = (e − Σ Y_k e_k) / Σ Y_k c_v,k at specific internal energy `e`.
    #[inline]
    pub fn temperature(&self, e: f64) -> f64 {
        (e - self.chemical_energy) / self.cv
    }
}

impl EquationOfState for GasMixture {
    /// p = ρ R_mix T, and c with γ = 1 + R_mix / c_v, at the state's composition.
    #[inline]
    fn evaluate(&self, state: &MaterialState, _materials: &Materials) -> EosOutput {
        let mixture = MixtureProperties::of(state);
        let p = state.rho * mixture.gas_constant * mixture.temperature(state.e);
        let gamma = 1.0 + mixture.gas_constant / mixture.cv;
        EosOutput {
            p,
            c: (gamma * p.max(0.0) / state.rho).sqrt(),
        }
    }

    fn reads(&self) -> &'static [&'static str] {
        &MixtureProperties::NAMES
    }

    /// T at the state's energy and composition.
    fn temperature(&self, state: &MaterialState) -> Option<f64> {
        Some(MixtureProperties::of(state).temperature(state.e))
    }
}

impl EosSpec for GasMixture {
    fn build(&self, _names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        Ok(Arc::new(*self))
    }
}
