//! A study's cases (a variant at one point of its axis), which of them a
//! process runs, running or reusing each, and the sweep assembled from them.

use super::fits::fits;
use super::spec::{Axis, Point, Tier};
use super::{CaseResult, Study, StudyError, StudyOutcome, Variant};

use crate::exact::reference::Level;
use crate::exact::Reference;
use crate::ranks::{Alone, Ranks, Reduce};
use crate::scene::Scene;
use crate::simulation::case_store;
use crate::simulation::{self, RunError, RunOutcome, Summary};
use crate::snapshot::Snapshot;
use crate::vtk::{self};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Particles and the exact solution along the profile coordinate at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub time: f64,
    /// "x" in 1D, "r" for radial profiles.
    pub coordinate: &'static str,
    /// Per particle: (coordinate, ρ, flow velocity, p).
    pub particles: Vec<[f64; 4]>,
    /// The exact solution sampled along the coordinate: (coordinate, ρ, v, p).
    pub exact: Vec<[f64; 4]>,
    /// Horizontal reference lines per panel (ρ, v, p), e.g. the CJ state; may be empty.
    pub levels: Vec<Level>,
    /// Per particle (coordinate, λ) and the exact λ along the coordinate,
    /// where the solution is of a reacting flow and the particles carry
    /// its `reacted_column`; else both empty.
    pub reacted: Vec<[f64; 2]>,
    pub reacted_exact: Vec<[f64; 2]>,
}

/// The largest ρ, |v| and p over the particles at each output time of one
/// case: how the peaks settle in time (a detonation's towards its CJ state).
#[derive(Clone, Debug, PartialEq)]
pub struct PeakHistory {
    pub particles: usize,
    /// Per output time: (t, max ρ, max |v|, max p).
    pub rows: Vec<[f64; 4]>,
}

impl PeakHistory {
    fn of(particles: usize, snapshots: &[Snapshot]) -> Self {
        let largest = |values: &mut dyn Iterator<Item = f64>| values.fold(f64::NAN, f64::max);
        let rows = snapshots
            .iter()
            .map(|s| {
                let speed = |i: usize| s.v.iter().map(|axis| axis[i] * axis[i]).sum::<f64>().sqrt();
                [
                    s.time,
                    largest(&mut s.rho.iter().copied()),
                    largest(&mut (0..s.len()).map(speed)),
                    largest(&mut s.p.iter().copied()),
                ]
            })
            .collect();
        Self { particles, rows }
    }
}

/// Output times from which a case's peaks are followed in time.
const PEAK_HISTORY_TIMES: usize = 3;

/// One case of a sweep: a variant at one point of its axis.
#[derive(Clone, Debug)]
pub struct Case<'a> {
    /// Its folder under `cases/`, unique in its study: `cubic-8000`.
    pub id: String,
    pub variant: &'a Variant,
    pub point: Point,
    /// The variant's scene at the point.
    pub scene: Scene,
    /// The processes it runs on, as an MPI job where more than one
    /// (`[processes]`).
    pub processes: usize,
}

impl Study {
    /// Every case of the sweep of `tier`, in the study file's order.
    pub fn cases(&self, tier: Tier) -> Vec<Case<'_>> {
        let mut cases = Vec::new();
        for variant in &self.variants {
            for point in self.points(variant, tier) {
                let mut scene = variant.scene_at(tier).clone();
                let id = match point {
                    Point::Particles(count) => {
                        scene.set_particle_count(count);
                        format!("{}-{count}", variant.name)
                    }
                    Point::Tolerance(tolerance) => {
                        let kinetics = scene.effects.kinetics.as_mut().expect("validated on load");
                        kinetics.tolerance = tolerance;
                        format!("{}-tol{tolerance:e}", variant.name)
                    }
                };
                let processes = match (point, self.spec.processes) {
                    (Point::Particles(count), Some(shared)) => shared.for_particles(count),
                    _ => 1,
                };
                cases.push(Case {
                    id,
                    variant,
                    point,
                    scene,
                    processes,
                });
            }
        }
        cases
    }
}

/// Which of a sweep's cases a process runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selection {
    All,
    /// The case of this id (`Case::id`).
    Case(String),
    /// The cases k with k mod `count` = `index`: this process's share when
    /// `count` processes split the sweep.
    Shard {
        index: usize,
        count: usize,
    },
}

