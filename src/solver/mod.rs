//! One time step: the stages of a rate evaluation (effects' own passes →
//! boundaries and neighbours → density, h and EOS → forces and the effects'
//! pair terms) inside a kick–drift–kick leapfrog, with the time-step control.
//! The stages run over whatever set of effects the solver is given
//! (`effects::Effect`) and name none of them.
//!
//! Every per-particle quantity is gathered by its own particle, and the
//! parallel reductions are minima, maxima and integer counts, so the numbers
//! do not depend on the thread count.

mod audit;
mod boundaries;
pub mod curvilinear;
mod decomposition;
mod density_pass;
mod energy_control;
mod forces;
mod ledger;
mod sources;
mod time_bins;

pub use audit::Breakdown;
pub use decomposition::DecompositionReport;
pub use ledger::Ledger;

use crate::density::{DensityEstimate, DensityState};
use crate::domain::Domain;
use crate::effects::{Effect, Evaluation, Fault, Registered, Source};
use crate::geometry::Geometry;
use crate::kernel::{Kernel, KernelAt};
use crate::materials::{EosOutput, MaterialState, Materials};
use crate::neighbor_list::NeighborList;
use crate::particles::{Particles, CHUNK, SWEEP};
use crate::ranks::Ranks;
use crate::space::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

/// A neighbour list is kept while every support could still grow by this
/// factor within what it covers, so that the h iteration rarely outgrows it.
const H_GROWTH: f64 = 1.05;

/// A time step below this fraction of the time to reach stops the run:
/// time would (nearly) stop advancing.
const MIN_DT_FRACTION: f64 = 1e-12;

/// Rebuilds of the neighbour list within one evaluation before giving up.
const MAX_REBUILDS: usize = 4;

/// Safety factors of the time-step criteria.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStepControl {
    /// dt ≤ C h / v_sig.
    pub courant: f64,
    /// dt ≤ C_f sqrt(h / |a|).
    #[serde(default = "default_force_factor")]
    pub force: f64,
    /// dt ≤ C_e e / |de/dt| while a particle cools: a cold particle beside a
    /// hot one must not be driven below zero energy within one step.
    #[serde(default = "default_energy_factor")]
    pub energy: f64,
    /// A run that would take more steps stops with an error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
    /// A run still stepping after this many seconds (from its set-up) stops with an error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_wall_seconds: Option<f64>,
    /// The largest relative change of the total energy one step may make:
    /// the steps after one that made more are shortened (`energy_control`).
    /// Only for scenes whose energy is conserved (no sources, no inflow),
    /// with a global step (between individual steps the total holds the
    /// predicted states of the particles not stepped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy_tolerance: Option<f64>,
    /// One step for all particles, or each its own (`time_bins`).
    #[serde(default, skip_serializing_if = "StepMode::is_global")]
    pub mode: StepMode,
}

/// `time_step.mode`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StepMode {
    /// Every particle takes the smallest particle's step.
    #[default]
    Global,
    /// Each particle takes a power-of-two fraction of the interval that
    /// its own criteria allow, within a factor 2 of its neighbours'.
    Individual,
}

impl StepMode {
    fn is_global(&self) -> bool {
        *self == Self::Global
    }
}

fn default_force_factor() -> f64 {
    0.25
}

fn default_energy_factor() -> f64 {
    0.3
}

