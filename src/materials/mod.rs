//! Materials: every particle carries a material id, every material an
//! equation of state, one file per EOS. A scene lists its `[[materials]]` by
//! name and each region names its own. The EOS sees the particle's state
//! beyond (ρ, e) where it needs it: the reacted fraction of a reacting
//! material, which a reaction effect fills in.

pub mod detonation;
pub mod equilibrium;
pub mod gas_mixture;
pub mod heat_release;
pub mod ideal_gas;
pub mod jwl;
pub mod reacting;
pub mod unreacted;

pub use equilibrium::Equilibrium;
pub use gas_mixture::{GasMixture, MixtureProperties};
pub use heat_release::HeatRelease;
pub use ideal_gas::IdealGas;
pub use jwl::Jwl;
pub use reacting::Reacting;
pub use unreacted::Unreacted;

use equilibrium::Mixture;
use serde::{Deserialize, Serialize};

/// What an EOS is evaluated at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialState {
    /// Density.
    pub rho: f64,
    /// Specific internal energy.
    pub e: f64,
    /// Reacted fraction λ in [0, 1] (read by reacting materials only).
    pub reacted: f64,
    /// The composition's gas properties (read by gas mixtures only).
    pub mixture: MixtureProperties,
}

impl MaterialState {
    /// The state at density `rho` and specific internal energy `e`, unreacted
    /// (λ = 0) and with default (zero) mixture properties.
    pub fn new(rho: f64, e: f64) -> Self {
        Self {
            rho,
            e,
            reacted: 0.0,
            mixture: MixtureProperties::default(),
        }
    }
}

/// What an EOS gives: pressure and sound speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EosOutput {
    /// Pressure.
    pub p: f64,
    /// Sound speed.
    pub c: f64,
}

/// A material's equation of state as a scene writes it (`kind = ...`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Eos {
    /// `kind = "ideal_gas"`: p = (γ − 1) ρ e.
    IdealGas(IdealGas),
    /// `kind = "jwl"`: Jones–Wilkins–Lee products (or an unreacted explosive's fit).
    Jwl(Jwl),
    /// `kind = "unreacted"`: solid explosive stiffened by its products' EOS.
    Unreacted(Unreacted),
    /// `kind = "reacting"`: unreacted explosive and products mixed by the reacted fraction.
    Reacting(Reacting),
    /// `kind = "heat_release"`: a polytropic gas that releases heat as it reacts.
    HeatRelease(HeatRelease),
    /// `kind = "equilibrium"`: unreacted and products phases in p-T equilibrium.
    Equilibrium(Equilibrium),
    /// `kind = "gas_mixture"`: an ideal-gas mixture of the kinetics' species.
    GasMixture(GasMixture),
}

/// One entry of a scene's `[[materials]]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// The name regions and other materials refer to it by.
    pub name: String,
    /// Its equation of state.
    pub eos: Eos,
}

/// The materials of a run, with the names they refer to each other by resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Materials {
    specs: Vec<MaterialSpec>,
    models: Vec<Model>,
}

/// An EOS a particle is evaluated with: a gas or JWL directly, the others
/// through the materials they name (by index).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Model {
    IdealGas(IdealGas),
    Jwl(Jwl),
    Unreacted {
        products: usize,
        /// The products' pressure at the explosive's initial state.
        initial_pressure: f64,
    },
    Reacting {
        unreacted: usize,
        products: usize,
    },
    HeatRelease(HeatRelease),
    Equilibrium(Mixture),
    GasMixture(GasMixture),
}

/// The explosive of a reacting material: its JWL products and the
/// unreacted state (ρ₀, e₀) it detonates from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Explosive {
    /// The products' JWL.
    pub products: Jwl,
    /// Density of the unreacted explosive (also the products' JWL ρ₀).
    pub rho0: f64,
    /// Specific internal energy of the explosive at rest: its detonation energy.
    pub e0: f64,
}

