//! The physics a scene can switch on, one file per effect, each behind the
//! same contract: its scene table (`EffectSpec`: serde type, defaults,
//! validation naming the key) and the effect itself (`Effect`: the fields it
//! owns, its part in each stage of a step, its time-step criterion, its
//! fault checks and its counters). The solver runs its stages over whatever
//! set of effects it is given and names none of them.
//!
//! A set of effects is itself an effect: `Option<E>` (absent: nothing runs,
//! nothing is allocated), pairs `(A, B)` and `()`. The set a scene can ask
//! for is `Registered`, made by the `registry!` line below; adding an effect
//! is one file and one line there. Dispatch is static: the pair loop is
//! compiled for the set, so an absent effect costs a test of `None`.

#[macro_use]
mod registry;
pub mod burn;
pub mod conduction;
pub mod conduction_switch;
mod evaluation;
pub mod kinetics;
pub mod smoothing;
pub mod switch;
pub mod viscosity;
pub mod viscosity_switch;

pub use evaluation::Evaluation;

use crate::density::DensityState;
use crate::kernel::KernelAt;
use crate::materials::{Eos, MaterialState, Materials};
use crate::particles::Particles;
use crate::space::Vector;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

// The registry: one line per effect a scene can switch on.
registry! {
    viscosity: viscosity::ViscositySpec,
    conduction: conduction::ConductionSpec,
    adaptive_h: smoothing::AdaptiveSmoothingSpec,
    burn: burn::BurnSpec,
    kinetics: kinetics::KineticsSpec,
}

/// What a scene table is checked against and built with.
#[derive(Clone, Copy, Debug)]
pub struct Context<'a> {
    /// The scene's dimension D.
    pub dim: usize,
    /// The scene's materials.
    pub materials: &'a Materials,
}

/// Why a file an effect's table names (a mechanism) could not be used.
#[derive(Clone, Debug, PartialEq)]
pub struct FileError {
    /// The file's path, joined to the scene's folder.
    pub file: PathBuf,
    /// The key inside the file ("" for the whole file).
    pub key: String,
    /// What is wrong with it.
    pub reason: String,
}

/// An effect's scene table, `[effects.<name>]`.
pub trait EffectSpec: Clone + std::fmt::Debug + PartialEq + Serialize + DeserializeOwned {
    /// The effect the table builds.
    type Effect: Effect;
    /// Reads the files the table names, relative to the scene's `folder`,
    /// into the table (so that the scene's hash covers them).
    fn load_files(&mut self, _folder: &Path) -> Result<(), FileError> {
        Ok(())
    }
    /// The first rule the table breaks, as (key inside the table, reason).
    fn validate(&self, _context: &Context) -> Result<(), (String, String)> {
        Ok(())
    }
    /// The effect of a validated table.
    fn build(&self, context: &Context) -> Self::Effect;
    /// Whether the effect advances the reaction of material `material`.
    fn advances(&self, _material: usize, _context: &Context) -> bool {
        false
    }
}

/// The material a reaction effect drives: the one `named`, or else the
/// scene's only material whose EOS is of the `kind` the effect needs.
pub fn reacting_material(
    named: Option<&str>,
    context: &Context,
    kind: &str,
    is_kind: impl Fn(&Eos) -> bool,
) -> Result<usize, (String, String)> {
    let materials = context.materials;
    if let Some(name) = named {
        return materials
            .id(name)
            .ok_or_else(|| ("material".into(), format!("no material named `{name}`")));
    }
    let candidates: Vec<usize> = (0..materials.len())
        .filter(|&id| is_kind(materials.eos(id)))
        .collect();
    match candidates[..] {
        [id] => Ok(id),
        [] => Err((
            String::new(),
            format!("needs a material with eos.kind = \"{kind}\""),
        )),
        _ => Err((
            "material".into(),
            format!("the scene has several materials of kind `{kind}`: name the one to drive"),
        )),
    }
}

/// A pair i–j of the force pass, as the pair terms see it.
pub struct Pair<'a, const D: usize> {
    /// The particle the pair's terms are summed for (a real one).
    pub i: usize,
    /// May be a wall's mirror particle (j ≥ N); `source_j` is the particle it copies.
    pub j: usize,
    /// c_i and ρ_i, read once per particle rather than once per pair.
    pub c_i: f64,
    /// ρ_i, read once per particle like c_i.
    pub rho_i: f64,
    /// r = |x_i − x_j|, the pair's distance.
    pub r: f64,
    /// r̂_ij = (x_i − x_j)/r.
    pub unit: Vector<D>,
    /// The kernel at h_i.
    pub kernel_i: &'a KernelAt<D>,
    /// w = (v_i − v_j)·r̂_ij, negative when the pair approaches.
    pub w: f64,
    /// ∂W/∂r at h_i and at h_j.
    pub f_i: f64,
    /// ∂W/∂r at h_j.
    pub f_j: f64,
    /// The particles of the pass: the N real ones, then the walls' mirrors.
    pub particles: &'a Particles<D>,
    pub(crate) mirror_sources: &'a [u32],
}

