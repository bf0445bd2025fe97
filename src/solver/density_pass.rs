//! The density pass: per particle, the density and smoothing length (solved
//! together by an effect that adapts h, or at fixed h), the pressure and
//! sound speed of its material, and the terms of the force pass.

use super::boundaries::source_of;
use super::curvilinear::LineMeasure;
use super::{Breakdown, ForceTerms, Solver, SolverConfig, H_GROWTH, MAX_REBUILDS};
use crate::density::{density_sums, DensityState};
use crate::effects::{Effect, Fault, Smoothing};
use crate::kernel::SUPPORT;
use crate::neighbor_list::NeighborList;
use crate::particles::{Particles, CHUNK};
use crate::ranks::{bytes_of, Ranks, Reduce, Segments};
use crate::space::Vector;
use rayon::prelude::*;
use std::time::Instant;

impl<const D: usize, E: Effect> Solver<D, E> {
    /// The density, smoothing length, Ω, pressure, sound speed and force
    /// terms of those of the first `n` particles the evaluation evaluates,
    /// in one pass, at time `t` (`None`: h solved from where it is). A
    /// support that outgrows what the list covers (its own, or a mirror's)
    /// rebuilds the list wide enough for the largest h tried, and every
    /// particle solves again from where it got.
    pub(super) fn solve_densities(
        &mut self,
        n: usize,
        mirror_sources: &[u32],
        t: Option<f64>,
    ) -> Result<(), Breakdown> {
        let len = self.particles.len();
        self.density_rate.resize(n, 0.0);
        let placeholder = ForceTerms {
            kernel: self.config.kernel.at(1.0),
            pressure: 0.0,
            volume: 1.0,
        };
        self.force_terms.resize(len, placeholder);
        self.kernel_rho.resize(len, 0.0);
        self.outgrown.resize(len, 0.0);
        let mut rebuilds = 0;
        loop {
            let status = self.density_sweep(n, t);
            self.effects.record_smoothing(status.iterations as u64);
            let mirror_outgrown = self.mirrors_outgrown(n, mirror_sources);
            if !(status.any_outgrown || mirror_outgrown) {
                return self.density_faults(&status);
            }
            rebuilds += 1;
            self.widen_neighbors(n, mirror_sources, rebuilds)?;
        }
    }

    /// One sweep of density solves over the evaluated particles of the
    /// first `n`, at time `t`: each h, ρ, Ω, p, c and force terms, and the
    /// h each tried beyond its row (`outgrown`). On individual steps only
    /// the active particles are visited (a tick costs what it evaluates);
    /// the others' `outgrown` stays zero, as every sweep that ended an
    /// evaluation left it.
    fn density_sweep(&mut self, n: usize, t: Option<f64>) -> DensityStatus {
        let own = self.own(n);
        let active_cut = self.active_cut();
        let list = self.neighbors.as_ref().expect("built before the densities");
        let (config, effects, density_rate) = (&self.config, &self.effects, &self.density_rate);
        let line = self.line.as_ref();
        // the time since the latest evaluation, over which h is carried
        // (individual steps carried each h already: `carry_smoothing_lengths`)
        let elapsed = match (t, &self.bins) {
            (Some(t), None) => t - self.rates_time.unwrap_or(t),
            _ => 0.0,
        };
        let Particles {
            x,
            m,
            e,
            rho,
            h,
            p: pressure,
            c,
            omega,
            material,
            ..
        } = &mut self.particles;
        let (x, m, e, material) = (&*x, &*m, &*e, &*material);
        let densities = DensitySolve {
            config,
            effects,
            list,
            line,
            carry: (elapsed, density_rate),
            particles: (x, m, e, material),
        };
        let Some(bins) = &self.bins else {
            // this process's particles (all of them, unless shared)
            let status = (
                &mut h[own.clone()],
                &mut rho[own.clone()],
                &mut omega[own.clone()],
                &mut pressure[own.clone()],
                &mut c[own.clone()],
                &mut self.force_terms[own.clone()],
                &mut self.kernel_rho[own.clone()],
                &mut self.outgrown[own.clone()],
            )
                .into_par_iter()
                .enumerate()
                .with_min_len(CHUNK)
                .map_init(
                    Vec::new,
                    |row, (k, (h, rho, omega, p, c, terms, kernel_rho, outgrown))| {
                        let summed = if line.is_some() { *kernel_rho } else { *rho };
                        densities
                            .solve(row, own.start + k, *h, summed)
                            .store((h, omega, kernel_rho, rho, p, c, terms, outgrown))
                    },
                )
                .reduce(DensityStatus::default, DensityStatus::merge);
            return self.share_densities(n, status, None);
        };
        // this process's active particles (all of them, unless shared)
        let mine = match &active_cut {
            Some(cut) => &bins.actives[cut.of(config.ranks.rank())],
            None => &bins.actives[..],
        };
        let solved: Vec<SolvedDensity<D>> = mine
            .par_iter()
            .with_min_len(CHUNK)
            .map_init(Vec::new, |row, &i| {
                let summed = if line.is_some() {
                    self.kernel_rho[i]
                } else {
                    rho[i]
                };
                densities.solve(row, i, h[i], summed)
            })
            .collect();
        let mut status = DensityStatus::default();
        for (&i, solved) in mine.iter().zip(solved) {
            status = status.merge(solved.store((
                &mut h[i],
                &mut omega[i],
                &mut self.kernel_rho[i],
                &mut rho[i],
                &mut pressure[i],
                &mut c[i],
                &mut self.force_terms[i],
                &mut self.outgrown[i],
            )));
        }
        self.share_densities(n, status, active_cut.as_ref())
    }

