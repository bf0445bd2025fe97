//! A high-resolution finite-volume solution of the 1D Euler equations of one
//! ideal gas, for flows with no closed form (Woodward–Colella's blast waves).
//!
//! The scheme is MUSCL–Hancock (van Leer 1979; Toro, *Riemann Solvers and
//! Numerical Methods for Fluid Dynamics*, 3rd ed. 2009, §14.4): the
//! primitive variables are reconstructed linearly in each cell with van
//! Leer's limiter, the face states are advanced half a step with the cell's
//! own fluxes, and the faces take the HLLC flux (Toro, Spruce & Speares
//! 1994; Toro 2009, §10.4) with Einfeldt's wave-speed bounds (Einfeldt et
//! al. 1991, positively conservative). A cell whose half-step face states
//! are not physical falls back to first order. It is second order in smooth
//! flow and conserves mass, momentum (walls aside) and energy to round-off.

use super::riemann::Primitive;
use rayon::prelude::*;

/// The Courant number of the steps (stable up to 1; 0.6 for margin at the
/// strong shocks of Woodward–Colella's problem).
pub const COURANT: f64 = 0.8;

/// The fewest cells a thread takes in a pass: a step's passes are short,
/// and smaller pieces cost more in scheduling than they save.
const CHUNK: usize = 2048;

/// The most steps an advance may take before it reports a stall.
const MAX_STEPS: usize = 50_000_000;

/// How the line's two ends behave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ends {
    /// A reflecting wall at each end.
    Walls,
    /// The line wraps around.
    Periodic,
}

/// Why the solution could not be advanced.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GodunovError {
    /// A cell's state stopped being physical (ρ or p not positive and finite).
    #[error("cell {cell} lost a physical state at t = {time:e} (ρ = {rho:e}, p = {p:e})")]
    Unphysical {
        cell: usize,
        time: f64,
        rho: f64,
        p: f64,
    },
    /// The step fell so far that the end time was not reached.
    #[error("the time step stalled at t = {time:e} after {steps} steps")]
    Stalled { time: f64, steps: usize },
}

/// An ideal gas's γ and 1/(γ − 1), which every energy takes.
#[derive(Clone, Copy, Debug)]
struct Gas {
    gamma: f64,
    inv_gm1: f64,
}

/// The conserved state of a cell: ρ, ρv, E (total energy per volume).
type Conserved = [f64; 3];

/// An ideal gas on a uniform line of cells.
#[derive(Clone, Debug)]
pub struct GodunovLine {
    lower: f64,
    dx: f64,
    gas: Gas,
    ends: Ends,
    cells: Vec<Conserved>,
    time: f64,
    /// The cells' primitive states with two ghosts at each end, kept
    /// between steps so that no step allocates.
    padded: Vec<Primitive>,
}

impl GodunovLine {
    /// The line [lower, upper] of `initial.len()` cells, each starting at its state.
    pub fn new(lower: f64, upper: f64, gamma: f64, ends: Ends, initial: &[Primitive]) -> Self {
        let dx = (upper - lower) / initial.len() as f64;
        let gas = Gas {
            gamma,
            inv_gm1: 1.0 / (gamma - 1.0),
        };
        let cells = initial.iter().map(|w| conserved(w, gas)).collect();
        Self {
            lower,
            dx,
            gas,
            ends,
            cells,
            time: 0.0,
            padded: Vec::new(),
        }
    }

    /// The centre of cell `i`.
    pub fn center(&self, i: usize) -> f64 {
        self.lower + (i as f64 + 0.5) * self.dx
    }

    /// The time the line has reached.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Every cell's ρ, v, p.
    pub fn primitives(&self) -> Vec<Primitive> {
        self.cells.iter().map(|u| primitive(u, self.gas)).collect()
    }