impl TimeStepControl {
    /// The first factor out of (0, 1], as (key, reason).
    pub fn validate(&self) -> Result<(), (String, String)> {
        for (key, value) in [
            ("courant", self.courant),
            ("force", self.force),
            ("energy", self.energy),
        ] {
            if !(value > 0.0 && value <= 1.0) {
                return Err((key.into(), format!("must lie in (0, 1] (got {value})")));
            }
        }
        if self.max_steps == Some(0) {
            return Err(("max_steps".into(), "must be at least 1 (got 0)".into()));
        }
        if let Some(tolerance) = self.energy_tolerance.filter(|t| !(*t > 0.0 && *t < 1.0)) {
            return Err((
                "energy_tolerance".into(),
                format!("must lie in (0, 1) (got {tolerance})"),
            ));
        }
        if self.energy_tolerance.is_some() && self.mode == StepMode::Individual {
            return Err((
                "energy_tolerance".into(),
                "needs mode = \"global\": between individual steps the total energy \
                 holds the predicted states of the particles not stepped"
                    .into(),
            ));
        }
        if let Some(seconds) = self
            .max_wall_seconds
            .filter(|s| !(*s > 0.0 && s.is_finite()))
        {
            return Err((
                "max_wall_seconds".into(),
                format!("must be positive and finite (got {seconds})"),
            ));
        }
        Ok(())
    }
}

/// What the solver is set up with: the box, the kernel, η, the materials
/// and the time-step control.
#[derive(Clone, Debug)]
pub struct SolverConfig<const D: usize> {
    /// The simulation box.
    pub domain: Domain<D>,
    /// The smoothing kernel.
    pub kernel: Kernel<D>,
    /// h = η (m/ρ)^(1/D).
    pub eta: f64,
    /// The materials, indexed by `Particles::material`.
    pub materials: Materials,
    /// The time-step criteria and limits.
    pub time_step: TimeStepControl,
    /// What a 1D line stands for (planar in 2D and 3D).
    pub geometry: Geometry,
    /// What the density sums weigh each particle by.
    pub density: DensityEstimate,
    /// The processes the run's pair passes are shared among
    /// (`ranks::Alone`: this one alone).
    pub ranks: Arc<dyn Ranks>,
}

/// Wall-clock seconds spent in each phase of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTimings {
    /// Keeping, checking and rebuilding the neighbour list.
    pub neighbors: f64,
    /// The density pass, with the EOS.
    pub density: f64,
    /// The force pass, with the effects' pair terms.
    pub forces: f64,
    /// The effects' own passes (a reaction's).
    pub effects: f64,
    /// The leapfrog's kicks and drifts, and the bookkeeping between steps.
    pub integration: f64,
}

impl PhaseTimings {
    /// The time spent since `earlier` was read.
    pub fn minus(&self, earlier: &Self) -> Self {
        Self {
            neighbors: self.neighbors - earlier.neighbors,
            density: self.density - earlier.density,
            forces: self.forces - earlier.forces,
            effects: self.effects - earlier.effects,
            integration: self.integration - earlier.integration,
        }
    }

    /// The seconds spent in all phases together.
    pub fn total(&self) -> f64 {
        self.neighbors + self.density + self.forces + self.effects + self.integration
    }
}

