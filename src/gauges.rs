//! Pressure gauges: the pressure, density and velocity at fixed points,
//! interpolated from the particles at every step, and what a blast engineer
//! reads off each record (arrival time, peak overpressure, the positive and
//! negative phases' impulse and duration).
//!
//! A sample is the kernel-weighted, Shepard-normalised average over the
//! particles whose support covers the gauge:
//! q(x) = Σ_j V_j q_j W(|x − x_j|, h_j) / Σ_j V_j W(|x − x_j|, h_j), with
//! V_j = m_j/ρ_j and each particle's own h (the scatter form, so that a gauge
//! in a coarse region sees the particles that reach it). The normalisation
//! keeps a uniform state exact, also beside an open boundary or a wall, where
//! the sum lacks the neighbours beyond. It visits the particles that the
//! solver's neighbour list says may reach the gauge (`NeighborList::
//! reaching`, found again at each build of the list), in index order.
//! Before the first list, and in the tests, it visits every particle.
//!
//! Where the scene names a TNT charge (`[kingery_bulmash]`), each gauge's
//! peak overpressure, positive impulse, arrival time and positive duration
//! are compared with the Kingery–Bulmash free-air fits at its distance from
//! the origin (`fit_errors`).

use crate::domain::Domain;
use crate::exact::kingery_bulmash::FreeAirBlast;
use crate::exact::lagrangian::{same_model_readings, SameModelError, Zoning};
use crate::exact::reference::radius;
use crate::kernel::{Kernel, SUPPORT};
use crate::neighbor_list::NeighborList;
use crate::particles::Particles;
use crate::scene::{KingeryBulmash, Scene};
use crate::space::Vector;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One sample of a gauge.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub rho: f64,
    pub p: f64,
    /// Velocity components, one per axis.
    pub v: Vec<f64>,
}

/// A gauge's samples through a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub name: String,
    pub position: Vec<f64>,
    /// In time order; none where no particle's support reached the gauge.
    pub samples: Vec<Sample>,
}

/// The interpolated state at `position` at time `t` from the particles
/// `candidates` (in index order, every one whose support covers it among
/// them), or None where no particle's support covers it;
/// `density_and_pressure(j)` gives particle j's ρ and p at t (on
/// individual steps predicted where they are stale).
pub fn sample<const D: usize>(
    (position, t): (&Vector<D>, f64),
    particles: &Particles<D>,
    (kernel, domain): (&Kernel<D>, &Domain<D>),
    candidates: impl IntoIterator<Item = usize>,
    density_and_pressure: impl Fn(usize) -> (f64, f64),
) -> Option<Sample> {
    let (mut weight, mut rho, mut p) = (0.0, 0.0, 0.0);
    let mut v = Vector::<D>::default();
    for j in candidates {
        let r = domain.separation(position, &particles.x[j]).norm();
        // most particles are out of reach: tested before the kernel is scaled to h
        if r >= SUPPORT * particles.h[j] {
            continue;
        }
        let w = kernel.value(r, particles.h[j]);
        if w > 0.0 {
            let (rho_j, p_j) = density_and_pressure(j);
            let vw = particles.m[j] / rho_j * w;
            weight += vw;
            rho += vw * rho_j;
            p += vw * p_j;
            v += particles.v[j] * vw;
        }
    }
    (weight > 0.0).then(|| Sample {
        t,
        rho: rho / weight,
        p: p / weight,
        v: (0..D).map(|k| v[k] / weight).collect(),
    })
}

/// The fraction of its peak at which the overpressure marks the arrival:
/// SPH spreads a shock over a few smoothing lengths, and the front's middle
/// is where the rise is half done.
pub const ARRIVAL_FRACTION: f64 = 0.5;

/// The least peak overpressure, relative to the ambient pressure, that
/// counts as a shock having reached the gauge (below it: noise).
pub const REACHED_FRACTION: f64 = 1e-2;

/// How far a gauge's record got by the end of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// No shock arrived: the overpressure stayed below `REACHED_FRACTION`
    /// of the ambient pressure.
    NotReached,
    /// The shock arrived and the overpressure is still positive.
    Positive,
    /// The positive phase ended and the overpressure is still negative.
    Negative,
    /// Both phases ended: the overpressure came back to zero from below.
    Complete,
}

