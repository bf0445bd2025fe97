//! `[exact] kind = "finite_volume"`: no closed form, so a high-resolution
//! finite-volume solution of the same 1D flow on `cells` cells (many more
//! than the sweep's particles) is the reference, measured inside
//! [`analysis_lower`, `analysis_upper`]. The flow is one ideal gas between
//! walls or on a periodic line, its regions boxes that tile the domain;
//! [`godunov`](super::godunov) solves it at every output time. Unlike a
//! refined particle run, it shares none of the particles' errors, so the
//! norms measure convergence to the flow, not to the method's own limit.

use super::checks::{analysis_inside, fail, gamma, unsuited};
use super::godunov::{Ends, GodunovLine};
use super::reference::Reference;
use super::riemann::Primitive;
use super::sampled::{SampledLine, SampledRun};
use super::{ExactError, ExactKind, Runs};
use crate::domain::Boundary;
use crate::materials::Materials;
use crate::scene::{Region, Scene};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex};

/// The most cells a solution may ask: its cost grows as cells², and 10⁵
/// cells of Woodward–Colella's problem take minutes.
const MAX_CELLS: usize = 100_000;

/// The table of a finite-volume reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FiniteVolumeSpec {
    /// The solution's cell count.
    pub cells: usize,
    /// The lower end of the analysis window.
    pub analysis_lower: f64,
    /// The upper end of the analysis window.
    pub analysis_upper: f64,
}

/// The regions sorted along x, if they are boxes of one ideal gas with a
/// uniform state that tile [lower, upper]; else the first rule broken.
fn tiling<'a>(
    scene: &'a Scene,
    materials: &Materials,
) -> Result<(Vec<&'a Region>, f64), (String, String)> {
    let uniform = |r: &Region| {
        r.shape.is_none() && r.velocity.is_none() && r.perturbation.is_none() && r.grading.is_none()
    };
    if !scene.regions.iter().all(uniform) {
        return fail(
            "exact.kind",
            "finite_volume needs box regions of uniform state (no shape, velocity field, \
             perturbation or grading)",
        );
    }
    let mut regions: Vec<&Region> = scene.regions.iter().collect();
    regions.sort_by(|a, b| a.lower[0].total_cmp(&b.lower[0]));
    let gammas: Vec<Option<f64>> = regions.iter().map(|r| gamma(r, materials)).collect();
    let Some(Some(first)) = gammas.first() else {
        return fail("exact.kind", "finite_volume needs a region of an ideal gas");
    };
    let mut reach = scene.domain.lower[0];
    for (region, gamma) in regions.iter().zip(&gammas) {
        if *gamma != Some(*first) {
            return fail(
                "exact.kind",
                "finite_volume needs every region of one ideal gas (one γ)",
            );
        }
        if region.lower[0] != reach {
            return fail(
                "exact.kind",
                format!(
                    "finite_volume needs the regions to tile the domain: nothing starts at x = {reach}"
                ),
            );
        }
        reach = region.upper[0];
    }
    if reach != scene.domain.upper[0] {
        return fail(
            "exact.kind",
            format!("finite_volume needs the regions to tile the domain: they end at x = {reach}"),
        );
    }
    Ok((regions, *first))
}