/// The SPH solver: the particles, the effects acting on them, and the
/// leapfrog that advances them in time.
pub struct Solver<const D: usize, E: Effect = Registered> {
    config: SolverConfig<D>,
    effects: E,
    particles: Particles<D>,
    time: f64,
    steps: u64,
    /// Σ over the steps of the particles each evaluated.
    particle_steps: u64,
    dt_next: f64,
    /// The particle whose criteria set `dt_next`.
    dt_limiting: usize,
    /// When the solver was set up, for `max_wall_seconds`.
    started: Instant,
    /// The first finite step, the scale of a collapse.
    dt_first: f64,
    /// Half-step velocity and energy of the leapfrog.
    v_half: Vec<Vector<D>>,
    e_half: Vec<f64>,
    timings: PhaseTimings,
    /// Kept across steps while it covers every support.
    neighbors: Option<NeighborList<D>>,
    neighbor_list_builds: u64,
    /// The walls' and the centre's mirrors, kept with the neighbour list.
    mirror_plan: boundaries::MirrorPlan,
    /// Per particle (mirrors included), from the density pass for the pair passes.
    force_terms: Vec<ForceTerms<D>>,
    /// A radius's smoothed measure (none for a planar scene).
    line: Option<curvilinear::LineMeasure>,
    /// Per particle (mirrors included), the density Σ m W the kernel sums
    /// gave: ρ itself where planar, the line density ĝ ρ on a radius.
    kernel_rho: Vec<f64>,
    /// Per particle, the h a density solve tried beyond its row (0 if none).
    outgrown: Vec<f64>,
    /// Per particle, dρ/dt at the latest rate evaluation (force pass), and
    /// (with a global step) that evaluation's time: the h solve starts from
    /// h carried along by the continuity equation, so that it rarely needs
    /// a second iteration.
    density_rate: Vec<f64>,
    rates_time: Option<f64>,
    /// Each particle's place on the timeline, with individual steps (from
    /// the first step on).
    bins: Option<time_bins::TimeBins>,
    /// Per particle, what the effects summed over its pairs.
    pair_sums: Vec<E::PairSum>,
    /// Per particle, the acceleration the wall mirrors gave it (force pass).
    wall_acceleration: Vec<Vector<D>>,
    /// Per particle, what the external sources gave it at its latest
    /// evaluation (empty without sources).
    sources: Vec<Source<D>>,
    /// The walls' push at the latest rate evaluation.
    wall_push_now: ledger::WallPush<D>,
    ledger: Ledger<D>,
    energy_control: Option<energy_control::EnergyControl>,
    /// Which particles this process evaluates in the pair passes.
    decomposition: decomposition::Decomposition,
}

impl<const D: usize, E: Effect> Solver<D, E> {
    /// Sets up the run: the effects allocate their fields, and the
    /// densities and rates are computed at t = 0.
    pub fn new(
        config: SolverConfig<D>,
        mut effects: E,
        particles: Particles<D>,
    ) -> Result<Self, Breakdown> {
        effects.start(&particles);
        let energy_control = config.time_step.energy_tolerance.map(|tolerance| {
            energy_control::EnergyControl::new(tolerance, particles.total_energy(particles.len()))
        });
        let decomposition = decomposition::Decomposition::new(particles.len(), config.ranks.size());
        let line = config.geometry.is_curvilinear().then(|| {
            let kernel = Kernel::new(config.kernel.kind());
            curvilinear::LineMeasure::new(config.geometry, &kernel, config.eta)
        });
        let mut solver = Self {
            config,
            effects,
            particles,
            time: 0.0,
            steps: 0,
            particle_steps: 0,
            dt_next: 0.0,
            dt_limiting: 0,
            started: Instant::now(),
            dt_first: 0.0,
            v_half: Vec::new(),
            e_half: Vec::new(),
            timings: PhaseTimings::default(),
            neighbors: None,
            neighbor_list_builds: 0,
            mirror_plan: Default::default(),
            force_terms: Vec::new(),
            line,
            kernel_rho: Vec::new(),
            outgrown: Vec::new(),
            density_rate: Vec::new(),
            rates_time: None,
            bins: None,
            pair_sums: Vec::new(),
            wall_acceleration: Vec::new(),
            sources: Vec::new(),
            wall_push_now: Default::default(),
            ledger: Ledger::default(),
            energy_control,
            decomposition,
        };
        solver.compute_rates(0.0)?;
        solver.record_extremes();
        (solver.dt_next, solver.dt_limiting) = solver.audit()?;
        solver.dt_first = solver.dt_next;
        Ok(solver)
    }