    /// Whether a mirror (of `mirror_sources`, after the first `n`) needs its
    /// source's h covered beyond its row; marks it in `outgrown`.
    fn mirrors_outgrown(&mut self, n: usize, mirror_sources: &[u32]) -> bool {
        let list = self.neighbors.as_ref().expect("built before the densities");
        let mut any = false;
        for (k, &source) in mirror_sources.iter().enumerate() {
            let s = source as usize;
            let h = self.particles.h[s].max(self.outgrown[s]);
            self.outgrown[n + k] = if SUPPORT * h > list.radius(n + k) {
                any = true;
                h
            } else {
                0.0
            };
        }
        any
    }

    /// The first particle whose h did not settle, else the first whose EOS
    /// gave no pressure, as the run's breakdown.
    fn density_faults(&self, status: &DensityStatus) -> Result<(), Breakdown> {
        match (status.unsettled, status.no_pressure) {
            (Some(i), _) => Err(self.breakdown(
                i,
                Fault {
                    quantity: "h",
                    value: self.particles.h[i],
                    reason: "smoothing length iteration did not converge",
                },
            )),
            (None, Some(i)) => {
                let p = self.particles.p[i];
                let material = self.particles.material[i] as usize;
                Err(self.breakdown(
                    i,
                    Fault {
                        quantity: "p",
                        value: p,
                        reason: self.config.materials.pressure_fault(material, p),
                    },
                ))
            }
            (None, None) => Ok(()),
        }
    }

    /// Where the pass is shared among processes: each process's solves
    /// (of its segment, or on individual steps of its part of the active
    /// particles, `active_cut`) sent to every other (the force terms'
    /// kernels made again from the h), and the status of the whole pass.
    fn share_densities(
        &mut self,
        n: usize,
        status: DensityStatus,
        active_cut: Option<&Segments>,
    ) -> DensityStatus {
        if !self.shared() && active_cut.is_none() {
            return status;
        }
        let ranks = &*self.config.ranks;
        let p = &mut self.particles;
        let mut terms: Vec<[f64; 2]> = self.force_terms[..n]
            .iter()
            .map(|terms| [terms.pressure, terms.volume])
            .collect();
        let mut fields = [
            bytes_of(&mut p.h, n),
            bytes_of(&mut p.omega, n),
            bytes_of(&mut p.rho, n),
            bytes_of(&mut p.p, n),
            bytes_of(&mut p.c, n),
            bytes_of(&mut self.kernel_rho, n),
            bytes_of(&mut self.outgrown, n),
            bytes_of(&mut terms, n),
        ];
        let rank = ranks.rank();
        let received: Vec<usize> = match (active_cut, &self.bins) {
            (Some(cut), Some(bins)) => {
                let decomposition = &mut self.decomposition;
                decomposition.share_actives(ranks, (cut, &bins.actives), n, &mut fields);
                let own = cut.of(rank);
                let (before, after) = (&bins.actives[..own.start], &bins.actives[own.end..]);
                before.iter().chain(after).copied().collect()
            }
            _ => {
                self.decomposition.share(ranks, &mut fields);
                let own = self.decomposition.segments.of(rank);
                (0..n).filter(|i| !own.contains(i)).collect()
            }
        };
        let kernel = self.config.kernel;
        for i in received {
            let [pressure, volume] = terms[i];
            self.force_terms[i] = ForceTerms {
                kernel: kernel.at(p.h[i]),
                pressure,
                volume,
            };
        }
        status.combined(ranks)
    }

