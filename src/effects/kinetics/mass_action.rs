//! Several elementary reactions among several species of an ideal-gas
//! mixture, by the law of mass action, as a constant-volume reactor: at
//! fixed ρ and e, dY_k/dt = (W_k/ρ) Σ_j (ν''_kj − ν'_kj) ω_j with
//! ω_j = A_j T^b_j exp(−E_j/T) Π_k (ρ Y_k/W_k)^ν'_kj. Each implicit step
//! is a Newton iteration on the whole composition, its Jacobian (by
//! differences) solved by faer's LU with partial pivoting. Every reaction
//! conserves mass, so Σ_k f_k = 0 and the steps keep Σ Y_k = 1.

use super::integrator::StiffSystem;
use super::mechanism::{Mechanism, RateLaw};
use crate::materials::MixtureProperties;
use faer::prelude::*;
use faer::Mat;

/// A mechanism compiled for evaluation: species by index.
#[derive(Clone, Debug, PartialEq)]
pub struct MassAction {
    molar_mass: Vec<f64>,
    cv: Vec<f64>,
    energy: Vec<f64>,
    gas_constant: f64,
    reactions: Vec<CompiledReaction>,
}

#[derive(Clone, Debug, PartialEq)]
struct CompiledReaction {
    a: f64,
    b: f64,
    activation: f64,
    /// (species, ν') of the reactants.
    reactants: Vec<(usize, f64)>,
    /// (species, ν'' − ν') of every species the reaction changes.
    net: Vec<(usize, f64)>,
}

impl MassAction {
    /// A validated mass-action mechanism, compiled.
    pub fn new(mechanism: &Mechanism) -> Self {
        let id = |name: &String| mechanism.species_id(name).expect("validated species");
        let reactions = mechanism
            .reactions
            .iter()
            .map(|reaction| {
                let RateLaw::MassAction { a, b, activation } = reaction.rate else {
                    unreachable!("validated: every reaction is mass action")
                };
                let mut net: Vec<(usize, f64)> = Vec::new();
                for (terms, sign) in [(&reaction.reactants, -1.0), (&reaction.products, 1.0)] {
                    for (name, &coefficient) in terms {
                        match net.iter_mut().find(|(k, _)| *k == id(name)) {
                            Some((_, change)) => *change += sign * coefficient,
                            None => net.push((id(name), sign * coefficient)),
                        }
                    }
                }
                CompiledReaction {
                    a,
                    b,
                    activation,
                    reactants: reaction
                        .reactants
                        .iter()
                        .map(|(name, &nu)| (id(name), nu))
                        .collect(),
                    net,
                }
            })
            .collect();
        let species = &mechanism.species;
        Self {
            molar_mass: species.iter().map(|s| s.molar_mass).collect(),
            cv: species
                .iter()
                .map(|s| s.cv.expect("validated: mass action has every cv"))
                .collect(),
            energy: species.iter().map(|s| s.energy).collect(),
            gas_constant: mechanism.gas_constant,
            reactions,
        }
    }

    /// The number of species.
    pub fn species(&self) -> usize {
        self.molar_mass.len()
    }

    /// The gas properties of composition `y`.
    pub fn mixture(&self, y: &[f64]) -> MixtureProperties {
        let mut mixture = MixtureProperties::default();
        for (k, &yk) in y.iter().enumerate() {
            mixture.gas_constant += self.gas_constant * yk / self.molar_mass[k];
            mixture.cv += yk * self.cv[k];
            mixture.chemical_energy += yk * self.energy[k];
        }
        mixture
    }