/// How a sweep runs.
pub struct SweepOptions<'a> {
    /// How far the sweep goes.
    pub tier: Tier,
    /// Where results, cases and plots go: `reports/<study>`.
    pub out: PathBuf,
    pub threads: Option<usize>,
    /// Whether each case also writes its snapshots as VTK files (`vtk`).
    pub vtk: bool,
    /// Called while a case runs and when it is done.
    pub progress: &'a (dyn Fn(Progress) + Sync),
}

/// What a sweep reports of its cases as they run; `case` counts from 1 to
/// `cases`, the cases this process runs.
#[derive(Clone, Copy, Debug)]
pub enum Progress<'a> {
    Running {
        case: usize,
        cases: usize,
        label: &'a str,
        time: f64,
        end: f64,
        steps: u64,
    },
    /// Finished now, or `reused` from the cases' folder.
    Finished {
        case: usize,
        cases: usize,
        label: &'a str,
        summary: &'a Summary,
        reused: bool,
    },
}

/// The selected cases of the sweep, in its order.
pub fn select<'a>(
    study: &'a Study,
    tier: Tier,
    selection: &Selection,
) -> Result<Vec<Case<'a>>, StudyError> {
    let cases = study.cases(tier);
    match selection {
        Selection::All => Ok(cases),
        Selection::Shard { index, count } => Ok(cases
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % count == *index)
            .map(|(_, case)| case)
            .collect()),
        Selection::Case(id) => match cases.iter().position(|case| &case.id == id) {
            Some(k) => Ok(vec![cases[k].clone()]),
            None => Err(StudyError::UnknownCase {
                study: study.spec.name.clone(),
                id: id.clone(),
                known: cases.into_iter().map(|case| case.id).collect(),
            }),
        },
    }
}

/// Runs (or reuses) the selected cases, keeping each in the cases' folder,
/// each run shared among the processes `ranks` (the first claims, reads
/// and writes the case); `report` then assembles the sweep once every case
/// is there.
pub fn run_cases(
    study: &Study,
    options: &SweepOptions,
    selection: &Selection,
    ranks: &Arc<dyn Ranks>,
) -> Result<(), StudyError> {
    let cases = select(study, options.tier, selection)?;
    for (k, case) in cases.iter().enumerate() {
        run_or_reuse(study, case, (k + 1, cases.len()), options, ranks)?;
    }
    Ok(())
}

/// Runs (or reuses) every case of the sweep and fits what they show.
pub fn sweep(study: &Study, options: &SweepOptions) -> Result<StudyOutcome, StudyError> {
    let total = study.cases(options.tier).len();
    let alone: Arc<dyn Ranks> = Arc::new(Alone);
    assemble(study, options, |k, case| {
        run_or_reuse(study, case, (k + 1, total), options, &alone)
    })
}

/// The sweep assembled from its finished cases, running none; names the
/// cases that are not finished, if any.
pub fn report(study: &Study, options: &SweepOptions) -> Result<StudyOutcome, StudyError> {
    let folder = |case: &Case| options.out.join("cases").join(&case.id);
    let missing: Vec<String> = study
        .cases(options.tier)
        .iter()
        .filter(|case| case_store::read_summary(&folder(case), &case.scene).is_none())
        .map(|case| case.id.clone())
        .collect();
    let unfinished = |missing| StudyError::Unfinished {
        study: study.spec.name.clone(),
        file: study.file.clone(),
        missing,
    };
    if !missing.is_empty() {
        return Err(unfinished(missing));
    }
    assemble(study, options, |_, case| {
        case_store::read(&folder(case), &case.scene)
            .ok_or_else(|| unfinished(vec![case.id.clone()]))
    })
}

