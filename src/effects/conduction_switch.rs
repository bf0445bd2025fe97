//! The conduction's switch (Price 2008, J. Comput. Phys. 227, 10040, §4):
//! a coefficient α_u per particle that rises where the energy has a kink and
//! decays elsewhere, so that contact discontinuities are smoothed while a
//! smooth flow keeps its energy. In the bounded form of the viscosity's
//! Morris–Monaghan switch: dα_u/dt = −(α_u − α_min)/τ + S (α_max − α_u),
//! S = h |∇²u| / √u, τ = h/(σ c), σ = `decay` (0.1 by default), with the
//! Brookshaw (1985) estimate ∇²u_i = 2 Σ_j (m_j/ρ_j)(u_i − u_j) (∂W/∂r)(h_i) / r.
//! The pair uses ᾱ_ij = ½ (α_i + α_j), which keeps the heat exchanged by
//! each pair equal and opposite.

use super::switch::{relax, Advance, Bounds, Coefficients};
use super::{Evaluation, Pair};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// `[effects.conduction] switch = { alpha_min = ..., decay = ... }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConductionSwitchSpec {
    /// α_min, the value α_u decays toward.
    pub alpha_min: f64,
    /// σ of the decay time τ = h/(σ c) (0.1 by default).
    #[serde(default = "default_decay")]
    pub decay: f64,
}

fn default_decay() -> f64 {
    0.1
}

impl ConductionSwitchSpec {
    /// The first rule the switch breaks, given the conduction's `alpha`, as (key, reason).
    pub fn validate(&self, alpha: f64) -> Result<(), (String, String)> {
        super::switch::validate(self.alpha_min, alpha, self.decay)
    }

    /// The switch between `alpha_min` and the conduction's `alpha`.
    pub fn build(&self, alpha: f64) -> ConductionSwitch {
        ConductionSwitch {
            bounds: Bounds {
                min: self.alpha_min,
                max: alpha,
            },
            decay: self.decay,
            coefficients: Coefficients::default(),
            laplacian: Vec::new(),
        }
    }
}

/// The conduction's switch: each particle's α_u and the ∇²u that drives it.
#[derive(Clone, Debug, PartialEq)]
pub struct ConductionSwitch {
    bounds: Bounds,
    decay: f64,
    coefficients: Coefficients,
    /// ∇²u of each particle at the latest force pass.
    laplacian: Vec<f64>,
}

impl ConductionSwitch {
    /// ᾱ_ij of a pair.
    #[inline]
    pub fn pair_alpha<const D: usize>(&self, pair: &Pair<D>) -> f64 {
        self.coefficients.pair_mean(pair.i, pair.source_j)
    }
}

/// The switch's part in the conduction's hooks (the conduction calls them);
/// a particle's pair sum is its ∇²u.
impl ConductionSwitch {
    /// Allocates each particle's α_u and ∇²u.
    pub fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        self.coefficients = Coefficients::new(particles.len(), self.bounds);
        self.laplacian = vec![0.0; particles.len()];
    }

    /// Advances the evaluated particles' α_u to the evaluation's time, with
    /// the ∇²u each one's latest force pass measured.
    pub fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        self.advance_coefficients(evaluation, Advance::Evaluated, particles);
    }

    /// Advances the coefficients of the particles `which` names (the
    /// conduction calls it after the density pass for those it reads).
    pub fn advance_coefficients<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        which: Advance,
        particles: &Particles<D>,
    ) {
        let p = particles;
        let (bounds, decay, laplacian) = (self.bounds, self.decay, &self.laplacian);
        self.coefficients
            .advance(evaluation, which, |i, alpha, dt| {
                let source = p.h[i] * laplacian[i].abs() / p.e[i].max(0.0).sqrt();
                let source = if source.is_nan() { 0.0 } else { source };
                relax(alpha, dt, decay * p.c[i] / p.h[i], source, bounds)
            });
    }

    /// Adds the pair's term of ∇²u.
    #[inline]
    pub fn pair<const D: usize>(&self, pair: &Pair<D>, sum: &mut f64) {
        let p = pair.particles;
        let j = pair.j;
        *sum += 2.0 * p.m[j] / pair.kernel_rho[j] * (p.e[pair.i] - p.e[j]) * pair.f_i / pair.r;
    }

    /// Keeps particle i's ∇²u.
    pub fn record_pairs(&mut self, i: usize, sum: f64) {
        self.laplacian[i] = sum;
    }

    /// α_u, as the output column `alpha_conduction`.
    pub fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        out.push(("alpha_conduction".into(), self.coefficients.alpha.clone()));
    }
}