impl<const D: usize> Pair<'_, D> {
    /// The real particle behind j: itself, or the source of a mirror.
    #[inline]
    pub fn source_j(&self) -> usize {
        let n = self.particles.len() - self.mirror_sources.len();
        match self.j.checked_sub(n) {
            Some(k) => self.mirror_sources[k] as usize,
            None => self.j,
        }
    }
}

/// A pair's terms along r̂_ij per unit m_j: dv_i/dt −= m_j push r̂ and
/// de_i/dt += m_j heat w; `signal` is the pair's signal speed for the
/// Courant condition, c_i + c_j − min(w, 0) unless an effect redefines it
/// (the viscosity's, with its β, replaces it).
#[derive(Clone, Copy, Debug)]
pub struct PairForce {
    /// dv_i/dt −= m_j push r̂_ij.
    pub push: f64,
    /// de_i/dt += m_j heat w.
    pub heat: f64,
    /// The pair's signal speed for the Courant condition.
    pub signal: f64,
}

/// A quantity of a particle that is not physical.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    /// What is unphysical, e.g. "mass fraction".
    pub quantity: &'static str,
    /// Its value (NaN when there is none to report).
    pub value: f64,
    /// Why it is not physical.
    pub reason: &'static str,
}

/// One effect's part in the stages of a step. Every hook has a default that
/// does nothing, so an effect writes only the stages it takes part in. The
/// particles an effect sees are the N real ones, followed in the pair pass by
/// mirror copies at walls; the fields an effect owns cover the real ones.
pub trait Effect: Send + Sync {
    /// What the effect sums over a particle's pairs in the force pass.
    type PairSum: Copy + Default + Send + Sync;

    /// Set-up at t = 0: allocate the fields the effect owns.
    fn start<const D: usize>(&mut self, _particles: &Particles<D>) {}

    /// At each evaluation, before the density pass, with the particles'
    /// state from the evaluation before (a pass of its own). A quantity the
    /// effect integrates in time advances for the particles the evaluation
    /// evaluates, each over its own elapsed time.
    fn before_density<const D: usize>(
        &mut self,
        _evaluation: &Evaluation,
        _particles: &Particles<D>,
    ) {
    }

    /// Solves particle i's smoothing length with its density from `h`
    /// (`sums(h)` gives ρ and ∂ρ/∂h): the state and the iterations used, or
    /// `Some(None)` if it does not settle. `None`: h is not this effect's.
    fn solve_smoothing<const D: usize>(
        &self,
        _mass: f64,
        _eta: f64,
        _h: f64,
        _sums: &mut impl FnMut(f64) -> (f64, f64),
    ) -> Option<Option<(DensityState, usize)>> {
        None
    }

    /// The smoothing-length iterations of one density pass.
    fn record_smoothing(&mut self, _iterations: u64) {}

    /// Fills in what particle i, of material `material`, has its EOS read
    /// beyond ρ and e.
    fn material_state(&self, _i: usize, _material: u32, _state: &mut MaterialState) {}

    /// Adds the effect's terms of a pair to `force` and `sum`.
    #[inline]
    fn pair<const D: usize>(
        &self,
        _pair: &Pair<D>,
        _force: &mut PairForce,
        _sum: &mut Self::PairSum,
    ) {
    }

    /// de/dt of particle i beyond the pair forces: from its pair sum, or a
    /// local source.
    #[inline]
    fn heating<const D: usize>(
        &self,
        _i: usize,
        _particles: &Particles<D>,
        _sum: &Self::PairSum,
    ) -> f64 {
        0.0
    }

    /// Keeps what particle i's pairs summed (called once per particle, in order).
    fn record_pairs(&mut self, _i: usize, _sum: Self::PairSum) {}

    /// The largest step particle i may take by this effect's criterion.
    #[inline]
    fn time_step<const D: usize>(&self, _i: usize, _particles: &Particles<D>) -> f64 {
        f64::INFINITY
    }

    /// The first unphysical quantity among the fields the effect owns.
    #[inline]
    fn fault(&self, _i: usize) -> Option<Fault> {
        None
    }

    /// The fields the effect owns, by output column name (copied for output).
    fn fields(&self, _out: &mut Vec<(String, Vec<f64>)>) {}

