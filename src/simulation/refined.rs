//! The runs a reference asks for (the refined run of `exact::refined`):
//! made by the code the first time a scene asks for it and kept under
//! `reports/references/` (by its scene hash, reused only while the code
//! that ran it is the same), so a sweep pays for it once.

use super::case_store;
use crate::exact::Runs;
use crate::scene::Scene;
use crate::snapshot::Snapshot;
use std::path::Path;

/// Where refined runs are kept, relative to the working directory (as
/// `reports/runs/` is).
pub const CACHE: &str = "reports/references";

/// Runs the scenes a reference needs, keeping each under [`CACHE`].
pub struct KeptRuns;

impl Runs for KeptRuns {
    /// The snapshots of `scene` kept under [`CACHE`], or else of a run now (then kept).
    fn snapshots(&self, scene: &Scene) -> Result<Vec<Snapshot>, String> {
        let folder = Path::new(CACHE).join(scene.hash());
        if let Some(kept) = case_store::read(&folder, scene) {
            return Ok(kept.snapshots);
        }
        let outcome = super::run(scene, &mut |_, _| {}).map_err(|e| {
            format!(
                "the refined run at {} particles: {e}",
                scene.particles.count
            )
        })?;
        case_store::write(&folder, &outcome)
            .map_err(|e| format!("keeping the refined run in {}: {e}", folder.display()))?;
        Ok(outcome.snapshots)
    }
}
