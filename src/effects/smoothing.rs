//! Adaptive smoothing length: h = η (m/ρ)^(1/D) solved together with the
//! summation density, per particle, by Newton–Raphson, with the grad-h
//! factor Ω. Without this effect every particle keeps the h it started with.

use super::{Context, Effect, EffectSpec, Smoothing};
use crate::density::{omega, DensityState};
use serde::{Deserialize, Serialize};

/// `[effects.adaptive_h]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSmoothingSpec {
    /// Relative change of h at which the iteration stops.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
}

fn default_tolerance() -> f64 {
    1e-6
}

impl EffectSpec for AdaptiveSmoothingSpec {
    type Effect = AdaptiveSmoothing;

    fn validate(&self, _context: &Context) -> Result<(), (String, String)> {
        if !(self.tolerance > 0.0 && self.tolerance < 0.1) {
            return Err((
                "tolerance".into(),
                format!("must lie in (0, 0.1) (got {})", self.tolerance),
            ));
        }
        Ok(())
    }

    fn build(&self, _context: &Context) -> AdaptiveSmoothing {
        AdaptiveSmoothing {
            tolerance: self.tolerance,
            iterations: 0,
        }
    }
}

/// Iterations before a particle's h is declared unsolvable.
pub const MAX_ITERATIONS: usize = 60;

/// The adaptive smoothing length: solves each particle's h with its density.
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveSmoothing {
    /// Relative change of h at which the iteration stops.
    pub tolerance: f64,
    /// Newton iterations over the run.
    iterations: u64,
}

impl AdaptiveSmoothing {
    /// Solves ρ_sum(h) = m (η/h)^D for h, starting from `h0`; `sums(h)`
    /// returns (ρ, ∂ρ/∂h) at h. Returns the state and the iterations used,
    /// or `None` when the iteration does not settle.
    pub fn solve<const D: usize>(
        &self,
        mass: f64,
        eta: f64,
        h0: f64,
        mut sums: impl FnMut(f64) -> (f64, f64),
    ) -> Option<(DensityState, usize)> {
        let target = |h: f64| mass * (eta / h).powi(D as i32);
        let mut h = h0;
        for iteration in 1..=MAX_ITERATIONS {
            let (rho, drho_dh) = sums(h);
            let f = rho - target(h);
            let slope = drho_dh + D as f64 * target(h) / h;
            // The target falls as h^-D, faster than the sum, so slope > 0;
            // limit the step to keep a poor start from overshooting.
            let h_new = if slope > 0.0 {
                (h - f / slope).clamp(0.7 * h, 1.3 * h)
            } else if f > 0.0 {
                1.3 * h
            } else {
                0.7 * h
            };
            if (h_new - h).abs() <= self.tolerance * h {
                let state = DensityState {
                    h,
                    rho,
                    omega: omega::<D>(h, rho, drho_dh),
                };
                return Some((state, iteration));
            }
            h = h_new;
        }
        None
    }
}

impl Effect for AdaptiveSmoothing {
    type PairSum = ();

    fn solve_smoothing<const D: usize>(
        &self,
        mass: f64,
        eta: f64,
        h: f64,
        sums: &mut impl FnMut(f64) -> (f64, f64),
    ) -> Smoothing {
        match self.solve::<D>(mass, eta, h, sums) {
            Some((state, iterations)) => Smoothing::Solved(state, iterations),
            None => Smoothing::Unsettled,
        }
    }

    fn record_smoothing(&mut self, iterations: u64) {
        self.iterations += iterations;
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        out.push(("adaptive_h", self.iterations));
    }
}