impl Materials {
    /// Checks every material and resolves the names they refer to; errors
    /// name the key (`materials[k].eos.gamma`) and the reason.
    pub fn new(specs: &[MaterialSpec]) -> Result<Self, (String, String)> {
        if specs.is_empty() {
            return Err(("materials".into(), "at least one material is needed".into()));
        }
        let key = |k: usize, field: &str| format!("materials[{k}].{field}");
        for (k, spec) in specs.iter().enumerate() {
            if spec.name.is_empty() {
                return Err((key(k, "name"), "must not be empty".into()));
            }
            if specs[..k].iter().any(|other| other.name == spec.name) {
                return Err((key(k, "name"), format!("`{}` is named twice", spec.name)));
            }
        }
        // The material an EOS names in its `field`, and that field's key.
        let named =
            |k: usize, field: &str, name: &str| -> Result<(usize, String), (String, String)> {
                let key = key(k, &format!("eos.{field}"));
                match specs.iter().position(|s| s.name == name) {
                    Some(id) => Ok((id, key)),
                    None => Err((key, format!("no material named `{name}`"))),
                }
            };
        // A name must refer to a gas or JWL: one level of reference only.
        let simple =
            |k: usize, field: &str, name: &str| -> Result<(usize, Model), (String, String)> {
                let (id, key) = named(k, field, name)?;
                match specs[id].eos {
                    Eos::IdealGas(gas) => Ok((id, Model::IdealGas(gas))),
                    Eos::Jwl(jwl) => Ok((id, Model::Jwl(jwl))),
                    _ => Err((
                        key,
                        format!("`{name}` must be an ideal gas or JWL material"),
                    )),
                }
            };
        let mut models = Vec::with_capacity(specs.len());
        for (k, spec) in specs.iter().enumerate() {
            let in_eos =
                |(field, reason): (String, String)| (key(k, &format!("eos.{field}")), reason);
            let model = match &spec.eos {
                Eos::IdealGas(gas) => {
                    gas.validate().map_err(in_eos)?;
                    Model::IdealGas(*gas)
                }
                Eos::Jwl(jwl) => {
                    jwl.validate().map_err(in_eos)?;
                    Model::Jwl(*jwl)
                }
                Eos::HeatRelease(gas) => {
                    gas.validate().map_err(in_eos)?;
                    Model::HeatRelease(*gas)
                }
                Eos::GasMixture(gas) => Model::GasMixture(*gas),
                Eos::Unreacted(unreacted) => {
                    unreacted.validate().map_err(in_eos)?;
                    let (products, model) = simple(k, "products", &unreacted.products)?;
                    let initial = MaterialState::new(unreacted.rho0, unreacted.e0);
                    Model::Unreacted {
                        products,
                        initial_pressure: model.evaluate_simple(&initial).p,
                    }
                }
                Eos::Reacting(reacting) => {
                    let (products, _) = simple(k, "products", &reacting.products)?;
                    let unreacted = specs
                        .iter()
                        .position(|s| s.name == reacting.unreacted)
                        .filter(|&id| !matches!(specs[id].eos, Eos::Reacting(_)))
                        .ok_or_else(|| {
                            (
                                key(k, "eos.unreacted"),
                                format!(
                                    "no material named `{}` that is not itself reacting",
                                    reacting.unreacted
                                ),
                            )
                        })?;
                    Model::Reacting {
                        unreacted,
                        products,
                    }
                }
                Eos::Equilibrium(mixture) => {
                    mixture.validate().map_err(in_eos)?;
                    // both phases need a temperature: JWL with c_v
                    let phase = |field: &str, name: &str| -> Result<Jwl, (String, String)> {
                        let (id, key) = named(k, field, name)?;
                        match specs[id].eos {
                            Eos::Jwl(jwl) if jwl.cv.is_some() => Ok(jwl),
                            Eos::Jwl(_) => Err((
                                key,
                                format!(
                                    "`{name}` has no cv: the p-T equilibrium needs its temperature"
                                ),
                            )),
                            _ => Err((key, format!("`{name}` must be a JWL material with cv"))),
                        }
                    };
                    Model::Equilibrium(Mixture {
                        unreacted: phase("unreacted", &mixture.unreacted)?,
                        products: phase("products", &mixture.products)?,
                        q: mixture.q,
                    })
                }
            };
            models.push(model);
        }
        Ok(Self {
            specs: specs.to_vec(),
            models,
        })
    }

    /// The number of materials (their ids are `0..len`).
    pub fn len(&self) -> usize {
        self.specs.len()
    }

    /// Whether there are no materials (never: `new` requires at least one).
    pub fn is_empty(&self) -> bool {
        self.specs.is_empty()
    }

    /// The id of the material called `name`.
    pub fn id(&self, name: &str) -> Option<usize> {
        self.specs.iter().position(|s| s.name == name)
    }

    /// The name of material `id`.
    pub fn name(&self, id: usize) -> &str {
        &self.specs[id].name
    }

    /// The EOS of material `id` as its spec gives it.
    pub fn eos(&self, id: usize) -> &Eos {
        &self.specs[id].eos
    }

    /// Whether material `id` needs a reacted fraction.
    pub fn reacts(&self, id: usize) -> bool {
        matches!(
            self.models[id],
            Model::Reacting { .. }
                | Model::HeatRelease(_)
                | Model::GasMixture(_)
                | Model::Equilibrium(_)
        )
    }

    /// The resolved phases of an equilibrium mixture.
    pub fn equilibrium(&self, id: usize) -> Option<Mixture> {
        match self.models[id] {
            Model::Equilibrium(mixture) => Some(mixture),
            _ => None,
        }
    }