    /// The line's mass, momentum and total energy.
    pub fn totals(&self) -> [f64; 3] {
        let mut totals = [0.0; 3];
        for u in &self.cells {
            for k in 0..3 {
                totals[k] += u[k] * self.dx;
            }
        }
        totals
    }

    /// Advances to time `end` (steps of `COURANT`, the last cut to land
    /// on it); returns the steps taken.
    pub fn advance_to(&mut self, end: f64) -> Result<usize, GodunovError> {
        let mut steps = 0;
        while self.time < end {
            if steps == MAX_STEPS {
                return Err(GodunovError::Stalled {
                    time: self.time,
                    steps,
                });
            }
            self.pad();
            let dt = (COURANT * self.dx / self.fastest_signal()?).min(end - self.time);
            self.step(dt);
            self.time = if dt == end - self.time {
                end
            } else {
                self.time + dt
            };
            steps += 1;
        }
        Ok(steps)
    }

    /// The largest |v| + c over the (padded) cells; an error at an
    /// unphysical cell.
    fn fastest_signal(&self) -> Result<f64, GodunovError> {
        let cells = &self.padded[2..self.padded.len() - 2];
        if let Some(cell) = cells
            .par_iter()
            .with_min_len(CHUNK)
            .position_first(|w| !physical(w))
        {
            return Err(GodunovError::Unphysical {
                cell,
                time: self.time,
                rho: cells[cell].rho,
                p: cells[cell].p,
            });
        }
        let gas = self.gas;
        Ok(cells
            .par_iter()
            .with_min_len(CHUNK)
            .map(|w| w.v.abs() + (gas.gamma * w.p / w.rho).sqrt())
            .reduce(|| 0.0, f64::max))
    }

    /// Fills `padded` with the cells' primitive states and two ghost cells
    /// at each end (mirrors with v reversed at a wall, the far end's cells
    /// on a periodic line).
    fn pad(&mut self) {
        let n = self.cells.len();
        let gas = self.gas;
        self.padded.clear();
        self.padded.extend([Primitive::default(); 2]);
        self.padded.par_extend(
            self.cells
                .par_iter()
                .with_min_len(CHUNK)
                .map(|u| primitive(u, gas)),
        );
        self.padded.extend([Primitive::default(); 2]);
        // Each ghost with the cell it copies on a periodic line and the
        // one it mirrors at a wall (as far inside as the ghost is outside).
        let w = &mut self.padded;
        for (ghost, periodic, mirror) in
            [(0, n, 3), (1, n + 1, 2), (n + 2, 2, n + 1), (n + 3, 3, n)]
        {
            w[ghost] = match self.ends {
                Ends::Periodic => w[periodic],
                Ends::Walls => Primitive {
                    v: -w[mirror].v,
                    ..w[mirror]
                },
            };
        }
    }

    /// One MUSCL–Hancock step of `dt` from the padded states, in pieces
    /// of `CHUNK` cells, each computing the faces it needs (the same
    /// arithmetic for any piece, so any thread count gives the same line).
    fn step(&mut self, dt: f64) {
        let (gas, padded) = (self.gas, &self.padded);
        let (half, ratio) = (0.5 * dt / self.dx, dt / self.dx);
        self.cells
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(piece, cells)| {
                // Cell c is padded[c + 2]; a cell's faces from the three
                // padded cells around it.
                let faces = |c: usize| half_step(&padded[c + 1..c + 4], half, gas);
                let first = piece * CHUNK;
                let below = half_step(&padded[first..first + 3], half, gas).1;
                let (lower, mut upper) = faces(first);
                let mut lower_flux = hllc(&below, &lower, gas);
                for (c, u) in (first..).zip(cells.iter_mut()) {
                    let next = faces(c + 1);
                    let upper_flux = hllc(&upper, &next.0, gas);
                    for k in 0..3 {
                        u[k] -= ratio * (upper_flux[k] - lower_flux[k]);
                    }
                    (lower_flux, upper) = (upper_flux, next.1);
                }
            });
    }
}

