//! A reacting material: unreacted explosive turning into its products, mixed
//! by the reacted fraction λ that a reaction effect (the programmed burn)
//! advances: p = λ p_products + (1 − λ) p_unreacted. The sound speed is the
//! products', so that the time step is ready for the front before it arrives.

use serde::{Deserialize, Serialize};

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
