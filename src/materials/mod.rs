//! Materials: every particle carries a material id, every material an
//! equation of state, one file per EOS. A scene lists its `[[materials]]` by
//! name and each region names its own.
//!
//! Every EOS is one file behind one contract: its table (`EosSpec`: the
//! serde type of `eos = { kind = ... }`, its validation naming the key, and
//! the EOS it builds, with the materials it names resolved) and the EOS a
//! particle is evaluated with (`EquationOfState`: p and c, what it reads
//! beyond (ρ, e) by name, its temperature where it has one). The
//! `eos_registry!` line below lists them; adding an EOS is one file and one
//! word there. What an EOS reads beyond (ρ, e), such as the reacted fraction
//! or a composition's properties, it names in `reads`; the effect that
//! advances the reaction fills those slots of the state, and drives only a
//! material whose EOS reads what it provides.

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

use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// `eos_registry! { Kind, ... }` makes `Eos`, the scene's `eos = { kind =
/// "..." }` table (one variant per EOS type, its kind the type's name in
/// snake case), and the dispatch from a table to its `EosSpec`.
macro_rules! eos_registry {
    ($($kind:ident),* $(,)?) => {
        /// A material's equation of state as a scene writes it (`kind = ...`).
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
        pub enum Eos {
            $(
                #[doc = concat!("The table of [`", stringify!($kind), "`].")]
                $kind($kind),
            )*
        }

        impl Eos {
            /// What the table does: its validation and the EOS it builds.
            pub fn spec(&self) -> &dyn EosSpec {
                match self {
                    $(Eos::$kind(table) => table,)*
                }
            }
        }
    };
}

// The registry: one word per EOS a scene can name.
eos_registry! {
    IdealGas,
    Jwl,
    Unreacted,
    Reacting,
    HeatRelease,
    Equilibrium,
    GasMixture,
}

/// The most quantities an EOS may read beyond (ρ, e).
pub const MAX_READS: usize = 3;

/// The name of the reacted fraction λ ∈ [0, 1] in an EOS's `reads`.
pub const REACTED_FRACTION: &str = "reacted_fraction";

/// What an EOS is evaluated at: ρ, e and what it reads beyond them, in the
/// order its `reads` names them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialState {
    /// Density.
    pub rho: f64,
    /// Specific internal energy.
    pub e: f64,
    /// The quantities the EOS reads beyond (ρ, e), slot k the k-th of its
    /// `reads` (zero until an effect fills it in).
    pub extra: [f64; MAX_READS],
}

impl MaterialState {
    /// The state at density `rho` and specific internal energy `e`, with
    /// every further quantity zero (unreacted).
    pub fn new(rho: f64, e: f64) -> Self {
        Self {
            rho,
            e,
            extra: [0.0; MAX_READS],
        }
    }

    /// The state at (ρ, e) with the first slots set to `extra`.
    pub fn with(rho: f64, e: f64, extra: &[f64]) -> Self {
        let mut state = Self::new(rho, e);
        state.extra[..extra.len()].copy_from_slice(extra);
        state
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

/// An EOS's table, `eos = { kind = ... }`.
pub trait EosSpec {
    /// The first parameter out of range, as (key inside `eos`, reason).
    fn validate(&self) -> Result<(), (String, String)> {
        Ok(())
    }

    /// The EOS of the validated table; `names` resolves the materials the
    /// table names, its errors keyed inside `eos`.
    fn build(&self, names: &Names) -> Result<Arc<dyn EquationOfState>, (String, String)>;
}

/// An equation of state as a particle is evaluated with it.
pub trait EquationOfState: std::fmt::Debug + Send + Sync {
    /// p and c at `state`; `materials` evaluates the materials it names.
    fn evaluate(&self, state: &MaterialState, materials: &Materials) -> EosOutput;

    /// What it reads beyond (ρ, e), by name, in the order of the state's slots.
    fn reads(&self) -> &'static [&'static str] {
        &[]
    }

    /// The temperature at `state`, where the EOS defines one.
    fn temperature(&self, _state: &MaterialState) -> Option<f64> {
        None
    }

    /// The specific internal energy that gives pressure `p` at density
    /// `rho` (unreacted, for an EOS that reads more), where a region may be
    /// given by its pressure.
    fn energy_for_pressure(&self, _rho: f64, _p: f64) -> Option<f64> {
        None
    }

    /// Why a pressure `p` it gave is not physical (the audit's reason).
    fn pressure_fault(&self, _p: f64) -> &'static str {
        "negative or non-finite pressure"
    }

