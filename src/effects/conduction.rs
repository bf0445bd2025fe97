//! Artificial conductivity (Price 2008, J. Comput. Phys. 227, 10040):
//! du_i/dt += Σ_j m_j α_u v_u (u_i − u_j) F̄_ij / ρ̄_ij, with the signal speed
//! v_u = sqrt(|p_i − p_j| / ρ̄_ij) and F̄_ij = ½ (∂W/∂r(h_i) + ∂W/∂r(h_j)) < 0,
//! so heat flows from hot to cold and the total energy is unchanged. With a
//! `switch` (`conduction_switch`) α_u is a coefficient per particle that
//! `alpha` bounds.

use super::conduction_switch::{ConductionSwitch, ConductionSwitchSpec};
use super::switch::Advance;
use super::{Context, Effect, EffectSpec, Evaluation, Pair, PairForce};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// `[effects.conduction]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConductionSpec {
    /// α_u, the conductivity coefficient (the largest α_u with a `switch`).
    pub alpha: f64,
    /// A time-dependent α_u per particle instead of one α_u; absent: α_u everywhere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub switch: Option<ConductionSwitchSpec>,
}

impl EffectSpec for ConductionSpec {
    type Effect = Conduction;

    fn validate(&self, _context: &Context) -> Result<(), (String, String)> {
        if !(self.alpha >= 0.0 && self.alpha.is_finite()) {
            return Err((
                "alpha".into(),
                format!("must be non-negative and finite (got {})", self.alpha),
            ));
        }
        self.switch
            .as_ref()
            .map_or(Ok(()), |switch| switch.validate(self.alpha))
    }

    fn build(&self, _context: &Context) -> Conduction {
        Conduction {
            alpha: self.alpha,
            switch: self.switch.map(|switch| switch.build(self.alpha)),
            rate: Vec::new(),
            pairs: 0,
        }
    }
}

/// The artificial conductivity, with each particle's heating rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Conduction {
    /// α_u, or the switch's upper bound when α_u varies per particle.
    pub alpha: f64,
    switch: Option<ConductionSwitch>,
    /// Each particle's conduction heating rate (output `du_conduction`).
    rate: Vec<f64>,
    pairs: u64,
}

/// One particle's heating rate and pair count.
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct ConductionSum {
    rate: f64,
    pairs: u64,
    /// What the switch measures.
    laplacian: f64,
}

impl Conduction {
    /// The pair's contribution to du_i/dt per unit m_j, with coefficient
    /// `alpha`: the signal speed √(|Δp|/ρ̄) from the mean density, the sum
    /// weighed by the kernel's (the same but on a radius, where it is the
    /// line density).
    #[inline]
    fn pair_rate(
        alpha: f64,
        (e_i, e_j): (f64, f64),
        (p_i, p_j): (f64, f64),
        (rho_mean, kernel_rho_mean): (f64, f64),
        f_mean: f64,
    ) -> f64 {
        let signal = ((p_i - p_j).abs() / rho_mean).sqrt();
        alpha * signal * (e_i - e_j) * f_mean / kernel_rho_mean
    }
}

impl Effect for Conduction {
    type PairSum = ConductionSum;

    fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        self.rate = vec![0.0; particles.len()];
        if let Some(switch) = &mut self.switch {
            switch.start(particles);
        }
    }

    fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        if let Some(switch) = &mut self.switch {
            switch.before_density(evaluation, particles);
        }
    }

    fn before_forces<const D: usize>(&mut self, evaluation: &Evaluation, particles: &Particles<D>) {
        if let Some(switch) = &mut self.switch {
            switch.advance_coefficients(evaluation, Advance::ReadInactive, particles);
        }
    }

    #[inline]
    fn pair<const D: usize>(
        &self,
        pair: &Pair<D>,
        _force: &mut PairForce,
        sum: &mut ConductionSum,
    ) {
        let p = pair.particles;
        let (i, j) = (pair.i, pair.j);
        let f_mean = 0.5 * (pair.f_i + pair.f_j);
        let rho_mean = 0.5 * (p.rho[i] + p.rho[j]);
        let kernel_rho_mean = 0.5 * (pair.kernel_rho[i] + pair.kernel_rho[j]);
        let alpha = self
            .switch
            .as_ref()
            .map_or(self.alpha, |switch| switch.pair_alpha(pair));
        sum.rate += p.m[j]
            * Self::pair_rate(
                alpha,
                (p.e[i], p.e[j]),
                (p.p[i], p.p[j]),
                (rho_mean, kernel_rho_mean),
                f_mean,
            );
        sum.pairs += 1;
        if let Some(switch) = &self.switch {
            switch.pair(pair, &mut sum.laplacian);
        }
    }

    #[inline]
    fn pair_heating<const D: usize>(
        &self,
        _i: usize,
        _particles: &Particles<D>,
        sum: &ConductionSum,
    ) -> f64 {
        sum.rate
    }

    fn record_pairs(&mut self, i: usize, sum: ConductionSum) {
        self.rate[i] = sum.rate;
        self.pairs += sum.pairs;
        if let Some(switch) = &mut self.switch {
            switch.record_pairs(i, sum.laplacian);
        }
    }

    fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        out.push(("du_conduction".into(), self.rate.clone()));
        if let Some(switch) = &self.switch {
            switch.fields(out);
        }
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        out.push(("conduction", self.pairs));
    }
}
