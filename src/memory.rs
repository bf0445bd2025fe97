//! The machine's memory as the harness sees it, from Linux's /proc (None
//! elsewhere): the process's resident memory, what a benchmark reports as
//! the solver's footprint, and the memory available, against which a
//! scene's estimate is checked before it runs (refused where it cannot fit,
//! a warning where it takes most of it). The scene itself is valid on any
//! machine; whether this one can run it is the harness's to say.

use crate::scene::Scene;

/// VmRSS (resident now) or VmHWM (peak since start or the last reset), in bytes.
fn status_bytes(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|line| line.starts_with(field))?;
    let kib: u64 = line[field.len()..]
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kib * 1024)
}

/// The resident memory now (VmRSS), in bytes.
pub fn resident_bytes() -> Option<u64> {
    status_bytes("VmRSS:")
}

/// The peak resident memory (VmHWM) since start or the last `reset_peak`,
/// in bytes.
pub fn peak_resident_bytes() -> Option<u64> {
    status_bytes("VmHWM:")
}

/// Starts the peak over from what is resident now, so that a later peak
/// measures what came after (Linux ≥ 4.0); false where it cannot.
pub fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Memory a particle takes while a scene runs: its fields, the solver's
/// per-particle state and its share of the neighbour list (generous).
const BYTES_PER_PARTICLE: f64 = 2048.0;

/// Memory a particle takes in one kept snapshot (its fields and a few extra columns).
const SNAPSHOT_BYTES_PER_PARTICLE: f64 = 160.0;

/// A run whose estimate takes more than this share of the available memory is warned of.
const LARGE_SHARE: f64 = 0.5;

/// The machine's available memory (MemAvailable in /proc/meminfo), or
/// 16 GiB where it cannot be read.
pub fn available_bytes() -> f64 {
    static AVAILABLE: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *AVAILABLE.get_or_init(|| {
        let kib = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|text| {
                let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
                line.split_whitespace().nth(1)?.parse::<f64>().ok()
            });
        kib.map_or(16.0 * (1u64 << 30) as f64, |kib| kib * 1024.0)
    })
}

/// What a scene's run would hold: the solver's state and the snapshots kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The solver's particles, fields and neighbour list.
    pub solver: f64,
    /// The snapshots kept of them, one per output time.
    pub snapshots: f64,
}

/// The particles a scene lays out, and the key that sets most of them:
/// `particles.count`, or a round region's own `count` or `spacing` (its
/// lattice is made in its bounding box before the shape is carved).
fn particle_count(scene: &Scene) -> (f64, String) {
    let mut largest = (scene.particles.count as f64, "particles.count".to_string());
    let mut total = largest.0;
    for (k, region) in scene.regions.iter().enumerate() {
        if let Some((n, key)) = region.own_round_layout(scene.dim) {
            total += n;
            if n > largest.0 {
                largest = (n, format!("regions[{k}].{key}"));
            }
        }
    }
    (total, largest.1)
}

impl Estimate {
    /// The estimate of a run of `scene`.
    pub fn of(scene: &Scene) -> Self {
        let (n, _) = particle_count(scene);
        Self {
            solver: n * BYTES_PER_PARTICLE,
            snapshots: scene.snapshot_times().len() as f64 * n * SNAPSHOT_BYTES_PER_PARTICLE,
        }
    }

    /// Whether the run fits in `available` bytes: the first thing that does
    /// not, as (scene key, reason); a warning where it takes most of it.
    pub fn check(&self, scene: &Scene, available: f64) -> Result<Option<String>, (String, String)> {
        let gib = |bytes: f64| bytes / (1u64 << 30) as f64;
        let (n, key) = particle_count(scene);
        let total = self.solver + self.snapshots;
        if self.solver > available {
            return Err((
                key,
                format!(
                    "{n:.0} particles need about {:.1} GiB, more than the {:.1} GiB this machine has available",
                    gib(self.solver),
                    gib(available)
                ),
            ));
        }
        if total > available {
            return Err((
                "output_times".into(),
                format!(
                    "{} snapshots of {n:.0} particles need about {:.1} GiB with the run, more than the {:.1} GiB this machine has available",
                    scene.snapshot_times().len(),
                    gib(total),
                    gib(available)
                ),
            ));
        }
        Ok((total > LARGE_SHARE * available).then(|| {
            format!(
                "the run needs about {:.1} GiB, most of the {:.1} GiB this machine has available",
                gib(total),
                gib(available)
            )
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_allocation_raises_the_peak() {
        if !reset_peak() {
            return; // not Linux: nothing to read
        }
        let before = resident_bytes().unwrap();
        // written page by page and kept visible, so that it is not optimised away
        let block = std::hint::black_box(vec![1u8; 64 << 20]);
        let peak = peak_resident_bytes().unwrap();
        assert!(
            peak >= before + (60 << 20),
            "peak {peak} after 64 MiB on {before}"
        );
        drop(block);
    }
}