/// The lower and upper face states of the middle of three cells after half
/// a step (`half` = dt / 2dx): linear in the cell with limited slopes, then
/// advanced by the difference of their fluxes; the cell's own state at both
/// faces where either would not be physical.
fn half_step(cell: &[Primitive], half: f64, gas: Gas) -> (Primitive, Primitive) {
    let [below, at, above] = [cell[0], cell[1], cell[2]];
    let slope = Primitive {
        rho: limited(at.rho - below.rho, above.rho - at.rho),
        v: limited(at.v - below.v, above.v - at.v),
        p: limited(at.p - below.p, above.p - at.p),
    };
    let edge = |sign: f64| Primitive {
        rho: at.rho + sign * 0.5 * slope.rho,
        v: at.v + sign * 0.5 * slope.v,
        p: at.p + sign * 0.5 * slope.p,
    };
    let (lower, upper) = (edge(-1.0), edge(1.0));
    let (fl, fu) = (flux(&lower, gas), flux(&upper, gas));
    let advance = |w: &Primitive| {
        let u = conserved(w, gas);
        primitive(&std::array::from_fn(|k| u[k] + half * (fl[k] - fu[k])), gas)
    };
    let (lower, upper) = (advance(&lower), advance(&upper));
    if physical(&lower) && physical(&upper) {
        (lower, upper)
    } else {
        (at, at)
    }
}

/// The limited slope from the two one-sided differences: van Leer's
/// harmonic mean, zero at an extremum.
fn limited(a: f64, b: f64) -> f64 {
    if a * b <= 0.0 {
        0.0
    } else {
        2.0 * a * b / (a + b)
    }
}

fn physical(w: &Primitive) -> bool {
    w.rho > 0.0 && w.p > 0.0 && w.rho.is_finite() && w.p.is_finite() && w.v.is_finite()
}

/// E, the total energy per volume.
fn total_energy(w: &Primitive, gas: Gas) -> f64 {
    w.p * gas.inv_gm1 + 0.5 * w.rho * w.v * w.v
}

fn conserved(w: &Primitive, gas: Gas) -> Conserved {
    [w.rho, w.rho * w.v, total_energy(w, gas)]
}

fn primitive(u: &Conserved, gas: Gas) -> Primitive {
    let v = u[1] / u[0];
    Primitive {
        rho: u[0],
        v,
        p: (gas.gamma - 1.0) * (u[2] - 0.5 * u[0] * v * v),
    }
}

/// The Euler flux of a state.
fn flux(w: &Primitive, gas: Gas) -> Conserved {
    let energy = total_energy(w, gas);
    [w.rho * w.v, w.rho * w.v * w.v + w.p, (energy + w.p) * w.v]
}

