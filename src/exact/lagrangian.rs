//! A Lagrangian finite-difference solution of a 1D flow of any materials
//! (planar, cylindrical or spherical), the same model as a particle run but
//! none of its numerics: what the model itself gives at a gauge.
//!
//! The scheme is von Neumann & Richtmyer's staggered mesh (J. Appl. Phys.
//! 21, 232, 1950): velocities at the nodes, density, energy and pressure in
//! the zones between them, each zone's mass fixed. The artificial viscosity
//! is quadratic and linear in the zone's compression (Wilkins, J. Comput.
//! Phys. 36, 281, 1980). Each zone's energy changes by the work its forces
//! do on its nodes (the compatible update of Caramana et al. 1998, in their
//! predictor–corrector), so the total energy is kept to round-off (tested).
//! In spherical and cylindrical symmetry a zone's volume is the shell's
//! (r^k / k per unit solid angle, k = 3 or 2) and the pressure pushes a
//! node through its area r^(k−1). Both ends are walls (the centre is one).
//! A gauge reads the pressure and density of the zone that holds its
//! radius, kept where they moved (`PRESSURE_STEP`).

use crate::domain::Boundary;
use crate::materials::{EosOutput, Jwl, MaterialState, Materials};
use crate::scene::{Region, Scene};
use serde::{Deserialize, Serialize};

/// The quadratic viscosity coefficient C_Q of q = ρ (C_Q Δu)² + …: about
/// three zones across a shock.
const QUADRATIC: f64 = 1.5;
/// The linear viscosity coefficient, which damps the ringing behind a shock.
const LINEAR: f64 = 0.1;
/// The Courant number of the steps.
const COURANT: f64 = 0.4;
/// The most a step may grow over the one before it.
const GROWTH: f64 = 1.2;
/// The most steps a run may take before it reports a stall.
const MAX_STEPS: usize = 20_000_000;
/// A gauge keeps a step's reading where its pressure moved by more than
/// this fraction since the last one kept, or where end / `MAX_READINGS`
/// passed since: every step of a shock's rise, few of the millions of steps
/// elsewhere, which would fill the memory.
const PRESSURE_STEP: f64 = 1e-3;
const MAX_READINGS: f64 = 100_000.0;

/// How a zone's pressure and sound speed follow from (ρ, e).
#[derive(Clone, Debug)]
pub enum ZoneEos {
    /// A material of the scene (one that reads nothing beyond ρ and e).
    Material(usize),
    /// An explosive's JWL products, detonated at once at constant volume.
    Detonated(Jwl),
}

/// One zone's starting state.
#[derive(Clone, Debug)]
pub struct ZoneStart {
    /// The zone's outer radius (the first zone's inner one is the line's lower end).
    pub outer: f64,
    pub eos: ZoneEos,
    pub rho: f64,
    pub e: f64,
}

/// What a gauge reads at a time: the state of the zone that holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    pub t: f64,
    pub rho: f64,
    pub p: f64,
    pub v: f64,
}

/// Why the line could not be advanced.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LagrangianError {
    /// A zone turned inside out or lost a physical state.
    #[error("zone {zone} lost a physical state at t = {time:e} (ρ = {rho:e}, p = {p:e})")]
    Unphysical {
        zone: usize,
        time: f64,
        rho: f64,
        p: f64,
    },
    /// The step fell so far that the end time was not reached.
    #[error("the time step stalled at t = {time:e} after {steps} steps")]
    Stalled { time: f64, steps: usize },
}

/// A line of zones between two walls.
pub struct LagrangianLine<'a> {
    materials: &'a Materials,
    /// Volumes go as r^k / k (k = 1, 2, 3), areas as r^(k−1).
    k: i32,
    eos: Vec<ZoneEos>,
    /// Node radii and velocities.
    r: Vec<f64>,
    u: Vec<f64>,
    /// Node masses (half of each zone beside).
    node_mass: Vec<f64>,
    /// Zone masses and states.
    m: Vec<f64>,
    rho: Vec<f64>,
    e: Vec<f64>,
    p: Vec<f64>,
    c: Vec<f64>,
    time: f64,
    dt: f64,
}

/// The line's nodes and zones' energies after an advance (`advanced`).
struct Advanced {
    u: Vec<f64>,
    r: Vec<f64>,
    e: Vec<f64>,
}

