//! A sweep split over processes: case ids, shards run side by side on one
//! cases folder, and `study report` merging them into the single-process
//! sweep's results; a sweep killed at random moments and resumed.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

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

/// Every file of the study's cases by its path in the cases folder: the
/// snapshots' text, and each summary without what differs between runs of
/// the same code (its seconds and memory).
fn case_files(dir: &Path) -> BTreeMap<String, String> {
    let cases = dir.join("reports/split/cases");
    let mut files = BTreeMap::new();
    for case in std::fs::read_dir(&cases).unwrap() {
        let case = case.unwrap().path();
        for file in std::fs::read_dir(&case).unwrap() {
            let path = file.unwrap().path();
            let name = path
                .strip_prefix(&cases)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let text = std::fs::read_to_string(&path).unwrap();
            let kept = match name.ends_with("summary.json") {
                true => {
                    let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
                    let fields = summary.as_object_mut().unwrap();
                    fields.retain(|key, _| !key.contains("seconds") && !key.contains("memory"));
                    summary.to_string()
                }
                false => text,
            };
            files.insert(name, kept);
        }
    }
    files
}

/// A sweep killed with SIGKILL at 20 moments spread over its run (during a
/// case, a snapshot or summary write, or the report) and resumed each time
/// ends with the uninterrupted sweep's cases, results and golden table: no
/// partial file is taken for a finished case.
#[test]
fn a_sweep_killed_twenty_times_resumes_to_the_uninterrupted_results() {
    let reference = tempfile::tempdir().unwrap();
    let file = write_study(reference.path());
    let file = file.to_str().unwrap();
    let sweep = ["sweep", file, "--no-vtk"];
    let started = Instant::now();
    // the golden table: the sweep's output without its progress lines
    let table = |output: String| -> Vec<String> {
        let lines = output.lines().filter(|line| !line.starts_with('['));
        lines.map(String::from).collect()
    };
    let golden = table(succeeded(study(reference.path(), &sweep).output().unwrap()));
    let whole = started.elapsed();

    let killed = tempfile::tempdir().unwrap();
    // moments spread over the whole sweep, in a fixed pseudo-random order
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    for _ in 0..20 {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        let share = (state >> 11) as f64 / (1u64 << 53) as f64;
        let mut child = study(killed.path(), &sweep)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_secs_f64(share * whole.as_secs_f64()));
        // SIGKILL: nothing of the sweep runs after it
        child.kill().unwrap();
        child.wait().unwrap();
    }
    let resumed = table(succeeded(study(killed.path(), &sweep).output().unwrap()));
    assert!(resumed.len() > 10, "{resumed:?}");
    assert_eq!(resumed, golden, "the golden table");
    assert_eq!(
        results_without_times(killed.path()),
        results_without_times(reference.path())
    );
    let (kept, made) = (case_files(killed.path()), case_files(reference.path()));
    assert_eq!(
        kept.keys().collect::<Vec<_>>(),
        made.keys().collect::<Vec<_>>()
    );
    for (name, text) in &made {
        assert!(
            kept[name] == *text,
            "{name} differs from the uninterrupted sweep's"
        );
    }
    assert!(killed.path().join("reports/split/section.json").exists());
}
