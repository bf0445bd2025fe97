//! A finished run kept in a folder: one CSV per output time, then its
//! summary, written last so that an interrupted write is run again. A kept
//! run is reused only for the scene that made it, run by this code
//! (`CODE_HASH`). Sweeps keep their cases this way, refined references theirs.
//! Processes that share the folders (the shards of a sweep) claim a case
//! before they run it, so that no two write one case.

use super::{RunOutcome, Summary, CODE_HASH};
use crate::gauges;
use crate::io::{self, WriteError};
use crate::output::{self, SnapshotError};
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use std::path::{Path, PathBuf};

fn snapshot_path(folder: &Path, k: usize) -> PathBuf {
    folder.join(format!("snapshot-{k:02}.csv"))
}

/// The summary of the run of `scene` kept in `folder`, if this code made
/// one: the case is finished (its summary is written last).
pub fn read_summary(folder: &Path, scene: &Scene) -> Option<Summary> {
    let text = std::fs::read_to_string(folder.join("summary.json")).ok()?;
    let summary: Summary = serde_json::from_str(&text).ok()?;
    (summary.scene_hash == scene.hash() && summary.code_hash == CODE_HASH).then_some(summary)
}

/// The run of `scene` kept in `folder`, if there is one this code made. A
/// run that stopped took the snapshots of the output times before its stop.
pub fn read(folder: &Path, scene: &Scene) -> Option<RunOutcome> {
    let summary = read_summary(folder, scene)?;
    let times: Vec<f64> = scene
        .snapshot_times()
        .into_iter()
        .filter(|&t| t <= summary.time)
        .collect();
    let snapshots = times
        .iter()
        .enumerate()
        .map(|(k, &t)| output::read_snapshot_csv(&snapshot_path(folder, k), t))
        .collect::<Result<Vec<Snapshot>, _>>()
        .ok()?;
    let gauges = match scene.gauges.is_empty() {
        true => Vec::new(),
        false => {
            let text = std::fs::read(folder.join(GAUGES_FILE)).ok()?;
            gauges::records_from_csv(&text, &scene.gauges, scene.dim)?
        }
    };
    Some(RunOutcome {
        summary,
        snapshots,
        gauges,
    })
}

/// The gauges' samples beside a run's summary.
pub const GAUGES_FILE: &str = "gauges.csv";

/// Writes the gauges' samples of `outcome` (if the scene has gauges) into `folder`.
pub fn write_gauges(folder: &Path, outcome: &RunOutcome) -> Result<(), SnapshotError> {
    if outcome.gauges.is_empty() {
        return Ok(());
    }
    let text =
        gauges::records_csv(&outcome.gauges, outcome.summary.dim).map_err(SnapshotError::Encode)?;
    Ok(io::write_atomic(&folder.join(GAUGES_FILE), &text)?)
}

/// Keeps `outcome` in `folder`, each file written atomically.
pub fn write(folder: &Path, outcome: &RunOutcome) -> Result<(), SnapshotError> {
    for (k, snapshot) in outcome.snapshots.iter().enumerate() {
        output::write_snapshot_csv(&snapshot_path(folder, k), snapshot)?;
    }
    write_gauges(folder, outcome)?;
    Ok(io::write_json(
        &folder.join("summary.json"),
        &outcome.summary,
    )?)
}

/// Claims `folder` for this process: waits while another process holds it
/// (it is running the case, whose result is then reused), and holds it until
/// the returned file is dropped. The operating system releases the lock of a
/// process that dies, so an interrupted case never stays claimed.
pub fn claim(folder: &Path) -> Result<std::fs::File, WriteError> {
    std::fs::create_dir_all(folder).map_err(|cause| WriteError::Folder {
        path: folder.to_path_buf(),
        cause,
    })?;
    let path = folder.join(".lock");
    let lock_error = |cause| WriteError::Lock {
        path: path.clone(),
        cause,
    };
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(lock_error)?;
    file.lock().map_err(lock_error)?;
    Ok(file)
}