    /// The particles at the current time.
    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }

    /// The current time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The steps taken: with individual steps, those of any particle.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Σ over the steps of the particles each one evaluated (N a step with
    /// a global step).
    pub fn particle_steps(&self) -> u64 {
        self.particle_steps
    }

    /// The wall-clock seconds spent so far in each phase.
    pub fn timings(&self) -> PhaseTimings {
        self.timings
    }

    /// The neighbour list of the latest evaluation, with how many times a
    /// list was built before it (from the set-up on, it included).
    pub fn neighbor_list(&self) -> Option<(u64, &NeighborList<D>)> {
        let list = self.neighbors.as_ref()?;
        Some((self.neighbor_list_builds, list))
    }

    /// How many times the neighbour list was built, from the set-up on.
    pub fn neighbor_list_builds(&self) -> u64 {
        self.neighbor_list_builds
    }

    /// How often each switched-on effect's code ran, by effect name.
    pub fn counters(&self) -> BTreeMap<String, u64> {
        let mut counters = Vec::new();
        self.effects.counters(&mut counters);
        counters
            .into_iter()
            .map(|(name, count)| (name.to_string(), count))
            .collect()
    }

    /// The fields the effects own, by output column name.
    pub fn effect_fields(&self) -> Vec<(String, Vec<f64>)> {
        let mut fields = Vec::new();
        self.effects.fields(&mut fields);
        fields
    }

    /// Every particle's temperature, if every particle's material defines one.
    pub fn temperatures(&self) -> Option<Vec<f64>> {
        let p = &self.particles;
        (0..p.len())
            .map(|i| {
                let mut state = MaterialState::new(p.rho[i], p.e[i]);
                self.effects.material_state(i, p.material[i], &mut state);
                self.config
                    .materials
                    .temperature(p.material[i] as usize, &state)
            })
            .collect()
    }

    /// What the solver was set up with.
    pub fn config(&self) -> &SolverConfig<D> {
        &self.config
    }

    /// Steps until `t_stop` exactly, calling `progress` after each step,
    /// and brings p and c up to date with the final energies for output.
    pub fn advance_to(
        &mut self,
        t_stop: f64,
        mut progress: impl FnMut(&Self),
    ) -> Result<(), Breakdown> {
        while self.time < t_stop {
            self.check_progress(t_stop)?;
            self.step_toward(t_stop)?;
            progress(self);
        }
        self.update_eos();
        self.audit().map(|_| ())
    }

    /// Stops a run whose next step would not advance time (by
    /// `MIN_DT_FRACTION` of `t_stop`), or that reached `max_steps` or
    /// `max_wall_seconds`; the particle named is the one limiting the step.
    fn check_progress(&self, t_stop: f64) -> Result<(), Breakdown> {
        let control = self.config.time_step;
        let stop = |quantity, value, reason| {
            Err(self.breakdown(
                self.dt_limiting,
                Fault {
                    quantity,
                    value,
                    reason,
                },
            ))
        };
        let dt = self.dt_next;
        if dt < MIN_DT_FRACTION * t_stop || self.time + dt == self.time {
            return stop(
                "dt",
                dt,
                "time step below 1e-12 of the time to reach: time stops advancing",
            );
        }
        if control.max_steps.is_some_and(|max| self.steps >= max) {
            return stop(
                "steps",
                self.steps as f64,
                "time_step.max_steps reached before the end time",
            );
        }
        let past = self
            .deadline()
            .is_some_and(|deadline| Instant::now() > deadline);
        if self.agreed(past) {
            return self
                .wall_time_reached("time_step.max_wall_seconds reached before the end time");
        }
        Ok(())
    }

    /// When `max_wall_seconds` is reached, if it is set (and not beyond
    /// what the clock can count).
    fn deadline(&self) -> Option<Instant> {
        let max = self.config.time_step.max_wall_seconds?;
        let limit = std::time::Duration::try_from_secs_f64(max).ok()?;
        self.started.checked_add(limit)
    }

    /// Stops the run at `max_wall_seconds`, saying where in the step.
    fn wall_time_reached(&self, reason: &'static str) -> Result<(), Breakdown> {
        Err(self.breakdown(
            self.dt_limiting,
            Fault {
                quantity: "wall_seconds",
                value: self.started.elapsed().as_secs_f64(),
                reason,
            },
        ))
    }

    /// One step of the stable size, shortened so as to land on `t_stop`
    /// without leaving a sliver of a step before it (with individual steps:
    /// a step of the particles whose steps end first, on the interval toward
    /// `t_stop` begun when the one before ended). Afterwards p and c are
    /// those of the rate evaluation (at the predicted energies); each step
    /// needs them only there, so the corrector does not pay for an EOS call.
    pub fn step_toward(&mut self, t_stop: f64) -> Result<(), Breakdown> {
        if self.config.time_step.mode == StepMode::Individual {
            return self.step_individually(t_stop);
        }
        let remaining = t_stop - self.time;
        if self.dt_next >= remaining * (1.0 - 1e-12) {
            self.step(remaining)?;
            self.time = t_stop;
            Ok(())
        } else if self.dt_next > 0.5 * remaining {
            self.step(0.5 * remaining)
        } else {
            self.step(self.dt_next)
        }
    }

    fn step(&mut self, dt: f64) -> Result<(), Breakdown> {
        let started = Instant::now();
        let domain = self.config.domain;
        self.book_source_kicks(0..self.particles.len(), |solver, i| {
            let p = &solver.particles;
            sources::Kick {
                length: 0.5 * dt,
                before: p.v[i],
                after: p.v[i] + p.a[i] * (0.5 * dt),
            }
        });
        // a radius's centre reflects, as a wall does
        let centre = self.line.is_some();
        let p = &mut self.particles;
        self.v_half.resize(p.len(), Vector::zero());
        self.e_half.resize(p.len(), 0.0);
        (
            &mut p.x,
            &mut p.v,
            &p.a,
            &mut p.e,
            &p.dedt,
            &mut self.v_half,
            &mut self.e_half,
        )
            .into_par_iter()
            .with_min_len(SWEEP)
            .for_each(|(x, v, a, e, dedt, v_half, e_half)| {
                (*v_half, *e_half) = half_kick((*v, *e), (*a, *dedt), dt);
                *x += *v_half * dt;
                confine(&domain, centre, x, v_half);
                // predicted state at the end of the step, for the rates
                (*v, *e) = half_kick((*v_half, *e_half), (*a, *dedt), dt);
            });
        self.timings.integration += started.elapsed().as_secs_f64();

        let push_before = self.wall_push_now;
        self.compute_rates(self.time + dt)?;
        self.ledger.book(dt, push_before, self.wall_push_now);

        let started = Instant::now();
        let p = &mut self.particles;
        (
            &mut p.v,
            &p.a,
            &mut p.e,
            &p.dedt,
            &self.v_half,
            &self.e_half,
        )
            .into_par_iter()
            .with_min_len(SWEEP)
            .for_each(|(v, a, e, dedt, v_half, e_half)| {
                (*v, *e) = half_kick((*v_half, *e_half), (*a, *dedt), dt);
            });
        self.book_source_kicks(0..self.particles.len(), |solver, i| sources::Kick {
            length: 0.5 * dt,
            before: solver.v_half[i],
            after: solver.particles.v[i],
        });
        self.time += dt;
        self.steps += 1;
        self.particle_steps += self.particles.len() as u64;
        self.record_extremes();
        let energy = self
            .energy_control
            .as_ref()
            .map(|_| self.particles.total_energy(self.particles.len()) - self.ledger.source_energy);
        self.timings.integration += started.elapsed().as_secs_f64();
        (self.dt_next, self.dt_limiting) = self.audit()?;
        if let (Some(control), Some(energy)) = (&mut self.energy_control, energy) {
            self.dt_next *= control.after_step(energy);
        }
        if !self.dt_first.is_finite() {
            self.dt_first = self.dt_next;
        }
        Ok(())
    }

    /// Runs one pass of a rate evaluation again at the current state, for
    /// benchmarks: the density pass (each h solved from its current value)
    /// or the force pass, of the particles the latest evaluation evaluated.
    /// Wall mirrors are not made: a pass's cost, not a step.
    pub fn rerun(&mut self, pass: Pass) -> Result<(), Breakdown> {
        let n = self.particles.len();
        match pass {
            Pass::Density => self.solve_densities(n, &[], None),
            Pass::Forces => {
                self.compute_forces(n, &[]);
                self.add_sources(self.time, n);
                Ok(())
            }
        }
    }

    /// Pressure and sound speed of every particle from its ρ, e and what
    /// the effects add to its material state.
    fn update_eos(&mut self) {
        let (materials, effects) = (&self.config.materials, &self.effects);
        let p = &mut self.particles;
        (&mut p.p, &mut p.c, &p.rho, &p.e, &p.material)
            .into_par_iter()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, (p, c, &rho, &e, &material))| {
                let mut state = MaterialState::new(rho, e);
                effects.material_state(i, material, &mut state);
                let eos = materials.evaluate(material as usize, &state);
                (*p, *c) = (eos.p, eos.c);
            });
    }

    /// Densities, smoothing lengths, pressures, accelerations and energy
    /// rates at the current positions, velocities and energies, at time `t`:
    /// the stages in order. Mirrors live for one evaluation only, whatever
    /// its outcome.
    fn compute_rates(&mut self, t: f64) -> Result<(), Breakdown> {
        let started = Instant::now();
        let past_deadline = self.effects_before_density(t);
        self.timings.effects += started.elapsed().as_secs_f64();
        // a long pass (the kinetics' substeps) is not left to run on
        if self.agreed(past_deadline) {
            return self.wall_time_reached(
                "time_step.max_wall_seconds reached inside a step, after the effects' pass",
            );
        }
        let started = Instant::now();
        self.carry_smoothing_lengths(t);
        self.timings.density += started.elapsed().as_secs_f64();

        let n = self.particles.len();
        let result = self
            .prepare_boundaries()
            .and_then(|mirror_sources| self.rates_with_mirrors(t, n, &mirror_sources));
        self.particles.truncate(n);
        result
    }

    fn rates_with_mirrors(
        &mut self,
        t: f64,
        n: usize,
        mirror_sources: &[u32],
    ) -> Result<(), Breakdown> {
        let started = Instant::now();
        if !self.neighbors_still_cover() {
            self.rebuild_neighbors(self.particles.h.clone(), n);
        }
        self.timings.neighbors += started.elapsed().as_secs_f64();

        let started = Instant::now();
        self.solve_densities(n, mirror_sources, Some(t))?;
        self.predict_read(t, n, mirror_sources);
        self.particles.refresh_copies(n, mirror_sources);
        for (k, &source) in mirror_sources.iter().enumerate() {
            self.force_terms[n + k] = self.force_terms[source as usize];
            self.kernel_rho[n + k] = self.kernel_rho[source as usize];
        }
        self.timings.density += started.elapsed().as_secs_f64();

        let started = Instant::now();
        let read_inactive = self
            .bins
            .as_ref()
            .map_or(&[][..], |bins| &bins.read_inactive);
        let evaluation =
            evaluation_of(self.bins.as_ref(), t, self.rates_time).reading(read_inactive);
        self.effects.before_forces(&evaluation, &self.particles);
        self.timings.effects += started.elapsed().as_secs_f64();

        let started = Instant::now();
        self.compute_forces(n, mirror_sources);
        self.add_sources(t, n);
        self.rates_time = Some(t);
        // a radius's hoop terms are booked with the walls' push, mirrors or not
        self.wall_push_now = if mirror_sources.is_empty() && self.line.is_none() {
            Default::default()
        } else {
            self.wall_push(n)
        };
        self.timings.forces += started.elapsed().as_secs_f64();
        Ok(())
    }
}