/// Fits the sweep from its cases, each obtained by `obtain(k, case)` in
/// the sweep's order.
fn assemble(
    study: &Study,
    options: &SweepOptions,
    mut obtain: impl FnMut(usize, &Case) -> Result<RunOutcome, StudyError>,
) -> Result<StudyOutcome, StudyError> {
    let axis = study.spec.axis();
    let first = &study.variants[0];
    // the first variant's finest case: the largest count, the tightest tolerance
    let finest = study
        .points(first, options.tier)
        .into_iter()
        .max_by(|a, b| refinement(*a).total_cmp(&refinement(*b)))
        .expect("validated non-empty");
    let mut cases = Vec::new();
    let mut largest = None;
    // each variant's last snapshot at the first variant's finest count
    let mut finest_by_variant = Vec::new();
    let mut peaks = Vec::new();
    for (k, this) in study.cases(options.tier).iter().enumerate() {
        let RunOutcome {
            summary,
            snapshots,
            gauges,
        } = obtain(k, this)?;
        if std::ptr::eq(this.variant, first) && snapshots.len() >= PEAK_HISTORY_TIMES {
            peaks.push(PeakHistory::of(summary.particles, &snapshots));
        }
        let (variant, scene, point) = (&this.variant.name, &this.scene, this.point);
        let case = CaseResult {
            variant: variant.clone(),
            kernel: scene.kernel.kind.name().to_string(),
            tolerance: match point {
                Point::Tolerance(tolerance) => Some(tolerance),
                Point::Particles(_) => None,
            },
            exact: crate::exact::describe(scene).to_string(),
            summary,
        };
        // a case that stopped before its first output time has nothing to show
        let last = snapshots.last();
        if let Some(last) =
            last.filter(|_| point == finest && study.variants.len() > 1 && axis == Axis::Particles)
        {
            let scene = this.variant.scene_at(options.tier).clone();
            finest_by_variant.push((variant.clone(), scene, last.clone()));
        }
        if largest.is_none() && point == finest {
            largest = Some((case.clone(), snapshots, gauges));
        }
        cases.push(case);
    }
    let (largest, largest_snapshots, largest_gauges) =
        largest.expect("the first variant ran its finest case");
    let largest_final = largest_snapshots.last().cloned();
    let reference_scene = study.variants[0].scene_at(options.tier);
    let profiles = match axis {
        // a reactor's state is uniform: there is no profile to show
        Axis::Tolerance => Vec::new(),
        // a study of gauges against a fit has no profile of an exact solution
        Axis::Particles if reference_scene.exact.is_none() => Vec::new(),
        Axis::Particles => {
            let reference = reference_of(reference_scene)?;
            largest_snapshots
                .iter()
                .map(|s| profile(s, reference.as_ref()))
                .collect()
        }
    };
    let variant_profiles = finest_by_variant
        .iter()
        .filter(|(_, scene, _)| scene.exact.is_some())
        .map(|(variant, scene, last)| {
            let reference = reference_of(scene)?;
            Ok((variant.clone(), profile(last, reference.as_ref())))
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    let (orders, costs, substeps) = fits(study, &cases)?;
    let mut scene_names: Vec<&str> = Vec::new();
    for v in &study.variants {
        if !scene_names.contains(&v.scene.name.as_str()) {
            scene_names.push(&v.scene.name);
        }
    }
    let outcome = StudyOutcome {
        spec: study.spec.clone(),
        scene_name: scene_names.join(", "),
        tier: options.tier,
        cases,
        orders,
        costs,
        substeps,
        largest,
        profiles,
        variant_profiles,
        units: reference_scene.units,
        largest_final,
        peaks,
        charge: reference_scene.kingery_bulmash.clone(),
        largest_gauges,
        same_model: None,
    };
    Ok(outcome)
}

/// The scene's reference, which a profile needs.
fn reference_of(scene: &Scene) -> Result<Box<dyn Reference>, StudyError> {
    simulation::reference_for(scene)
        .map_err(|reason| StudyError::Exact {
            scene: scene.name.clone(),
            reason,
        })?
        .ok_or_else(|| StudyError::NoExact {
            scene: scene.name.clone(),
        })
}

/// Larger is finer: the particle count, or the inverse tolerance.
pub(super) fn refinement(point: Point) -> f64 {
    match point {
        Point::Particles(n) => n as f64,
        Point::Tolerance(t) => 1.0 / t,
    }
}

/// A finished case is reused when it is kept in its folder for this scene
/// and code (`case_store`); otherwise it runs and is kept there. The folder
/// is claimed first, so that a process sharing it waits for the run there
/// and then reuses it. `place` is (k, n): the k-th of the n cases run here.
fn run_or_reuse(
    study: &Study,
    case: &Case,
    place: (usize, usize),
    options: &SweepOptions,
    ranks: &Arc<dyn Ranks>,
) -> Result<RunOutcome, StudyError> {
    let folder = options.out.join("cases").join(&case.id);
    let first = ranks.rank() == 0;
    let label = format!(
        "{} {} {}",
        study.spec.name,
        case.variant.name,
        case.point.label()
    );
    let (k, n) = place;
    // the first process speaks for all
    let progress = |event: Progress| {
        if first {
            (options.progress)(event)
        }
    };
    let finished = |summary: &Summary, reused| {
        progress(Progress::Finished {
            case: k,
            cases: n,
            label: &label,
            summary,
            reused,
        })
    };
    let (_claim, kept) = claim_or_reuse(&folder, &case.scene, &**ranks)?;
    if let Some(kept) = kept {
        finished(&kept.summary, true);
        return Ok(kept);
    }
    if first {
        // the case is ours to run: what a writer killed here left half-written goes
        crate::io::remove_stale_temporaries(&folder);
    }
    let end = case.scene.end_time;
    let outcome = match simulation::with_threads(options.threads, || {
        simulation::run_shared(&case.scene, Arc::clone(ranks), &mut |time, steps| {
            progress(Progress::Running {
                case: k,
                cases: n,
                label: &label,
                time,
                end,
                steps,
            })
        })
    })? {
        Ok(outcome) => outcome,
        // kept and reported as a case that stopped, never hidden
        Err(RunError::Stopped { outcome, .. }) => *outcome,
        Err(error) => return Err(error.into()),
    };
    if first {
        // the VTK files before the case store, whose summary marks the case done
        if options.vtk {
            vtk::write_series(&folder, &outcome.snapshots)?;
        }
        case_store::write(&folder, &outcome)?;
    }
    finished(&outcome.summary, false);
    Ok(outcome)
}

/// The first process's claim on the case in `folder` (held while it runs),
/// and the case kept there if it is finished already, as every process
/// reads it: the first decides, so that all of them run it or none does.
fn claim_or_reuse(
    folder: &Path,
    scene: &Scene,
    ranks: &dyn Ranks,
) -> Result<(Option<std::fs::File>, Option<RunOutcome>), StudyError> {
    const RUN: u64 = 0;
    const KEPT: u64 = 1;
    const UNCLAIMED: u64 = 2;
    let claim = (ranks.rank() == 0).then(|| case_store::claim(folder));
    let kept = match &claim {
        Some(Ok(_)) => case_store::read(folder, scene),
        _ => None,
    };
    let mut decision = [match (&claim, &kept) {
        (Some(Err(_)), _) => UNCLAIMED,
        (_, Some(_)) => KEPT,
        _ => RUN,
    }];
    ranks.combine(&mut decision, Reduce::Max);
    let claim = claim.transpose()?;
    let kept = match decision[0] {
        RUN => return Ok((claim, None)),
        KEPT => kept.or_else(|| case_store::read(folder, scene)),
        _ => None,
    };
    let unshared = || StudyError::Unshared {
        case: folder.to_path_buf(),
    };
    kept.map(|kept| (claim, Some(kept))).ok_or_else(unshared)
}

/// Particles and exact solution along the profile coordinate, inside the
/// analysis interval (of the reference as the snapshot places it).
pub fn profile(snapshot: &Snapshot, reference: &dyn Reference) -> Profile {
    const SAMPLES: usize = 500;
    let placed = reference.placed(snapshot);
    let reference = placed.as_deref().unwrap_or(reference);
    let (lower, upper) = reference.analysis(snapshot.time);
    let inside: Vec<(usize, Vec<f64>, f64)> = (0..snapshot.len())
        .filter_map(|i| {
            let x = snapshot.position(i);
            let s = reference.coordinate(&x);
            (lower..=upper).contains(&s).then_some((i, x, s))
        })
        .collect();
    let particles = inside
        .iter()
        .map(|(i, x, s)| {
            let v = reference.flow_velocity(x, &snapshot.velocity(*i));
            [*s, snapshot.rho[*i], v, snapshot.p[*i]]
        })
        .collect();
    let samples: Vec<f64> = (0..SAMPLES)
        .map(|k| lower + (upper - lower) * k as f64 / (SAMPLES - 1) as f64)
        .collect();
    let exact = samples
        .iter()
        .map(|&s| {
            let state = reference.state(s, snapshot.time);
            [s, state.rho, state.v, state.p]
        })
        .collect();
    let column = snapshot
        .extra
        .iter()
        .find(|(name, _)| Some(name.as_str()) == reference.reacted_column())
        .map(|(_, values)| values);
    let (reacted, reacted_exact) = match column {
        Some(lambda) if reference.reacted_fraction(lower, snapshot.time).is_some() => (
            inside.iter().map(|(i, _, s)| [*s, lambda[*i]]).collect(),
            samples
                .iter()
                .filter_map(|&s| Some([s, reference.reacted_fraction(s, snapshot.time)?]))
                .collect(),
        ),
        _ => (Vec::new(), Vec::new()),
    };
    Profile {
        time: snapshot.time,
        coordinate: reference.coordinate_name(),
        particles,
        exact,
        levels: reference.levels(),
        reacted,
        reacted_exact,
    }
}
