//! Finite-rate kinetics: the particles of one reacting material carry the
//! mass fractions Y_k of the species of a reaction mechanism
//! (`mechanism`, a file under `studies/mechanisms/`), which change by its
//! reactions' rates. They move with the particle (SPH is Lagrangian: there
//! is no advection error) and are written out as columns named after the
//! species. A one-step law (`one_step`) drives the reacted fraction λ of a
//! heat-releasing or condensed-explosive material; mass-action reactions
//! (`mass_action`) drive the composition of an ideal-gas mixture.
//!
//! **Splitting.** The reactions advance in a pass of their own before each
//! density pass, over the time since the last evaluation, at the particle's
//! density and energy (ρ of the last evaluation, e predicted for the end of
//! the step): each particle is a constant-volume, adiabatic reactor for that
//! interval. The energy e includes the chemical energy, so reacting at
//! constant e conserves the total energy exactly. The integration is
//! implicit with error control (`integrator`), so the hydrodynamic step is
//! never limited by the chemistry: a stiff reaction takes more substeps
//! inside it.

pub mod integrator;
pub mod mass_action;
pub mod mechanism;
pub mod one_step;

use super::{
    reacting_material, Context, Effect, EffectSpec, Evaluation, Fault, FileError, ReadFile,
};
use crate::materials::{Explosive, MaterialState, Materials, MixtureProperties, REACTED_FRACTION};
use crate::particles::Particles;
use crate::ranks::bytes_of;
use crate::table::bounded;
use integrator::{integrate, Substeps};
use mass_action::{MassAction, MassActionReactor};
use mechanism::{Mechanism, MechanismSource, RateLaw};
use one_step::OneStep;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// `[effects.kinetics]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KineticsSpec {
    /// The mechanism file (relative to the scene's folder) or table.
    pub mechanism: MechanismSource,
    /// The largest error of a mass fraction a substep may make.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// The reacting material it drives, needed only when the scene has several.
    #[serde(default)]
    pub material: Option<String>,
}

fn default_tolerance() -> f64 {
    1e-8
}

/// The smallest tolerance f64 can honour: a mass fraction near 1 holds
/// about 16 digits, so below this the substeps would chase round-off.
pub const MIN_TOLERANCE: f64 = 1e-14;

/// Why a kinetics tolerance cannot be used, if it cannot: it must lie in
/// [MIN_TOLERANCE, 0.1).
pub fn check_tolerance(tolerance: f64) -> Result<(), String> {
    if (MIN_TOLERANCE..0.1).contains(&tolerance) {
        Ok(())
    } else {
        Err(format!(
            "a kinetics tolerance must lie in [{MIN_TOLERANCE:e}, 0.1) (got {tolerance:e}): \
             below {MIN_TOLERANCE:e} a mass fraction's round-off exceeds it"
        ))
    }
}

impl KineticsSpec {
    /// The mechanism (read from its file when the scene was loaded).
    pub fn mechanism(&self) -> Option<&Mechanism> {
        match &self.mechanism {
            MechanismSource::Inline(mechanism) => Some(mechanism),
            MechanismSource::File(_) => None,
        }
    }

    /// (k, ν, E_a) of a one-step Arrhenius mechanism.
    pub fn arrhenius(&self) -> Option<(f64, f64, f64)> {
        match self.mechanism()?.one_step()? {
            RateLaw::Arrhenius {
                k,
                order,
                activation,
            } => Some((k, order, activation)),
            _ => None,
        }
    }

    /// The product species of a one-step mechanism, whose mass fraction is λ.
    pub fn product(&self) -> Option<&str> {
        let mechanism = self.mechanism()?;
        mechanism.one_step()?;
        mechanism.reactions[0]
            .products
            .keys()
            .next()
            .map(String::as_str)
    }

    /// The condensed explosive it drives (a `reacting` material of JWL
    /// products and an unreacted explosive) and that material's id.
    pub fn explosive(&self, context: &Context) -> Result<(Explosive, usize), (String, String)> {
        let id = self.material(context)?;
        let explosive = context
            .materials
            .explosive(id)
            .map_err(|reason| ("material".to_string(), reason))?;
        Ok((explosive, id))
    }

    fn material(&self, context: &Context) -> Result<usize, (String, String)> {
        reacting_material(self.material.as_deref(), context, "mixture", |id| {
            mixture_kind(context.materials, id).is_some()
        })
    }
}

/// Which laws a material can react by, from what its EOS reads:
/// `Some(true)` for the one-step laws (an EOS of λ alone), `Some(false)` for
/// mass action (an EOS of a gas mixture's properties).
fn mixture_kind(materials: &Materials, id: usize) -> Option<bool> {
    match materials.reads(id) {
        [REACTED_FRACTION] => Some(true),
        reads if reads == MixtureProperties::NAMES => Some(false),
        _ => None,
    }
}