/// The volume per unit solid angle of the shell from `inner` to `outer`, r^k / k.
fn shell_volume(k: i32, inner: f64, outer: f64) -> f64 {
    (power(outer, k) - power(inner, k)) / k as f64
}

/// r^n for the n ≤ 3 of the geometries, multiplied out (`powi` with a
/// run-time n is a library call, a tenth of a free-air run).
fn power(r: f64, n: i32) -> f64 {
    match n {
        0 => 1.0,
        1 => r,
        2 => r * r,
        _ => r * r * r,
    }
}

impl<'a> LagrangianLine<'a> {
    /// The line from `lower` through `zones` at rest, with volumes as r^k/k.
    pub fn new(materials: &'a Materials, k: usize, lower: f64, zones: &[ZoneStart]) -> Self {
        let k = k as i32;
        let mut r = vec![lower];
        r.extend(zones.iter().map(|z| z.outer));
        let m: Vec<f64> = zones
            .iter()
            .zip(r.windows(2))
            .map(|(z, w)| z.rho * shell_volume(k, w[0], w[1]))
            .collect();
        let mut node_mass = vec![0.0; r.len()];
        for (i, mass) in m.iter().enumerate() {
            node_mass[i] += 0.5 * mass;
            node_mass[i + 1] += 0.5 * mass;
        }
        let mut line = Self {
            materials,
            k,
            eos: zones.iter().map(|z| z.eos.clone()).collect(),
            u: vec![0.0; r.len()],
            r,
            node_mass,
            m,
            rho: zones.iter().map(|z| z.rho).collect(),
            e: zones.iter().map(|z| z.e).collect(),
            p: vec![0.0; zones.len()],
            c: vec![0.0; zones.len()],
            time: 0.0,
            dt: 0.0,
        };
        for i in 0..zones.len() {
            let out = line.state(i, line.rho[i], line.e[i]);
            (line.p[i], line.c[i]) = (out.p, out.c);
        }
        line
    }

    fn state(&self, zone: usize, rho: f64, e: f64) -> EosOutput {
        let state = MaterialState::new(rho, e);
        match &self.eos[zone] {
            ZoneEos::Material(id) => self.materials.evaluate(*id, &state),
            ZoneEos::Detonated(jwl) => jwl.evaluate(&state),
        }
    }

    /// The total energy: internal and kinetic.
    pub fn energy(&self) -> f64 {
        let internal: f64 = self.m.iter().zip(&self.e).map(|(m, e)| m * e).sum();
        let kinetic: f64 = self
            .node_mass
            .iter()
            .zip(&self.u)
            .map(|(m, u)| 0.5 * m * u * u)
            .sum();
        internal + kinetic
    }

    /// The zones' centres and (ρ, v, p).
    pub fn profile(&self) -> Vec<(f64, [f64; 3])> {
        (0..self.m.len())
            .map(|i| {
                let centre = 0.5 * (self.r[i] + self.r[i + 1]);
                let v = 0.5 * (self.u[i] + self.u[i + 1]);
                (centre, [self.rho[i], v, self.p[i]])
            })
            .collect()
    }

    /// The next step: `COURANT` of the shortest crossing of a zone by
    /// sound and by the viscosity's signal, growing at most by `GROWTH`.
    fn next_step(&self) -> f64 {
        let shortest = (0..self.m.len())
            .map(|i| {
                let width = self.r[i + 1] - self.r[i];
                let squeeze = (self.u[i] - self.u[i + 1]).max(0.0);
                width / (self.c[i] + 2.0 * QUADRATIC * QUADRATIC * squeeze)
            })
            .fold(f64::INFINITY, f64::min);
        let dt = COURANT * shortest;
        if self.dt > 0.0 {
            dt.min(GROWTH * self.dt)
        } else {
            dt
        }
    }

    /// The viscous pressure of zone i at density `rho` as its nodes move at `u`.
    fn viscous_pressure(&self, i: usize, rho: f64, u: &[f64]) -> f64 {
        let squeeze = (u[i] - u[i + 1]).max(0.0);
        rho * squeeze * (QUADRATIC * QUADRATIC * squeeze + LINEAR * self.c[i])
    }