    /// Rebuilds the list wide enough for the h each outgrown particle tried
    /// (the rest their own, a mirror its source's, which the sweep may have
    /// changed), the `rebuilds`-th time in this evaluation; too many stop
    /// the run.
    fn widen_neighbors(
        &mut self,
        n: usize,
        mirror_sources: &[u32],
        rebuilds: usize,
    ) -> Result<(), Breakdown> {
        let source = |i: usize| source_of(i, n, mirror_sources);
        if rebuilds > MAX_REBUILDS {
            let i = self
                .outgrown
                .iter()
                .position(|&h| h > 0.0)
                .expect("some particle outgrew");
            return Err(self.breakdown(
                source(i),
                Fault {
                    quantity: "h",
                    value: self.outgrown[i],
                    reason: "smoothing length keeps outgrowing its neighbour list",
                },
            ));
        }
        let h = &self.particles.h;
        let h_covered = self
            .outgrown
            .iter()
            .enumerate()
            .map(|(i, &tried)| tried.max(h[source(i)]))
            .collect();
        let started = Instant::now();
        self.rebuild_neighbors(h_covered, n);
        let seconds = started.elapsed().as_secs_f64();
        // counted as neighbour time, not density time
        self.timings.neighbors += seconds;
        self.timings.density -= seconds;
        Ok(())
    }

    /// A fresh neighbour list at the current positions that covers
    /// smoothing length `h_covered[i]` for each particle, and the first
    /// `n` (the real ones) shared anew among processes if need be.
    pub(super) fn rebuild_neighbors(&mut self, h_covered: Vec<f64>, n: usize) {
        let reach: Vec<f64> = h_covered.into_iter().map(|h| self.reach(h)).collect();
        let build = |solver: &mut Self, reach| {
            let rows = solver.rows(n, solver.particles.len());
            let list =
                NeighborList::build_rows(&solver.particles.x, &solver.config.domain, reach, rows);
            solver.neighbors = Some(list);
        };
        build(self, reach.clone());
        self.neighbor_list_builds += 1;
        let per_segment = self.rows_per_segment();
        if self.balance(n) && per_segment {
            // the same list, with the rows of the particles now this process's
            build(self, reach);
        }
        if per_segment {
            self.measure_halo(n);
        }
    }

    /// Whether the kept list still covers every support grown by `H_GROWTH`.
    pub(super) fn neighbors_still_cover(&mut self) -> bool {
        let h = &self.particles.h;
        let domain = &self.config.domain;
        let x = &self.particles.x;
        self.neighbors
            .as_mut()
            .is_some_and(|list| list.update(x, domain, |i| SUPPORT * H_GROWTH * h[i]))
    }
}

/// What a particle's density solve reads: the solver's set-up, the
/// neighbour list, the particles' x, m, e and material, and the time since
/// the latest evaluation with the rates of the kernels' densities, over
/// which h is carried.
struct DensitySolve<'a, const D: usize, E> {
    config: &'a SolverConfig<D>,
    effects: &'a E,
    list: &'a NeighborList<D>,
    line: Option<&'a LineMeasure>,
    carry: (f64, &'a [f64]),
    particles: (&'a [Vector<D>], &'a [f64], &'a [f64], &'a [u32]),
}

impl<const D: usize, E: Effect> DensitySolve<'_, D, E> {
    /// Particle i's solve from its h and the density its kernel summed.
    fn solve(&self, row: &mut Vec<(f64, f64)>, i: usize, h: f64, summed: f64) -> SolvedDensity<D> {
        let Self {
            config,
            effects,
            list,
            line,
            ..
        } = *self;
        let (x, m, e, material) = self.particles;
        let kernel = config.kernel;
        let mut tried: f64 = 0.0;
        let weight = |j: usize| config.density.weight(m[j]);
        // the row's weights and distances, once for every h tried
        row.clear();
        row.extend(
            list.row(i, x, &config.domain)
                .map(|(j, _, r)| (weight(j), r)),
        );
        let row = &*row;
        let mut sums = |h: f64| {
            if SUPPORT * h > list.radius(i) {
                tried = tried.max(h);
            }
            density_sums(&kernel, weight(i), row.iter().copied(), h)
        };
        let (elapsed, density_rate) = self.carry;
        let carried = carried_h::<D>(h, summed, elapsed * density_rate[i]);
        let solution = match effects.solve_smoothing::<D>(weight(i), config.eta, carried, &mut sums)
        {
            Smoothing::Fixed => {
                let (rho, _) = sums(h);
                Smoothing::Solved(DensityState { h, rho, omega: 1.0 }, 0)
            }
            solved => solved,
        };
        match solution {
            _ if tried > 0.0 => SolvedDensity {
                tried,
                state: None,
                status: DensityStatus::OUTGROWN,
            },
            Smoothing::Solved(state, iterations) => {
                // the sum y weighs by x, λ = (m / x) y, and on a
                // radius ρ = λ / ĝ (`curvilinear`)
                let measure = line.map_or(1.0, |line| line.at(x[i][0], state.h).value);
                let kernel_rho = state.rho * (m[i] / weight(i));
                let rho = kernel_rho / measure;
                let (eos, terms) =
                    ForceTerms::of(config, effects, (i, material[i], m[i]), state, (rho, e[i]));
                SolvedDensity {
                    tried,
                    state: Some(Solved {
                        state,
                        kernel_rho,
                        rho,
                        p: eos.p,
                        c: eos.c,
                        terms,
                    }),
                    status: DensityStatus {
                        iterations,
                        // an EOS that found no state (e.g. no phase
                        // equilibrium) stops the run here, before the
                        // NaN spreads to the neighbours' rates
                        no_pressure: eos.p.is_nan().then_some(i),
                        ..DensityStatus::default()
                    },
                }
            }
            Smoothing::Unsettled | Smoothing::Fixed => SolvedDensity {
                tried,
                state: None,
                status: DensityStatus {
                    unsettled: Some(i),
                    ..DensityStatus::default()
                },
            },
        }
    }
}

