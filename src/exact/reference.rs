//! Exact solutions as the error norms and plots see them: functions of one
//! profile coordinate, with the figures a study records beside the norms.

use super::cj::TaylorWave;
use super::noh::NohSolution;
use super::riemann::Primitive;
use super::riemann_eos::EosRiemannProblem;
use super::sedov::SedovSolution;
use super::znd::ZndSolution;
use crate::scene::GreshoVortex;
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
fn shell_means(snapshot: &Snapshot, reference: &dyn Reference, r_max: f64) -> Vec<f64> {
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

/// A shock tube measured inside a window.
pub struct ShockTube {
    pub problem: EosRiemannProblem,
    pub lower: f64,
    pub upper: f64,
}

impl Reference for ShockTube {
    fn state(&self, s: f64, t: f64) -> Primitive {
        self.problem.sample(s, t)
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }
}

/// A point blast against the Sedov–Taylor solution, measured for
/// r ≤ `analysis_radius` r_shock(t).
pub struct SedovBlast {
    pub solution: SedovSolution,
    pub center: Vec<f64>,
    pub analysis_radius: f64,
}

impl SedovBlast {
    /// The peak of the particles' density averaged in shells one spacing
    /// thick (a single particle's maximum is dominated by noise), and the
    /// shock radius seen in them: where that average falls, outside its
    /// peak, to halfway between the peak and the ambient density.
    fn particle_shock(&self, snapshot: &Snapshot) -> (f64, f64) {
        let r_max = self.analysis_radius * self.solution.shock_radius(snapshot.time);
        let mean = shell_means(snapshot, self, r_max);
        let bins = mean.len();
        let peak = (0..bins)
            .max_by(|&a, &b| mean[a].total_cmp(&mean[b]))
            .expect("bins");
        let half = 0.5 * (mean[peak] + self.solution.rho0());
        let width = r_max / bins as f64;
        let radius = (peak..bins - 1)
            .find(|&k| mean[k + 1] <= half)
            .map(|k| {
                // linear interpolation between the centres of bins k and k + 1
                let fraction = (mean[k] - half) / (mean[k] - mean[k + 1]);
                (k as f64 + 0.5 + fraction) * width
            })
            .unwrap_or(r_max);
        (mean[peak], radius)
    }
}

impl Reference for SedovBlast {
    fn center(&self) -> Option<&[f64]> {
        Some(&self.center)
    }

    fn state(&self, s: f64, t: f64) -> Primitive {
        let (rho, v, p) = self.solution.state(s, t);
        Primitive { rho, v, p }
    }

    fn analysis(&self, t: f64) -> (f64, f64) {
        (0.0, self.analysis_radius * self.solution.shock_radius(t))
    }

    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let last = snapshots.last().expect("the end time is always a snapshot");
        let (peak, shock) = self.particle_shock(last);
        let (rho2, _, _) = self.solution.post_shock(last.time);
        let exact = self.solution.shock_radius(last.time);
        let densest = last.rho.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        vec![
            ("peak_rho".into(), peak),
            ("peak_rho_ratio".into(), peak / rho2),
            // a single particle's, against the strong-shock limit: an overshoot is ringing
            ("max_particle_rho_ratio".into(), densest / rho2),
            ("shock_radius".into(), shock),
            ("shock_radius_exact".into(), exact),
            ("shock_radius_ratio".into(), shock / exact),
        ]
    }
}

/// Noh's implosion toward `center`, measured for `core_radius` ≤ r/r_s ≤
/// `analysis_radius` (both in shock radii r_s): inside the core the
/// particles carry the wall heating of artificial viscosity (Noh 1987,
/// §V: ρ too low, e too high at the centre), which the figures report
/// apart instead of letting it dominate the norms.
pub struct NohImplosion {
    pub solution: NohSolution,
    pub center: Vec<f64>,
    pub analysis_radius: f64,
    pub core_radius: f64,
}

