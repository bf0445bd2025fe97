//! The force pass: accelerations, energy rates and signal speeds of grad-h
//! SPH, each pair's pressure terms and whatever the effects add to them.

use super::boundaries::source_of;
use super::decomposition::evaluated_here;
use super::{evaluates, ForceTerms, Solver};
use crate::effects::{Effect, Pair, PairForce};
use crate::neighbor_list::Neighbour;
use crate::ranks::{bytes_of, Segments};
use crate::space::Vector;
use rayon::prelude::*;

impl<const D: usize, E: Effect> Solver<D, E> {
    /// Rates of the first `n` particles; the rest are mirrors (of `mirror_sources`).
    pub(super) fn compute_forces(&mut self, n: usize, mirror_sources: &[u32]) {
        let per_task = self.particles_per_task(n);
        let own = self.own(n);
        let active_cut = self.active_cut();
        let cut = (active_cut.as_ref(), self.config.ranks.rank());
        let evaluated = (self.bins.as_ref()).map(|bins| evaluated_here(bins, n, cut));
        let list = self.neighbors.as_ref().expect("built with the densities");
        let (domain, effects, terms) = (&self.config.domain, &self.effects, &self.force_terms);
        // each evaluated particle's sums start from zero in the pass (a tick clears its own)
        self.pair_sums.resize(n, E::PairSum::default());
        self.wall_acceleration.resize(n, Vector::zero());
        // The rates being computed are taken out of the particles while the
        // pass reads everything else of them (pair terms read no rates).
        let mut a = std::mem::take(&mut self.particles.a);
        let mut dedt = std::mem::take(&mut self.particles.dedt);
        let mut signal = std::mem::take(&mut self.particles.signal);
        let particles = &self.particles;
        // the densities the kernel sums gave, which the pair terms weigh with
        let (line, kernel_rho) = match &self.line {
            Some(line) => (Some(line), &self.kernel_rho[..]),
            None => (None, &particles.rho[..]),
        };
        // this process's particles (all of them, unless shared)
        (
            &mut a[own.clone()],
            &mut dedt[own.clone()],
            &mut signal[own.clone()],
            &mut self.pair_sums[own.clone()],
            &mut self.wall_acceleration[own.clone()],
            &mut self.density_rate[own.clone()],
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(per_task)
            .for_each_init(
                Vec::new,
                |row, (k, (a_i, dedt_i, signal_i, sum, wall_i, density_rate_i))| {
                    let i = own.start + k;
                    if !evaluates(evaluated.as_deref(), i) {
                        return;
                    }
                    *sum = E::PairSum::default();
                    let p = particles;
                    let ForceTerms {
                        kernel: kernel_i,
                        pressure: pressure_i,
                        volume: volume_i,
                    } = terms[i];
                    let (v_i, c_i, rho_i) = (p.v[i], p.c[i], kernel_rho[i]);
                    let mut a = Vector::zero();
                    let mut dedt = 0.0;
                    let mut compression = 0.0;
                    let mut signal = c_i;
                    let mut wall = Vector::zero();
                    for &Neighbour { j, dx, r } in
                        list.gather_interacting(i, (&p.x, &p.h), domain, row)
                    {
                        if r == 0.0 {
                            continue;
                        }
                        let unit = dx * (1.0 / r);
                        let (value_i, f_i) = kernel_i.value_and_derivative(r);
                        let f_j = terms[j].kernel.derivative(r);
                        let w = (v_i - p.v[j]).dot(&unit);
                        // (p/Ωρ²)_i ∇W_i + (p/Ωρ²)_j ∇W_j along the unit vector,
                        // and for de/dt (p/Ωρ²)_i ∇W_i, before the effects' terms
                        // (in the sums' weights, scaled to the mass-weighted m_j)
                        let weights = volume_i * terms[j].volume;
                        let mut force = PairForce {
                            push: (pressure_i * f_i + terms[j].pressure * f_j) * weights,
                            heat: pressure_i * f_i * weights,
                            signal: c_i + p.c[j] - w.min(0.0),
                        };
                        let pair = Pair {
                            i,
                            j,
                            c_i,
                            rho_i,
                            kernel_rho,
                            r,
                            unit,
                            value_i,
                            w,
                            f_i,
                            f_j,
                            particles: p,
                            source_j: source_of(j, n, mirror_sources),
                        };
                        effects.pair(&pair, &mut force, sum);
                        signal = signal.max(force.signal);
                        let push = unit * (p.m[j] * force.push);
                        a -= push;
                        if j >= n {
                            wall -= push;
                        }
                        dedt += p.m[j] * force.heat * w;
                        compression += p.m[j] * terms[j].volume * f_i * w;
                    }
                    if let Some(line) = line {
                        // the hoop terms, booked with the centre's push
                        // as what the geometry gives the radial momentum
                        let measure = line.at(p.x[i][0], p.h[i]);
                        let hoop = measure.slope / measure.value * p.p[i] / p.rho[i];
                        a[0] += hoop;
                        wall[0] += hoop;
                        dedt -= hoop * v_i[0];
                    }
                    (*a_i, *dedt_i, *signal_i) =
                        (a, dedt + effects.pair_heating(i, p, sum), signal);
                    *wall_i = wall;
                    // dλ_i/dt = (m_i / Ω_i x_i) Σ_j x_j v_ij·∇W_ij(h_i)
                    *density_rate_i = compression / (p.omega[i] * volume_i);
                },
            );
        (self.particles.a, self.particles.dedt, self.particles.signal) = (a, dedt, signal);
        self.share_forces(n, active_cut.as_ref());
        self.record_pair_sums();
    }

    /// Where the pass is shared among processes: each process's rates and
    /// pair sums (of its segment, or on individual steps of its part of the
    /// active particles, `active_cut`) sent to every other.
    fn share_forces(&mut self, n: usize, active_cut: Option<&Segments>) {
        let shared = self.shared();
        let p = &mut self.particles;
        let mut fields = [
            bytes_of(&mut p.a, n),
            bytes_of(&mut p.dedt, n),
            bytes_of(&mut p.signal, n),
            bytes_of(&mut self.wall_acceleration, n),
            bytes_of(&mut self.density_rate, n),
            bytes_of(&mut self.pair_sums, n),
        ];
        let ranks = &*self.config.ranks;
        match (active_cut, &self.bins) {
            (Some(cut), Some(bins)) => {
                let actives = (cut, &bins.actives[..]);
                self.decomposition
                    .share_actives(ranks, actives, n, &mut fields);
            }
            _ if shared => self.decomposition.share(ranks, &mut fields),
            _ => {}
        }
    }

    /// Hands the effects the pair sums of the particles just evaluated.
    fn record_pair_sums(&mut self) {
        match &self.bins {
            Some(bins) => {
                for &i in &bins.actives {
                    self.effects.record_pairs(i, self.pair_sums[i]);
                }
            }
            None => {
                for (i, &sum) in self.pair_sums.iter().enumerate() {
                    self.effects.record_pairs(i, sum);
                }
            }
        }
    }
}
