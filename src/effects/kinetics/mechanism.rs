//! A reaction mechanism (TOML, under `studies/mechanisms/`): the species a
//! reacting material's particles carry as mass fractions, and the reactions
//! among them, each with its rate law. The file is read when the scene is
//! loaded; every error names the file, the key and the reason.
//!
//! ```toml
//! gas_constant = 1.0                      # R of the mass-action rates' temperature
//! species = [
//!     { name = "fuel", molar_mass = 1.0, cv = 5.0, energy = 50.0 },
//!     { name = "products", molar_mass = 1.0, cv = 5.0, energy = 0.0 },
//! ]
//! [[reactions]]
//! reactants = { fuel = 1 }
//! products = { products = 1 }
//! rate = { law = "arrhenius", k = 16.4397, order = 1.0, activation = 20.0 }
//! ```
//!
//! The one-step laws (`arrhenius`, `pressure`, `lee_tarver`) drive a single
//! reaction, reactant → product, whose progress is the reacted fraction λ =
//! Y_product of a heat-releasing or condensed-explosive material. The
//! `mass_action` law is for several elementary reactions among several
//! species of an ideal-gas mixture (`materials::gas_mixture`): each species
//! then has a molar mass W, a specific heat c_v and an energy of formation
//! per unit mass, and the temperature is T = (e − Σ Y_k e_k) / Σ Y_k c_v,k.

use crate::effects::FileError;
use crate::table::bounded;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A reaction mechanism: its species and the reactions among them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mechanism {
    /// The species, in the order of the composition; every particle starts as the first.
    pub species: Vec<Species>,
    /// The reactions among the species, each with its rate law.
    pub reactions: Vec<Reaction>,
    /// The universal gas constant in the mechanism's units.
    #[serde(default = "unit")]
    pub gas_constant: f64,
}

fn unit() -> f64 {
    1.0
}

/// A species of the mechanism.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// Its name, also the name of its output column.
    pub name: String,
    /// W, the molar mass (1 by default).
    #[serde(default = "unit")]
    pub molar_mass: f64,
    /// Specific heat at constant volume (per unit mass); needed by gas mixtures.
    #[serde(default)]
    pub cv: Option<f64>,
    /// Energy of formation per unit mass (the chemical energy it holds).
    #[serde(default)]
    pub energy: f64,
}

/// One reaction, reactants → products, with its rate law.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reaction {
    /// Stoichiometric coefficients by species name.
    pub reactants: BTreeMap<String, f64>,
    /// Stoichiometric coefficients of the products by species name.
    pub products: BTreeMap<String, f64>,
    /// How fast the reaction goes.
    pub rate: RateLaw,
}

/// How fast a reaction goes. λ is the reacted fraction of a one-step law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum RateLaw {
    /// dλ/dt = k (1 − λ)^ν exp(−E_a ρ/p): the one-step law of the detonation
    /// literature (Fickett & Davis, *Detonation*, 1979), E_a in units of p/ρ.
    Arrhenius {
        /// k, the rate constant (per unit time).
        k: f64,
        /// ν, the order in the unreacted fraction 1 − λ (1 by default).
        #[serde(default = "unit")]
        order: f64,
        /// E_a, in units of p/ρ (0 by default).
        #[serde(default)]
        activation: f64,
    },
    /// dλ/dt = G p^b (1 − λ)^ν: the pressure-dependent rate of JWL++
    /// (Souers et al., Propellants Explos. Pyrotech. 25, 54, 2000).
    Pressure {
        /// G, the rate coefficient.
        g: f64,
        /// b, the exponent of the pressure.
        b: f64,
        /// ν, the order in the unreacted fraction 1 − λ (1 by default).
        #[serde(default = "unit")]
        order: f64,
    },
    /// Lee–Tarver ignition and growth, its three terms:
    /// dλ/dt = I (1 − λ)^b (ρ/ρ₀ − 1 − a)^x           for λ < λ_ig,max
    ///       + G₁ (1 − λ)^c λ^d p^y                    for λ < λ_G1,max
    ///       + G₂ (1 − λ)^e λ^g p^z                    for λ > λ_G2,min
    /// (Tarver, Hallquist & Erickson, 8th Symposium (Int.) on Detonation, 1985).
    LeeTarver(LeeTarver),
    /// An elementary reaction of the law of mass action: its rate of
    /// progress is A T^b exp(−E_a/T) Π_k (ρ Y_k / W_k)^ν'_k over its
    /// reactants, E_a in units of T (the gas constant is in T).
    MassAction {
        /// A, the pre-exponential factor.
        a: f64,
        /// b, the exponent of the temperature (may be negative; 0 by default).
        #[serde(default)]
        b: f64,
        /// E_a, in units of T (0 by default).
        #[serde(default)]
        activation: f64,
    },
}