/// The evaluation at `t` as the effects see it: every particle on one
/// global step (the previous evaluation at `previous`), else the particles
/// the bins mark active.
fn evaluation_of(
    bins: Option<&time_bins::TimeBins>,
    t: f64,
    previous: Option<f64>,
) -> Evaluation<'_> {
    match bins {
        Some(bins) => Evaluation::each(t, (&bins.active, bins.actives.len()), &bins.evaluated_at),
        None => Evaluation::all(t, previous),
    }
}

/// v and e half a step `dt` on from (v, e) at the rates (a, de/dt): a
/// step's opening half kick, or from the half-step values its closing one.
#[inline]
fn half_kick<const D: usize>(
    (v, e): (Vector<D>, f64),
    (a, dedt): (Vector<D>, f64),
    dt: f64,
) -> (Vector<D>, f64) {
    (v + a * (0.5 * dt), e + dedt * (0.5 * dt))
}

/// Keeps a particle that drifted to x, moving at v, in the domain: across
/// a periodic end it wraps, across a wall or a radius's centre (`centre`)
/// it comes back reflected.
fn confine<const D: usize>(domain: &Domain<D>, centre: bool, x: &mut Vector<D>, v: &mut Vector<D>) {
    domain.confine(x, v);
    if centre && x[0] < 0.0 {
        (x[0], v[0]) = (-x[0], -v[0]);
    }
}

