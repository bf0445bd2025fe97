//! Steps shortened where a step changes the total energy by more than the
//! scene allows. A scheme that conserves energy in continuous time changes
//! it in a step only by the error of the time integration, so that change
//! is a measure of the step's accuracy that costs one sum over the particles.
//! The steps after one that made too much error are shortened by a factor
//! (never lengthened beyond the stability criteria), which grows back while
//! the steps keep within the tolerance. It matters at a blast's start: the
//! first steps of a point deposit make most of a run's energy error.

/// The factor applied to the stable step, and the energy it is measured by.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyControl {
    tolerance: f64,
    /// E(0), the scale of the relative change.
    scale: f64,
    /// The total energy after the latest step.
    energy: f64,
    factor: f64,
}

/// The factor changes by at most these between steps.
const SHRINK_LIMIT: f64 = 0.2;
const GROWTH_LIMIT: f64 = 1.25;

impl EnergyControl {
    pub fn new(tolerance: f64, energy: f64) -> Self {
        Self {
            tolerance,
            scale: energy.abs(),
            energy,
            factor: 1.0,
        }
    }

    /// The factor for the next step, given the total energy after this one.
    /// The leapfrog's energy error in a step grows as dt², hence the square
    /// root; 0.9 keeps the next step inside the tolerance.
    pub fn after_step(&mut self, energy: f64) -> f64 {
        let change = (energy - self.energy).abs() / self.scale;
        self.energy = energy;
        let wanted = if change > 0.0 {
            0.9 * (self.tolerance / change).sqrt()
        } else {
            GROWTH_LIMIT
        };
        self.factor = (self.factor * wanted.clamp(SHRINK_LIMIT, GROWTH_LIMIT)).min(1.0);
        self.factor
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_over_the_tolerance_shortens_the_next_and_the_factor_grows_back() {
        let mut control = EnergyControl::new(1e-6, 1.0);
        // a change of 1e-4: 100 times the tolerance, dt² wants 0.09, held to 0.2
        assert_eq!(control.after_step(1.0 + 1e-4), SHRINK_LIMIT);
        // a change of 4e-6: 0.9 / 2 = 0.45 more
        let factor = control.after_step(1.0 + 1e-4 + 4e-6);
        assert!((factor - 0.2 * 0.45).abs() < 1e-9, "{factor}");
        // within the tolerance the factor grows by at most 1.25 a step, to 1
        let mut energy = 1.0 + 1e-4 + 4e-6;
        let mut factors = Vec::new();
        for _ in 0..12 {
            energy += 1e-9;
            factors.push(control.after_step(energy));
        }
        assert!(factors
            .windows(2)
            .all(|w| w[1] >= w[0] && w[1] <= 1.25 * w[0] * (1.0 + 1e-12)));
        assert_eq!(*factors.last().unwrap(), 1.0);
    }
}