impl NohImplosion {
    /// Where the shell-averaged density, coming from outside, first reaches
    /// halfway between the stagnated gas and the inflow just ahead of the
    /// shock, interpolated between the centres of shells holding particles
    /// (the outermost crossing, so the wall-heating dip at the centre does
    /// not count).
    fn particle_shock(&self, snapshot: &Snapshot) -> f64 {
        let exact = self.solution.shock_radius(snapshot.time);
        let r_max = self.analysis_radius * exact;
        let mean = shell_means(snapshot, self, r_max);
        let ahead = self
            .solution
            .state(exact * (1.0 + 1e-12), snapshot.time)
            .rho;
        let level = 0.5 * (self.solution.post_shock().rho + ahead);
        let width = r_max / mean.len() as f64;
        // (shell centre, mean) of the shells holding particles
        let shells: Vec<(f64, f64)> = (0..mean.len())
            .filter(|&k| mean[k] > 0.0)
            .map(|k| ((k as f64 + 0.5) * width, mean[k]))
            .collect();
        match shells.iter().rposition(|&(_, rho)| rho >= level) {
            Some(k) if k + 1 < shells.len() => {
                let ((r_in, a), (r_out, b)) = (shells[k], shells[k + 1]);
                r_in + (a - level) / (a - b) * (r_out - r_in)
            }
            Some(_) => r_max,
            None => f64::NAN,
        }
    }
}

impl Reference for NohImplosion {
    fn center(&self) -> Option<&[f64]> {
        Some(&self.center)
    }

    fn state(&self, s: f64, t: f64) -> Primitive {
        self.solution.state(s, t)
    }

    fn analysis(&self, t: f64) -> (f64, f64) {
        let r_s = self.solution.shock_radius(t);
        (self.core_radius * r_s, self.analysis_radius * r_s)
    }

    /// At the end time: the mean ρ and e of the particles within the core
    /// against the stagnated gas's (`center_rho_error`, `center_e_error`:
    /// mean / exact − 1, NaN for an empty core) and the shock radius seen in
    /// the particles against r_s.
    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let last = snapshots.last().expect("the end time is always a snapshot");
        let core = self.core_radius * self.solution.shock_radius(last.time);
        let (mut count, mut rho, mut e) = (0usize, 0.0, 0.0);
        for i in 0..last.len() {
            if self.coordinate(&last.position(i)) <= core {
                count += 1;
                rho += last.rho[i];
                e += last.e[i];
            }
        }
        let n = count as f64;
        let shock = self.particle_shock(last);
        let exact = self.solution.shock_radius(last.time);
        vec![
            (
                "center_rho_error".into(),
                rho / n / self.solution.post_shock().rho - 1.0,
            ),
            (
                "center_e_error".into(),
                e / n / self.solution.post_shock_energy() - 1.0,
            ),
            ("shock_radius".into(), shock),
            ("shock_radius_exact".into(), exact),
            ("shock_radius_error".into(), shock / exact - 1.0),
        ]
    }
}

/// The Gresho–Chan vortex about `center` in gas of density `rho`, measured
/// for r ≤ `analysis_radius` (absolute); the flow velocity is the
/// azimuthal component, positive counter-clockwise.
pub struct Vortex {
    pub vortex: GreshoVortex,
    pub rho: f64,
    pub center: Vec<f64>,
    pub analysis_radius: f64,
}

impl Reference for Vortex {
    fn center(&self) -> Option<&[f64]> {
        Some(&self.center)
    }

    /// The azimuthal component, counter-clockwise.
    fn flow_velocity(&self, position: &[f64], velocity: &[f64]) -> f64 {
        let r = self.coordinate(position);
        if r == 0.0 {
            return 0.0;
        }
        let (dx, dy) = (position[0] - self.center[0], position[1] - self.center[1]);
        (dx * velocity[1] - dy * velocity[0]) / r
    }

    fn state(&self, s: f64, _t: f64) -> Primitive {
        Primitive {
            rho: self.rho,
            v: self.vortex.velocity(s),
            p: self.vortex.pressure(s),
        }
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (0.0, self.analysis_radius)
    }
}

