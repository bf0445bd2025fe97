//! A reacting material: unreacted explosive turning into its products, mixed
//! by the reacted fraction λ that a reaction effect (the programmed burn)
//! advances: p = λ p_products + (1 − λ) p_unreacted. The sound speed is the
//! products', so that the time step is ready for the front before it arrives.

use super::{
    EosOutput, EosSpec, EquationOfState, Explosive, MaterialState, Materials, Names, Unreacted,
    REACTED_FRACTION,
};
use crate::materials::Eos;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A reacting material,
/// `eos = { kind = "reacting", unreacted = "...", products = "..." }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reacting {
    /// The materials of the two phases, by name.
    pub unreacted: String,
    /// The products' material, by name (an ideal gas or JWL).
    pub products: String,
}

impl Reacting {
    /// p = λ p_products + (1 − λ) p_unreacted at reacted fraction λ.
    #[inline]
    pub fn pressure(reacted: f64, products: f64, unreacted: f64) -> f64 {
        reacted * products + (1.0 - reacted) * unreacted
    }
}

/// A reacting material with its phases resolved.
#[derive(Clone, Copy, Debug)]
struct Mixed {
    unreacted: usize,
    products: usize,
    /// The initial pressure of an unreacted phase stiffened by these very
    /// products (the usual case), so that their EOS is evaluated once.
    shared_stiffness: Option<f64>,
}

impl EquationOfState for Mixed {
    #[inline]
    fn evaluate(&self, state: &MaterialState, materials: &Materials) -> EosOutput {
        let out = materials.evaluate(self.products, state);
        let p_unreacted = match self.shared_stiffness {
            Some(initial_pressure) => Unreacted::pressure(out.p, initial_pressure),
            None => materials.evaluate(self.unreacted, state).p,
        };
        EosOutput {
            p: Reacting::pressure(state.extra[0], out.p, p_unreacted),
            c: out.c,
        }
    }

    /// λ, in slot 0.
    fn reads(&self) -> &'static [&'static str] {
        &[REACTED_FRACTION]
    }

    fn explosive(&self, name: &str, materials: &Materials) -> Result<Explosive, String> {
        let Eos::Jwl(products) = *materials.eos(self.products) else {
            return Err(format!("the products of `{name}` must be JWL"));
        };
        let Eos::Unreacted(initial) = materials.eos(self.unreacted) else {
            return Err(format!(
                "the unreacted phase of `{name}` must be an unreacted explosive (eos.kind = \"unreacted\")"
            ));
        };
        // V = ρ₀/ρ of the JWL and the CJ state both start from the unreacted density
        if initial.rho0 != products.rho0 {
            return Err(format!(
                "the unreacted density of `{name}` ({}) differs from its products' JWL rho0 ({})",
                initial.rho0, products.rho0
            ));
        }
        Ok(Explosive {
            products,
            rho0: initial.rho0,
            e0: initial.e0,
        })
    }
}

impl EosSpec for Reacting {
    fn build(&self, names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)> {
        let (products, _) = names.standalone("products", &self.products)?;
        let not_reacting = || {
            (
                "unreacted".to_string(),
                format!(
                    "no material named `{}` that is not itself reacting",
                    self.unreacted
                ),
            )
        };
        let (unreacted, eos) = names
            .material("unreacted", &self.unreacted)
            .map_err(|_| not_reacting())?;
        let shared_stiffness = match eos {
            Eos::Reacting(_) => return Err(not_reacting()),
            Eos::Unreacted(phase) if phase.products == self.products => {
                Some(phase.stiffness(names)?.1)
            }
            _ => None,
        };
        // the phase is evaluated with λ in the state's first slot
        if let Some(reads) = eos.spec().build(names).ok().map(|phase| phase.reads()) {
            if !reads.is_empty() {
                return Err((
                    "unreacted".into(),
                    format!(
                        "`{}` reads {} beyond ρ and e, which a reacting material does not carry: \
                         its unreacted phase must be an EOS of ρ and e alone",
                        self.unreacted,
                        reads.join(", ")
                    ),
                ));
            }
        }
        Ok(Arc::new(Mixed {
            unreacted,
            products,
            shared_stiffness,
        }))
    }
}
