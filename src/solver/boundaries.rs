//! Boundaries as the pair passes see them: periodic axes wrap (the support
//! must stay below half the box), walls are mirror particles appended after
//! the N real ones for one evaluation, and so is a radius's centre.

use super::{Breakdown, Solver};
use crate::domain::Boundary;
use crate::effects::{Effect, Fault};
use crate::kernel::SUPPORT;
use crate::space::Vector;

impl<const D: usize, E: Effect> Solver<D, E> {
    /// Checks the periodic reach and appends the wall mirrors; returns the
    /// mirrors' sources. An open domain needs neither, nor the largest h.
    pub(super) fn prepare_boundaries(&mut self) -> Result<Vec<u32>, Breakdown> {
        let domain = self.config.domain;
        if domain.boundary.iter().all(|&b| b == Boundary::Open) && self.line.is_none() {
            return Ok(Vec::new());
        }
        let h_max = self.particles.h.iter().cloned().fold(0.0, f64::max);
        self.check_periodic_reach(h_max)?;
        Ok(self.append_mirrors(self.reach(h_max)))
    }

    /// Mirror copies of the particles within `reach` of a wall (or of a
    /// radius's centre), reflected across it (and across both walls near a
    /// corner). Returns their sources.
    fn append_mirrors(&mut self, reach: f64) -> Vec<u32> {
        let domain = self.config.domain;
        let n = self.particles.len();
        let mut sources = Vec::new();
        if !domain.boundary.contains(&Boundary::Wall) && self.line.is_none() {
            return sources;
        }
        let centre = self.line.is_some();
        // the planes axis k mirrors across: a wall's two ends, a radius's centre
        let planes = |k: usize| {
            let wall = domain.boundary[k] == Boundary::Wall;
            let lower = wall || (centre && k == 0);
            [(lower, domain.lower[k]), (wall, domain.upper[k])]
        };
        for i in 0..n {
            // Per axis: the coordinates this particle's images take (itself first).
            let mut images: Vec<(Vector<D>, Vector<D>)> =
                vec![(self.particles.x[i], self.particles.v[i])];
            for k in 0..D {
                let x = self.particles.x[i][k];
                for (_, wall) in planes(k).into_iter().filter(|(mirrors, _)| *mirrors) {
                    if (x - wall).abs() < reach {
                        for m in 0..images.len() {
                            let (mut xm, mut vm) = images[m];
                            xm[k] = 2.0 * wall - xm[k];
                            vm[k] = -vm[k];
                            images.push((xm, vm));
                        }
                    }
                }
            }
            for &(x, v) in &images[1..] {
                self.particles.push_copy(i, x, v);
                sources.push(i as u32);
            }
        }
        sources
    }

    /// Periodic minimum images are unique only while the support stays below half the box.
    fn check_periodic_reach(&self, h_max: f64) -> Result<(), Breakdown> {
        let domain = self.config.domain;
        for k in 0..D {
            if domain.is_periodic(k) && SUPPORT * h_max >= 0.5 * domain.length(k) {
                let i = (0..self.particles.len())
                    .find(|&i| self.particles.h[i] == h_max)
                    .expect("h_max is some particle's h");
                return Err(self.breakdown(
                    i,
                    Fault {
                        quantity: "h",
                        value: h_max,
                        reason: "kernel support reaches half the periodic box",
                    },
                ));
            }
        }
        Ok(())
    }

    /// The radius a particle with smoothing length h gathers candidates
    /// within: its support and the skin, but less than half a periodic box.
    pub(super) fn reach(&self, h: f64) -> f64 {
        let domain = self.config.domain;
        let half_box = (0..D)
            .filter(|&k| domain.is_periodic(k))
            .map(|k| 0.5 * domain.length(k))
            .fold(f64::INFINITY, f64::min);
        (SUPPORT * h * skin_factor::<D>()).min(half_box)
    }
}

/// Candidates reach this factor times the support: the skin adds half the
/// support's volume again, which lets the list serve several steps.
fn skin_factor<const D: usize>() -> f64 {
    1.5_f64.powf(1.0 / D as f64)
}
