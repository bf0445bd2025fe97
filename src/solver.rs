//! One time step: neighbours → density/h with the EOS and the burn → forces
//! → effects → integrate (kick–drift–kick leapfrog), with the time-step
//! control.
//!
//! Every per-particle quantity is gathered by its own particle, and the
//! parallel reductions are minima, maxima and integer counts, so the numbers
//! do not depend on the thread count.

use crate::domain::{Boundary, Domain};
use crate::effects::{smoothing, EffectCounters, Effects};
use crate::eos::Eos;
use crate::kernel::{Kernel, KernelAt, SUPPORT};
use crate::neighbor_list::NeighborList;
use crate::particles::Particles;
use crate::space::Vector;
use rayon::iter::Either;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A neighbour list is kept while every support could still grow by this
/// factor within what it covers, so that the h iteration rarely outgrows it.
const H_GROWTH: f64 = 1.05;

/// Rebuilds of the neighbour list within one evaluation before giving up.
const MAX_REBUILDS: usize = 4;

/// Particles per parallel task: small enough to balance two cores, large
/// enough that the per-step loops of a 1D run are not all scheduling.
const CHUNK: usize = 256;

/// A time step below this fraction of the first one counts as a collapse.
const COLLAPSE_FRACTION: f64 = 1e-8;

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
}

fn default_force_factor() -> f64 {
    0.25
}

fn default_energy_factor() -> f64 {
    0.3
}

#[derive(Clone, Copy, Debug)]
pub struct SolverConfig<const D: usize> {
    pub domain: Domain<D>,
    pub kernel: Kernel<D>,
    /// h = η (m/ρ)^(1/D).
    pub eta: f64,
    pub eos: Eos,
    pub effects: Effects,
    pub time_step: TimeStepControl,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("step {step}, t = {time:e}: particle {particle}: {quantity} = {value:e} ({reason})")]
pub struct Breakdown {
    pub step: u64,
    pub time: f64,
    pub particle: usize,
    pub quantity: &'static str,
    pub value: f64,
    pub reason: &'static str,
}

/// Wall-clock seconds spent in each phase of the step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTimings {
    pub neighbors: f64,
    /// The density pass, with the EOS and the reacted fraction of a burn.
    pub density: f64,
    pub forces: f64,
    /// Pairwise effects beyond the forces (conduction).
    pub effects: f64,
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

    pub fn total(&self) -> f64 {
        self.neighbors + self.density + self.forces + self.effects + self.integration
    }
}

pub struct Solver<const D: usize> {
    config: SolverConfig<D>,
    particles: Particles<D>,
    time: f64,
    steps: u64,
    dt_next: f64,
    dt_first: f64,
    /// Half-step velocity and energy of the leapfrog.
    v_half: Vec<Vector<D>>,
    e_half: Vec<f64>,
    timings: PhaseTimings,
    counters: EffectCounters,
    /// Kept across steps while it covers every support.
    neighbors: Option<NeighborList<D>>,
    neighbor_list_builds: u64,
    /// Per particle (mirrors included), from the density pass for the pair passes.
    force_terms: Vec<ForceTerms<D>>,
    /// Per particle, the h a density solve tried beyond its row (0 if none).
    outgrown: Vec<f64>,
}

impl<const D: usize> Solver<D> {
    /// Sets up the run: computes densities and rates at t = 0.
    pub fn new(config: SolverConfig<D>, mut particles: Particles<D>) -> Result<Self, Breakdown> {
        if config.effects.conduction.is_some() {
            particles.conduction_rate = Some(vec![0.0; particles.len()]);
        }
        if let Some(burn) = config.effects.burn {
            particles.light_time =
                Some(particles.x.iter().map(|x| burn.light_time(&x.0)).collect());
            particles.burn_fraction = Some(vec![0.0; particles.len()]);
        }
        let mut solver = Self {
            counters: EffectCounters::new(&config.effects),
            config,
            particles,
            time: 0.0,
            steps: 0,
            dt_next: 0.0,
            dt_first: 0.0,
            v_half: Vec::new(),
            e_half: Vec::new(),
            timings: PhaseTimings::default(),
            neighbors: None,
            neighbor_list_builds: 0,
            force_terms: Vec::new(),
            outgrown: Vec::new(),
        };
        solver.compute_rates(0.0)?;
        solver.dt_next = solver.audit()?;
        solver.dt_first = solver.dt_next;
        Ok(solver)
    }

    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn timings(&self) -> PhaseTimings {
        self.timings
    }