/// The parameters of Lee–Tarver ignition and growth (`RateLaw::LeeTarver`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeeTarver {
    /// I, the ignition coefficient.
    pub i: f64,
    /// b, the ignition term's exponent of 1 − λ.
    pub b: f64,
    /// a, the compression ρ/ρ₀ − 1 the ignition term needs to exceed.
    pub a: f64,
    /// x, the ignition term's exponent of the compression ρ/ρ₀ − 1 − a.
    pub x: f64,
    /// G₁, the first growth term's coefficient.
    pub g1: f64,
    /// c, the first growth term's exponent of 1 − λ.
    pub c: f64,
    /// d, the first growth term's exponent of λ.
    pub d: f64,
    /// y, the first growth term's exponent of p.
    pub y: f64,
    /// G₂, the second growth term's coefficient.
    pub g2: f64,
    /// e, the second growth term's exponent of 1 − λ.
    pub e: f64,
    /// g, the second growth term's exponent of λ.
    pub g: f64,
    /// z, the second growth term's exponent of p.
    pub z: f64,
    /// λ_ig,max: the ignition term runs while λ is below it.
    pub ignition_max: f64,
    /// λ_G1,max: the first growth term runs while λ is below it.
    pub growth1_max: f64,
    /// λ_G2,min: the second growth term runs once λ is above it.
    pub growth2_min: f64,
    /// The unreacted explosive's initial density, the reference of the compression.
    pub rho0: f64,
}

impl RateLaw {
    /// Whether the law is a one-step law of the reacted fraction.
    pub fn is_one_step(&self) -> bool {
        !matches!(self, RateLaw::MassAction { .. })
    }

    /// The parameters as (key, value).
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        match *self {
            RateLaw::Arrhenius {
                k,
                order,
                activation,
            } => vec![("k", k), ("order", order), ("activation", activation)],
            RateLaw::Pressure { g, b, order } => vec![("g", g), ("b", b), ("order", order)],
            RateLaw::LeeTarver(l) => vec![
                ("i", l.i),
                ("b", l.b),
                ("a", l.a),
                ("x", l.x),
                ("g1", l.g1),
                ("c", l.c),
                ("d", l.d),
                ("y", l.y),
                ("g2", l.g2),
                ("e", l.e),
                ("g", l.g),
                ("z", l.z),
                ("ignition_max", l.ignition_max),
                ("growth1_max", l.growth1_max),
                ("growth2_min", l.growth2_min),
                ("rho0", l.rho0),
            ],
            RateLaw::MassAction { a, b, activation } => {
                vec![("a", a), ("activation", activation), ("b", b)]
            }
        }
    }

    fn validate(&self) -> Result<(), (String, String)> {
        for (key, value) in self.parameters() {
            // a temperature exponent may be negative; nothing else may
            let signed = key == "b" && matches!(self, RateLaw::MassAction { .. });
            if !(value.is_finite() && (signed || value >= 0.0)) {
                return Err((
                    key.into(),
                    format!("must be non-negative and finite (got {value})"),
                ));
            }
        }
        if let RateLaw::LeeTarver(l) = self {
            if l.rho0 <= 0.0 {
                return Err(("rho0".into(), format!("must be positive (got {})", l.rho0)));
            }
            for (key, value) in [
                ("ignition_max", l.ignition_max),
                ("growth1_max", l.growth1_max),
                ("growth2_min", l.growth2_min),
            ] {
                if value > 1.0 {
                    return Err((key.into(), format!("must lie in [0, 1] (got {value})")));
                }
            }
        }
        Ok(())
    }
}

/// Columns of every particle, which a species may not be named after.
const RESERVED: [&str; 13] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "m",
    "rho",
    "p",
    "e",
    "h",
    "temperature",
    "material",
];