    /// The nodes' velocities and radii and the zones' energies after `dt`
    /// from the step's start under the zones' pressures `pressure`, pushing
    /// through the areas at radii `at` (both walls at rest): each zone's
    /// energy changes by exactly the work its forces do on its two nodes at
    /// their mean velocity, so the internal energy gains what the kinetic
    /// loses, to round-off.
    fn advanced(&self, pressure: &[f64], at: &[f64], dt: f64) -> Advanced {
        let area = |j: usize| power(at[j], self.k - 1);
        let mut u = self.u.clone();
        for j in 1..self.m.len() {
            u[j] -= dt * area(j) * (pressure[j] - pressure[j - 1]) / self.node_mass[j];
        }
        let mean: Vec<f64> = self.u.iter().zip(&u).map(|(a, b)| 0.5 * (a + b)).collect();
        let r = self.r.iter().zip(&mean).map(|(r, u)| r + dt * u).collect();
        let e = (0..self.m.len())
            .map(|i| {
                let work = pressure[i] * (area(i + 1) * mean[i + 1] - area(i) * mean[i]);
                self.e[i] - dt * work / self.m[i]
            })
            .collect();
        Advanced { u, r, e }
    }

    /// One step of `dt`: the compatible energy update of Caramana, Burton,
    /// Shashkov & Whalen (J. Comput. Phys. 146, 227, 1998) in their
    /// predictor–corrector. The pressures and viscous pressures at the
    /// step's start advance the line by half a step; the pressures there
    /// (the viscosity from the half step's velocities) advance it by the
    /// whole step from its start.
    fn step(&mut self, dt: f64) -> Result<(), LagrangianError> {
        let zones = self.m.len();
        let start: Vec<f64> = (0..zones)
            .map(|i| self.p[i] + self.viscous_pressure(i, self.rho[i], &self.u))
            .collect();
        let half = self.advanced(&start, &self.r, 0.5 * dt);
        let mut middle = Vec::with_capacity(zones);
        for i in 0..zones {
            let rho = self.m[i] / shell_volume(self.k, half.r[i], half.r[i + 1]);
            let p = self.physical(i, rho, half.e[i])?.p;
            middle.push(p + self.viscous_pressure(i, rho, &half.u));
        }
        let end = self.advanced(&middle, &half.r, dt);
        for i in 0..zones {
            let rho = self.m[i] / shell_volume(self.k, end.r[i], end.r[i + 1]);
            let out = self.physical(i, rho, end.e[i])?;
            (self.rho[i], self.p[i], self.c[i]) = (rho, out.p, out.c);
        }
        (self.u, self.r, self.e) = (end.u, end.r, end.e);
        self.dt = dt;
        self.time += dt;
        Ok(())
    }

    /// Zone i's EOS at (ρ, e), or why that state is not physical (a zone
    /// turned inside out, or a state the EOS gives no finite p and c).
    fn physical(&self, i: usize, rho: f64, e: f64) -> Result<EosOutput, LagrangianError> {
        let out = self.state(i, rho, e);
        if rho > 0.0 && rho.is_finite() && out.p.is_finite() && out.c.is_finite() && e.is_finite() {
            Ok(out)
        } else {
            Err(LagrangianError::Unphysical {
                zone: i,
                time: self.time,
                rho,
                p: out.p,
            })
        }
    }

    /// The zone that holds radius `radius`.
    fn zone_at(&self, radius: f64) -> usize {
        self.r
            .partition_point(|&r| r <= radius)
            .clamp(1, self.m.len())
            - 1
    }

    /// What a gauge at `radius` reads now.
    fn reading(&self, radius: f64) -> Reading {
        let i = self.zone_at(radius);
        Reading {
            t: self.time,
            rho: self.rho[i],
            p: self.p[i],
            v: 0.5 * (self.u[i] + self.u[i + 1]),
        }
    }

    /// Runs to `end`; what a gauge at each of `radii` read at the start,
    /// then after the steps `PRESSURE_STEP` keeps, and at the end.
    pub fn run(&mut self, end: f64, radii: &[f64]) -> Result<Vec<Vec<Reading>>, LagrangianError> {
        let mut readings: Vec<Vec<Reading>> =
            radii.iter().map(|&r| vec![self.reading(r)]).collect();
        let mut steps = 0;
        while self.time < end {
            if steps == MAX_STEPS {
                return Err(LagrangianError::Stalled {
                    time: self.time,
                    steps,
                });
            }
            let dt = self.next_step().min(end - self.time);
            self.step(dt)?;
            steps += 1;
            for (gauge, &radius) in readings.iter_mut().zip(radii) {
                let reading = self.reading(radius);
                let last = gauge.last().expect("the start's reading");
                if (reading.p - last.p).abs() > PRESSURE_STEP * last.p.abs()
                    || reading.t >= last.t + end / MAX_READINGS
                    || reading.t >= end
                {
                    gauge.push(reading);
                }
            }
        }
        Ok(readings)
    }
}

