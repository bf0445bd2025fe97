//! The glasses the initial conditions ask for, kept in a cache folder so
//! that sweeps relax each glass once: `reports/cache/glass/` under the
//! working directory (beside the reports), or `$XDG_CACHE_HOME/blastsph/glass`
//! where that is set; never in the source tree of the build.
//!
//! A cache file's name holds everything the points depend on: a build-time
//! fingerprint of the code the relaxation runs (`init/glass.rs`,
//! `kernel.rs`, `neighbors.rs`, `domain.rs`, `space.rs`;
//! `BLASTSPH_GLASS_HASH` from `src/build.rs`), the relaxation's parameters,
//! and the dimension, count, seed and box. The file keeps the relaxation's
//! report beside the points, so that a glass read from the cache still says
//! whether it converged.

use crate::init::glass::{
    GlassReport, Glasses, Relaxed, ETA, MAX_ITERATIONS, NOISE_TARGET, STEP_CAP,
};
use crate::io;
use std::path::{Path, PathBuf};

/// Glasses kept in a folder.
pub struct GlassCache {
    folder: PathBuf,
}

impl GlassCache {
    /// The cache in `folder`.
    pub fn new(folder: PathBuf) -> Self {
        Self { folder }
    }

    /// The cache where the harness keeps it: `$XDG_CACHE_HOME/blastsph/glass`,
    /// or else `reports/cache/glass` under the working directory.
    pub fn default_place() -> Self {
        let folder = match std::env::var_os("XDG_CACHE_HOME").filter(|v| !v.is_empty()) {
            Some(home) => PathBuf::from(home).join("blastsph").join("glass"),
            None => PathBuf::from("reports").join("cache").join("glass"),
        };
        Self::new(folder)
    }

    /// The cache file of a glass, named by the relaxation code's
    /// fingerprint, its parameters and the glass's dimension, count, seed
    /// and box.
    pub fn path(&self, count: usize, seed: u64, lengths: &[f64]) -> PathBuf {
        let sides: Vec<String> = lengths.iter().map(|l| l.to_string()).collect();
        self.folder.join(format!(
            "glass-{}-noise{NOISE_TARGET}-iter{MAX_ITERATIONS}-eta{ETA}-cap{STEP_CAP}\
             -d{}-n{count}-seed{seed}-box{}.bin",
            env!("BLASTSPH_GLASS_HASH"),
            lengths.len(),
            sides.join("x")
        ))
    }
}

impl Glasses for GlassCache {
    fn glass(&self, lengths: &[f64], count: usize, seed: u64) -> (Vec<f64>, GlassReport) {
        let path = self.path(count, seed, lengths);
        read(&path, count * lengths.len()).unwrap_or_else(|| {
            let (coordinates, report) = Relaxed.glass(lengths, count, seed);
            // a cache that cannot be written only costs a relaxation next time
            let _ = io::write_atomic(&path, &bytes(&coordinates, &report));
            (coordinates, report)
        })
    }
}

/// A cache file: the points' coordinates, then the report's sweeps (u64),
/// noise (f64) and converged flag (one byte), little-endian.
fn bytes(coordinates: &[f64], report: &GlassReport) -> Vec<u8> {
    let mut bytes: Vec<u8> = coordinates.iter().flat_map(|x| x.to_le_bytes()).collect();
    bytes.extend((report.iterations as u64).to_le_bytes());
    bytes.extend(report.noise.to_le_bytes());
    bytes.push(u8::from(report.converged));
    bytes
}

/// The `values` coordinates and the report of a cache file, if it holds them.
fn read(path: &Path, values: usize) -> Option<(Vec<f64>, GlassReport)> {
    let bytes = std::fs::read(path).ok()?;
    let coordinates = values * 8;
    if bytes.len() != coordinates + 17 {
        return None;
    }
    let word = |at: usize| -> [u8; 8] { bytes[at..at + 8].try_into().expect("8 bytes") };
    let points = (0..values)
        .map(|k| f64::from_le_bytes(word(8 * k)))
        .collect();
    let report = GlassReport {
        iterations: usize::try_from(u64::from_le_bytes(word(coordinates))).ok()?,
        noise: f64::from_le_bytes(word(coordinates + 8)),
        converged: match bytes[coordinates + 16] {
            0 => false,
            1 => true,
            _ => return None,
        },
    };
    Some((points, report))
}