    pub fn neighbor_list_builds(&self) -> u64 {
        self.neighbor_list_builds
    }

    pub fn counters(&self) -> EffectCounters {
        self.counters
    }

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
            self.step_toward(t_stop)?;
            progress(self);
        }
        self.update_eos();
        self.audit().map(|_| ())
    }

    /// One step of the stable size, shortened so as to land on `t_stop`
    /// without leaving a sliver of a step before it. Afterwards p and c are
    /// those of the rate evaluation (at the predicted energies); each step
    /// needs them only there, so the corrector does not pay for an EOS call.
    pub fn step_toward(&mut self, t_stop: f64) -> Result<(), Breakdown> {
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
            .with_min_len(CHUNK)
            .for_each(|(x, v, a, e, dedt, v_half, e_half)| {
                *v_half = *v + *a * (0.5 * dt);
                *e_half = *e + *dedt * (0.5 * dt);
                *x += *v_half * dt;
                domain.confine(x, v_half);
                // predicted state at the end of the step, for the rates
                *v = *v_half + *a * (0.5 * dt);
                *e = *e_half + *dedt * (0.5 * dt);
            });
        self.timings.integration += started.elapsed().as_secs_f64();

        self.compute_rates(self.time + dt)?;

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
            .with_min_len(CHUNK)
            .for_each(|(v, a, e, dedt, v_half, e_half)| {
                *v = *v_half + *a * (0.5 * dt);
                *e = *e_half + *dedt * (0.5 * dt);
            });
        self.time += dt;
        self.steps += 1;
        self.timings.integration += started.elapsed().as_secs_f64();
        self.dt_next = self.audit()?;
        Ok(())
    }

    /// Pressure and sound speed of every particle from its ρ and e.
    fn update_eos(&mut self) {
        let config = self.config;
        let p = &mut self.particles;
        let fraction = p.burn_fraction.as_deref();
        (&mut p.p, &mut p.c, &p.rho, &p.e)
            .into_par_iter()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, (p, c, &rho, &e))| {
                (*p, *c) = pressure_and_sound_speed(&config, rho, e, fraction.map(|f| f[i]))
            });
    }

    /// Mirror copies of the particles within `reach` of a wall, reflected
    /// across it (and across both walls near a corner). Returns their sources.
    fn append_mirrors(&mut self, reach: f64) -> Vec<u32> {
        let domain = self.config.domain;
        let n = self.particles.len();
        let mut sources = Vec::new();
        if !domain.boundary.contains(&Boundary::Wall) {
            return sources;
        }
        for i in 0..n {
            // Per axis: the coordinates this particle's images take (itself first).
            let mut images: Vec<(Vector<D>, Vector<D>)> =
                vec![(self.particles.x[i], self.particles.v[i])];
            for k in 0..D {
                if domain.boundary[k] != Boundary::Wall {
                    continue;
                }
                let x = self.particles.x[i][k];
                for wall in [domain.lower[k], domain.upper[k]] {
                    if (x - wall).abs() < reach {
                        for m in 0..images.len() {
                            let (mut xm, mut vm) = images[m];
                            xm[k] = 2.0 * wall - xm[k];
                            vm[k] = -vm[k];
                            images.push((xm, vm));
                        }
                    }
                }
            }
            for &(x, v) in &images[1..] {
                self.particles.push_copy(i, x, v);
                sources.push(i as u32);
            }
        }
        sources
    }

    /// Densities, smoothing lengths, pressures, accelerations and energy rates
    /// at the current positions, velocities and energies, at time `t`.
    fn compute_rates(&mut self, t: f64) -> Result<(), Breakdown> {
        let n = self.particles.len();
        let config = self.config;

        let started = Instant::now();
        let mirror_sources = self.prepare_boundaries()?;
        // Mirrors are made afresh each evaluation, so their rows cannot be kept.
        let h = &self.particles.h;
        let kept = mirror_sources.is_empty()
            && self.neighbors.as_mut().is_some_and(|list| {
                list.update(&self.particles.x, &config.domain, |i| {
                    SUPPORT * H_GROWTH * h[i]
                })
            });
        if !kept {
            self.rebuild_neighbors(h.clone());
        }
        self.timings.neighbors += started.elapsed().as_secs_f64();

        let started = Instant::now();
        self.solve_densities(t, n, &mirror_sources)?;
        self.particles.refresh_copies(n, &mirror_sources);
        for (k, &source) in mirror_sources.iter().enumerate() {
            self.force_terms[n + k] = self.force_terms[source as usize];
        }
        self.timings.density += started.elapsed().as_secs_f64();

        let started = Instant::now();
        self.compute_forces(n);
        self.timings.forces += started.elapsed().as_secs_f64();

        let started = Instant::now();
        if let Some(conduction) = config.effects.conduction {
            let list = self.neighbors.as_ref().expect("built above");
            let p = &self.particles;
            let terms = &self.force_terms;
            let rates: Vec<(f64, u64)> = (0..n)
                .into_par_iter()
                .with_min_len(CHUNK)
                .map(|i| {
                    let mut rate = 0.0;
                    let mut pairs = 0;
                    for (j, _, r) in interacting(list, &p.x, &p.h, &config.domain, i) {
                        let f_mean =
                            0.5 * (terms[i].kernel.derivative(r) + terms[j].kernel.derivative(r));
                        let rho_mean = 0.5 * (p.rho[i] + p.rho[j]);
                        rate += p.m[j]
                            * conduction
                                .pair_rate(p.e[i], p.e[j], p.p[i], p.p[j], rho_mean, f_mean);
                        pairs += 1;
                    }
                    (rate, pairs)
                })
                .collect();
            let particles = &mut self.particles;
            let stored = particles
                .conduction_rate
                .as_mut()
                .expect("allocated with the effect");
            for (i, &(rate, pairs)) in rates.iter().enumerate() {
                particles.dedt[i] += rate;
                stored[i] = rate;
                self.counters.conduction.evaluations += pairs;
            }
        }
        self.timings.effects += started.elapsed().as_secs_f64();
        self.particles.truncate(n);
        Ok(())
    }

    /// Periodic reach checked and wall mirrors made; returns the mirrors'
    /// sources. An open domain needs neither, nor the largest h.
    fn prepare_boundaries(&mut self) -> Result<Vec<u32>, Breakdown> {
        if self
            .config
            .domain
            .boundary
            .iter()
            .all(|&b| b == Boundary::Open)
        {
            return Ok(Vec::new());
        }
        let h_max = self.particles.h.iter().cloned().fold(0.0, f64::max);
        self.check_periodic_reach(h_max)?;
        Ok(self.append_mirrors(self.reach(h_max)))
    }

    /// At time t, the reacted fraction (under a burn), density, smoothing
    /// length, Ω, pressure, sound speed and force terms of the first `n`
    /// particles, in one pass. A support that outgrows what the list covers
    /// (its own, or a mirror's) rebuilds the list wide enough for the largest
    /// h tried, and every particle solves again from where it got.
    fn solve_densities(
        &mut self,
        t: f64,
        n: usize,
        mirror_sources: &[u32],
    ) -> Result<(), Breakdown> {
        let config = self.config;
        let kernel = config.kernel;
        let len = self.particles.len();
        let placeholder = ForceTerms {
            kernel: kernel.at(1.0),
            pressure: 0.0,
        };
        self.force_terms.resize(len, placeholder);
        self.outgrown.resize(len, 0.0);
        let mut rebuilds = 0;
        loop {
            let list = self.neighbors.as_ref().expect("built above");
            let Particles {
                x,
                m,
                e,
                rho,
                h,
                p: pressure,
                c,
                omega,
                light_time,
                burn_fraction,
                ..
            } = &mut self.particles;
            let (x, m, e, light_time) = (&*x, &*m, &*e, light_time.as_deref());
            let fractions = match burn_fraction {
                Some(f) => Either::Left(f[..n].par_iter_mut().map(Some)),
                None => Either::Right((0..n).into_par_iter().map(|_| None)),
            };
            let status = (
                &mut h[..n],
                &mut rho[..n],
                &mut omega[..n],
                &mut pressure[..n],
                &mut c[..n],
                fractions,
                &mut self.force_terms[..n],
                &mut self.outgrown[..n],
            )
                .into_par_iter()
                .enumerate()
                .with_min_len(CHUNK)
                .map(
                    |(i, (h, rho, omega, p, c, mut fraction, terms, outgrown))| {
                        // The reaction advances with the density of the last
                        // evaluation, which a retry has partly overwritten.
                        if let (Some(burn), Some(f), Some(lit)) = (
                            config.effects.burn.filter(|_| rebuilds == 0),
                            fraction.as_mut(),
                            light_time,
                        ) {
                            **f = f.max(burn.fraction(t, lit[i], *h, *rho));
                        }
                        let mut tried: f64 = 0.0;
                        let mut sums = |h: f64| {
                            if SUPPORT * h > list.radius(i) {
                                tried = tried.max(h);
                            }
                            let masses = list.row(i, x, &config.domain).map(|(j, _, r)| (m[j], r));
                            smoothing::density_sums(&kernel, m[i], masses, h)
                        };
                        let solution = match config.effects.adaptive_h {
                            Some(adaptive) => adaptive.solve::<D>(m[i], config.eta, *h, sums),
                            None => {
                                let (rho, _) = sums(*h);
                                Some((
                                    smoothing::DensityState {
                                        h: *h,
                                        rho,
                                        omega: 1.0,
                                    },
                                    0,
                                ))
                            }
                        };
                        *outgrown = tried;
                        match solution {
                            _ if tried > 0.0 => DensityStatus::OUTGROWN,
                            Some((state, iterations)) => {
                                (*h, *rho, *omega) = (state.h, state.rho, state.omega);
                                (*p, *c) = pressure_and_sound_speed(
                                    &config,
                                    *rho,
                                    e[i],
                                    fraction.as_deref().copied(),
                                );
                                *terms = ForceTerms {
                                    kernel: kernel.at(*h),
                                    pressure: *p / (*omega * *rho * *rho),
                                };
                                DensityStatus {
                                    iterations,
                                    ..DensityStatus::default()
                                }
                            }
                            None => DensityStatus {
                                unsettled: Some(i),
                                ..DensityStatus::default()
                            },
                        }
                    },
                )
                .reduce(DensityStatus::default, DensityStatus::merge);
            self.counters.adaptive_h.evaluations += status.iterations as u64;
            // A mirror needs its source's h covered.
            let mut any_outgrown = status.any_outgrown;
            for (k, &source) in mirror_sources.iter().enumerate() {
                let s = source as usize;
                let h = self.particles.h[s].max(self.outgrown[s]);
                self.outgrown[n + k] = if SUPPORT * h > list.radius(n + k) {
                    any_outgrown = true;
                    h
                } else {
                    0.0
                };
            }
            if !any_outgrown {
                if let Some(i) = status.unsettled {
                    return Err(self.breakdown(
                        i,
                        "h",
                        self.particles.h[i],
                        "smoothing length iteration did not converge",
                    ));
                }
                if config.effects.burn.is_some() {
                    self.counters.burn.evaluations += n as u64;
                }
                return Ok(());
            }
            rebuilds += 1;
            if rebuilds > MAX_REBUILDS {
                let i = self
                    .outgrown
                    .iter()
                    .position(|&h| h > 0.0)
                    .expect("some particle outgrew");
                return Err(self.breakdown(
                    i,
                    "h",
                    self.outgrown[i],
                    "smoothing length keeps outgrowing its neighbour list",
                ));
            }
            // Outgrown particles need their tried h covered, the rest their
            // own (a mirror its source's, which this pass may have changed).
            let h = &self.particles.h;
            let own = |i: usize| match i.checked_sub(n) {
                Some(k) => h[mirror_sources[k] as usize],
                None => h[i],
            };
            let h_covered = self
                .outgrown
                .iter()
                .enumerate()
                .map(|(i, &tried)| tried.max(own(i)))
                .collect();
            let started = Instant::now();
            self.rebuild_neighbors(h_covered);
            let seconds = started.elapsed().as_secs_f64();
            // counted as neighbour time, not density time
            self.timings.neighbors += seconds;
            self.timings.density -= seconds;
        }
    }

    /// The radius a particle with smoothing length h gathers candidates
    /// within: its support and the skin, but less than half a periodic box.
    fn reach(&self, h: f64) -> f64 {
        let domain = self.config.domain;
        let half_box = (0..D)
            .filter(|&k| domain.is_periodic(k))
            .map(|k| 0.5 * domain.length(k))
            .fold(f64::INFINITY, f64::min);
        (SUPPORT * h * skin_factor::<D>()).min(half_box)
    }

    /// A fresh neighbour list at the current positions that covers
    /// smoothing length `h_covered[i]` for each particle.
    fn rebuild_neighbors(&mut self, h_covered: Vec<f64>) {
        let reach = h_covered.into_iter().map(|h| self.reach(h)).collect();
        self.neighbors = Some(NeighborList::build(
            &self.particles.x,
            &self.config.domain,
            reach,
        ));
        self.neighbor_list_builds += 1;
    }

    /// Accelerations, energy rates and signal speeds (grad-h SPH with viscosity).
    /// Only the first `n` particles get rates; the rest are mirrors.
    fn compute_forces(&mut self, n: usize) {
        let config = self.config;
        let viscosity = config.effects.viscosity;
        let list = self.neighbors.as_ref().expect("built with the densities");
        let terms = &self.force_terms;
        let Particles {
            x,
            v,
            m,
            rho,
            h,
            c,
            a,
            dedt,
            signal,
            ..
        } = &mut self.particles;
        let (x, v, m, rho, h, c) = (&*x, &*v, &*m, &*rho, &*h, &*c);
        let viscous_pairs: u64 = (&mut a[..n], &mut dedt[..n], &mut signal[..n])
            .into_par_iter()
            .enumerate()
            .with_min_len(CHUNK)
            .map(|(i, (a_i, dedt_i, signal_i))| {
                let ForceTerms {
                    kernel: kernel_i,
                    pressure: pressure_i,
                } = terms[i];
                let (v_i, c_i, rho_i) = (v[i], c[i], rho[i]);
                let mut a = Vector::zero();
                let mut dedt = 0.0;
                let mut signal = c_i;
                let mut viscous_pairs = 0;
                for (j, dx, r) in interacting(list, x, h, &config.domain, i) {
                    if r == 0.0 {
                        continue;
                    }
                    let unit = dx * (1.0 / r);
                    let f_i = kernel_i.derivative(r);
                    let f_j = terms[j].kernel.derivative(r);
                    let w = (v_i - v[j]).dot(&unit);
                    // (p/Ωρ²)_i ∇W_i + (p/Ωρ²)_j ∇W_j + Π ∇W̄, and for de/dt
                    // (p/Ωρ²)_i ∇W_i + ½ Π ∇W̄, both along the unit vector
                    let mut push = pressure_i * f_i + terms[j].pressure * f_j;
                    let mut heat = pressure_i * f_i;
                    match viscosity {
                        Some(visc) => {
                            signal = signal.max(visc.signal_speed(w, c_i, c[j]));
                            if w < 0.0 {
                                let pi = visc.pi(w, c_i, c[j], 0.5 * (rho_i + rho[j]));
                                let viscous = pi * 0.5 * (f_i + f_j);
                                push += viscous;
                                heat += 0.5 * viscous;
                                viscous_pairs += 1;
                            }
                        }
                        None => signal = signal.max(c_i + c[j] - w.min(0.0)),
                    }
                    a -= unit * (m[j] * push);
                    dedt += m[j] * heat * w;
                }
                (*a_i, *dedt_i, *signal_i) = (a, dedt, signal);
                viscous_pairs
            })
            .sum();
        self.counters.viscosity.evaluations += viscous_pairs;
    }

    /// Checks that every particle's state is physical (the first that is
    /// not breaks the run) and returns the largest stable time step: the
    /// minimum over the particles of the Courant, force and energy criteria.
    fn audit(&self) -> Result<f64, Breakdown> {
        let control = self.config.time_step;
        let p = &self.particles;
        let (first_fault, (dt, limiting)) = (0..p.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|i| {
                let fault = if self.fault(i).is_some() {
                    i
                } else {
                    usize::MAX
                };
                let mut dt = control.courant * p.h[i] / p.signal[i];
                let a = p.a[i].norm();
                if a > 0.0 {
                    dt = dt.min(control.force * (p.h[i] / a).sqrt());
                }
                if p.dedt[i] < 0.0 {
                    dt = dt.min(control.energy * p.e[i] / -p.dedt[i]);
                }
                (fault, (dt, i))
            })
            .reduce(
                // NaN sorts after every number, so a NaN step stays visible
                || (usize::MAX, (f64::NAN, usize::MAX)),
                // the lowest index wins both, so any thread count agrees
                |(fault_a, dt_a), (fault_b, dt_b)| {
                    let dt = match dt_a.0.total_cmp(&dt_b.0).then(dt_a.1.cmp(&dt_b.1)) {
                        std::cmp::Ordering::Greater => dt_b,
                        _ => dt_a,
                    };
                    (fault_a.min(fault_b), dt)
                },
            );
        if let Some((quantity, value, reason)) = self.fault(first_fault) {
            return Err(self.breakdown(first_fault, quantity, value, reason));
        }
        // A gas at rest and without pressure may take any step (dt = ∞).
        if dt.is_nan() || dt <= COLLAPSE_FRACTION * self.dt_first {
            return Err(self.breakdown(limiting, "dt", dt, "time step collapsed"));
        }
        Ok(dt)
    }

    /// The first quantity of particle i (if it exists) that is not
    /// physical, with its value and what is wrong with it.
    fn fault(&self, i: usize) -> Option<(&'static str, f64, &'static str)> {
        let p = &self.particles;
        if i >= p.len() {
            None
        } else if !(p.rho[i] > 0.0 && p.rho[i].is_finite()) {
            Some(("rho", p.rho[i], "density not positive and finite"))
        } else if !(p.e[i] >= 0.0 && p.e[i].is_finite()) {
            Some(("e", p.e[i], "negative or non-finite internal energy"))
        } else if !(p.p[i] >= 0.0 && p.p[i].is_finite()) {
            Some(("p", p.p[i], "negative or non-finite pressure"))
        } else if !p.x[i].is_finite() {
            Some(("x", p.x[i].norm(), "non-finite position"))
        } else if !p.v[i].is_finite() {
            Some(("v", p.v[i].norm(), "non-finite velocity"))
        } else {
            None
        }
    }

    /// Periodic minimum images are unique only while the support stays below half the box.
    fn check_periodic_reach(&self, h_max: f64) -> Result<(), Breakdown> {
        let domain = self.config.domain;
        for k in 0..D {
            if domain.is_periodic(k) && SUPPORT * h_max >= 0.5 * domain.length(k) {
                let i = (0..self.particles.len())
                    .find(|&i| self.particles.h[i] == h_max)
                    .expect("h_max is some particle's h");
                return Err(self.breakdown(
                    i,
                    "h",
                    h_max,
                    "kernel support reaches half the periodic box",
                ));
            }
        }
        Ok(())
    }

    fn breakdown(
        &self,
        particle: usize,
        quantity: &'static str,
        value: f64,
        reason: &'static str,
    ) -> Breakdown {
        Breakdown {
            step: self.steps,
            time: self.time,
            particle,
            quantity,
            value,
            reason,
        }
    }
}