/// A planar detonation lit at `origin` running both ways through the slab
/// [lower, upper]: on each side the CJ front, the Taylor wave behind it and
/// the products at rest around the origin.
pub struct Detonation {
    pub wave: TaylorWave,
    pub origin: f64,
    pub lower: f64,
    pub upper: f64,
    /// The detonation speed is fitted to the fronts at the output times from this one on.
    pub fit_from: f64,
    /// The particles' column of the reacted fraction λ (the burn's, or the
    /// kinetics' product species), where the CJ point is measured.
    pub column: Option<String>,
}

/// Where ZND theory puts the CJ state: the end of the reaction zone, here
/// the first point behind the front where λ reaches this.
pub const CJ_POINT_LAMBDA: f64 = 0.9999;

/// One side of a two-sided detonation: the particles from the outer end
/// of the slab inward, as (distance from the origin, particle index).
fn outward(snapshot: &Snapshot, origin: f64, side: f64) -> Vec<(f64, usize)> {
    let x = &snapshot.x[0];
    let mut order: Vec<(f64, usize)> = (0..snapshot.len())
        .map(|i| ((x[i] - origin) * side, i))
        .filter(|&(d, _)| d > 0.0)
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0));
    order
}

/// The first entry, coming from the outer end, whose `value` reaches
/// `level`, interpolated linearly against its outer neighbour: its
/// position (distance from the origin) and the interpolation (outer
/// index, inner index, fraction of the way to the inner one).
fn crossing(
    order: &[(f64, usize)],
    value: impl Fn(usize) -> f64,
    level: f64,
) -> Option<(f64, usize, usize, f64)> {
    let k = order.iter().position(|&(_, i)| value(i) >= level)?;
    let (d_in, inner) = order[k];
    let Some(&(d_out, outer)) = k.checked_sub(1).and_then(|j| order.get(j)) else {
        return Some((d_in, inner, inner, 1.0));
    };
    let (a, b) = (value(outer), value(inner));
    let fraction = if b > a { (level - a) / (b - a) } else { 1.0 };
    Some((d_out + fraction * (d_in - d_out), outer, inner, fraction))
}

impl Detonation {
    /// The front's distance from the origin, averaged over the two sides:
    /// on each, the outermost point where p, coming from the unreacted
    /// explosive, reaches p_CJ/2 (which only the front crosses),
    /// interpolated between particles; NaN where no particle reaches it.
    pub fn front(&self, snapshot: &Snapshot) -> f64 {
        let level = 0.5 * self.wave.cj().p;
        let fronts: Vec<f64> = [1.0, -1.0]
            .into_iter()
            .filter_map(|side| {
                let order = outward(snapshot, self.origin, side);
                crossing(&order, |i| snapshot.p[i], level).map(|c| c.0)
            })
            .collect();
        if fronts.is_empty() {
            return f64::NAN;
        }
        fronts.iter().sum::<f64>() / fronts.len() as f64
    }

    /// ρ, outward flow speed and p at the end of the reaction zone (the
    /// first point behind the front where λ reaches [`CJ_POINT_LAMBDA`],
    /// interpolated), averaged over the two sides; None without λ.
    pub fn cj_point(&self, snapshot: &Snapshot) -> Option<[f64; 3]> {
        let column = self.column.as_deref()?;
        let lambda = &snapshot.extra.iter().find(|(name, _)| name == column)?.1;
        let mut sum = [0.0; 3];
        let mut sides = 0;
        for side in [1.0, -1.0] {
            let order = outward(snapshot, self.origin, side);
            let Some((_, outer, inner, f)) = crossing(&order, |i| lambda[i], CJ_POINT_LAMBDA)
            else {
                continue;
            };
            let at = |q: &dyn Fn(usize) -> f64| q(outer) + f * (q(inner) - q(outer));
            sum[0] += at(&|i| snapshot.rho[i]);
            sum[1] += at(&|i| snapshot.v[0][i] * side);
            sum[2] += at(&|i| snapshot.p[i]);
            sides += 1;
        }
        (sides > 0).then(|| sum.map(|q| q / sides as f64))
    }
}

