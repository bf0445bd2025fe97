//! A sweep split over processes: case ids, shards run side by side on one
//! cases folder, and `study report` merging them into the single-process
//! sweep's results.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small two-variant Sod study in `dir` (not long: `study report` takes
/// its full sweep, as `study sweep` does).
fn write_study(dir: &Path) -> PathBuf {
    let scene = common::studies().join("sod.toml");
    let text = format!(
        "name = \"split\"\ntitle = \"split Sod\"\nscene = {:?}\n\
         counts = [100, 200, 400]\nquick_counts = [100, 200]\nquantities = [\"rho\", \"p\"]\n\
         [[variants]]\nname = \"cubic\"\nset = {{ \"kernel.kind\" = \"cubic\" }}\n\
         [[variants]]\nname = \"wendland_c2\"\nset = {{ \"kernel.kind\" = \"wendland_c2\" }}\n\
         [gate]\nmin_order = {{ rho = 0.5 }}\nmax_energy_error = 1e-3\n",
        scene.to_string_lossy()
    );
    let path = dir.join("split.study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn study(dir: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_study"));
    command.current_dir(dir).args(args).env("CI", "true");
    command
}

fn succeeded(output: Output) -> String {
    assert!(
        output.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

/// results.csv without the columns of seconds, which differ between runs.
fn results_without_times(dir: &Path) -> Vec<Vec<String>> {
    let path = dir.join("reports/split/results.csv");
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let header = reader.headers().unwrap().clone();
    let kept: Vec<usize> = (0..header.len())
        .filter(|&k| !header[k].ends_with("seconds"))
        .collect();
    let mut rows = vec![kept.iter().map(|&k| header[k].to_string()).collect()];
    for record in reader.records() {
        let record = record.unwrap();
        rows.push(kept.iter().map(|&k| record[k].to_string()).collect());
    }
    rows
}

#[test]
fn the_case_ids_are_listed_one_per_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_study(dir.path());
    let listed = succeeded(
        study(dir.path(), &["sweep", file.to_str().unwrap(), "--list"])
            .output()
            .unwrap(),
    );
    assert_eq!(
        listed.lines().collect::<Vec<_>>(),
        [
            "cubic-100",
            "cubic-200",
            "cubic-400",
            "wendland_c2-100",
            "wendland_c2-200",
            "wendland_c2-400"
        ]
    );
    let quick = succeeded(
        study(
            dir.path(),
            &["sweep", file.to_str().unwrap(), "--list", "--quick"],
        )
        .output()
        .unwrap(),
    );
    assert_eq!(quick.lines().count(), 4);
}

#[test]
fn an_unknown_case_is_refused_with_the_known_ones() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_study(dir.path());
    let output = study(
        dir.path(),
        &["sweep", file.to_str().unwrap(), "--case", "cubic-300"],
    )
    .output()
    .unwrap();
    assert!(!output.status.success());
    let error = String::from_utf8_lossy(&output.stderr);
    assert!(
        error.contains("study `split` has no case `cubic-300`; its cases: cubic-100, cubic-200"),
        "{error}"
    );
}

#[test]
fn two_shards_at_once_merge_into_the_single_process_sweep() {
    let shared = tempfile::tempdir().unwrap();
    let file = write_study(shared.path());
    let file = file.to_str().unwrap();
    let shards: Vec<_> = ["0/2", "1/2"]
        .iter()
        .map(|shard| {
            study(
                shared.path(),
                &[
                    "sweep",
                    file,
                    "--shard",
                    shard,
                    "--threads",
                    "1",
                    "--no-vtk",
                ],
            )
            .spawn()
            .unwrap()
        })
        .collect();
    for shard in shards {
        assert!(shard.wait_with_output().unwrap().status.success());
    }
    let cases = shared.path().join("reports/split/cases");
    // the shards ran every case between them, and nothing was assembled yet
    assert_eq!(std::fs::read_dir(&cases).unwrap().count(), 6);
    assert!(!shared.path().join("reports/split/results.csv").exists());

    // a missing case is named, and nothing is written
    let kept = cases.join("wendland_c2-400/summary.json");
    let summary = std::fs::read(&kept).unwrap();
    std::fs::remove_file(&kept).unwrap();
    let output = study(shared.path(), &["report", file]).output().unwrap();
    assert!(!output.status.success());
    let error = String::from_utf8_lossy(&output.stderr);
    assert!(
        error.contains("study `split`: 1 case(s) not finished: wendland_c2-400"),
        "{error}"
    );
    assert!(!shared.path().join("reports/split/results.csv").exists());
    std::fs::write(&kept, summary).unwrap();

    let report = succeeded(study(shared.path(), &["report", file]).output().unwrap());
    assert!(report.contains("split"), "{report}");
    assert!(shared
        .path()
        .join("reports/split/convergence_rho.png")
        .exists());

    let single = tempfile::tempdir().unwrap();
    succeeded(
        study(
            single.path(),
            &["sweep", file, "--threads", "2", "--no-vtk"],
        )
        .output()
        .unwrap(),
    );
    let merged = results_without_times(shared.path());
    assert_eq!(merged.len(), 7, "a header and six cases");
    assert_eq!(merged, results_without_times(single.path()));
}

#[test]
fn a_bad_shard_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_study(dir.path());
    for (shard, reason) in [
        ("2/2", "needs N ≥ 1 and 0 ≤ I < N"),
        ("0/0", "needs N ≥ 1 and 0 ≤ I < N"),
        ("1", "is not a shard"),
        ("a/2", "I `a` is not a whole number"),
    ] {
        let output = study(
            dir.path(),
            &["sweep", file.to_str().unwrap(), "--shard", shard],
        )
        .output()
        .unwrap();
        assert!(!output.status.success());
        let error = String::from_utf8_lossy(&output.stderr);
        assert!(error.contains(reason), "{shard}: {error}");
    }
}