/// What a gauge's record says of the blast that passed it. A quantity of a
/// phase that had not ended by the end time is absent, not zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaugeSummary {
    pub name: String,
    pub position: Vec<f64>,
    /// p0: the pressure of the gauge's first sample (before the first step,
    /// where a particle covers it then).
    pub ambient_pressure: f64,
    pub phase: Phase,
    /// When p − p0 first reached `ARRIVAL_FRACTION` of its peak
    /// (interpolated between steps).
    pub arrival_time: Option<f64>,
    /// The largest p − p0, and when.
    pub peak_overpressure: Option<f64>,
    pub peak_time: Option<f64>,
    /// ∫ (p − p0)⁺ dt up to the end of the positive phase (when p − p0
    /// falls back to zero after the peak), and that end less the arrival.
    pub positive_impulse: Option<f64>,
    pub positive_duration: Option<f64>,
    /// The lowest p − p0 of the negative phase (negative), ∫ (p − p0)⁻ dt
    /// over it (negative) and its length.
    pub negative_peak: Option<f64>,
    pub negative_impulse: Option<f64>,
    pub negative_duration: Option<f64>,
}

impl GaugeSummary {
    /// The blast read off `record` (whose first sample is the ambient state).
    pub fn of(record: &Record) -> Self {
        let samples = &record.samples;
        let p0 = samples.first().map_or(f64::NAN, |s| s.p);
        let over: Vec<(f64, f64)> = samples.iter().map(|s| (s.t, s.p - p0)).collect();
        let mut summary = GaugeSummary {
            name: record.name.clone(),
            position: record.position.clone(),
            ambient_pressure: p0,
            phase: Phase::NotReached,
            arrival_time: None,
            peak_overpressure: None,
            peak_time: None,
            positive_impulse: None,
            positive_duration: None,
            negative_peak: None,
            negative_impulse: None,
            negative_duration: None,
        };
        let peak =
            over.iter()
                .enumerate()
                .fold(
                    None,
                    |best: Option<(usize, f64)>, (k, &(_, dp))| match best {
                        Some((_, top)) if top >= dp => best,
                        _ => Some((k, dp)),
                    },
                );
        let Some((k_peak, peak)) = peak.filter(|&(_, dp)| dp > REACHED_FRACTION * p0.abs()) else {
            return summary;
        };
        summary.phase = Phase::Positive;
        summary.peak_overpressure = Some(peak);
        summary.peak_time = Some(over[k_peak].0);
        let arrival = crossing(&over[..=k_peak], ARRIVAL_FRACTION * peak, Rising)
            .expect("the peak reaches its own fraction");
        summary.arrival_time = Some(arrival);
        let Some(positive_end) = crossing(&over[k_peak..], 0.0, Falling) else {
            return summary;
        };
        summary.phase = Phase::Negative;
        summary.positive_impulse = Some(integral(&over, f64::NEG_INFINITY, positive_end, 1.0));
        summary.positive_duration = Some(positive_end - arrival);
        // the samples after the positive phase, the first of them negative
        let k_negative = over.partition_point(|&(t, _)| t <= positive_end);
        let Some(negative_end) = crossing(&over[k_negative..], 0.0, Rising) else {
            return summary;
        };
        summary.phase = Phase::Complete;
        summary.negative_peak = over
            .iter()
            .filter(|&&(t, _)| t > positive_end && t < negative_end)
            .map(|&(_, dp)| dp)
            .reduce(f64::min);
        summary.negative_impulse = Some(-integral(&over, positive_end, negative_end, -1.0));
        summary.negative_duration = Some(negative_end - positive_end);
        summary
    }

    /// The gauge's peak overpressure, positive impulse, arrival time and
    /// positive duration, in the order of `FIT_FIGURES`; None where the
    /// record did not get that far.
    pub fn fit_figures(&self) -> [Option<f64>; 4] {
        [
            self.peak_overpressure,
            self.positive_impulse,
            self.arrival_time,
            self.positive_duration,
        ]
    }

    /// The gauge's distance from the origin.
    pub fn distance(&self) -> f64 {
        radius(&self.position, &[0.0; 3][..self.position.len()])
    }
}

