//! A constant-volume, adiabatic reactor: the composition of a uniform box at
//! rest, where every particle reacts at the region's (ρ, e) from the
//! mechanism's first species. Either the closed form of a chain of
//! first-order reactions without activation (Bateman's solution), or the
//! code's own integrator (`effects::kinetics::integrator`) run on one
//! reactor from t = 0 to each time at a tolerance of 1e-10: computed for
//! every run, never stored. ρ and v = 0 are the region's; p is the EOS's at
//! the reference composition.

use super::checks::{fail, unsuited};
use super::reference::Reference;
use super::riemann::Primitive;
use super::{ExactError, ExactKind, Runs};
use crate::domain::Boundary;
use crate::effects::kinetics::Kinetics;
use crate::effects::{Context, EffectSpec};
use crate::materials::Materials;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};

/// `[exact] kind = "reactor"`: a uniform periodic box at rest of the
/// kinetics' material, every particle a constant-volume reactor at the
/// region's (ρ, e), whose composition is the `reference`'s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReactorSpec {
    /// What the composition is measured against.
    pub reference: ReactorReference,
}

/// What a reactor's composition is measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReactorReference {
    /// The closed form of a chain of first-order reactions without
    /// activation (`Mechanism::first_order_chain`).
    ClosedForm,
    /// The code's own integrator, one reactor integrated from t = 0 to each
    /// output time at a tolerance of 1e-10 (computed for every run, never stored).
    Integrator,
}

impl ExactKind for ReactorSpec {
    fn describe(&self) -> &'static str {
        match self.reference {
            ReactorReference::ClosedForm => "closed form",
            ReactorReference::Integrator => "integrator at tolerance 1e-10",
        }
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        let context = Context {
            dim: scene.dim,
            geometry: scene.geometry,
            materials,
        };
        let kinetics = scene.effects.kinetics.as_ref();
        let region = &scene.regions[0];
        let at_rest = region
            .v
            .as_ref()
            .is_none_or(|v| v.iter().all(|&v| v == 0.0))
            && region.velocity.is_none()
            && region.perturbation.is_none()
            && scene.blast.is_none();
        let reacting = region
            .material_id(materials)
            .zip(kinetics)
            .is_some_and(|(id, kinetics)| kinetics.advances(id, &context));
        let periodic = scene
            .domain
            .boundary
            .iter()
            .all(|&b| b == Boundary::Periodic);
        if !(scene.regions.len() == 1 && at_rest && reacting && periodic) {
            return fail(
                "exact.kind",
                "reactor needs kinetics and one region of its material at rest (no v, perturbation or blast) in a periodic box",
            );
        }
        let chain = kinetics
            .and_then(|k| k.mechanism())
            .and_then(|m| m.first_order_chain());
        if self.reference == ReactorReference::ClosedForm && chain.is_none() {
            return fail(
                "exact.reference",
                "closed_form needs a chain of first-order reactions without activation (species k → k + 1, distinct rates): use \"integrator\"",
            );
        }
        Ok(())
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let reactor = Reactor::new(scene, self.reference)
            .ok_or_else(|| unsuited("reactor", "kinetics with a closed form or the integrator"))?;
        Ok(Box::new(reactor))
    }
}

/// The tolerance of the integrated reference.
pub const REFERENCE_TOLERANCE: f64 = 1e-10;

/// How the reference composition is computed.
#[derive(Clone, Debug, PartialEq)]
enum Method {
    /// Bateman's solution with these rate constants.
    ClosedForm(Vec<f64>),
    /// The integrator at `REFERENCE_TOLERANCE`.
    Integrator,
}

/// One reactor at (ρ, e) and its composition over time.
#[derive(Clone, Debug)]
pub struct ReactorSolution {
    kinetics: Kinetics,
    materials: Materials,
    rho: f64,
    e: f64,
    method: Method,
}

impl ReactorSolution {
    /// The reactor of a validated scene whose exact solution is a reactor.
    pub fn new(scene: &Scene, reference: ReactorReference) -> Option<Self> {
        let spec = scene.effects.kinetics.as_ref()?;
        let materials = scene.materials();
        let context = Context {
            dim: scene.dim,
            geometry: scene.geometry,
            materials: &materials,
        };
        let method = match reference {
            ReactorReference::ClosedForm => {
                Method::ClosedForm(spec.mechanism()?.first_order_chain()?)
            }
            ReactorReference::Integrator => Method::Integrator,
        };
        let region = &scene.regions[0];
        Some(Self {
            kinetics: spec.build(&context),
            rho: region.rho,
            e: region.energy(&materials),
            materials,
            method,
        })
    }

