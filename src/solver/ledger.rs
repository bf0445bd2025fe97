//! What a run passed through beside its state: the lowest density and
//! energy any particle reached, the impulse and angular impulse the wall
//! mirrors gave the real particles, and the energy and impulse the
//! external sources added (`sources`), so that conservation can be checked
//! net of what the walls and the sources did.

use super::Solver;
use crate::domain::Boundary;
use crate::effects::Effect;
use crate::particles::SWEEP;
use crate::space::{accumulate, Vector};
use rayon::prelude::*;

/// The walls' push on the real particles at one rate evaluation: the force
/// and the torque about the domain's centre.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct WallPush<const D: usize> {
    force: Vector<D>,
    torque: [f64; 3],
}

/// The extremes and the wall impulses of a run so far.
#[derive(Clone, Copy, Debug)]
pub struct Ledger<const D: usize> {
    /// The lowest density any particle reached so far.
    pub min_rho: f64,
    /// The lowest specific internal energy any particle reached so far.
    pub min_e: f64,
    /// ∫ F_wall dt (on a radius, with what the hoop terms gave).
    pub wall_impulse: Vector<D>,
    /// ∫ τ_wall dt about the domain's centre (zero in 1D).
    pub wall_angular_impulse: [f64; 3],
    /// The energy the external sources added.
    pub source_energy: f64,
    /// The momentum the external sources added.
    pub source_impulse: Vector<D>,
}

impl<const D: usize> Default for Ledger<D> {
    fn default() -> Self {
        Self {
            min_rho: f64::INFINITY,
            min_e: f64::INFINITY,
            wall_impulse: Vector::zero(),
            wall_angular_impulse: [0.0; 3],
            source_energy: 0.0,
            source_impulse: Vector::zero(),
        }
    }
}

impl<const D: usize> Ledger<D> {
    /// Books a leapfrog step of `dt` between pushes `before` and `after`:
    /// the kicks use the rates at both ends, half a step each, so this is
    /// exactly what the walls added to the momentum and angular momentum.
    pub(super) fn book(&mut self, dt: f64, before: WallPush<D>, after: WallPush<D>) {
        self.wall_impulse += (before.force + after.force) * (0.5 * dt);
        accumulate(&mut self.wall_angular_impulse, before.torque, 0.5 * dt);
        accumulate(&mut self.wall_angular_impulse, after.torque, 0.5 * dt);
    }
}

impl<const D: usize, E: Effect> Solver<D, E> {
    /// The walls' push from the per-particle wall accelerations of the
    /// force pass, summed in index order so that any thread count agrees.
    pub(super) fn wall_push(&self, n: usize) -> WallPush<D> {
        let p = &self.particles;
        let centre = self.config.domain.centre();
        let mut push = WallPush::default();
        for i in (0..n).filter(|&i| self.wall_acceleration[i] != Vector::zero()) {
            let force = self.wall_acceleration[i] * p.m[i];
            push.force += force;
            accumulate(&mut push.torque, (p.x[i] - centre).cross(&force), 1.0);
        }
        push
    }

    /// Books the walls' push in the kicks of `length(solver, i)` given to
    /// the particles `kicked`, particle by particle in index order: on
    /// individual steps each particle is kicked with its own push over its
    /// own step.
    pub(super) fn book_wall_kicks(
        &mut self,
        kicked: &[usize],
        length: impl Fn(&Self, usize) -> f64,
    ) {
        // without a wall or a radius no particle is pushed
        if self.line.is_none() && !self.config.domain.boundary.contains(&Boundary::Wall) {
            return;
        }
        let p = &self.particles;
        let centre = self.config.domain.centre();
        let (mut impulse, mut angular_impulse) = (Vector::zero(), [0.0; 3]);
        for &i in kicked {
            let acceleration = self.wall_acceleration[i];
            if acceleration == Vector::zero() {
                continue;
            }
            let (force, length) = (acceleration * p.m[i], length(self, i));
            impulse += force * length;
            accumulate(
                &mut angular_impulse,
                (p.x[i] - centre).cross(&force),
                length,
            );
        }
        self.ledger.wall_impulse += impulse;
        accumulate(&mut self.ledger.wall_angular_impulse, angular_impulse, 1.0);
    }

    /// Lowers the ledger's minima to the particles' current ρ and e (on
    /// individual steps a particle no active one reads keeps the ρ of its
    /// latest evaluation or prediction).
    pub(super) fn record_extremes(&mut self) {
        let p = &self.particles;
        let lowest = |values: &[f64]| {
            values
                .par_iter()
                .with_min_len(SWEEP)
                .copied()
                .reduce(|| f64::INFINITY, f64::min)
        };
        self.ledger.min_rho = self.ledger.min_rho.min(lowest(&p.rho));
        self.ledger.min_e = self.ledger.min_e.min(lowest(&p.e));
    }

    /// The extremes and wall impulses of the run so far.
    pub fn ledger(&self) -> Ledger<D> {
        self.ledger
    }
}