/// The figures compared with the Kingery–Bulmash fits, as named in the
/// summary's figures (`peak_error_Z1` is the Z1 gauge's peak over the fit's,
/// less one).
pub const FIT_FIGURES: [&str; 4] = ["peak", "impulse", "arrival", "duration"];

/// The four figures of `FIT_FIGURES` from a fit.
pub fn fit_values(fit: &FreeAirBlast) -> [f64; 4] {
    [fit.overpressure, fit.impulse, fit.arrival, fit.duration]
}

/// The fits at a gauge: at its distance from the origin, where the charge is.
pub fn fit_at(
    charge: &KingeryBulmash,
    position: &[f64],
) -> Result<FreeAirBlast, crate::exact::kingery_bulmash::KingeryBulmashError> {
    let distance = radius(position, &[0.0; 3][..position.len()]);
    FreeAirBlast::new(charge.charge_mass, distance)
}

/// Every gauge of a scene that compares them lies inside the fits' ranges,
/// as (key, reason).
pub fn check_fits(scene: &Scene) -> Result<(), (String, String)> {
    let Some(charge) = &scene.kingery_bulmash else {
        return Ok(());
    };
    for (g, gauge) in scene.gauges.iter().enumerate() {
        fit_at(charge, &gauge.position).map_err(|reason| {
            (
                format!("gauges[{g}].position"),
                format!(
                    "{reason} (the gauge `{}` against the {} kg charge of `kingery_bulmash`)",
                    gauge.name, charge.charge_mass
                ),
            )
        })?;
    }
    Ok(())
}

/// `<figure>_error_<gauge>` = measured / fit − 1 for every figure of
/// `FIT_FIGURES` that a gauge's record has (one whose phase had not ended
/// by the end time has none), of every gauge inside the fits (`check_fits`
/// refuses a scene with one outside).
pub fn fit_errors(charge: &KingeryBulmash, gauges: &[GaugeSummary]) -> Vec<(String, f64)> {
    let mut errors = Vec::new();
    for gauge in gauges {
        let Ok(fit) = fit_at(charge, &gauge.position) else {
            continue;
        };
        let measured = gauge.fit_figures();
        for ((name, value), reference) in FIT_FIGURES.iter().zip(measured).zip(fit_values(&fit)) {
            if let Some(value) = value {
                errors.push((
                    format!("{name}_error_{}", gauge.name),
                    value / reference - 1.0,
                ));
            }
        }
    }
    errors
}

/// Which way a level is crossed.
#[derive(Clone, Copy)]
enum Direction {
    Rising,
    Falling,
}
use Direction::{Falling, Rising};

/// The first time the piecewise linear (t, y) crosses `level` going that
/// way (a sample on the level counts), interpolated within the interval.
fn crossing(points: &[(f64, f64)], level: f64, direction: Direction) -> Option<f64> {
    let beyond = |y: f64| match direction {
        Rising => y >= level,
        Falling => y <= level,
    };
    if let Some(&(t, y)) = points.first() {
        if beyond(y) {
            return Some(t);
        }
    }
    points.windows(2).find_map(|pair| {
        let [(t0, y0), (t1, y1)] = [pair[0], pair[1]];
        beyond(y1).then(|| t0 + (level - y0) / (y1 - y0) * (t1 - t0))
    })
}

/// ∫ max(sign·y, 0) dt over [from, to] of the piecewise linear (t, y), by
/// the trapezoidal rule on each interval clipped to the range and split
/// where y changes sign.
fn integral(points: &[(f64, f64)], from: f64, to: f64, sign: f64) -> f64 {
    let at =
        |t: f64, (t0, y0): (f64, f64), (t1, y1): (f64, f64)| y0 + (y1 - y0) * (t - t0) / (t1 - t0);
    points
        .windows(2)
        .map(|pair| {
            let (a, b) = (pair[0], pair[1]);
            let (t0, t1) = (a.0.max(from), b.0.min(to));
            if t1 <= t0 {
                return 0.0;
            }
            let (y0, y1) = (sign * at(t0, a, b), sign * at(t1, a, b));
            match (y0 >= 0.0, y1 >= 0.0) {
                (true, true) => 0.5 * (y0 + y1) * (t1 - t0),
                (false, false) => 0.0,
                // the positive part's triangle up to the zero crossing
                _ => {
                    let t_zero = t0 + y0 / (y0 - y1) * (t1 - t0);
                    let (y, dt) = if y0 > 0.0 {
                        (y0, t_zero - t0)
                    } else {
                        (y1, t1 - t_zero)
                    };
                    0.5 * y * dt
                }
            }
        })
        .sum()
}

