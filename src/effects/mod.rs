//! The physics a scene can switch on, one file per effect, each behind the
//! same contract: its scene table (`EffectSpec`: serde type, defaults,
//! validation naming the key) and the effect itself (`Effect`: the fields it
//! owns, its part in each stage of a step, its time-step criterion, its
//! fault checks and its counters). The solver runs its stages over whatever
//! set of effects it is given and names none of them.
//!
//! A set of effects is itself an effect: a flat struct with one optional
//! field per effect, made by [`effect_set!`](crate::effect_set) (absent:
//! nothing runs, nothing is allocated). The set a scene can ask for is
//! `Registered`, made by the `registry!` line below; adding an effect is one
//! file and one line there. Dispatch is static: the pair loop is compiled
//! for the set, so an absent effect costs a test of `None`.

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
use crate::geometry::Geometry;
use crate::materials::{MaterialState, Materials};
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
    /// What a 1D line stands for (planar in 2D and 3D).
    pub geometry: Geometry,
    /// The scene's materials.
    pub materials: &'a Materials,
}

/// Why a file an effect's table names (a mechanism) could not be used.
#[derive(Clone, Debug, PartialEq)]
pub struct FileError {
    /// The file at fault: the named file's path, joined to the scene's
    /// folder, or empty for the scene itself (the named file cannot be read).
    pub file: PathBuf,
    /// The key inside that file ("" for the whole file); in the scene, the
    /// key inside the effect's table.
    pub key: String,
    /// What is wrong with it.
    pub reason: String,
}

/// How an effect's table reads a file it names (a mechanism): the scene
/// loader's reader, given the path as the table writes it (relative to the
/// scene's folder), returns the file's path joined to that folder and its
/// text, or why it cannot be read (the system's reason, which the effect
/// words). The effects themselves touch no file.
pub type ReadFile<'a> = dyn Fn(&Path) -> Result<(PathBuf, String), FileError> + 'a;

/// An effect's scene table, `[effects.<name>]`.
pub trait EffectSpec: Clone + std::fmt::Debug + PartialEq + Serialize + DeserializeOwned {
    /// The effect the table builds.
    type Effect: Effect;
    /// Reads the files the table names through `read` into the table (so
    /// that the scene's hash covers them).
    fn load_files(&mut self, _read: &ReadFile) -> Result<(), FileError> {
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
/// scene's only material (by id) that `is_kind`, the kind the effect needs.
pub fn reacting_material(
    named: Option<&str>,
    context: &Context,
    kind: &str,
    is_kind: impl Fn(usize) -> bool,
) -> Result<usize, (String, String)> {
    let materials = context.materials;
    if let Some(name) = named {
        return materials
            .id(name)
            .ok_or_else(|| ("material".into(), format!("no material named `{name}`")));
    }
    let candidates: Vec<usize> = (0..materials.len()).filter(|&id| is_kind(id)).collect();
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
    /// ρ_i as the kernel sums gave it (`kernel_rho[i]`), read once per
    /// particle like c_i.
    pub rho_i: f64,
    /// Per particle, the density the kernel sums gave: ρ itself in planar
    /// geometry, the line density ĝ ρ on a radius (`solver::curvilinear`).
    /// Pair terms weigh with it, as the pressure terms do.
    pub kernel_rho: &'a [f64],
    /// r = |x_i − x_j|, the pair's distance.
    pub r: f64,
    /// r̂_ij = (x_i − x_j)/r.
    pub unit: Vector<D>,
    /// W(r, h_i), the kernel at h_i.
    pub value_i: f64,
    /// w = (v_i − v_j)·r̂_ij, negative when the pair approaches.
    pub w: f64,
    /// ∂W/∂r at h_i.
    pub f_i: f64,
    /// ∂W/∂r at h_j.
    pub f_j: f64,
    /// The particles of the pass: the N real ones, then the walls' mirrors.
    pub particles: &'a Particles<D>,
    /// The real particle behind j: j itself, or the particle a mirror copies.
    pub source_j: usize,
}

/// A pair's terms along r̂_ij per unit m_j: dv_i/dt −= m_j push r̂ and
/// de_i/dt += m_j heat w; `signal` is the pair's signal speed for the
/// Courant condition, c_i + c_j − min(w, 0) to begin with, which an effect
/// may raise (the viscosity's, with its β) but never lower: each effect
/// takes the maximum of its own and what it finds, so the order of the
/// effects does not matter.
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

/// How an effect solved a particle's smoothing length with its density.
#[derive(Clone, Copy, Debug)]
pub enum Smoothing {
    /// h is not this effect's: it stays where it is.
    Fixed,
    /// The density state and the iterations it took.
    Solved(DensityState, usize),
    /// The iteration did not settle.
    Unsettled,
}

/// What an external source gives a particle beyond the pair forces: a
/// body force (gravity) and a heating rate (a heat source). The solver's
/// ledger books the momentum and energy it adds, so that conservation is
/// checked net of it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Source<const D: usize> {
    /// dv/dt from the source.
    pub acceleration: Vector<D>,
    /// de/dt from the source.
    pub heating: f64,
}

impl<const D: usize> std::ops::AddAssign for Source<D> {
    fn add_assign(&mut self, other: Self) {
        self.acceleration += other.acceleration;
        self.heating += other.heating;
    }
}

/// One effect's part in the stages of a step. Every hook has a default that
/// does nothing, so an effect writes only the stages it takes part in. The
/// particles an effect sees are the N real ones, followed in the pair pass by
/// mirror copies at walls; the fields an effect owns cover the real ones.
pub trait Effect: Send + Sync {
    /// What the effect sums over a particle's pairs in the force pass
    /// (plain numbers, `Pod`: the sums of a run shared among processes
    /// cross between them as bytes, `ranks`).
    type PairSum: Copy + Default + Send + Sync + bytemuck::Pod;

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

