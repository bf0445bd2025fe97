//! Unreacted solid explosive that resists compression but cannot pull: the
//! pressure of its products' EOS measured from the explosive's initial
//! state, p_u = max(p(ρ, e) − p(ρ₀, e₀), 0). It is zero at rest, as stiff as
//! the products (the sound speed of TNT's JWL at rest is 4.1 km/s, below the
//! detonation speed, so no precursor outruns the front) and never negative.
//! Without it the front of a programmed burn pushes on explosive that has no
//! stiffness, and the compressed particles light late with a pressure spike.

use super::{EosOutput, EosSpec, EquationOfState, MaterialState, Materials, Names};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// An unreacted explosive,
/// `eos = { kind = "unreacted", products = "...", rho0 = ..., e0 = ... }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unreacted {
    /// The material whose EOS gives the stiffness (ideal gas or JWL).
    pub products: String,
    /// The explosive's initial density and specific internal energy.
    pub rho0: f64,
    /// The initial specific internal energy: the detonation energy, in the
    /// products' frame.
    pub e0: f64,
}

impl Unreacted {
    /// p_u from the products' pressure at the same (ρ, e) and at (ρ₀, e₀).
    #[inline]
    pub fn pressure(products: f64, initial: f64) -> f64 {
        (products - initial).max(0.0)
    }

    /// The id of the material whose EOS stiffens it, and that EOS's
    /// pressure at the explosive's initial state (ρ₀, e₀).
    pub fn stiffness(&self, names: &Names) -> Result<(usize, f64), (String, String)> {
        let (products, eos) = names.standalone("products", &self.products)?;
        let initial = MaterialState::new(self.rho0, self.e0);
        // a standalone EOS names no material: it evaluates without the list
        let none = Materials::empty();
        Ok((products, eos.evaluate(&initial, &none).p))
    }
}

/// The unreacted explosive with its products resolved.
#[derive(Clone, Copy, Debug)]
struct Stiffened {
    products: usize,
    /// The products' pressure at the explosive's initial state.
    initial_pressure: f64,
}

impl EquationOfState for Stiffened {
    fn evaluate(&self, state: &MaterialState, materials: &Materials) -> EosOutput {
        let products = materials.evaluate(self.products, state);
        EosOutput {
            p: Unreacted::pressure(products.p, self.initial_pressure),
            c: products.c,
        }
    }
}

impl EosSpec for Unreacted {
    fn build(&self, names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        let (products, initial_pressure) = self.stiffness(names)?;
        Ok(Arc::new(Stiffened {
            products,
            initial_pressure,
        }))
    }

    fn validate(&self) -> Result<(), (String, String)> {
        if !(self.rho0 > 0.0 && self.rho0.is_finite()) {
            return Err((
                "rho0".into(),
                format!("must be positive (got {})", self.rho0),
            ));
        }
        if !(self.e0 >= 0.0 && self.e0.is_finite()) {
            return Err((
                "e0".into(),
                format!("must be non-negative and finite (got {})", self.e0),
            ));
        }
        Ok(())
    }
}
