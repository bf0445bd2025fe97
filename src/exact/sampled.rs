//! A reference known only at sample points along x, one line of them per
//! output time (a refined run's particles, a finite-volume solution's
//! cells): linear between neighbouring samples, measured inside a window.

use super::reference::Reference;
use super::riemann::Primitive;
use std::sync::Arc;

/// One output time's samples, sorted along x.
pub struct SampledLine {
    time: f64,
    x: Vec<f64>,
    state: Vec<Primitive>,
}

impl SampledLine {
    /// The samples (x, state) at `time`, in any order.
    pub fn new(time: f64, mut samples: Vec<(f64, Primitive)>) -> Self {
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (x, state) = samples.into_iter().unzip();
        Self { time, x, state }
    }

    /// The state at x, linear between the neighbouring samples.
    fn at(&self, x: f64) -> Primitive {
        let k = self.x.partition_point(|&xk| xk < x);
        if k == 0 {
            return self.state[0];
        }
        if k == self.x.len() {
            return self.state[k - 1];
        }
        let (x0, x1) = (self.x[k - 1], self.x[k]);
        let w = (x - x0) / (x1 - x0);
        let (a, b) = (self.state[k - 1], self.state[k]);
        Primitive {
            rho: a.rho + w * (b.rho - a.rho),
            v: a.v + w * (b.v - a.v),
            p: a.p + w * (b.p - a.p),
        }
    }
}

/// Lines of samples at output times, measured inside [lower, upper].
pub struct SampledRun {
    /// One per output time (at least the end time's), shared by the runs
    /// measured against the same solution.
    pub lines: Arc<[SampledLine]>,
    /// The analysis window's lower end.
    pub lower: f64,
    /// The analysis window's upper end.
    pub upper: f64,
}

impl Reference for SampledRun {
    fn state(&self, s: f64, t: f64) -> Primitive {
        let line = self
            .lines
            .iter()
            .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
            .expect("a run has its end-time line");
        line.at(s)
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }
}