/// Time bins of a record in `gauges.csv`: a run of more steps keeps each
/// bin's lowest- and highest-pressure samples (`thinned`), so that the file
/// stays a few MB while its peaks and troughs stay exact (the summary is
/// read off every step's sample before).
pub const CSV_BINS: usize = 20_000;

/// The indices of the items kept when `items` (in time order, with their
/// time `t` and value `y`) are thinned to `bins` equal time bins: each
/// bin's lowest and highest, in time order; all of them when there are no
/// more than two a bin.
pub fn thinned<T>(
    items: &[T],
    t: impl Fn(&T) -> f64,
    y: impl Fn(&T) -> f64,
    bins: usize,
) -> Vec<usize> {
    let (Some(first), Some(last)) = (items.first(), items.last()) else {
        return Vec::new();
    };
    let (t0, t1) = (t(first), t(last));
    if items.len() <= 2 * bins || !(t1 > t0) {
        return (0..items.len()).collect();
    }
    let bin = |item: &T| (((t(item) - t0) / (t1 - t0) * bins as f64) as usize).min(bins - 1);
    let mut kept = Vec::new();
    let mut start = 0;
    while start < items.len() {
        let this = bin(&items[start]);
        let end = start
            + items[start..]
                .iter()
                .position(|item| bin(item) != this)
                .unwrap_or(items.len() - start);
        let by_value = |a: &usize, b: &usize| y(&items[*a]).total_cmp(&y(&items[*b]));
        let low = (start..end).min_by(by_value).expect("a bin holds an item");
        let high = (start..end).max_by(by_value).expect("a bin holds an item");
        kept.push(low.min(high));
        if high != low {
            kept.push(low.max(high));
        }
        start = end;
    }
    kept
}

/// The records as CSV, one row per sample kept (`thinned` to `CSV_BINS`):
/// `gauge, t, rho, p, vx[, vy, vz]`.
pub fn records_csv(records: &[Record], dim: usize) -> Result<Vec<u8>, csv::Error> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["gauge", "t", "rho", "p"];
    header.extend(&["vx", "vy", "vz"][..dim]);
    writer.write_record(&header)?;
    for record in records {
        let kept = thinned(&record.samples, |s| s.t, |s| s.p, CSV_BINS);
        for s in kept.iter().map(|&k| &record.samples[k]) {
            let mut row = vec![record.name.clone()];
            row.extend([s.t, s.rho, s.p].iter().chain(&s.v).map(|x| x.to_string()));
            writer.write_record(&row)?;
        }
    }
    writer.into_inner().map_err(|e| e.into_error().into())
}

/// The records of a scene's gauges, filled as a run steps.
pub struct Recorder<const D: usize> {
    positions: Vec<Vector<D>>,
    records: Vec<Record>,
    /// Per gauge, the particles that may reach it, and the neighbour-list
    /// build they were found for.
    reaching: Vec<Vec<u32>>,
    reaching_build: Option<u64>,
}

impl<const D: usize> Recorder<D> {
    /// Empty records of `gauges`.
    pub fn new(gauges: &[crate::scene::Gauge]) -> Self {
        Self {
            positions: gauges
                .iter()
                .map(|g| Vector::from_slice(&g.position))
                .collect(),
            records: empty_records(gauges),
            reaching: Vec::new(),
            reaching_build: None,
        }
    }