impl Reference for Detonation {
    fn state(&self, s: f64, t: f64) -> Primitive {
        let (rho, u, p) = self.wave.state((s - self.origin).abs(), t);
        Primitive {
            rho,
            v: u * (s - self.origin).signum(),
            p,
        }
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// At every output time: the peaks of ρ, p and |v| relative to the CJ
    /// state, the profile L1 errors, the front's distance from the origin
    /// and, where the particles carry λ, the state at the end of the
    /// reaction zone relative to CJ (`cj_*_error`); the detonation speed D
    /// fitted to the fronts from `fit_from` on and its error against D_CJ.
    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let cj = self.wave.cj();
        let mut figures = Vec::new();
        let mut fitted = (Vec::new(), Vec::new());
        for snapshot in snapshots {
            let label = microseconds(snapshot.time);
            let front = self.front(snapshot);
            figures.push((format!("front_{label}"), front));
            if snapshot.time >= self.fit_from {
                fitted.0.push(snapshot.time);
                fitted.1.push(front);
            }
            if let Some([rho, v, p]) = self.cj_point(snapshot) {
                figures.extend([
                    (format!("cj_rho_error_{label}"), rho / cj.rho - 1.0),
                    (format!("cj_v_error_{label}"), v / cj.u - 1.0),
                    (format!("cj_p_error_{label}"), p / cj.p - 1.0),
                ]);
            }
            let peak = |values: &[f64]| values.iter().fold(0.0, |acc: f64, v| acc.max(v.abs()));
            let speed = peak(&snapshot.v[0]);
            let [l1_rho, l1_v, l1_p] = weighted_l1(snapshot, self);
            figures.extend([
                (
                    format!("peak_rho_error_{label}"),
                    peak(&snapshot.rho) / cj.rho - 1.0,
                ),
                (
                    format!("peak_p_error_{label}"),
                    peak(&snapshot.p) / cj.p - 1.0,
                ),
                (format!("peak_v_error_{label}"), speed / cj.u - 1.0),
                (format!("l1_rho_{label}"), l1_rho),
                (format!("l1_v_{label}"), l1_v),
                (format!("l1_p_{label}"), l1_p),
            ]);
        }
        let d = slope(&fitted.0, &fitted.1);
        figures.extend([
            ("detonation_speed".into(), d),
            ("detonation_speed_cj".into(), cj.detonation_speed),
            ("d_error".into(), d / cj.detonation_speed - 1.0),
        ]);
        figures
    }

    fn levels(&self) -> Vec<Level> {
        let cj = self.wave.cj();
        [(0, cj.rho), (1, cj.u), (2, cj.p)]
            .into_iter()
            .map(|(panel, value)| Level {
                name: "CJ state".into(),
                panel,
                value,
            })
            .collect()
    }
}

/// A steady ZND detonation running toward +x into gas at rest in its own
/// frame, (ρ₀, p₀) moving at `v0` (the solution's lab frame is the unshocked
/// gas's, so D is the front's speed relative to it). Where the front is
/// depends on how the detonation started, so every snapshot places the
/// exact profile at the front its particles show ([`ZndFrame`]); left
/// unplaced, the front is where one lit at `origin` at t = 0 would be.
pub struct ZndDetonation {
    pub solution: ZndSolution,
    /// The unshocked gas's velocity along x.
    pub v0: f64,
    pub origin: f64,
    /// The analysis window behind the front (its length).
    pub window: f64,
    /// The speed is fitted to the front positions at the output times from this one on.
    pub fit_from: f64,
    /// The front is where the pressure, coming from the unshocked side,
    /// first exceeds this: halfway between p₀ and p_CJ, which only the
    /// shock crosses (the exact pressure falls from p_vN to p_CJ behind it,
    /// and a smeared shock rises through p_CJ at any resolution).
    pub threshold: f64,
    /// The particles' column of λ.
    pub column: String,
    half_length: f64,
}