/// The h a particle's solve starts from: its last, carried over a change
/// `drho` of its kernel's density `rho` (none yet at set-up), as
/// h ∝ ρ^(-1/D) gives dh/dt = −h (dρ/dt) / (D ρ).
fn carried_h<const D: usize>(h: f64, rho: f64, drho: f64) -> f64 {
    if rho > 0.0 {
        h * (-drho / (D as f64 * rho)).exp()
    } else {
        h
    }
}

/// One particle's density solve: the h it tried beyond its row, what it
/// solved, and its share of the sweep's status.
struct SolvedDensity<const D: usize> {
    tried: f64,
    state: Option<Solved<D>>,
    status: DensityStatus,
}

/// What a settled solve gives a particle: h and Ω, the density its kernel
/// summed, ρ, p, c and its force terms.
struct Solved<const D: usize> {
    state: DensityState,
    kernel_rho: f64,
    rho: f64,
    p: f64,
    c: f64,
    terms: ForceTerms<D>,
}

/// Where a particle's solve is stored: its h, Ω, kernel density, ρ, p, c,
/// force terms and outgrown h.
type DensitySlots<'a, const D: usize> = (
    &'a mut f64,
    &'a mut f64,
    &'a mut f64,
    &'a mut f64,
    &'a mut f64,
    &'a mut f64,
    &'a mut ForceTerms<D>,
    &'a mut f64,
);

impl<const D: usize> SolvedDensity<D> {
    /// Stores the solve (the outgrown h, and what it solved if it settled)
    /// and returns its status.
    fn store(
        self,
        (h, omega, kernel_rho, rho, p, c, terms, outgrown): DensitySlots<D>,
    ) -> DensityStatus {
        *outgrown = self.tried;
        if let Some(solved) = self.state {
            (*h, *omega) = (solved.state.h, solved.state.omega);
            (*kernel_rho, *rho, *p, *c, *terms) = (
                solved.kernel_rho,
                solved.rho,
                solved.p,
                solved.c,
                solved.terms,
            );
        }
        self.status
    }
}

/// What one pass of density solves found: the Newton iterations of the
/// solved particles, whether any outgrew its row, the first whose
/// iteration did not settle and the first whose EOS gave no pressure.
#[derive(Clone, Copy, Default)]
struct DensityStatus {
    iterations: usize,
    any_outgrown: bool,
    unsettled: Option<usize>,
    no_pressure: Option<usize>,
}

impl DensityStatus {
    const OUTGROWN: Self = Self {
        iterations: 0,
        any_outgrown: true,
        unsettled: None,
        no_pressure: None,
    };

    /// The status of a pass whose processes each found `self`.
    fn combined(self, ranks: &dyn Ranks) -> Self {
        let index = |i: Option<usize>| i.map_or(u64::MAX, |i| i as u64);
        let mut first = [index(self.unsettled), index(self.no_pressure)];
        ranks.combine(&mut first, Reduce::Min);
        let mut counts = [self.iterations as u64, self.any_outgrown as u64];
        ranks.combine(&mut counts, Reduce::Sum);
        let found = |i: u64| (i != u64::MAX).then_some(i as usize);
        Self {
            iterations: counts[0] as usize,
            any_outgrown: counts[1] > 0,
            unsettled: found(first[0]),
            no_pressure: found(first[1]),
        }
    }

    fn merge(self, other: Self) -> Self {
        // the lowest index, so that any thread count names the same particle
        let first = |a: Option<usize>, b: Option<usize>| match (a, b) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        Self {
            iterations: self.iterations + other.iterations,
            any_outgrown: self.any_outgrown || other.any_outgrown,
            unsettled: first(self.unsettled, other.unsettled),
            no_pressure: first(self.no_pressure, other.no_pressure),
        }
    }
}