impl EffectSpec for KineticsSpec {
    type Effect = Kinetics;

    fn load_files(&mut self, read: &ReadFile) -> Result<(), FileError> {
        if let MechanismSource::File(path) = &self.mechanism {
            let (path, text) = read(path).map_err(|e| FileError {
                file: std::path::PathBuf::new(),
                key: "mechanism".into(),
                reason: format!(
                    "cannot read the mechanism file {}: {}",
                    e.file.display(),
                    e.reason
                ),
            })?;
            let mechanism = Mechanism::parse(&text, &path)?;
            self.mechanism = MechanismSource::Inline(mechanism);
        }
        Ok(())
    }

    fn validate(&self, context: &Context) -> Result<(), (String, String)> {
        let Some(mechanism) = self.mechanism() else {
            return Err(("mechanism".into(), "the mechanism file was not read".into()));
        };
        mechanism
            .validate()
            .map_err(|(key, reason)| (format!("mechanism.{}", bounded(&key)), bounded(&reason)))?;
        check_tolerance(self.tolerance).map_err(|reason| ("tolerance".to_string(), reason))?;
        let id = self.material(context)?;
        let name = context.materials.name(id);
        let one_step = mechanism.one_step().is_some();
        match mixture_kind(context.materials, id) {
            None => Err((
                "material".into(),
                format!("`{name}` has no mixture EOS: one that reads a reacted fraction or a gas mixture's composition (eos.kind = \"heat_release\", \"reacting\", \"equilibrium\" or \"gas_mixture\")"),
            )),
            Some(true) if !one_step => Err((
                "material".into(),
                format!("`{name}` reacts by a reacted fraction: its mechanism must be one reaction with a one-step law"),
            )),
            Some(false) if one_step => Err((
                "material".into(),
                format!("`{name}` is a gas mixture: its mechanism's reactions must be mass action"),
            )),
            _ => Ok(()),
        }
    }

    fn advances(&self, material: usize, context: &Context) -> bool {
        self.material(context) == Ok(material)
    }