/// The HLLC flux between the face states `l` and `r`.
fn hllc(l: &Primitive, r: &Primitive, gas: Gas) -> Conserved {
    let (el, er) = (total_energy(l, gas), total_energy(r, gas));
    let (inv_l, inv_r) = (1.0 / l.rho, 1.0 / r.rho);
    let (cl, cr) = (
        (gas.gamma * l.p * inv_l).sqrt(),
        (gas.gamma * r.p * inv_r).sqrt(),
    );
    // Einfeldt's bounds: the outer of each side's and the Roe average's.
    let (root_l, root_r) = (l.rho.sqrt(), r.rho.sqrt());
    let weight = 1.0 / (root_l + root_r);
    let roe = |a: f64, b: f64| (root_l * a + root_r * b) * weight;
    let v_roe = roe(l.v, r.v);
    let h_roe = roe((el + l.p) * inv_l, (er + r.p) * inv_r);
    let c_roe = ((gas.gamma - 1.0) * (h_roe - 0.5 * v_roe * v_roe))
        .max(0.0)
        .sqrt();
    let s_left = (l.v - cl).min(v_roe - c_roe);
    let s_right = (r.v + cr).max(v_roe + c_roe);
    if s_left >= 0.0 {
        return flux(l, gas);
    }
    if s_right <= 0.0 {
        return flux(r, gas);
    }
    let (ml, mr) = (l.rho * (s_left - l.v), r.rho * (s_right - r.v));
    let s_star = (r.p - l.p + l.v * ml - r.v * mr) / (ml - mr);
    // The flux of the star state beside the side the face lies in.
    let (w, e, inv, s, m) = if s_star >= 0.0 {
        (l, el, inv_l, s_left, ml)
    } else {
        (r, er, inv_r, s_right, mr)
    };
    let scale = m / (s - s_star);
    let u = conserved(w, gas);
    let u_star = [
        scale,
        scale * s_star,
        scale * (e * inv + (s_star - w.v) * (s_star + w.p / m)),
    ];
    let f = flux(w, gas);
    std::array::from_fn(|k| f[k] + s * (u_star[k] - u[k]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::riemann::RiemannProblem;

    /// Sod's tube on `n` cells to t = 0.2, against the exact Riemann solution.
    fn sod_l1(n: usize) -> (f64, GodunovLine) {
        let initial: Vec<Primitive> = (0..n)
            .map(|i| match (i as f64 + 0.5) / (n as f64) < 0.5 {
                true => Primitive {
                    rho: 1.0,
                    v: 0.0,
                    p: 1.0,
                },
                false => Primitive {
                    rho: 0.125,
                    v: 0.0,
                    p: 0.1,
                },
            })
            .collect();
        let mut line = GodunovLine::new(0.0, 1.0, 1.4, Ends::Walls, &initial);
        line.advance_to(0.2).unwrap();
        let exact = RiemannProblem::new(initial[0], initial[n - 1], 1.4, 0.5).unwrap();
        let error = line
            .primitives()
            .iter()
            .enumerate()
            .map(|(i, w)| (w.rho - exact.sample(line.center(i), 0.2).rho).abs())
            .sum::<f64>()
            / n as f64;
        (error, line)
    }

    #[test]
    fn sod_converges_to_the_exact_riemann_solution() {
        let (coarse, _) = sod_l1(200);
        let (fine, line) = sod_l1(800);
        assert!(fine < 2.5e-3, "L1(ρ) {fine:e} at 800 cells");
        // Discontinuities bound the order near 1 in L1 (between 0.6 and 1).
        let order = (coarse / fine).log2() / 2.0;
        assert!((0.6..1.2).contains(&order), "order {order}");
        assert_eq!(line.time(), 0.2);
    }

    #[test]
    fn walls_conserve_mass_and_energy_to_round_off() {
        let (_, line) = sod_l1(400);
        let [mass, momentum, energy] = line.totals();
        let (mass0, energy0) = (0.5 * 1.0 + 0.5 * 0.125, (0.5 * 1.0 + 0.5 * 0.1) / 0.4);
        assert!((mass - mass0).abs() < 1e-13, "mass {mass}");
        assert!((energy - energy0).abs() < 1e-12, "energy {energy}");
        // The waves have not reached the walls: the left one pushes with
        // p = 1, the right one back with 0.1, for 0.2.
        assert!((momentum - 0.9 * 0.2).abs() < 1e-12, "momentum {momentum}");
    }

    #[test]
    fn a_periodic_uniform_flow_stays_uniform() {
        let w = Primitive {
            rho: 2.0,
            v: 0.7,
            p: 3.0,
        };
        let mut line = GodunovLine::new(0.0, 1.0, 5.0 / 3.0, Ends::Periodic, &[w; 64]);
        line.advance_to(1.0).unwrap();
        for got in line.primitives() {
            assert!((got.rho - 2.0).abs() < 1e-12 && (got.v - 0.7).abs() < 1e-12);
            assert!((got.p - 3.0).abs() < 1e-11);
        }
    }
}