impl ExactKind for FiniteVolumeSpec {
    fn describe(&self) -> &'static str {
        "high-resolution finite-volume solution"
    }

    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)> {
        if !scene.is_planar_line() || scene.blast.is_some() {
            return fail(
                "exact.kind",
                "finite_volume needs a planar 1D scene without a blast deposit",
            );
        }
        if !matches!(
            scene.domain.boundary[0],
            Boundary::Wall | Boundary::Periodic
        ) {
            return fail(
                "domain.boundary",
                "finite_volume needs walls or a periodic line (an open end is a free surface)",
            );
        }
        tiling(scene, materials)?;
        let count = scene.particles.count;
        if !(2 * count <= self.cells && self.cells <= MAX_CELLS) {
            return fail(
                "exact.cells",
                format!(
                    "must be at least twice the scene's {count} particles and at most \
                     {MAX_CELLS} (got {})",
                    self.cells
                ),
            );
        }
        analysis_inside(scene, self.analysis_lower, self.analysis_upper)
    }

    fn build(&self, scene: &Scene, _runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError> {
        let materials = scene.materials();
        let (regions, gamma) = tiling(scene, &materials).map_err(|(key, reason)| {
            unsuited(
                "finite-volume",
                &format!("a tiling of regions ({key}: {reason})"),
            )
        })?;
        let (lower, upper) = (scene.domain.lower[0], scene.domain.upper[0]);
        let initial: Vec<Primitive> = regions
            .iter()
            .map(|region| Primitive {
                rho: region.rho,
                v: region.v.as_ref().map_or(0.0, |v| v[0]),
                p: (gamma - 1.0) * region.rho * region.energy(&materials),
            })
            .collect();
        let flow = Flow {
            cells: self.cells,
            lower,
            upper,
            gamma,
            periodic: scene.domain.boundary[0] == Boundary::Periodic,
            faces: regions.iter().map(|r| r.upper[0]).collect(),
            initial,
            times: scene.snapshot_times(),
        };
        Ok(Box::new(SampledRun {
            lines: solved(&flow)?,
            lower: self.analysis_lower,
            upper: self.analysis_upper,
        }))
    }
}

/// What a finite-volume solution depends on (not the scene's particles):
/// the line, the gas, the regions' upper faces and states, the output times.
#[derive(Clone, Debug, PartialEq)]
struct Flow {
    cells: usize,
    lower: f64,
    upper: f64,
    gamma: f64,
    periodic: bool,
    faces: Vec<f64>,
    initial: Vec<Primitive>,
    times: Vec<f64>,
}

/// The solutions made in this process: every case of a sweep (one per
/// particle count) and its profiles ask for the same flow's.
static SOLVED: Mutex<Vec<(Flow, Arc<[SampledLine]>)>> = Mutex::new(Vec::new());

/// The flow's solution at its output times, made once per process. It is
/// made outside the lock (it runs on the thread pool, whose other tasks may
/// ask for it), so two threads may both make it; they make the same.
fn solved(flow: &Flow) -> Result<Arc<[SampledLine]>, ExactError> {
    let kept = |solved: &[(Flow, Arc<[SampledLine]>)]| {
        solved
            .iter()
            .find(|(f, _)| f == flow)
            .map(|(_, lines)| lines.clone())
    };
    if let Some(lines) = kept(&SOLVED.lock().unwrap_or_else(|e| e.into_inner())) {
        return Ok(lines);
    }
    let dx = (flow.upper - flow.lower) / flow.cells as f64;
    let initial: Vec<Primitive> = (0..flow.cells)
        .map(|i| {
            let x = flow.lower + (i as f64 + 0.5) * dx;
            let region = flow.faces.partition_point(|&face| face <= x);
            flow.initial[region.min(flow.initial.len() - 1)]
        })
        .collect();
    let ends = if flow.periodic {
        Ends::Periodic
    } else {
        Ends::Walls
    };
    let mut line = GodunovLine::new(flow.lower, flow.upper, flow.gamma, ends, &initial);
    let mut lines = Vec::new();
    for &time in &flow.times {
        line.advance_to(time)?;
        let samples = line
            .primitives()
            .into_iter()
            .enumerate()
            .map(|(i, w)| (line.center(i), w))
            .collect();
        lines.push(SampledLine::new(time, samples));
    }
    let lines: Arc<[SampledLine]> = lines.into();
    let mut solved = SOLVED.lock().unwrap_or_else(|e| e.into_inner());
    if kept(&solved).is_none() {
        solved.push((flow.clone(), lines.clone()));
    }
    Ok(lines)
}