/// How a scene's line is cut into zones: `charge_zones` equal zones across
/// its innermost region, then each zone `grading` times wider than the one
/// inside it (a region's last zone stretched or merged to end on its upper
/// face). A study's `same_model` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Zoning {
    pub charge_zones: usize,
    pub grading: f64,
}

/// The widest growth from zone to zone (as a graded particle region's).
pub const MAX_GRADING: f64 = 1.05;
/// The most zones a line may hold.
const MAX_ZONES: usize = 200_000;

/// Why a scene has no same-model solution.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SameModelError {
    /// The scene is not one the Lagrangian line solves.
    #[error("{0}")]
    Unsuited(String),
    /// The zoning's `key` (`charge_zones` or `grading`) is out of range.
    #[error("the zoning's {key} {reason}")]
    Zoning { key: &'static str, reason: String },
    /// The line could not be advanced.
    #[error(transparent)]
    Run(#[from] LagrangianError),
}

/// What the same model on a Lagrangian line read: each of the scene's
/// gauges' readings (in its order), and the line's change of total energy
/// over the run relative to its start, |ΔE| / E₀.
#[derive(Clone, Debug, PartialEq)]
pub struct SameModelRun {
    pub readings: Vec<Vec<Reading>>,
    pub energy_error: f64,
}

/// The scene's gauges as the same model on a Lagrangian line reads them,
/// from the scene's regions at rest with each explosive detonated at once
/// at constant volume (its products at the region's ρ and e): a 1D scene
/// whose outer end is a wall, its regions boxes of one material each.
pub fn same_model_readings(scene: &Scene, zoning: Zoning) -> Result<SameModelRun, SameModelError> {
    let (materials, lower, zones) = line_zones(scene, zoning)?;
    let mut line = LagrangianLine::new(&materials, scene.geometry.exponent(), lower, &zones);
    let radii: Vec<f64> = scene.gauges.iter().map(|g| g.position[0]).collect();
    let energy = line.energy();
    let readings = line.run(scene.end_time, &radii)?;
    Ok(SameModelRun {
        readings,
        energy_error: ((line.energy() - energy) / energy).abs(),
    })
}

/// Whether the scene has a same-model solution at the zoning (what
/// `same_model_readings` refuses, found without running the line).
pub fn check_same_model(scene: &Scene, zoning: Zoning) -> Result<(), SameModelError> {
    line_zones(scene, zoning).map(|_| ())
}

/// The scene's materials, the line's lower end and its zones at the zoning.
fn line_zones(
    scene: &Scene,
    zoning: Zoning,
) -> Result<(Materials, f64, Vec<ZoneStart>), SameModelError> {
    let unsuited = |why: &str| Err(SameModelError::Unsuited(why.to_string()));
    if scene.dim != 1 || scene.domain.boundary[0] != Boundary::Wall {
        return unsuited("the Lagrangian line needs a 1D scene between walls");
    }
    if zoning.charge_zones < 4 {
        return Err(SameModelError::Zoning {
            key: "charge_zones",
            reason: format!("must be at least 4 (got {})", zoning.charge_zones),
        });
    }
    if !(1.0..=MAX_GRADING).contains(&zoning.grading) {
        return Err(SameModelError::Zoning {
            key: "grading",
            reason: format!("must lie in [1, {MAX_GRADING}] (got {})", zoning.grading),
        });
    }
    let materials = scene.materials();
    let mut regions: Vec<&Region> = scene.regions.iter().collect();
    if regions
        .iter()
        .any(|r| r.lower.is_empty() || r.velocity.is_some() || r.v.is_some())
    {
        return unsuited("the Lagrangian line needs box regions at rest");
    }
    regions.sort_by(|a, b| a.lower[0].total_cmp(&b.lower[0]));
    let mut zones: Vec<ZoneStart> = Vec::new();
    let mut width = (regions[0].upper[0] - regions[0].lower[0]) / zoning.charge_zones as f64;
    for region in &regions {
        let Some(id) = region.material_id(&materials) else {
            return unsuited("every region needs a material");
        };
        let (rho, e) = (region.rho, region.energy(&materials));
        let eos = match materials.explosive(id) {
            Ok(explosive) => ZoneEos::Detonated(explosive.products),
            Err(_) if materials.reads(id).is_empty() => ZoneEos::Material(id),
            Err(_) => return unsuited("a material that reads more than ρ and e"),
        };
        let (lower, upper) = (region.lower[0], region.upper[0]);
        let mut inner = lower;
        while inner < upper {
            if zones.len() == MAX_ZONES {
                return Err(SameModelError::Zoning {
                    key: "charge_zones",
                    reason: format!(
                        "with this grading needs more than {MAX_ZONES} zones to reach {upper}"
                    ),
                });
            }
            // A sliver left at the face joins this zone.
            let outer = if upper - (inner + width) < 0.5 * width {
                upper
            } else {
                inner + width
            };
            zones.push(ZoneStart {
                outer,
                eos: eos.clone(),
                rho,
                e,
            });
            inner = outer;
            width *= zoning.grading;
        }
    }
    let lower = regions[0].lower[0];
    Ok((materials, lower, zones))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::riemann::{Primitive, RiemannProblem};
    use crate::materials::{MaterialSpec, Materials};

    fn gas(gamma: f64) -> Materials {
        let spec: MaterialSpec = toml::from_str(&format!(
            "name = \"gas\"\neos = {{ kind = \"ideal_gas\", gamma = {gamma} }}"
        ))
        .unwrap();
        Materials::new(&[spec]).unwrap()
    }

    /// Sod's tube on `n` planar zones to t = 0.2: L1(ρ) against the exact
    /// solution, and the relative energy change.
    fn sod(n: usize) -> (f64, f64) {
        let materials = gas(1.4);
        let zones: Vec<ZoneStart> = (0..n)
            .map(|i| {
                let outer = (i + 1) as f64 / n as f64;
                let (rho, p) = if outer <= 0.5 {
                    (1.0, 1.0)
                } else {
                    (0.125, 0.1)
                };
                ZoneStart {
                    outer,
                    eos: ZoneEos::Material(0),
                    rho,
                    e: p / (0.4 * rho),
                }
            })
            .collect();
        let mut line = LagrangianLine::new(&materials, 1, 0.0, &zones);
        let energy = line.energy();
        line.run(0.2, &[]).unwrap();
        let state = |rho, p| Primitive { rho, v: 0.0, p };
        let exact = RiemannProblem::new(state(1.0, 1.0), state(0.125, 0.1), 1.4, 0.5).unwrap();
        let profile = line.profile();
        let error = profile
            .iter()
            .zip(line.r.windows(2))
            .map(|((x, [rho, ..]), w)| (rho - exact.sample(*x, 0.2).rho).abs() * (w[1] - w[0]))
            .sum::<f64>();
        (error, (line.energy() - energy) / energy)
    }

    #[test]
    fn sod_converges_to_the_exact_riemann_solution() {
        let (coarse, _) = sod(200);
        let (fine, energy) = sod(800);
        assert!(fine < 4e-3, "L1(ρ) {fine:e} at 800 zones");
        assert!(coarse / fine > 2.0, "L1(ρ) {coarse:e} → {fine:e}");
        assert!(energy.abs() < 1e-12, "energy change {energy:e}");
    }

    /// A spherical and a cylindrical blast: hot gas in the inner tenth of
    /// cold gas.
    #[test]
    fn a_curved_blast_keeps_its_energy() {
        let materials = gas(1.4);
        let zones: Vec<ZoneStart> = (0..400)
            .map(|i| {
                let outer = (i + 1) as f64 / 400.0;
                let p = if outer <= 0.1 { 100.0 } else { 0.1 };
                ZoneStart {
                    outer,
                    eos: ZoneEos::Material(0),
                    rho: 1.0,
                    e: p / 0.4,
                }
            })
            .collect();
        for k in [2, 3] {
            let mut line = LagrangianLine::new(&materials, k, 0.0, &zones);
            let energy = line.energy();
            let readings = line.run(0.2, &[0.5]).unwrap();
            let drift = (line.energy() - energy) / energy;
            // compatible: the energy is kept to round-off
            assert!(drift.abs() < 1e-12, "k = {k}: energy change {drift:e}");
            // The shock has passed r = 0.5: the gauge saw its pressure rise.
            let peak = readings[0].iter().map(|s| s.p).fold(0.0, f64::max);
            assert!(peak > 1.0, "k = {k}: peak {peak} at r = 0.5");
        }
    }
}
