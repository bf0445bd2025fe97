//! Exact solutions as the error norms and plots see them: functions of one
//! profile coordinate, with the figures a study records beside the norms.

use super::riemann::Primitive;
use crate::snapshot::Snapshot;

/// A constant drawn across a profile panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub name: String,
    /// 0 = ρ, 1 = v, 2 = p.
    pub panel: usize,
    pub value: f64,
}

/// Σ V_i |q_i − q_exact(x_i)| / Σ V_i with V_i = m_i/ρ_i, over the particles
/// of the reference's analysis region, for q = ρ, flow velocity, p (in that
/// order). `metrics::l1_errors` names them; a reference's figures use it too.
pub fn weighted_l1(snapshot: &Snapshot, reference: &dyn Reference) -> [f64; 3] {
    let placed = reference.placed(snapshot);
    let reference = placed.as_deref().unwrap_or(reference);
    let (lower, upper) = reference.analysis(snapshot.time);
    let (mut volume, mut rho, mut v, mut p) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..snapshot.len() {
        let x = snapshot.position(i);
        let s = reference.coordinate(&x);
        if !(lower..=upper).contains(&s) {
            continue;
        }
        let exact = reference.state(s, snapshot.time);
        let weight = snapshot.m[i] / snapshot.rho[i];
        volume += weight;
        rho += weight * (snapshot.rho[i] - exact.rho).abs();
        v += weight * (reference.flow_velocity(&x, &snapshot.velocity(i)) - exact.v).abs();
        p += weight * (snapshot.p[i] - exact.p).abs();
    }
    [rho / volume, v / volume, p / volume]
}

/// An exact solution as the error norms and the profile plots see it: a
/// function of one profile coordinate (x in 1D, the radius otherwise).
pub trait Reference: Sync {
    /// The centre of a solution of the radius (a blast, an implosion); none
    /// for a profile along x.
    fn center(&self) -> Option<&[f64]> {
        None
    }
    /// "r" about a centre, else "x".
    fn coordinate_name(&self) -> &'static str {
        match self.center() {
            Some(_) => "r",
            None => "x",
        }
    }
    /// The profile coordinate of a position: its distance from the centre, or x.
    fn coordinate(&self, position: &[f64]) -> f64 {
        match self.center() {
            Some(center) => radius(position, center),
            None => position[0],
        }
    }
    /// The velocity component the solution describes: radial about the
    /// centre, or along x.
    fn flow_velocity(&self, position: &[f64], velocity: &[f64]) -> f64 {
        match self.center() {
            Some(center) => radial_velocity(position, center, velocity),
            None => velocity[0],
        }
    }
    /// ρ, flow velocity and p at coordinate `s` and time `t`.
    fn state(&self, s: f64, t: f64) -> Primitive;
    /// The coordinate interval where errors are measured at time `t`.
    fn analysis(&self, t: f64) -> (f64, f64);
    /// Named figures of merit of a run's snapshots (peaks, shock positions).
    fn figures(&self, _snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        Vec::new()
    }
    /// Constant states worth drawing across the profiles (e.g. the CJ state).
    fn levels(&self) -> Vec<Level> {
        Vec::new()
    }
    /// The reacted fraction λ at `s` and `t`, for a solution of a reacting
    /// flow whose particles carry it (in `reacted_column`).
    fn reacted_fraction(&self, _s: f64, _t: f64) -> Option<f64> {
        None
    }
    /// The particles' column that holds λ (the product species').
    fn reacted_column(&self) -> Option<&str> {
        None
    }
    /// The reference as a snapshot's particles place it, for a solution
    /// known up to where its front is (a steady detonation aligned at the
    /// front measured in them); None: the reference as it is. The norms and
    /// the profiles of the snapshot use it.
    fn placed(&self, _snapshot: &Snapshot) -> Option<Box<dyn Reference + '_>> {
        None
    }
    /// The species' mass fractions at time `t`, named as the particles'
    /// columns; none for a solution without chemistry.
    fn species(&self, _t: f64) -> Vec<(String, f64)> {
        Vec::new()
    }
}

/// Σ V_i max_k |Y_ik − Y_k,exact| / Σ V_i over the particles of the
/// analysis region, Y_k the mass fractions of the species the reference
/// gives (the largest over species, as the kinetics' tolerance bounds
/// them); `None` when it gives none, NaN when the snapshot lacks one of
/// their columns.
pub fn species_l1(snapshot: &Snapshot, reference: &dyn Reference) -> Option<f64> {
    let exact = reference.species(snapshot.time);
    if exact.is_empty() {
        return None;
    }
    let columns: Option<Vec<(&[f64], f64)>> = exact
        .iter()
        .map(|(name, y)| {
            let column = snapshot.extra.iter().find(|(column, _)| column == name);
            column.map(|(_, values)| (values.as_slice(), *y))
        })
        .collect();
    let Some(columns) = columns else {
        return Some(f64::NAN);
    };
    let (lower, upper) = reference.analysis(snapshot.time);
    let (mut volume, mut error) = (0.0, 0.0);
    for i in 0..snapshot.len() {
        let s = reference.coordinate(&snapshot.position(i));
        if !(lower..=upper).contains(&s) {
            continue;
        }
        let weight = snapshot.m[i] / snapshot.rho[i];
        let largest = columns
            .iter()
            .map(|(values, y)| (values[i] - y).abs())
            .fold(0.0, f64::max);
        volume += weight;
        error += weight * largest;
    }
    Some(error / volume)
}

/// The distance of `position` from `center`.
pub fn radius(position: &[f64], center: &[f64]) -> f64 {
    position
        .iter()
        .zip(center)
        .map(|(x, c)| (x - c).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The component of `velocity` away from `center` (0 at the centre).
pub fn radial_velocity(position: &[f64], center: &[f64], velocity: &[f64]) -> f64 {
    let r = radius(position, center);
    if r == 0.0 {
        return 0.0;
    }
    position
        .iter()
        .zip(center)
        .zip(velocity)
        .map(|((x, c), v)| (x - c) * v)
        .sum::<f64>()
        / r
}

/// The particles' density averaged in shells of the reference's (radial)
/// coordinate over [0, r_max], about one particle spacing thick (a single
/// particle is dominated by noise); empty shells give 0.
pub fn shell_means(snapshot: &Snapshot, reference: &dyn Reference, r_max: f64) -> Vec<f64> {
    let spacing =
        (r_max.powi(snapshot.dim as i32) / snapshot.len() as f64).powf(1.0 / snapshot.dim as f64);
    let bins = ((r_max / spacing).ceil() as usize).max(8);
    let mut sum = vec![0.0; bins];
    let mut count = vec![0usize; bins];
    for i in 0..snapshot.len() {
        let r = reference.coordinate(&snapshot.position(i));
        let bin = (r / r_max * bins as f64) as usize;
        if bin < bins {
            sum[bin] += snapshot.rho[i];
            count[bin] += 1;
        }
    }
    sum.iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
        .collect()
}

/// The least-squares slope of y against x (NaN with fewer than two points
/// or any y not finite).
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    if x.len() < 2 || sxx == 0.0 {
        return f64::NAN;
    }
    sxy / sxx
}
