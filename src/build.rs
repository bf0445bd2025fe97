//! Build script: a fingerprint of the sources that compute a case (all of
//! src/ except the report and the command-line driver), so that a study
//! reuses a finished case only while the code that would compute it again
//! is the same.

use std::path::{Path, PathBuf};

fn main() {
    let src = Path::new(&std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo")).join("src");
    let mut files = Vec::new();
    collect_sources(&src, &mut files);
    files.sort();
    // FNV-1a over each file's path and bytes: stable across toolchains.
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for file in &files {
        let relative = file.strip_prefix(&src).expect("found below src");
        if ["report", "bin", "build.rs"]
            .iter()
            .any(|skipped| relative.starts_with(skipped))
        {
            continue;
        }
        let bytes = std::fs::read(file).expect("a source file is readable");
        for byte in relative.to_string_lossy().bytes().chain(bytes) {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    println!("cargo:rustc-env=BLASTSPH_CODE_HASH={hash:016x}");
    println!("cargo:rerun-if-changed=src");
}

fn collect_sources(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            collect_sources(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}