    /// dY/dt of composition `y` at density ρ and energy e, into `rate`.
    pub fn rates(&self, y: &[f64], rho: f64, e: f64, rate: &mut [f64]) {
        rate.fill(0.0);
        let temperature = self.mixture(y).temperature(e);
        if !(temperature > 0.0) {
            return;
        }
        for reaction in &self.reactions {
            let mut progress = reaction.a * (-reaction.activation / temperature).exp();
            if reaction.b != 0.0 {
                progress *= temperature.powf(reaction.b);
            }
            for &(k, nu) in &reaction.reactants {
                let concentration = rho * y[k].max(0.0) / self.molar_mass[k];
                progress *= if nu == 1.0 {
                    concentration
                } else {
                    concentration.powf(nu)
                };
            }
            for &(k, change) in &reaction.net {
                rate[k] += self.molar_mass[k] / rho * change * progress;
            }
        }
    }
}

/// One particle's reactor: the mechanism at its (ρ, e).
#[derive(Clone, Copy, Debug)]
pub struct MassActionReactor<'a> {
    /// The compiled mechanism.
    pub mechanism: &'a MassAction,
    /// The particle's density, fixed over the integration.
    pub rho: f64,
    /// The particle's energy per unit mass (chemical energy included), fixed over the integration.
    pub e: f64,
}

impl MassActionReactor<'_> {
    fn rates(&self, y: &[f64]) -> Vec<f64> {
        let mut rate = vec![0.0; y.len()];
        self.mechanism.rates(y, self.rho, self.e, &mut rate);
        rate
    }
}

impl MassActionReactor<'_> {
    /// I − h ∂f/∂Y at y (whose rate is `rate`), ∂f/∂Y by forward differences.
    fn newton_matrix(&self, y: &[f64], rate: &[f64], h: f64) -> Mat<f64> {
        let n = y.len();
        let mut matrix = Mat::<f64>::identity(n, n);
        let mut shifted = y.to_vec();
        for l in 0..n {
            let delta = 1e-8 * y[l].abs().max(1e-6);
            shifted[l] = y[l] + delta;
            let shifted_rate = self.rates(&shifted);
            shifted[l] = y[l];
            for k in 0..n {
                matrix[(k, l)] -= h * (shifted_rate[k] - rate[k]) / delta;
            }
        }
        matrix
    }
}

impl StiffSystem for MassActionReactor<'_> {
    type State = Vec<f64>;

    fn rate(&self, y: &[f64], rate: &mut [f64]) {
        self.mechanism.rates(y, self.rho, self.e, rate);
    }

    /// Newton's method on G(Y) = Y − Y0 − h f(Y), from Y0; the Jacobian is
    /// kept while the iteration contracts fast and rebuilt when it slows.
    fn implicit(&self, y0: &Vec<f64>, h: f64) -> Option<Vec<f64>> {
        let n = y0.len();
        let mut y = y0.clone();
        let mut rate = self.rates(&y);
        let mut lu = self.newton_matrix(&y, &rate, h).partial_piv_lu();
        let mut last = f64::INFINITY;
        for _ in 0..30 {
            let residual = Mat::from_fn(n, 1, |k, _| -(y[k] - y0[k] - h * rate[k]));
            let step = lu.solve(&residual);
            let mut largest: f64 = 0.0;
            for (k, y) in y.iter_mut().enumerate() {
                *y += step[(k, 0)];
                largest = largest.max(step[(k, 0)].abs());
            }
            if !largest.is_finite() {
                return None;
            }
            if largest <= 1e-13 {
                return Some(y);
            }
            rate = self.rates(&y);
            if largest > 0.1 * last {
                lu = self.newton_matrix(&y, &rate, h).partial_piv_lu();
            }
            last = largest;
        }
        None
    }

    /// A step may overshoot a species to below zero: clip it and restore
    /// Σ Y = 1 (the mass the clip added).
    fn project(&self, _from: &[f64], y: &mut [f64]) {
        if y.iter().any(|&y| y < 0.0) {
            y.iter_mut().for_each(|y| *y = y.max(0.0));
            let sum: f64 = y.iter().sum();
            y.iter_mut().for_each(|y| *y /= sum);
        }
    }

    fn finished(&self, y: &[f64], remainder: f64) -> bool {
        self.mechanism
            .reactions
            .iter()
            .all(|reaction| reaction.reactants.iter().any(|&(k, _)| y[k] <= remainder))
    }
}