    /// The fields `before_density` advances for the particles the
    /// evaluation `owns` alone, each as the bytes of the N real particles'
    /// values (`ranks::bytes_of`): where the evaluation is shared among
    /// processes, each process advances its own and the solver sends them
    /// to every other after the pass. An effect that names none advances
    /// every particle on every process.
    fn shared_fields<'a>(&'a mut self, _out: &mut Vec<&'a mut [u8]>) {}

    /// At each evaluation, after the density pass, with the inactive
    /// particles the force pass reads predicted to its time
    /// (`Evaluation::read_inactive`; none on one global step): a
    /// coefficient that the pairs read and that advances where it is read
    /// advances here for them.
    fn before_forces<const D: usize>(
        &mut self,
        _evaluation: &Evaluation,
        _particles: &Particles<D>,
    ) {
    }

    /// Solves particle i's smoothing length with its density from `h`
    /// (`sums(h)` gives ρ and ∂ρ/∂h).
    fn solve_smoothing<const D: usize>(
        &self,
        _mass: f64,
        _eta: f64,
        _h: f64,
        _sums: &mut impl FnMut(f64) -> (f64, f64),
    ) -> Smoothing {
        Smoothing::Fixed
    }

    /// The smoothing-length iterations of one density pass.
    fn record_smoothing(&mut self, _iterations: u64) {}

    /// Fills in what particle i, of material `material`, has its EOS read
    /// beyond ρ and e.
    fn material_state(&self, _i: usize, _material: u32, _state: &mut MaterialState) {}

    /// Adds the effect's terms of a pair to `force` and `sum`.
    ///
    /// Every effect's pair terms are compiled into the one pair loop of the
    /// force pass, present or not, so what they hold costs every scene
    /// (`study bench studies/bench_box2d.toml --steps 30`, the viscosity-only
    /// box, force phase 0.38-0.39 s as it is): a branch never taken to a
    /// function not inlined, added to the viscosity's terms, cost 8 to 12 %
    /// (0.42-0.43 s); the same branch inlined and calling nothing 1 to 3 %;
    /// a never-taken sum into per-particle atomic cells 13 % more. An
    /// option's own sums carried in `PairSum` (a gradient and its moment)
    /// raised every scene's peak memory by about 290 bytes per particle.
    /// Keep a pair term to arithmetic that inlines and calls nothing (libm's
    /// `exp` and `cbrt` are calls; `sqrt` is an instruction), and what an
    /// option alone needs out of `PairSum`.
    #[inline]
    fn pair<const D: usize>(
        &self,
        _pair: &Pair<D>,
        _force: &mut PairForce,
        _sum: &mut Self::PairSum,
    ) {
    }

    /// de/dt of particle i that the effect's pair terms exchange with its
    /// neighbours beyond the pair force (the conduction's, from its pair
    /// sum): an exchange, which leaves the total energy as it is.
    #[inline]
    fn pair_heating<const D: usize>(
        &self,
        _i: usize,
        _particles: &Particles<D>,
        _sum: &Self::PairSum,
    ) -> f64 {
        0.0
    }

    /// Whether the effect is an external source (`source`): only then does
    /// the solver ask for it and book what it adds.
    fn has_source(&self) -> bool {
        false
    }

    /// What an external source gives particle i at time `t`: a body force
    /// and a heating rate, whose momentum and energy the ledger books.
    #[inline]
    fn source<const D: usize>(&self, _i: usize, _t: f64, _particles: &Particles<D>) -> Source<D> {
        Source::default()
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