impl<const D: usize, E: Effect> Solver<D, E> {
    /// Of the first `n` particles, how many a parallel task of a pass over
    /// the evaluated ones takes (`particles::particles_per_task`).
    fn particles_per_task(&self, n: usize) -> usize {
        let evaluated = self.bins.as_ref().map_or(n, |bins| bins.actives.len());
        crate::particles::particles_per_task(n, evaluated)
    }
}

/// Whether the evaluation under way evaluates particle i: every particle
/// with a global step (`active` is `None`).
#[inline]
fn evaluates(active: Option<&[bool]>, i: usize) -> bool {
    active.is_none_or(|active| active[i])
}

/// A pass of the rate evaluation, for [`Solver::rerun`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// The density pass: ρ, h and Ω, with the EOS.
    Density,
    /// The force pass: accelerations, energy rates and signal speeds, with
    /// the effects' pair terms.
    Forces,
}

/// A particle's kernel at its h, p/(Ωρ²) and x/m: worked out once per
/// particle rather than once per pair.
#[derive(Clone, Copy)]
struct ForceTerms<const D: usize> {
    kernel: KernelAt<D>,
    /// p/(Ω y ρ) (m/x), with y the kernel sum weighted by x: P/(Ω y²) on
    /// a radius (P = ĝ p) and with number densities, p/(Ω ρ²) otherwise.
    pressure: f64,
    /// The particle's weight in the sums over its mass, x/m (1 with mass
    /// densities): a pair's pressure terms are (x_i x_j / m_i m_j) times
    /// the mass-weighted ones.
    volume: f64,
}