    /// The explosive of a material named `name` of this EOS: JWL products
    /// and the unreacted state they detonate from, or why it has none.
    fn explosive(&self, name: &str, _materials: &Materials) -> Result<Explosive, String> {
        Err(format!(
            "material `{name}` does not react (eos.kind = \"reacting\")"
        ))
    }
}

/// The materials an EOS table names, as it is built: the scene's list and
/// the table's place in it.
pub struct Names<'a> {
    specs: &'a [MaterialSpec],
    own: usize,
}

impl Names<'_> {
    /// The id and table of the material the table names `name` in its
    /// `field` (the error keyed `field`).
    pub fn material(&self, field: &str, name: &str) -> Result<(usize, &Eos), (String, String)> {
        match self.specs.iter().position(|s| s.name == name) {
            Some(id) => Ok((id, &self.specs[id].eos)),
            None => Err((field.into(), format!("no material named `{name}`"))),
        }
    }

    /// The id and EOS of a material named in `field` that names no other
    /// (one level of reference only: an ideal gas or JWL material).
    pub fn standalone(
        &self,
        field: &str,
        name: &str,
    ) -> Result<(usize, Arc<dyn EquationOfState>), (String, String)> {
        let (id, eos) = self.material(field, name)?;
        let alone = Names {
            specs: &[],
            own: id,
        };
        match eos.spec().build(&alone) {
            Ok(built) if id != self.own => Ok((id, built)),
            _ => Err((
                field.into(),
                format!("`{name}` must be an ideal gas or JWL material"),
            )),
        }
    }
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
#[derive(Clone, Debug)]
pub struct Materials {
    specs: Vec<MaterialSpec>,
    models: Vec<Arc<dyn EquationOfState>>,
}

/// Materials are equal when their tables are: the EOS are built from them.
impl PartialEq for Materials {
    fn eq(&self, other: &Self) -> bool {
        self.specs == other.specs
    }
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
        let models = specs
            .iter()
            .enumerate()
            .map(|(k, spec)| {
                let in_eos =
                    |(field, reason): (String, String)| (key(k, &format!("eos.{field}")), reason);
                let table = spec.eos.spec();
                table.validate().map_err(in_eos)?;
                table.build(&Names { specs, own: k }).map_err(in_eos)
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            specs: specs.to_vec(),
            models,
        })
    }

    /// No materials: what a standalone EOS (one that names no other) is
    /// evaluated with.
    fn empty() -> Self {
        Self {
            specs: Vec::new(),
            models: Vec::new(),
        }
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

    /// The EOS of material `id` as its table gives it.
    pub fn eos(&self, id: usize) -> &Eos {
        &self.specs[id].eos
    }

    /// What material `id`'s EOS reads beyond (ρ, e), by name.
    pub fn reads(&self, id: usize) -> &'static [&'static str] {
        self.models[id].reads()
    }

    /// Whether material `id` reads something an effect must advance (a
    /// reacted fraction, a composition).
    pub fn reacts(&self, id: usize) -> bool {
        !self.reads(id).is_empty()
    }

    /// Why the pressure `p` that material `id` gave is not physical.
    pub fn pressure_fault(&self, id: usize, p: f64) -> &'static str {
        self.models[id].pressure_fault(p)
    }

    /// The explosive of a reacting material whose products are JWL and whose
    /// unreacted phase is an unreacted explosive.
    pub fn explosive(&self, id: usize) -> Result<Explosive, String> {
        self.models[id].explosive(self.name(id), self)
    }

    /// The specific internal energy that gives pressure `p` at density `rho`,
    /// where material `id`'s EOS defines it.
    pub fn energy_for_pressure(&self, id: usize, rho: f64, p: f64) -> Option<f64> {
        self.models[id].energy_for_pressure(rho, p)
    }

    /// The temperature of material `id` at `state`, where its EOS defines one.
    pub fn temperature(&self, id: usize, state: &MaterialState) -> Option<f64> {
        self.models[id].temperature(state)
    }

    /// p and c of material `id` at `state`.
    #[inline]
    pub fn evaluate(&self, id: usize, state: &MaterialState) -> EosOutput {
        self.models[id].evaluate(state, self)
    }
}