    /// How often the effect's code ran, by effect name.
    fn counters(&self, _out: &mut Vec<(&'static str, u64)>) {}
}

/// No effect.
impl Effect for () {
    type PairSum = ();
}

/// An effect the scene may leave out: when absent, no hook runs.
impl<E: Effect> Effect for Option<E> {
    type PairSum = E::PairSum;

    fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        if let Some(e) = self {
            e.start(particles)
        }
    }

    fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        if let Some(e) = self {
            e.before_density(evaluation, particles)
        }
    }

    fn solve_smoothing<const D: usize>(
        &self,
        mass: f64,
        eta: f64,
        h: f64,
        sums: &mut impl FnMut(f64) -> (f64, f64),
    ) -> Option<Option<(DensityState, usize)>> {
        self.as_ref()
            .and_then(|e| e.solve_smoothing::<D>(mass, eta, h, sums))
    }

    fn record_smoothing(&mut self, iterations: u64) {
        if let Some(e) = self {
            e.record_smoothing(iterations)
        }
    }

    #[inline]
    fn material_state(&self, i: usize, material: u32, state: &mut MaterialState) {
        if let Some(e) = self {
            e.material_state(i, material, state)
        }
    }

    #[inline]
    fn pair<const D: usize>(&self, pair: &Pair<D>, force: &mut PairForce, sum: &mut E::PairSum) {
        if let Some(e) = self {
            e.pair(pair, force, sum)
        }
    }

    #[inline]
    fn heating<const D: usize>(&self, i: usize, particles: &Particles<D>, sum: &E::PairSum) -> f64 {
        self.as_ref().map_or(0.0, |e| e.heating(i, particles, sum))
    }

    fn record_pairs(&mut self, i: usize, sum: E::PairSum) {
        if let Some(e) = self {
            e.record_pairs(i, sum)
        }
    }

    #[inline]
    fn time_step<const D: usize>(&self, i: usize, particles: &Particles<D>) -> f64 {
        self.as_ref()
            .map_or(f64::INFINITY, |e| e.time_step(i, particles))
    }

    #[inline]
    fn fault(&self, i: usize) -> Option<Fault> {
        self.as_ref().and_then(|e| e.fault(i))
    }

    fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        if let Some(e) = self {
            e.fields(out)
        }
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        if let Some(e) = self {
            e.counters(out)
        }
    }
}

/// Two effects, run in order: A's hooks before B's.
impl<A: Effect, B: Effect> Effect for (A, B) {
    type PairSum = (A::PairSum, B::PairSum);

    fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        self.0.start(particles);
        self.1.start(particles);
    }

    fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        self.0.before_density(evaluation, particles);
        self.1.before_density(evaluation, particles);
    }

    fn solve_smoothing<const D: usize>(
        &self,
        mass: f64,
        eta: f64,
        h: f64,
        sums: &mut impl FnMut(f64) -> (f64, f64),
    ) -> Option<Option<(DensityState, usize)>> {
        self.0
            .solve_smoothing::<D>(mass, eta, h, sums)
            .or_else(|| self.1.solve_smoothing::<D>(mass, eta, h, sums))
    }

    fn record_smoothing(&mut self, iterations: u64) {
        self.0.record_smoothing(iterations);
        self.1.record_smoothing(iterations);
    }

    #[inline]
    fn material_state(&self, i: usize, material: u32, state: &mut MaterialState) {
        self.0.material_state(i, material, state);
        self.1.material_state(i, material, state);
    }

    #[inline]
    fn pair<const D: usize>(&self, pair: &Pair<D>, force: &mut PairForce, sum: &mut Self::PairSum) {
        self.0.pair(pair, force, &mut sum.0);
        self.1.pair(pair, force, &mut sum.1);
    }

    #[inline]
    fn heating<const D: usize>(
        &self,
        i: usize,
        particles: &Particles<D>,
        sum: &Self::PairSum,
    ) -> f64 {
        self.0.heating(i, particles, &sum.0) + self.1.heating(i, particles, &sum.1)
    }

    fn record_pairs(&mut self, i: usize, sum: Self::PairSum) {
        self.0.record_pairs(i, sum.0);
        self.1.record_pairs(i, sum.1);
    }

    #[inline]
    fn time_step<const D: usize>(&self, i: usize, particles: &Particles<D>) -> f64 {
        self.0
            .time_step(i, particles)
            .min(self.1.time_step(i, particles))
    }

    #[inline]
    fn fault(&self, i: usize) -> Option<Fault> {
        self.0.fault(i).or_else(|| self.1.fault(i))
    }

    fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        self.0.fields(out);
        self.1.fields(out);
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        self.0.counters(out);
        self.1.counters(out);
    }
}