impl<const D: usize> ForceTerms<D> {
    /// Particle i, of mass m, with pressure and sound speed from its EOS at
    /// density `rho` and energy `e`, and its terms for the force pass from
    /// its density state (the kernel sum's).
    fn of<E: Effect>(
        config: &SolverConfig<D>,
        effects: &E,
        (i, material, m): (usize, u32, f64),
        state: DensityState,
        (rho, e): (f64, f64),
    ) -> (EosOutput, Self) {
        let mut local = MaterialState::new(rho, e);
        effects.material_state(i, material, &mut local);
        let eos = config.materials.evaluate(material as usize, &local);
        let volume = config.density.weight_per_mass(m);
        let terms = Self {
            kernel: config.kernel.at(state.h),
            pressure: eos.p / volume / (state.omega * state.rho * rho),
            volume,
        };
        (eos, terms)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Boundary;
    use crate::effects::{Context, EffectsSpec};
    use crate::kernel::KernelKind;
    use crate::materials::{Eos, IdealGas, MaterialSpec};

    /// A line of gas at rest between walls, set up.
    fn walled_line() -> Solver<1> {
        line_between_walls(&[0.01; 100])
    }

    /// A line of gas at rest and density 1 between walls, its particles
    /// `widths` wide from the lower wall on, set up.
    fn line_between_walls(widths: &[f64]) -> Solver<1> {
        let n = widths.len();
        let upper: f64 = widths.iter().sum();
        let materials = Materials::new(&[MaterialSpec {
            name: "gas".into(),
            eos: Eos::IdealGas(IdealGas {
                gamma: 1.4,
                cv: None,
            }),
        }])
        .unwrap();
        // the solver names no effect: the set comes from a scene's table
        let effects = toml::from_str::<EffectsSpec>("adaptive_h = { tolerance = 1e-8 }")
            .expect("an effects table")
            .build(&Context {
                dim: 1,
                geometry: Geometry::Planar,
                materials: &materials,
            });
        let config = SolverConfig {
            domain: Domain {
                lower: Vector([0.0]),
                upper: Vector([upper]),
                boundary: [Boundary::Wall],
            },
            kernel: Kernel::new(KernelKind::Cubic),
            eta: 1.2,
            materials,
            time_step: TimeStepControl {
                courant: 0.3,
                force: 0.25,
                energy: 0.3,
                max_steps: None,
                max_wall_seconds: None,
                energy_tolerance: None,
                mode: StepMode::Global,
            },
            geometry: Geometry::Planar,
            density: DensityEstimate::Mass,
            ranks: Arc::new(crate::ranks::Alone),
        };
        let lower_edges = widths.iter().scan(0.0, |edge, &dx| {
            *edge += dx;
            Some(*edge - dx)
        });
        let particles = Particles::new(
            lower_edges
                .zip(widths)
                .map(|(x, dx)| Vector([x + 0.5 * dx]))
                .collect(),
            vec![Vector::zero(); n],
            widths.to_vec(),
            vec![1.0; n],
            widths.iter().map(|dx| 1.2 * dx).collect(),
        );
        Solver::new(config, effects, particles).unwrap()
    }

    #[test]
    fn each_wall_mirrors_its_own_neighbourhood_and_misses_no_pair() {
        // each particle 3 % wider than the one below: the upper wall's
        // neighbours are 80 times wider than the lower's
        let widths: Vec<f64> = (0..150).map(|i| 1e-3 * 1.03_f64.powi(i)).collect();
        let mut solver = line_between_walls(&widths);
        let (rho, a) = (solver.particles.rho.clone(), solver.particles.a.clone());
        let mirrored = solver.mirror_plan.planes.len();
        // the plan as the largest h anywhere would make it: a superset,
        // which the kept plan's check accepts
        let h_max = solver.particles.h.iter().cloned().fold(0.0, f64::max);
        solver.mirror_plan = solver.plan_mirrors([solver.reach(h_max); boundaries::PLANES]);
        solver.neighbors = None;
        let mirrored_by_h_max = solver.mirror_plan.planes.len();
        solver.compute_rates(0.0).unwrap();
        assert!(
            mirrored * 4 < mirrored_by_h_max,
            "{mirrored} mirrored against {mirrored_by_h_max}"
        );
        for i in 0..widths.len() {
            let (rho_wide, a_wide) = (solver.particles.rho[i], solver.particles.a[i][0]);
            assert!((rho[i] - rho_wide).abs() <= 1e-12 * rho_wide, "ρ of {i}");
            let scale = rho_wide * widths[i].powi(-1) * 1e-12;
            assert!(
                (a[i][0] - a_wide).abs() <= scale,
                "a of {i}: {} {a_wide}",
                a[i][0]
            );
        }
    }

    #[test]
    fn a_failed_evaluation_drops_its_wall_mirrors() {
        let mut solver = walled_line();
        let n = solver.particles.len();
        // A smoothing length 1e-9 of its solution cannot grow to it within
        // the Newton iterations (1.3 per step): the evaluation fails after
        // the mirrors were made.
        solver.particles.h[0] *= 1e-9;
        let breakdown = solver.compute_rates(0.0).unwrap_err();
        assert_eq!(solver.particles.len(), n, "the mirrors were left behind");
        assert_eq!(
            (breakdown.particle, breakdown.quantity, breakdown.reason),
            (0, "h", "smoothing length iteration did not converge")
        );
    }
}
