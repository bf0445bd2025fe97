//! A finished run kept in a folder: one CSV per output time, then its
//! summary, written last so that an interrupted write is run again. A kept
//! run is reused only for the scene that made it, run by this code
//! (`CODE_HASH`). Sweeps keep their cases this way, refined references theirs.

use super::{RunOutcome, Summary, CODE_HASH};
use crate::io;
use crate::output::{self, SnapshotError};
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use std::path::{Path, PathBuf};

fn snapshot_path(folder: &Path, k: usize) -> PathBuf {
    folder.join(format!("snapshot-{k:02}.csv"))
}

/// The run of `scene` kept in `folder`, if there is one this code made. A
/// run that stopped took the snapshots of the output times before its stop.
pub fn read(folder: &Path, scene: &Scene) -> Option<RunOutcome> {
    let text = std::fs::read_to_string(folder.join("summary.json")).ok()?;
    let summary: Summary = serde_json::from_str(&text).ok()?;
    if summary.scene_hash != scene.hash() || summary.code_hash != CODE_HASH {
        return None;
    }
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
    Some(RunOutcome { summary, snapshots })
}

/// Keeps `outcome` in `folder`, each file written atomically.
pub fn write(folder: &Path, outcome: &RunOutcome) -> Result<(), SnapshotError> {
    for (k, snapshot) in outcome.snapshots.iter().enumerate() {
        output::write_snapshot_csv(&snapshot_path(folder, k), snapshot)?;
    }
    Ok(io::write_json(
        &folder.join("summary.json"),
        &outcome.summary,
    )?)
}