/// What one pass of density solves found: the Newton iterations of the
/// solved particles, whether any outgrew its row, and the first whose
/// iteration did not settle.
#[derive(Clone, Copy, Default)]
struct DensityStatus {
    iterations: usize,
    any_outgrown: bool,
    unsettled: Option<usize>,
}

impl DensityStatus {
    const OUTGROWN: Self = Self {
        iterations: 0,
        any_outgrown: true,
        unsettled: None,
    };

    fn merge(self, other: Self) -> Self {
        Self {
            iterations: self.iterations + other.iterations,
            any_outgrown: self.any_outgrown || other.any_outgrown,
            unsettled: match (self.unsettled, other.unsettled) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            },
        }
    }
}

/// A particle's kernel at its h and p/(Ωρ²): worked out once per particle
/// rather than once per pair.
#[derive(Clone, Copy)]
struct ForceTerms<const D: usize> {
    kernel: KernelAt<D>,
    pressure: f64,
}

/// (p, c) of one particle from its ρ and e; under a burn the pressure mixes
/// reacted and unreacted explosive by the reacted fraction. The sound speed
/// stays the products' so that the time step is ready for the front.
#[inline]
fn pressure_and_sound_speed<const D: usize>(
    config: &SolverConfig<D>,
    rho: f64,
    e: f64,
    fraction: Option<f64>,
) -> (f64, f64) {
    let (p, c) = config.eos.pressure_and_sound_speed(rho, e);
    match (config.effects.burn, fraction) {
        (Some(burn), Some(f)) => (burn.pressure(p, f), c),
        _ => (p, c),
    }
}

/// The particles j that interact with i, r < 2 max(h_i, h_j), with x_i − x_j and r.
fn interacting<'a, const D: usize>(
    list: &'a NeighborList<D>,
    x: &'a [Vector<D>],
    h: &'a [f64],
    domain: &'a Domain<D>,
    i: usize,
) -> impl Iterator<Item = (usize, Vector<D>, f64)> + 'a {
    let h_i = h[i];
    list.row(i, x, domain)
        .filter(move |&(j, _, r)| r < SUPPORT * h_i.max(h[j]))
}

/// Candidates reach this factor times the support: the skin adds half the
/// support's volume again, which lets the list serve several steps.
fn skin_factor<const D: usize>() -> f64 {
    1.5_f64.powf(1.0 / D as f64)
}