impl ZndDetonation {
    /// `window` in half-reaction lengths.
    pub fn new(
        solution: ZndSolution,
        v0: f64,
        origin: f64,
        window: f64,
        fit_from: f64,
        column: String,
    ) -> Self {
        let summary = solution.summary();
        let p0 = solution.problem().p0;
        Self {
            v0,
            origin,
            window: window * summary.half_reaction_length,
            fit_from,
            threshold: 0.5 * (p0 + summary.p_cj),
            column,
            half_length: summary.half_reaction_length,
            solution,
        }
    }

    /// The state and λ at distance ξ behind the shock (ξ < 0: ahead of it).
    fn behind(&self, xi: f64) -> (Primitive, f64) {
        let z = self.solution.problem();
        if xi < 0.0 {
            let state = Primitive {
                rho: z.rho0,
                v: self.v0,
                p: z.p0,
            };
            return (state, 0.0);
        }
        let s = self.solution.state_at(self.solution.lambda_at(xi));
        let state = Primitive {
            rho: s.rho,
            v: self.v0 + s.u,
            p: s.p,
        };
        (state, s.lambda)
    }

    /// Where the pressure, coming from the unshocked side (+x), first
    /// exceeds the threshold, interpolated linearly between that particle
    /// and its neighbour ahead; None if no particle exceeds it.
    pub fn front(&self, snapshot: &Snapshot) -> Option<f64> {
        let x = &snapshot.x[0];
        let mut order: Vec<usize> = (0..snapshot.len()).collect();
        order.sort_by(|&a, &b| x[b].total_cmp(&x[a]));
        let p = &snapshot.p;
        let k = order.iter().position(|&i| p[i] > self.threshold)?;
        let behind = order[k];
        let Some(&ahead) = k.checked_sub(1).and_then(|j| order.get(j)) else {
            return Some(x[behind]);
        };
        let fraction = (p[behind] - self.threshold) / (p[behind] - p[ahead]);
        Some(x[behind] + fraction * (x[ahead] - x[behind]))
    }

    /// Where a front lit at `origin` at t = 0 would be.
    fn unplaced_front(&self, t: f64) -> f64 {
        self.origin + (self.solution.speed() + self.v0) * t
    }
}

/// A ZND detonation placed at a measured front: the coordinate is the
/// distance behind it, ξ = x_front − x.
pub struct ZndFrame<'a> {
    pub wave: &'a ZndDetonation,
    pub front: f64,
}

impl Reference for ZndFrame<'_> {
    fn coordinate_name(&self) -> &'static str {
        "distance behind the front"
    }

    fn coordinate(&self, position: &[f64]) -> f64 {
        self.front - position[0]
    }

    fn state(&self, s: f64, _t: f64) -> Primitive {
        self.wave.behind(s).0
    }

    fn analysis(&self, _t: f64) -> (f64, f64) {
        (0.0, self.wave.window)
    }

    fn levels(&self) -> Vec<Level> {
        self.wave.levels()
    }

    fn reacted_fraction(&self, s: f64, _t: f64) -> Option<f64> {
        Some(self.wave.behind(s).1)
    }

    fn reacted_column(&self) -> Option<&str> {
        Some(&self.wave.column)
    }
}

impl Reference for ZndDetonation {
    fn state(&self, s: f64, t: f64) -> Primitive {
        self.behind(self.unplaced_front(t) - s).0
    }

    fn analysis(&self, t: f64) -> (f64, f64) {
        let front = self.unplaced_front(t);
        (front - self.window, front)
    }

    fn reacted_fraction(&self, s: f64, t: f64) -> Option<f64> {
        Some(self.behind(self.unplaced_front(t) - s).1)
    }

    fn reacted_column(&self) -> Option<&str> {
        Some(&self.column)
    }