    fn build(&self, context: &Context) -> Kinetics {
        let material = self.material(context).expect("validated");
        let mechanism = self.mechanism().expect("validated");
        let law = match mechanism.one_step() {
            Some(law) => {
                let reaction = &mechanism.reactions[0];
                let species = |terms: &std::collections::BTreeMap<String, f64>| {
                    let name = terms.keys().next().expect("validated");
                    mechanism.species_id(name).expect("validated")
                };
                Law::OneStep {
                    law,
                    reactant: species(&reaction.reactants),
                    product: species(&reaction.products),
                }
            }
            None => Law::MassAction(MassAction::new(mechanism)),
        };
        Kinetics {
            law,
            materials: context.materials.clone(),
            material: material as u32,
            species: mechanism.species.iter().map(|s| s.name.clone()).collect(),
            tolerance: self.tolerance,
            composition: Vec::new(),
            substeps: Substeps::default(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Law {
    /// λ = Y_product; Y_reactant = 1 − λ.
    OneStep {
        law: RateLaw,
        reactant: usize,
        product: usize,
    },
    MassAction(MassAction),
}

/// Finite-rate kinetics: the composition Y_k of each particle of the material it drives.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinetics {
    law: Law,
    materials: Materials,
    material: u32,
    species: Vec<String>,
    tolerance: f64,
    /// Y_k of particle i at i × species + k (zero for other materials).
    composition: Vec<f64>,
    substeps: Substeps,
}

impl Kinetics {
    /// The mechanism's species, in order (the particles' column names).
    pub fn species(&self) -> &[String] {
        &self.species
    }

    /// The material the kinetics drives.
    pub fn material(&self) -> usize {
        self.material as usize
    }

    /// The composition every particle of the material starts from: the
    /// mechanism's first species alone.
    pub fn initial_composition(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.species.len()];
        y[0] = 1.0;
        y
    }

    /// The material state (ρ, e) of a particle as it starts: all of the
    /// mechanism's first species.
    pub fn initial_state(&self, rho: f64, e: f64) -> MaterialState {
        let mut y = vec![0.0; self.species.len()];
        y[0] = 1.0;
        self.material_state_of(&y, rho, e)
    }

    /// The material state (ρ, e) with composition `y`, as the EOS reads it.
    pub fn material_state_of(&self, y: &[f64], rho: f64, e: f64) -> MaterialState {
        let mut state = MaterialState::new(rho, e);
        self.read_composition(y, &mut state);
        state
    }

    /// What the EOS reads of composition `y`: λ, or the mixture's properties.
    #[inline]
    fn read_composition(&self, y: &[f64], state: &mut MaterialState) {
        match &self.law {
            // the material reads λ alone, or the mixture's properties in their order
            Law::OneStep { product, .. } => state.extra[0] = y[*product],
            Law::MassAction(mechanism) => {
                let values = mechanism.mixture(y).values();
                state.extra[..values.len()].copy_from_slice(&values);
            }
        }
    }

    /// Advances a constant-volume reactor's composition `y` over `duration`
    /// at (ρ, e) to `tolerance`, by the integrator every particle uses; a
    /// composition that cannot be integrated becomes NaN.
    pub fn react_at(
        &self,
        y: &mut [f64],
        duration: f64,
        rho: f64,
        e: f64,
        tolerance: f64,
    ) -> Substeps {
        let material = self.material as usize;
        let outcome = match &self.law {
            Law::OneStep {
                law,
                reactant,
                product,
            } => {
                let reactor = OneStep {
                    law: *law,
                    materials: &self.materials,
                    material,
                    rho,
                    e,
                };
                integrate(&reactor, &[y[*product]], duration, tolerance).map(
                    |([lambda], counts)| {
                        (y[*reactant], y[*product]) = (1.0 - lambda, lambda);
                        counts
                    },
                )
            }
            Law::MassAction(mechanism) => {
                let reactor = MassActionReactor { mechanism, rho, e };
                integrate(&reactor, &y.to_vec(), duration, tolerance).map(|(next, counts)| {
                    y.copy_from_slice(&next);
                    counts
                })
            }
        };
        outcome.unwrap_or_else(|counts| {
            y.fill(f64::NAN);
            counts
        })
    }
}

impl Effect for Kinetics {
    type PairSum = ();

    /// Every particle of the material starts as the mechanism's first species.
    fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        let n = self.species.len();
        self.composition = vec![0.0; particles.len() * n];
        for (y, &id) in self.composition.chunks_mut(n).zip(&particles.material) {
            if id == self.material {
                y[0] = 1.0;
            }
        }
    }

    fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        let mut composition = std::mem::take(&mut self.composition);
        let this = &*self;
        let p = particles;
        let counts = (
            composition.par_chunks_mut(this.species.len()),
            &p.rho,
            &p.e,
            &p.material,
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(evaluation.particles_per_task(p.len()))
            .map(|(i, (y, &rho, &e, &id))| match evaluation.elapsed(i) {
                // past the wall-time limit the run stops after this pass (the
                // clock is read only where an integration would follow)
                Some(duration)
                    if id == this.material
                        && duration > 0.0
                        && evaluation.owns(i)
                        && !evaluation.past_deadline() =>
                {
                    this.react_at(y, duration, rho, e, this.tolerance)
                }
                _ => Substeps::default(),
            })
            .reduce(Substeps::default, |a, b| a + b);
        self.composition = composition;
        let mut counts = [counts.taken, counts.rejected];
        evaluation.sum_over_processes(&mut counts);
        let [taken, rejected] = counts;
        self.substeps = self.substeps + Substeps { taken, rejected };
    }

    fn shared_fields<'a>(&'a mut self, out: &mut Vec<&'a mut [u8]>) {
        let len = self.composition.len();
        out.push(bytes_of(&mut self.composition, len));
    }

    #[inline]
    fn material_state(&self, i: usize, material: u32, state: &mut MaterialState) {
        if material != self.material {
            return;
        }
        let n = self.species.len();
        self.read_composition(&self.composition[i * n..(i + 1) * n], state);
    }

    fn fault(&self, i: usize) -> Option<Fault> {
        let n = self.species.len();
        let y = &self.composition[i * n..(i + 1) * n];
        if y.iter().any(|y| !y.is_finite()) {
            return Some(Fault {
                quantity: "mass fractions",
                value: f64::NAN,
                reason: "the stiff integration of the composition did not converge",
            });
        }
        if let Some(&value) = y.iter().find(|&&y| !(-1e-9..=1.0 + 1e-9).contains(&y)) {
            return Some(Fault {
                quantity: "mass fraction",
                value,
                reason: "a mass fraction lies outside [0, 1]",
            });
        }
        let sum: f64 = y.iter().sum();
        // the other materials' particles carry no composition
        if (sum - 1.0).abs() > 1e-9 && sum != 0.0 {
            return Some(Fault {
                quantity: "mass fractions",
                value: sum,
                reason: "the mass fractions do not sum to 1",
            });
        }
        None
    }

    fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        let n = self.species.len();
        for (k, name) in self.species.iter().enumerate() {
            let column = self
                .composition
                .iter()
                .skip(k)
                .step_by(n)
                .copied()
                .collect();
            out.push((name.clone(), column));
        }
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        out.push(("kinetics_substeps", self.substeps.taken));
        out.push(("kinetics_rejected", self.substeps.rejected));
    }
}