    pub fn species(&self) -> &[String] {
        self.kinetics.species()
    }

    /// The mass fractions at time t, in the mechanism's species order.
    pub fn composition(&self, t: f64) -> Vec<f64> {
        match &self.method {
            Method::ClosedForm(rates) => bateman(rates, t),
            Method::Integrator => {
                let mut y = self.kinetics.initial_composition();
                self.kinetics
                    .react_at(&mut y, t, self.rho, self.e, REFERENCE_TOLERANCE);
                y
            }
        }
    }

    /// The pressure of composition `y` at the reactor's (ρ, e).
    pub fn pressure(&self, y: &[f64]) -> f64 {
        let state = self.kinetics.material_state_of(y, self.rho, self.e);
        self.materials.evaluate(self.kinetics.material(), &state).p
    }
}

/// Y_0, …, Y_n at time t of the chain 0 → 1 → … → n with rate constants
/// k_0, …, k_(n−1) (distinct), from Y_0 = 1: for m < n
/// Y_m = (Π_{i<m} k_i) Σ_{j≤m} exp(−k_j t) / Π_{l≤m, l≠j} (k_l − k_j),
/// and the last species the rest, 1 − Σ_{m<n} Y_m.
pub fn bateman(rates: &[f64], t: f64) -> Vec<f64> {
    let mut y: Vec<f64> = (0..rates.len())
        .map(|m| {
            let feed: f64 = rates[..m].iter().product();
            let sum: f64 = (0..=m)
                .map(|j| {
                    let denominator: f64 = (0..=m)
                        .filter(|&l| l != j)
                        .map(|l| rates[l] - rates[j])
                        .product();
                    (-rates[j] * t).exp() / denominator
                })
                .sum();
            feed * sum
        })
        .collect();
    y.push(1.0 - y.iter().sum::<f64>());
    y
}

/// The reactor as the norms see it: a state uniform in space, its
/// composition computed once per output time of the scene.
pub struct Reactor {
    solution: ReactorSolution,
    lower: f64,
    upper: f64,
    /// (t, composition) at the scene's output times.
    compositions: Vec<(f64, Vec<f64>)>,
}

impl Reactor {
    pub fn new(scene: &Scene, reference: ReactorReference) -> Option<Self> {
        let solution = ReactorSolution::new(scene, reference)?;
        let compositions = scene
            .snapshot_times()
            .into_iter()
            .map(|t| (t, solution.composition(t)))
            .collect();
        Some(Self {
            solution,
            lower: scene.domain.lower[0],
            upper: scene.domain.upper[0],
            compositions,
        })
    }

    fn composition(&self, t: f64) -> Vec<f64> {
        match self.compositions.iter().find(|(time, _)| *time == t) {
            Some((_, y)) => y.clone(),
            None => self.solution.composition(t),
        }
    }
}

impl Reference for Reactor {
    fn state(&self, _s: f64, t: f64) -> Primitive {
        Primitive {
            rho: self.solution.rho,
            v: 0.0,
            p: self.solution.pressure(&self.composition(t)),
        }
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }

    fn species(&self, t: f64) -> Vec<(String, f64)> {
        self.solution
            .species()
            .iter()
            .cloned()
            .zip(self.composition(t))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::bateman;

    #[test]
    fn bateman_of_one_link_is_the_exponential() {
        let y = bateman(&[3.0], 0.5);
        assert!((y[0] - (-1.5_f64).exp()).abs() < 1e-15);
        assert!((y[1] + (-1.5_f64).exp_m1()).abs() < 1e-15);
    }

    #[test]
    fn bateman_of_two_links_solves_the_chain() {
        let (a, b, t) = (5.0, 2.0, 0.3);
        let y = bateman(&[a, b], t);
        let middle = a / (b - a) * ((-a * t).exp() - (-b * t).exp());
        assert!((y[1] - middle).abs() < 1e-15, "{} vs {middle}", y[1]);
        assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // dY_1/dt = a Y_0 − b Y_1, by central differences
        let d = 1e-6;
        let rate = (bateman(&[a, b], t + d)[1] - bateman(&[a, b], t - d)[1]) / (2.0 * d);
        assert!((rate - (a * y[0] - b * y[1])).abs() < 1e-8, "{rate}");
    }
}
