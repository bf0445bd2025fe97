//! Monaghan's (1997) signal-velocity artificial viscosity, in the convention
//! of Price (2012, J. Comput. Phys. 231, 759):
//! Π_ij = −½ α v_sig w_ij / ρ̄_ij for approaching pairs (w_ij = v_ij·r̂_ij < 0),
//! with v_sig = c_i + c_j − β w_ij and ρ̄_ij = (ρ_i + ρ_j)/2. With the factor ½,
//! α = 1 and β = 2 are the usual values; scenes state both. With a `switch`
//! (`viscosity_switch`) α is a coefficient per particle that `alpha` bounds.

use super::switch::Advance;
use super::viscosity_switch::{FlowSum, ViscositySwitch, ViscositySwitchSpec};
use super::{Context, Effect, EffectSpec, Evaluation, Pair, PairForce};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// `[effects.viscosity]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// α, the viscosity coefficient (the largest α_i with a `switch`).
    pub alpha: f64,
    /// β, the coefficient of −w_ij in the signal speed.
    pub beta: f64,
    /// A time-dependent α_i instead of one α; absent: α everywhere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub switch: Option<ViscositySwitchSpec>,
}

impl EffectSpec for ViscositySpec {
    type Effect = Viscosity;

    fn validate(&self, _context: &Context) -> Result<(), (String, String)> {
        for (key, value) in [("alpha", self.alpha), ("beta", self.beta)] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err((
                    key.into(),
                    format!("must be non-negative and finite (got {value})"),
                ));
            }
        }
        self.switch
            .as_ref()
            .map_or(Ok(()), |switch| switch.validate(self.alpha))
    }

    fn build(&self, context: &Context) -> Viscosity {
        Viscosity {
            alpha: self.alpha,
            beta: self.beta,
            switch: self.switch.map(|switch| switch.build(self.alpha, context)),
            approaching_pairs: 0,
        }
    }
}

/// The artificial viscosity: Π_ij in the pair force, and the pairs' signal speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Viscosity {
    /// α, or the switch's upper bound when α varies per particle.
    pub alpha: f64,
    /// β of the signal speed v_sig = c_i + c_j − β w_ij.
    pub beta: f64,
    switch: Option<ViscositySwitch>,
    approaching_pairs: u64,
}

impl Viscosity {
    /// Π_ij with coefficient `alpha` for a pair approaching at w < 0
    /// (callers skip receding pairs).
    #[inline]
    pub fn pi(&self, alpha: f64, w: f64, c_i: f64, c_j: f64, rho_mean: f64) -> f64 {
        let signal = c_i + c_j - self.beta * w;
        -0.5 * alpha * signal * w / rho_mean
    }

    /// The pair's signal speed for the Courant condition.
    #[inline]
    pub fn signal_speed(&self, w: f64, c_i: f64, c_j: f64) -> f64 {
        c_i + c_j - self.beta * w.min(0.0)
    }
}

/// What the viscosity sums over a particle's pairs.
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct ViscositySum {
    /// The approaching pairs.
    approaching: u64,
    /// What the switch measures.
    flow: FlowSum,
}

impl Effect for Viscosity {
    type PairSum = ViscositySum;

    fn start<const D: usize>(&mut self, particles: &Particles<D>) {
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
    fn pair<const D: usize>(&self, pair: &Pair<D>, force: &mut PairForce, sum: &mut Self::PairSum) {
        let p = pair.particles;
        let (c_i, c_j) = (pair.c_i, p.c[pair.j]);
        force.signal = force.signal.max(self.signal_speed(pair.w, c_i, c_j));
        if pair.w < 0.0 {
            let alpha = self
                .switch
                .as_ref()
                .map_or(self.alpha, |switch| switch.pair_alpha(pair));
            let pi = self.pi(
                alpha,
                pair.w,
                c_i,
                c_j,
                0.5 * (pair.rho_i + pair.kernel_rho[pair.j]),
            );
            let viscous = pi * 0.5 * (pair.f_i + pair.f_j);
            force.push += viscous;
            force.heat += 0.5 * viscous;
            sum.approaching += 1;
        }
        if let Some(switch) = &self.switch {
            switch.pair(pair, &mut sum.flow);
        }
    }

    fn record_pairs(&mut self, i: usize, sum: Self::PairSum) {
        self.approaching_pairs += sum.approaching;
        if let Some(switch) = &mut self.switch {
            switch.record_pairs(i, sum.flow);
        }
    }

    fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        if let Some(switch) = &self.switch {
            switch.fields(out);
        }
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        out.push(("viscosity", self.approaching_pairs));
    }
}