    /// Samples every gauge at time `t` (`sample`), from the particles
    /// that `list` (the solver's, and the count of its build) says may
    /// reach it, or from all of them before there is a list.
    pub fn record(
        &mut self,
        t: f64,
        particles: &Particles<D>,
        space: (&Kernel<D>, &Domain<D>),
        list: Option<(u64, &NeighborList<D>)>,
        density_and_pressure: impl Fn(usize) -> (f64, f64),
    ) {
        let n = particles.len();
        match list {
            Some((build, list)) if self.reaching_build != Some(build) => {
                let reaching = |position| list.reaching(position, space.1);
                self.reaching = self.positions.iter().map(reaching).collect();
                self.reaching_build = Some(build);
            }
            Some(_) => {}
            None => {
                self.reaching = vec![(0..n as u32).collect(); self.positions.len()];
                self.reaching_build = None;
            }
        }
        for ((position, record), reaching) in self
            .positions
            .iter()
            .zip(&mut self.records)
            .zip(&self.reaching)
        {
            // the list's mirrors (past the n particles) are not sampled
            let candidates = reaching.iter().map(|&j| j as usize).filter(|&j| j < n);
            let sampled = sample(
                (position, t),
                particles,
                space,
                candidates,
                &density_and_pressure,
            );
            record.samples.extend(sampled);
        }
    }

    /// The records.
    pub fn records(self) -> Vec<Record> {
        self.records
    }
}

/// The records of `gauges` read back from `records_csv`'s text; None
/// where the text is not such a file of these gauges.
pub fn records_from_csv(
    text: &[u8],
    gauges: &[crate::scene::Gauge],
    dim: usize,
) -> Option<Vec<Record>> {
    let mut records = empty_records(gauges);
    let mut reader = csv::Reader::from_reader(text);
    for row in reader.records() {
        let row = row.ok()?;
        let record = records
            .iter_mut()
            .find(|r| Some(r.name.as_str()) == row.get(0))?;
        let numbers: Vec<f64> = row
            .iter()
            .skip(1)
            .map(|x| x.parse().ok())
            .collect::<Option<_>>()?;
        if numbers.len() != 3 + dim {
            return None;
        }
        record.samples.push(Sample {
            t: numbers[0],
            rho: numbers[1],
            p: numbers[2],
            v: numbers[3..].to_vec(),
        });
    }
    Some(records)
}

/// A record without samples for each of `gauges`.
fn empty_records(gauges: &[crate::scene::Gauge]) -> Vec<Record> {
    gauges
        .iter()
        .map(|g| Record {
            name: g.name.clone(),
            position: g.position.clone(),
            samples: Vec::new(),
        })
        .collect()
}

/// The same model on a Lagrangian line (`exact::lagrangian`) at the scene's
/// gauges: each gauge's figures, read off its record as the particles'
/// are, their errors against the Kingery–Bulmash fits where the scene
/// names a charge, and the line's energy error.
#[derive(Clone, Debug, PartialEq)]
pub struct SameModelFigures {
    pub zoning: Zoning,
    pub gauges: Vec<GaugeSummary>,
    /// `<figure>_error_<gauge>`, as a run's summary names them.
    pub fit_errors: BTreeMap<String, f64>,
    /// |ΔE| / E₀ of the line over the run.
    pub energy_error: f64,
}

impl SameModelFigures {
    /// Runs the scene's same model at the zoning.
    pub fn of(scene: &Scene, zoning: Zoning) -> Result<Self, SameModelError> {
        let run = same_model_readings(scene, zoning)?;
        let gauges: Vec<GaugeSummary> = scene
            .gauges
            .iter()
            .zip(&run.readings)
            .map(|(gauge, readings)| {
                GaugeSummary::of(&Record {
                    name: gauge.name.clone(),
                    position: gauge.position.clone(),
                    samples: readings
                        .iter()
                        .map(|r| Sample {
                            t: r.t,
                            rho: r.rho,
                            p: r.p,
                            v: vec![r.v],
                        })
                        .collect(),
                })
            })
            .collect();
        let fit_errors = match &scene.kingery_bulmash {
            Some(charge) => fit_errors(charge, &gauges).into_iter().collect(),
            None => BTreeMap::new(),
        };
        Ok(Self {
            zoning,
            gauges,
            fit_errors,
            energy_error: run.energy_error,
        })
    }
}

/// The gauges' blast figures, `<figure>_error_<gauge>` against the
/// Kingery–Bulmash fits where the scene compares with them, and the
/// energy error of the run that read them, as JSON.
pub fn figures_json(
    gauges: &[GaugeSummary],
    fit_errors: &BTreeMap<String, f64>,
    energy_error: f64,
) -> serde_json::Value {
    serde_json::json!({
        "gauges": gauges,
        "kingery_bulmash_errors": fit_errors,
        "energy_error": energy_error,
    })
}
