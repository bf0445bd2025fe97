//! A one-step reaction, reactant → product, as a constant-volume reactor:
//! its reacted fraction λ = Y_product under a one-step rate law
//! (`mechanism::RateLaw`), the pressure the law reads from the material's
//! EOS at (ρ, e, λ). The rate depends on λ through p, so each implicit step
//! solves for λ by Newton's method kept inside a bisection bracket.

use super::integrator::StiffSystem;
use super::mechanism::{LeeTarver, RateLaw};
use crate::materials::{MaterialState, Materials};

/// One particle's reactor: its material, rate law and (ρ, e).
#[derive(Clone, Copy, Debug)]
pub struct OneStep<'a> {
    /// The one-step rate law.
    pub law: RateLaw,
    /// The scene's materials, whose EOS gives the pressure the law reads.
    pub materials: &'a Materials,
    /// The id of the reacting material.
    pub material: usize,
    /// The particle's density, fixed over the integration.
    pub rho: f64,
    /// The particle's energy per unit mass (chemical energy included), fixed over the integration.
    pub e: f64,
}

/// x^n, without powf for the usual reaction orders (powf costs as much as
/// the rest of the rate).
#[inline]
fn power(x: f64, n: f64) -> f64 {
    match n {
        0.0 => 1.0,
        1.0 => x,
        2.0 => x * x,
        n => x.powf(n),
    }
}

impl OneStep<'_> {
    /// dλ/dt at reacted fraction λ.
    #[inline]
    pub fn rate(&self, lambda: f64) -> f64 {
        // the material reads λ alone (checked when the kinetics is validated)
        let state = MaterialState::with(self.rho, self.e, &[lambda]);
        let p = self.materials.evaluate(self.material, &state).p;
        let left = (1.0 - lambda).max(0.0);
        match self.law {
            RateLaw::Arrhenius {
                k,
                order,
                activation,
            } => {
                let arrhenius = if activation > 0.0 {
                    (-activation * self.rho / p.max(f64::MIN_POSITIVE)).exp()
                } else {
                    1.0
                };
                k * power(left, order) * arrhenius
            }
            RateLaw::Pressure { g, b, order } => g * power(p.max(0.0), b) * power(left, order),
            RateLaw::LeeTarver(law) => lee_tarver(&law, lambda, self.rho, p),
            RateLaw::MassAction { .. } => unreachable!("validated: a one-step law"),
        }
    }
}

/// The three terms of ignition and growth, each inside its range of λ.
fn lee_tarver(l: &LeeTarver, lambda: f64, rho: f64, p: f64) -> f64 {
    let (left, p) = ((1.0 - lambda).max(0.0), p.max(0.0));
    let compression = rho / l.rho0 - 1.0 - l.a;
    let mut rate = 0.0;
    if lambda < l.ignition_max && compression > 0.0 {
        rate += l.i * power(left, l.b) * power(compression, l.x);
    }
    if lambda < l.growth1_max {
        rate += l.g1 * power(left, l.c) * power(lambda, l.d) * power(p, l.y);
    }
    if lambda > l.growth2_min {
        rate += l.g2 * power(left, l.e) * power(lambda, l.g) * power(p, l.z);
    }
    rate
}

impl StiffSystem for OneStep<'_> {
    /// The reacted fraction `[λ]`.
    type State = [f64; 1];

    fn rate(&self, y: &[f64], rate: &mut [f64]) {
        rate[0] = self.rate(y[0]);
    }

    /// The root of g(λ) = λ − λ0 − h r(λ) in [λ0, 1] (g(λ0) ≤ 0 ≤ g(1)
    /// unless the reaction completes within the step).
    fn implicit(&self, &[lambda0]: &[f64; 1], h: f64) -> Option<[f64; 1]> {
        let g = |l: f64| l - lambda0 - h * self.rate(l);
        if g(1.0) <= 0.0 {
            return Some([1.0]);
        }
        let (mut low, mut high) = (lambda0, 1.0);
        let mut l = lambda0;
        for _ in 0..100 {
            let value = g(l);
            if value.abs() <= 1e-15 {
                break;
            }
            if value < 0.0 {
                low = l;
            } else {
                high = l;
            }
            let step = 1e-7 * (1.0 - l).max(1e-12);
            let slope = (g((l + step).min(1.0)) - value) / step;
            let newton = l - value / slope;
            l = if slope > 0.0 && newton > low && newton < high {
                newton
            } else {
                0.5 * (low + high)
            };
            if high - low <= 1e-15 {
                break;
            }
        }
        Some([l])
    }

    /// λ never falls back, nor passes 1.
    fn project(&self, from: &[f64], y: &mut [f64]) {
        y[0] = y[0].clamp(from[0], 1.0);
    }

    fn finished(&self, y: &[f64], remainder: f64) -> bool {
        1.0 - y[0] <= remainder
    }
}