    /// Why the pressure `p` that material `id` gave is not physical: the
    /// audit's reason, which for a mixture without a pressure (NaN) is its
    /// equilibrium that did not converge.
    pub fn pressure_fault(&self, id: usize, p: f64) -> &'static str {
        match self.models[id] {
            Model::Equilibrium(_) if p.is_nan() => equilibrium::NOT_CONVERGED,
            _ => "negative or non-finite pressure",
        }
    }

    /// The gas of a heat-releasing material.
    pub fn heat_release(&self, id: usize) -> Option<HeatRelease> {
        match self.models[id] {
            Model::HeatRelease(gas) => Some(gas),
            _ => None,
        }
    }

    /// The adiabatic index of an ideal-gas material.
    pub fn gamma(&self, id: usize) -> Option<f64> {
        match self.models[id] {
            Model::IdealGas(gas) => Some(gas.gamma),
            _ => None,
        }
    }

    /// The explosive of a reacting material whose products are JWL and whose
    /// unreacted phase is an unreacted explosive.
    pub fn explosive(&self, id: usize) -> Result<Explosive, String> {
        let name = self.name(id);
        let Model::Reacting {
            unreacted,
            products,
        } = self.models[id]
        else {
            return Err(format!(
                "material `{name}` does not react (eos.kind = \"reacting\")"
            ));
        };
        let Model::Jwl(products) = self.models[products] else {
            return Err(format!("the products of `{name}` must be JWL"));
        };
        let Eos::Unreacted(initial) = self.eos(unreacted) else {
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

    /// The specific internal energy that gives pressure `p` at density `rho`,
    /// for a gas, a JWL material, or (unreacted) a heat-releasing gas or an
    /// equilibrium mixture.
    pub fn energy_for_pressure(&self, id: usize, rho: f64, p: f64) -> Option<f64> {
        match self.models[id] {
            Model::IdealGas(gas) => Some(gas.energy_for_pressure(rho, p)),
            Model::Jwl(jwl) => Some(jwl.energy_for_pressure(rho, p)),
            Model::HeatRelease(gas) => Some(gas.energy_for_pressure(rho, p)),
            Model::Equilibrium(mixture) => {
                Some(mixture.unreacted.energy_for_pressure(rho, p) + mixture.q)
            }
            _ => None,
        }
    }

    /// The temperature of material `id` at `state`, where its EOS defines one.
    pub fn temperature(&self, id: usize, state: &MaterialState) -> Option<f64> {
        match self.models[id] {
            Model::IdealGas(gas) => gas.temperature(state),
            Model::Jwl(jwl) => jwl.temperature(state.rho, state.e),
            Model::Equilibrium(mixture) => mixture.temperature(state),
            Model::GasMixture(gas) => Some(gas.temperature(state)),
            _ => None,
        }
    }

    /// p and c of material `id` at `state`.
    #[inline]
    pub fn evaluate(&self, id: usize, state: &MaterialState) -> EosOutput {
        match self.models[id] {
            Model::IdealGas(gas) => gas.evaluate(state),
            Model::Jwl(jwl) => jwl.evaluate(state),
            Model::HeatRelease(gas) => gas.evaluate(state),
            Model::Equilibrium(mixture) => mixture.evaluate(state),
            Model::GasMixture(gas) => gas.evaluate(state),
            Model::Unreacted {
                products,
                initial_pressure,
            } => {
                let products = self.models[products].evaluate_simple(state);
                EosOutput {
                    p: Unreacted::pressure(products.p, initial_pressure),
                    c: products.c,
                }
            }
            Model::Reacting {
                unreacted,
                products,
            } => {
                let out = self.models[products].evaluate_simple(state);
                let p_unreacted = match self.models[unreacted] {
                    // the usual case: the unreacted phase is stiffened by these
                    // very products, so their EOS is evaluated once
                    Model::Unreacted {
                        products: stiffness,
                        initial_pressure,
                    } if stiffness == products => Unreacted::pressure(out.p, initial_pressure),
                    _ => self.evaluate(unreacted, state).p,
                };
                EosOutput {
                    p: Reacting::pressure(state.reacted, out.p, p_unreacted),
                    c: out.c,
                }
            }
        }
    }
}

impl Model {
    /// A gas or JWL (validated: materials refer to no other kind).
    #[inline]
    fn evaluate_simple(&self, state: &MaterialState) -> EosOutput {
        match self {
            Model::IdealGas(gas) => gas.evaluate(state),
            Model::Jwl(jwl) => jwl.evaluate(state),
            _ => unreachable!("validated: a referenced material is a gas or JWL"),
        }
    }
}