    fn placed(&self, snapshot: &Snapshot) -> Option<Box<dyn Reference + '_>> {
        let front = self.front(snapshot)?;
        Some(Box::new(ZndFrame { wave: self, front }))
    }

    /// The front at every output time; the detonation speed D fitted to
    /// the fronts from `fit_from` on, relative to the unshocked gas, and its
    /// error against D_CJ; at the end time the L1 error of λ over the
    /// window, the pressure peak against p_vN, and the resolution in
    /// particles per half-reaction length of the unshocked gas.
    fn figures(&self, snapshots: &[Snapshot]) -> Vec<(String, f64)> {
        let mut figures = Vec::new();
        let mut fitted = (Vec::new(), Vec::new());
        for snapshot in snapshots {
            let front = self.front(snapshot).unwrap_or(f64::NAN);
            figures.push((format!("front_{}", time_label(snapshot.time)), front));
            if snapshot.time >= self.fit_from {
                fitted.0.push(snapshot.time);
                fitted.1.push(front);
            }
        }
        let d = slope(&fitted.0, &fitted.1) - self.v0;
        let d_cj = self.solution.d_cj();
        let summary = self.solution.summary();
        let last = snapshots.last().expect("the end time is always a snapshot");
        let (l1_lambda, peak) = match self.placed(last) {
            Some(frame) => {
                let (lower, upper) = frame.analysis(last.time);
                let reacted = last
                    .extra
                    .iter()
                    .find(|(name, _)| *name == self.column)
                    .map(|(_, values)| values);
                let (mut volume, mut error, mut peak) = (0.0, 0.0, 0.0_f64);
                for i in 0..last.len() {
                    let s = frame.coordinate(&last.position(i));
                    if !(lower..=upper).contains(&s) {
                        continue;
                    }
                    let weight = last.m[i] / last.rho[i];
                    volume += weight;
                    let exact = frame.reacted_fraction(s, last.time).unwrap_or(f64::NAN);
                    error += weight * reacted.map_or(f64::NAN, |l| (l[i] - exact).abs());
                    peak = peak.max(last.p[i]);
                }
                (error / volume, peak)
            }
            None => (f64::NAN, f64::NAN),
        };
        // the unshocked gas's particles are the ones at the upper end
        let ahead = (0..last.len())
            .max_by(|&a, &b| last.x[0][a].total_cmp(&last.x[0][b]))
            .expect("particles");
        let spacing = last.m[ahead] / self.solution.problem().rho0;
        figures.extend([
            ("detonation_speed".into(), d),
            ("detonation_speed_cj".into(), d_cj),
            ("d_error".into(), d / d_cj - 1.0),
            ("l1_lambda".into(), l1_lambda),
            ("peak_p_ratio".into(), peak / summary.p_vn),
            (
                "particles_per_half_length".into(),
                self.half_length / spacing,
            ),
        ]);
        figures
    }

    /// The von Neumann and CJ states, in the lab frame.
    fn levels(&self) -> Vec<Level> {
        let s = self.solution.summary();
        let mut levels = Vec::new();
        for (name, rho, u, p) in [
            ("von Neumann state", s.rho_vn, s.u_vn, s.p_vn),
            ("CJ state", s.rho_cj, s.u_cj, s.p_cj),
        ] {
            for (panel, value) in [(0, rho), (1, self.v0 + u), (2, p)] {
                levels.push(Level {
                    name: name.into(),
                    panel,
                    value,
                });
            }
        }
        levels
    }
}

/// The least-squares slope of y against x (NaN with fewer than two points
/// or any y not finite).
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    if x.len() < 2 || sxx == 0.0 {
        return f64::NAN;
    }
    sxy / sxx
}

/// A time as a label, e.g. `t04` (whole times) or `t2p5`.
fn time_label(t: f64) -> String {
    if (t - t.round()).abs() < 1e-9 * t.abs().max(1.0) {
        format!("t{:02}", t.round() as i64)
    } else {
        format!("t{t}").replace('.', "p")
    }
}

/// A time as a label in whole microseconds, e.g. `t10us`.
fn microseconds(t: f64) -> String {
    format!("t{:02}us", (t * 1e6).round() as i64)
}
