//! One time step: neighbours → density/h → EOS → forces → effects →
//! integrate (kick–drift–kick leapfrog), with the time-step control.
//!
//! Every per-particle quantity is gathered by its own particle, and the only
//! parallel reductions are minima, so the numbers do not depend on the thread
//! count.

use crate::domain::{Boundary, Domain};
use crate::effects::{smoothing, EffectCounters, Effects};
use crate::eos::Eos;
use crate::kernel::{Kernel, KernelAt, SUPPORT};
use crate::neighbor_list::NeighborList;
use crate::particles::Particles;
use crate::space::Vector;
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
    pub density: f64,
    pub forces: f64,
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
        };
        solver.compute_rates(0.0)?;
        solver.check_state()?;
        solver.dt_next = solver.stable_time_step()?;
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
        self.check_state()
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
        self.check_state()?;
        self.dt_next = self.stable_time_step()?;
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

    /// Advances the reacted fractions to time `t` (they never fall).
    fn update_burn(&mut self, t: f64) {
        let Some(burn) = self.config.effects.burn else {
            return;
        };
        let p = &mut self.particles;
        let (Some(light), Some(fraction)) = (&p.light_time, &mut p.burn_fraction) else {
            unreachable!("allocated with the effect");
        };
        (fraction, light, &p.h, &p.rho)
            .into_par_iter()
            .with_min_len(CHUNK)
            .for_each(|(f, &lit, &h, &rho)| *f = f.max(burn.fraction(t, lit, h, rho)));
        self.counters.burn.evaluations += p.len() as u64;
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
        let kernel = config.kernel;

        let started = Instant::now();
        self.update_burn(t);
        self.timings.effects += started.elapsed().as_secs_f64();

        let started = Instant::now();
        let h_max = self.particles.h.iter().cloned().fold(0.0, f64::max);
        self.check_periodic_reach(h_max)?;
        let mirror_sources = self.append_mirrors(self.reach(h_max));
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
        self.solve_densities(n, &mirror_sources)?;
        self.particles.refresh_copies(n, &mirror_sources);
        self.timings.density += started.elapsed().as_secs_f64();

        let started = Instant::now();
        self.compute_forces(n);
        self.timings.forces += started.elapsed().as_secs_f64();

        let started = Instant::now();
        if let Some(conduction) = config.effects.conduction {
            let list = self.neighbors.as_ref().expect("built above");
            let p = &self.particles;
            let rates: Vec<(f64, u64)> = (0..n)
                .into_par_iter()
                .with_min_len(CHUNK)
                .map(|i| {
                    let mut rate = 0.0;
                    let mut pairs = 0;
                    for (j, _, r) in interacting(list, &p.x, &p.h, &config.domain, i) {
                        let f_mean =
                            0.5 * (kernel.derivative(r, p.h[i]) + kernel.derivative(r, p.h[j]));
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

    /// Density, smoothing length, Ω, pressure and sound speed of the first
    /// `n` particles. A support that outgrows what the list covers (its own,
    /// or a mirror's) rebuilds the list wide enough for the largest h tried,
    /// and every particle solves again.
    fn solve_densities(&mut self, n: usize, mirror_sources: &[u32]) -> Result<(), Breakdown> {
        let config = self.config;
        let kernel = config.kernel;
        let mut rebuilds = 0;
        loop {
            let list = self.neighbors.as_ref().expect("built above");
            let p = &self.particles;
            let fraction = p.burn_fraction.as_deref();
            let solve = |i: usize| -> DensitySolution {
                let mut outgrown: f64 = 0.0;
                let mut sums = |h: f64| {
                    if SUPPORT * h > list.radius(i) {
                        outgrown = outgrown.max(h);
                    }
                    let masses = list
                        .row(i, &p.x, &config.domain)
                        .map(|(j, _, r)| (p.m[j], r));
                    smoothing::density_sums(&kernel, p.m[i], masses, h)
                };
                let solution = match config.effects.adaptive_h {
                    Some(adaptive) => adaptive.solve::<D>(p.m[i], config.eta, p.h[i], sums),
                    None => {
                        let h = p.h[i];
                        let (rho, _) = sums(h);
                        Some((smoothing::DensityState { h, rho, omega: 1.0 }, 0))
                    }
                };
                match solution {
                    _ if outgrown > 0.0 => DensitySolution::Outgrown(outgrown),
                    Some((state, iterations)) => {
                        let (pressure, sound_speed) = pressure_and_sound_speed(
                            &config,
                            state.rho,
                            p.e[i],
                            fraction.map(|f| f[i]),
                        );
                        DensitySolution::Solved {
                            state,
                            pressure,
                            sound_speed,
                            iterations,
                        }
                    }
                    None => DensitySolution::Unsettled,
                }
            };
            let solutions: Vec<DensitySolution> = (0..n)
                .into_par_iter()
                .with_min_len(CHUNK)
                .map(solve)
                .collect();
            // The h each particle needs covered (0 when it is), mirrors after their sources.
            let mut outgrown: Vec<f64> = solutions
                .iter()
                .map(|solution| match solution {
                    DensitySolution::Outgrown(h) => *h,
                    _ => 0.0,
                })
                .collect();
            for (k, &source) in mirror_sources.iter().enumerate() {
                let h = match solutions[source as usize] {
                    DensitySolution::Outgrown(h) => h,
                    DensitySolution::Solved { state, .. } => state.h,
                    DensitySolution::Unsettled => 0.0,
                };
                outgrown.push(if SUPPORT * h > list.radius(n + k) {
                    h
                } else {
                    0.0
                });
            }
            if outgrown.iter().all(|&h| h == 0.0) {
                if let Some(i) = solutions
                    .iter()
                    .position(|s| matches!(s, DensitySolution::Unsettled))
                {
                    return Err(self.breakdown(
                        i,
                        "h",
                        p.h[i],
                        "smoothing length iteration did not converge",
                    ));
                }
                let Particles {
                    h,
                    rho,
                    omega,
                    p,
                    c,
                    ..
                } = &mut self.particles;
                let iterations: usize = (
                    &mut h[..n],
                    &mut rho[..n],
                    &mut omega[..n],
                    &mut p[..n],
                    &mut c[..n],
                    &solutions,
                )
                    .into_par_iter()
                    .with_min_len(CHUNK)
                    .map(|(h, rho, omega, p, c, solution)| {
                        let DensitySolution::Solved {
                            state,
                            pressure,
                            sound_speed,
                            iterations,
                        } = *solution
                        else {
                            unreachable!("every particle solved");
                        };
                        (*h, *rho, *omega, *p, *c) =
                            (state.h, state.rho, state.omega, pressure, sound_speed);
                        iterations
                    })
                    .sum();
                self.counters.adaptive_h.evaluations += iterations as u64;
                return Ok(());
            }
            rebuilds += 1;
            if rebuilds > MAX_REBUILDS {
                let i = outgrown
                    .iter()
                    .position(|&h| h > 0.0)
                    .expect("some particle outgrew");
                return Err(self.breakdown(
                    i,
                    "h",
                    outgrown[i],
                    "smoothing length keeps outgrowing its neighbour list",
                ));
            }
            // Outgrown particles need their tried h covered, the rest their own.
            let h_covered = outgrown
                .iter()
                .zip(&self.particles.h)
                .map(|(&tried, &h)| tried.max(h))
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
        let kernel = config.kernel;
        let viscosity = config.effects.viscosity;
        let list = self.neighbors.as_ref().expect("built with the densities");
        let p = &self.particles;
        // p/(Ωρ²) of every particle, mirrors included, once rather than per pair.
        let pressure_terms: Vec<f64> = (&p.p, &p.omega, &p.rho)
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|(&p, &omega, &rho)| p / (omega * rho * rho))
            .collect();
        let kernels: Vec<KernelAt<D>> =
            p.h.par_iter()
                .with_min_len(CHUNK)
                .map(|&h| kernel.at(h))
                .collect();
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
                let pressure_i = pressure_terms[i];
                let mut a = Vector::zero();
                let mut dedt = 0.0;
                let mut signal = c[i];
                let mut viscous_pairs = 0;
                for (j, dx, r) in interacting(list, x, h, &config.domain, i) {
                    if r == 0.0 {
                        continue;
                    }
                    let unit = dx * (1.0 / r);
                    let f_i = kernels[i].derivative(r);
                    let f_j = kernels[j].derivative(r);
                    let pressure_j = pressure_terms[j];
                    let w = (v[i] - v[j]).dot(&unit);
                    a -= unit * (m[j] * (pressure_i * f_i + pressure_j * f_j));
                    dedt += m[j] * pressure_i * f_i * w;
                    match viscosity {
                        Some(visc) => {
                            signal = signal.max(visc.signal_speed(w, c[i], c[j]));
                            if w < 0.0 {
                                let pi = visc.pi(w, c[i], c[j], 0.5 * (rho[i] + rho[j]));
                                let f_mean = 0.5 * (f_i + f_j);
                                a -= unit * (m[j] * pi * f_mean);
                                dedt += 0.5 * m[j] * pi * w * f_mean;
                                viscous_pairs += 1;
                            }
                        }
                        None => signal = signal.max(c[i] + c[j] - w.min(0.0)),
                    }
                }
                (*a_i, *dedt_i, *signal_i) = (a, dedt, signal);
                viscous_pairs
            })
            .sum();
        self.counters.viscosity.evaluations += viscous_pairs;
    }

    /// The largest stable time step: the minimum over the particles of the
    /// Courant, force and energy criteria.
    fn stable_time_step(&self) -> Result<f64, Breakdown> {
        let control = self.config.time_step;
        let p = &self.particles;
        let (dt, limiting) = (0..p.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .map(|i| {
                let mut dt = control.courant * p.h[i] / p.signal[i];
                let a = p.a[i].norm();
                if a > 0.0 {
                    dt = dt.min(control.force * (p.h[i] / a).sqrt());
                }
                if p.dedt[i] < 0.0 {
                    dt = dt.min(control.energy * p.e[i] / -p.dedt[i]);
                }
                (dt, i)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .expect("at least one particle");
        // A gas at rest and without pressure may take any step (dt = ∞).
        if dt.is_nan() || dt <= COLLAPSE_FRACTION * self.dt_first {
            return Err(self.breakdown(limiting, "dt", dt, "time step collapsed"));
        }
        Ok(dt)
    }

    /// The first particle whose state is not physical, if any.
    fn check_state(&self) -> Result<(), Breakdown> {
        let p = &self.particles;
        let bad = (0..p.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .find_map_first(|i| {
                let checks: [(&'static str, f64, bool, &'static str); 5] = [
                    (
                        "rho",
                        p.rho[i],
                        p.rho[i] > 0.0 && p.rho[i].is_finite(),
                        "density not positive and finite",
                    ),
                    (
                        "e",
                        p.e[i],
                        p.e[i] >= 0.0 && p.e[i].is_finite(),
                        "negative or non-finite internal energy",
                    ),
                    (
                        "p",
                        p.p[i],
                        p.p[i] >= 0.0 && p.p[i].is_finite(),
                        "negative or non-finite pressure",
                    ),
                    (
                        "x",
                        p.x[i].norm(),
                        p.x[i].is_finite(),
                        "non-finite position",
                    ),
                    (
                        "v",
                        p.v[i].norm(),
                        p.v[i].is_finite(),
                        "non-finite velocity",
                    ),
                ];
                checks
                    .into_iter()
                    .find(|check| !check.2)
                    .map(|(quantity, value, _, reason)| (i, quantity, value, reason))
            });
        match bad {
            Some((i, quantity, value, reason)) => Err(self.breakdown(i, quantity, value, reason)),
            None => Ok(()),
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

/// One particle's density solve: its state, pressure and sound speed and the
/// Newton iterations used; or the smoothing length it tried that its
/// neighbour row does not cover; or an iteration that did not settle.
#[derive(Clone, Copy)]
enum DensitySolution {
    Solved {
        state: smoothing::DensityState,
        pressure: f64,
        sound_speed: f64,
        iterations: usize,
    },
    Outgrown(f64),
    Unsettled,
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
