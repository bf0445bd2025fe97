//! External sources (`effects::Effect::source`): a body force and a heating
//! rate per particle, added to the rates after the force pass, and what
//! they add at every kick, booked in the ledger so that energy and momentum
//! are checked net of them. None of it runs for a set of effects without a
//! source.

use super::{evaluates, Solver};
use crate::effects::{Effect, Source};
use crate::space::Vector;
use rayon::prelude::*;

/// One particle's kick as the ledger books it: its length and the
/// velocity before and after it.
pub(super) struct Kick<const D: usize> {
    pub(super) length: f64,
    pub(super) before: Vector<D>,
    pub(super) after: Vector<D>,
}

impl<const D: usize, E: Effect> Solver<D, E> {
    /// Adds the sources' terms to the rates of the first `n` particles that
    /// the evaluation at `t` evaluates, and keeps each one's source for the
    /// kicks that use these rates.
    pub(super) fn add_sources(&mut self, t: f64, n: usize) {
        if !self.effects.has_source() {
            return;
        }
        self.sources.resize(n, Source::default());
        let per_task = self.particles_per_task(n);
        let active = self.bins.as_ref().map(|bins| &bins.active[..]);
        let (effects, p) = (&self.effects, &mut self.particles);
        let sourced: Vec<Source<D>> = (0..n)
            .into_par_iter()
            .with_min_len(per_task)
            .map(|i| match evaluates(active, i) {
                true => effects.source(i, t, p),
                false => Source::default(),
            })
            .collect();
        for (i, source) in sourced.into_iter().enumerate() {
            if evaluates(active, i) {
                p.a[i] += source.acceleration;
                p.dedt[i] += source.heating;
                self.sources[i] = source;
            }
        }
    }

    /// Books what the sources added in the kicks `kick(solver, i)` gives to
    /// the particles `kicked` (in index order): m (q + ½ (v_before +
    /// v_after)·a) times the kick's length, the kick's exact share of the
    /// energy, and m a times it of the momentum; summed in index order, so
    /// any thread count agrees.
    pub(super) fn book_source_kicks(
        &mut self,
        kicked: impl IntoIterator<Item = usize>,
        kick: impl Fn(&Self, usize) -> Kick<D>,
    ) {
        if !self.effects.has_source() {
            return;
        }
        let m = &self.particles.m;
        let (mut energy, mut impulse) = (0.0, Vector::zero());
        for i in kicked {
            let source = &self.sources[i];
            let Kick {
                length,
                before,
                after,
            } = kick(self, i);
            let mean = (before + after) * 0.5;
            energy += m[i] * length * (source.heating + mean.dot(&source.acceleration));
            impulse += source.acceleration * (m[i] * length);
        }
        self.ledger.source_energy += energy;
        self.ledger.source_impulse += impulse;
    }
}
