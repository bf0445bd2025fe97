//! The stiff integrator of a particle's composition at fixed ρ and e.
//!
//! An interval the rates hardly change over takes one explicit step (Euler
//! for a negligible rate, else Heun, second order, its error estimated by
//! the change of the rate across the step): a particle far ahead of a
//! front, or in the long tail of a reaction that is nearly done. Otherwise the interval is split into
//! substeps of backward Euler with one Richardson extrapolation (second
//! order; the difference of one step and two half steps estimates the
//! error), sized to keep that error below the tolerance, rejected and
//! retried smaller otherwise. Backward Euler is L-stable, so a rate whose
//! time scale is far below the substep damps instead of blowing up: the
//! substeps follow the accuracy, not the stiffness.

/// A composition's rate equations, dy/dt = f(y), at one particle's (ρ, e).
pub trait StiffSystem {
    /// The composition's components.
    type State: Clone + AsRef<[f64]> + AsMut<[f64]>;

    /// f(y) into `rate`.
    fn rate(&self, y: &[f64], rate: &mut [f64]);

    /// One backward-Euler step of size h from y, or `None` if its
    /// nonlinear solve fails (the substep is then retried smaller).
    fn implicit(&self, y: &Self::State, h: f64) -> Option<Self::State>;

    /// Brings a composition reached from `from` back where it is physical.
    fn project(&self, from: &[f64], y: &mut [f64]);

    /// Whether what is left to react is below `remainder` (as a mass fraction).
    fn finished(&self, y: &[f64], remainder: f64) -> bool;
}

/// Substeps of an integration: taken, and rejected by the error test.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Substeps {
    /// Substeps accepted.
    pub taken: u64,
    /// Substeps that failed the error test or the implicit solve, retried smaller.
    pub rejected: u64,
}

impl std::ops::Add for Substeps {
    type Output = Substeps;
    fn add(self, other: Substeps) -> Substeps {
        Substeps {
            taken: self.taken + other.taken,
            rejected: self.rejected + other.rejected,
        }
    }
}

/// The largest |a_k − b_k|.
fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0, |m: f64, (a, b)| m.max((a - b).abs()))
}

/// One explicit step of size h from y, if it is within the tolerance: Euler
/// where the rate moves y by under a thousandth of the tolerance (nothing
/// it leaves out can matter), else Heun if its error estimate
/// ½ h |f(y + h f) − f(y)| is within the tolerance.
fn explicit<S: StiffSystem>(system: &S, y: &S::State, h: f64, tolerance: f64) -> Option<S::State> {
    let (mut start, mut end) = (y.clone(), y.clone());
    system.rate(y.as_ref(), start.as_mut());
    let mut euler = y.clone();
    for (e, f) in euler.as_mut().iter_mut().zip(start.as_ref()) {
        *e += h * f;
    }
    let fastest = start.as_ref().iter().fold(0.0, |m: f64, f| m.max(f.abs()));
    if fastest * h <= 1e-3 * tolerance {
        system.project(y.as_ref(), euler.as_mut());
        return Some(euler);
    }
    system.rate(euler.as_ref(), end.as_mut());
    if 0.5 * h * largest_difference(start.as_ref(), end.as_ref()) > tolerance {
        return None;
    }
    let mut next = y.clone();
    for ((n, a), b) in next
        .as_mut()
        .iter_mut()
        .zip(start.as_ref())
        .zip(end.as_ref())
    {
        *n += 0.5 * h * (a + b);
    }
    system.project(y.as_ref(), next.as_mut());
    Some(next)
}

/// y after `duration` from y0, to `tolerance`, and the substeps it took;
/// `Err` with the substeps tried if a hundred substeps in a row fail, or
/// the substep is too short to advance the time done in f64 (the system
/// cannot be integrated from this state).
pub fn integrate<S: StiffSystem>(
    system: &S,
    y0: &S::State,
    duration: f64,
    tolerance: f64,
) -> Result<(S::State, Substeps), Substeps> {
    // what is left is below what the tolerance can see: nothing to do (the
    // burnt-out products behind a front)
    if system.finished(y0.as_ref(), 1e-3 * tolerance) {
        return Ok((y0.clone(), Substeps::default()));
    }
    if let Some(y) = explicit(system, y0, duration, tolerance) {
        let counts = Substeps {
            taken: 1,
            rejected: 0,
        };
        return Ok((y, counts));
    }
    let mut counts = Substeps::default();
    let mut failures_in_a_row = 0;
    let (mut y, mut done) = (y0.clone(), 0.0);
    // a first guess from the rate: a substep changing y by about 1e-2
    let mut rate = y0.clone();
    system.rate(y0.as_ref(), rate.as_mut());
    let fastest = rate.as_ref().iter().fold(0.0, |m: f64, r| m.max(r.abs()));
    let mut h = (1e-2 / fastest).min(duration);
    while done < duration && !system.finished(y.as_ref(), 0.0) {
        if failures_in_a_row == 100 || done + h == done {
            return Err(counts);
        }
        h = h.min(duration - done);
        let attempt = system.implicit(&y, h).and_then(|full| {
            let half = system.implicit(&y, 0.5 * h)?;
            let two_halves = system.implicit(&half, 0.5 * h)?;
            Some((full, two_halves))
        });
        let error = match attempt {
            Some((full, two_halves)) => {
                let error = largest_difference(full.as_ref(), two_halves.as_ref());
                if error <= tolerance {
                    let mut next = two_halves;
                    for (n, f) in next.as_mut().iter_mut().zip(full.as_ref()) {
                        *n = 2.0 * *n - f;
                    }
                    system.project(y.as_ref(), next.as_mut());
                    y = next;
                    done += h;
                    counts.taken += 1;
                    failures_in_a_row = 0;
                } else {
                    counts.rejected += 1;
                    failures_in_a_row += 1;
                }
                error
            }
            None => {
                counts.rejected += 1;
                failures_in_a_row += 1;
                f64::INFINITY
            }
        };
        // the error of backward Euler's difference grows as h² (an error of
        // 0 gives the largest growth)
        let factor = 0.9 * (tolerance / error).sqrt();
        h *= factor.clamp(0.2, 4.0);
    }
    Ok((y, counts))
}