/// Where a scene's mechanism comes from: a file (relative to the scene's
/// folder), read on load, or a table written in the scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum MechanismSource {
    /// A mechanism file, relative to the scene's folder.
    File(PathBuf),
    /// The mechanism itself: a table in the scene, or a file once read.
    Inline(Mechanism),
}

/// A string is a file, a table a mechanism, read field by field so that an
/// error in the table names its field (an untagged enum would only say
/// that no variant matched).
impl<'de> Deserialize<'de> for MechanismSource {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Source;
        impl<'de> serde::de::Visitor<'de> for Source {
            type Value = MechanismSource;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a mechanism file's name or a mechanism table")
            }
            fn visit_str<E: serde::de::Error>(self, path: &str) -> Result<Self::Value, E> {
                Ok(MechanismSource::File(PathBuf::from(path)))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<Self::Value, A::Error> {
                Mechanism::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(MechanismSource::Inline)
            }
        }
        deserializer.deserialize_any(Source)
    }
}

impl Mechanism {
    /// Parses and validates the text of the mechanism file at `path` (which
    /// names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, FileError> {
        // a key or reason may echo a name of any length
        let fail = |key: String, reason: String| FileError {
            file: path.to_path_buf(),
            key: bounded(&key),
            reason: bounded(&reason),
        };
        let mechanism: Mechanism = crate::table::parse(text).map_err(|e| fail(e.key, e.reason))?;
        mechanism
            .validate()
            .map_err(|(key, reason)| fail(key, reason))?;
        Ok(mechanism)
    }

    /// The index of the species called `name`.
    pub fn species_id(&self, name: &str) -> Option<usize> {
        self.species.iter().position(|s| s.name == name)
    }

    /// Whether the mechanism is one reaction with a one-step law.
    pub fn one_step(&self) -> Option<RateLaw> {
        match &self.reactions[..] {
            [reaction] if reaction.rate.is_one_step() => Some(reaction.rate),
            _ => None,
        }
    }

    /// The rate constants k_0, k_1, … when the mechanism is a chain of
    /// first-order reactions without activation, species j → species j + 1
    /// at dY_j+1/dt = k_j Y_j (a one-step Arrhenius law of order 1 with
    /// E_a = 0, or mass action with b = 0 and E_a = 0), with distinct
    /// constants: its constant-volume reactor then has a closed form
    /// (Bateman's). `None` otherwise.
    pub fn first_order_chain(&self) -> Option<Vec<f64>> {
        let link = |j: usize, reaction: &Reaction| {
            let one = |terms: &BTreeMap<String, f64>, k: usize| {
                self.species
                    .get(k)
                    .is_some_and(|s| terms.len() == 1 && terms.get(&s.name) == Some(&1.0))
            };
            let k = match reaction.rate {
                RateLaw::Arrhenius {
                    k,
                    order,
                    activation,
                } if order == 1.0 && activation == 0.0 => k,
                RateLaw::MassAction { a, b, activation } if b == 0.0 && activation == 0.0 => a,
                _ => return None,
            };
            (one(&reaction.reactants, j) && one(&reaction.products, j + 1)).then_some(k)
        };
        if self.reactions.len() + 1 != self.species.len() {
            return None;
        }
        let rates: Vec<f64> = self
            .reactions
            .iter()
            .enumerate()
            .map(|(j, reaction)| link(j, reaction))
            .collect::<Option<_>>()?;
        // Bateman's sums divide by k_l − k_j: equal constants have another form
        let distinct = rates
            .iter()
            .enumerate()
            .all(|(j, &a)| a > 0.0 && rates[..j].iter().all(|&b| (a - b).abs() > 1e-6 * a.max(b)));
        distinct.then_some(rates)
    }

    /// The first rule the mechanism breaks, as (key, reason).
    pub fn validate(&self) -> Result<(), (String, String)> {
        let fail = |key: String, reason: String| Err((key, reason));
        if self.species.is_empty() {
            return fail("species".into(), "at least one species is needed".into());
        }
        if !(self.gas_constant > 0.0 && self.gas_constant.is_finite()) {
            return fail(
                "gas_constant".into(),
                format!("must be positive and finite (got {})", self.gas_constant),
            );
        }
        for k in 0..self.species.len() {
            self.validate_species(k)?;
        }
        if self.reactions.is_empty() {
            return fail("reactions".into(), "at least one reaction is needed".into());
        }
        for r in 0..self.reactions.len() {
            self.validate_reaction(r)?;
        }
        Ok(())
    }

    /// The first rule species k breaks, as (key, reason).
    fn validate_species(&self, k: usize) -> Result<(), (String, String)> {
        let fail = |key: String, reason: String| Err((key, reason));
        let species = &self.species[k];
        let key = |field: &str| format!("species[{k}].{field}");
        let identifier = |c: char| c.is_ascii_alphanumeric() || c == '_';
        if species.name.is_empty() || !species.name.chars().all(identifier) {
            return fail(
                key("name"),
                format!(
                    "`{}` must be letters, digits and underscores (a column name)",
                    species.name
                ),
            );
        }
        if RESERVED.contains(&species.name.as_str()) {
            return fail(
                key("name"),
                format!("`{}` is the name of a particle column", species.name),
            );
        }
        if self.species[..k].iter().any(|s| s.name == species.name) {
            return fail(key("name"), format!("`{}` is named twice", species.name));
        }
        if !(species.molar_mass > 0.0 && species.molar_mass.is_finite()) {
            return fail(
                key("molar_mass"),
                format!("must be positive and finite (got {})", species.molar_mass),
            );
        }
        if let Some(cv) = species.cv {
            if !(cv > 0.0 && cv.is_finite()) {
                return fail(key("cv"), format!("must be positive and finite (got {cv})"));
            }
        }
        if !species.energy.is_finite() {
            return fail(
                key("energy"),
                format!("must be finite (got {})", species.energy),
            );
        }
        Ok(())
    }

    /// The first rule reaction r breaks, as (key, reason): a valid rate,
    /// known species with positive coefficients, mass conserved, and a
    /// one-step law alone in a two-species mechanism.
    fn validate_reaction(&self, r: usize) -> Result<(), (String, String)> {
        let fail = |key: String, reason: String| Err((key, reason));
        let reaction = &self.reactions[r];
        let key = |field: &str| format!("reactions[{r}].{field}");
        reaction
            .rate
            .validate()
            .map_err(|(field, reason)| (key(&format!("rate.{field}")), reason))?;
        let mut mass = [0.0; 2];
        for (side, (field, terms)) in [
            ("reactants", &reaction.reactants),
            ("products", &reaction.products),
        ]
        .into_iter()
        .enumerate()
        {
            if terms.is_empty() {
                return fail(key(field), "must name at least one species".into());
            }
            for (name, &coefficient) in terms {
                let Some(id) = self.species_id(name) else {
                    return fail(
                        key(&format!("{field}.{name}")),
                        format!("unknown species `{name}`"),
                    );
                };
                if !(coefficient > 0.0 && coefficient.is_finite()) {
                    return fail(
                        key(&format!("{field}.{name}")),
                        format!(
                            "a stoichiometric coefficient must be positive (got {coefficient})"
                        ),
                    );
                }
                mass[side] += coefficient * self.species[id].molar_mass;
            }
        }
        if (mass[0] - mass[1]).abs() > 1e-9 * mass[0].max(mass[1]) {
            return fail(
                key("products"),
                format!(
                    "does not conserve mass: the reactants weigh {} and the products {} (Σ ν W)",
                    mass[0], mass[1]
                ),
            );
        }
        if reaction.rate.is_one_step() {
            if self.species.len() != 2 {
                return fail(
                    "species".into(),
                    "a one-step law's mechanism has two species, the reactant and the product"
                        .into(),
                );
            }
            if self.reactions.len() != 1 {
                return fail(
                    key("rate.law"),
                    "a one-step law drives the only reaction of its mechanism (use `mass_action` for several)".into(),
                );
            }
            let single = |terms: &BTreeMap<String, f64>| {
                terms.len() == 1 && terms.values().all(|&c| c == 1.0)
            };
            if !(single(&reaction.reactants) && single(&reaction.products))
                || reaction.reactants.keys().eq(reaction.products.keys())
            {
                return fail(
                    key("reactants"),
                    "a one-step law turns one species into another, one to one".into(),
                );
            }
        } else if let Some(k) = self.species.iter().position(|s| s.cv.is_none()) {
            return fail(
                format!("species[{k}].cv"),
                "a mass-action mechanism needs every species' cv (its temperature)".into(),
            );
        }
        Ok(())
    }
}
