//! The command-line driver refuses bad arguments with a message, not a panic.

use std::process::Command;

fn study(args: &[&str]) -> (bool, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the driver starts");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn absurd_thread_counts_are_refused_by_name() {
    let out = tempfile::tempdir().unwrap();
    let out = out.path().to_string_lossy().into_owned();
    for threads in ["0", "100000", "-3", "many"] {
        for command in [
            vec![
                "run",
                "studies/sod.toml",
                "--particles",
                "50",
                "--out",
                &out,
            ],
            vec!["bench", "studies/sod.toml", "--steps", "1"],
            vec!["sweep", "studies/sod.study.toml", "--quick"],
        ] {
            let option = format!("--threads={threads}");
            let mut args = command.clone();
            args.push(&option);
            let (success, stderr) = study(&args);
            assert!(!success, "{args:?} succeeded");
            assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
            assert!(stderr.contains("--threads"), "{args:?}: {stderr}");
        }
    }
}

#[test]
fn the_library_refuses_them_too() {
    use blastsph::simulation::{with_threads, ThreadsError};
    for threads in [0, 100_000] {
        assert!(matches!(
            with_threads(Some(threads), || ()),
            Err(ThreadsError::OutOfRange { .. })
        ));
    }
    assert_eq!(
        with_threads(Some(2), rayon::current_num_threads).unwrap(),
        2
    );
}

#[test]
fn a_same_model_run_refuses_a_bad_zoning_or_scene_by_name() {
    for (args, named) in [
        (
            vec![
                "exact",
                "same-model",
                "studies/free_air.toml",
                "--charge-zones",
                "2",
            ],
            "charge_zones",
        ),
        (
            vec![
                "exact",
                "same-model",
                "studies/free_air.toml",
                "--grading",
                "1.5",
            ],
            "grading",
        ),
        (
            vec!["exact", "same-model", "studies/sedov.toml"],
            "1D scene between walls",
        ),
        (
            vec!["exact", "same-model", "studies/missing.toml"],
            "studies/missing.toml",
        ),
    ] {
        let (success, stderr) = study(&args);
        assert!(!success, "{args:?} succeeded");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(stderr.contains(named), "{args:?}: {stderr}");
    }
}

#[test]
#[cfg(not(feature = "mpi"))]
fn a_bench_over_process_counts_names_the_build_it_needs() {
    let (success, stderr) = study(&["bench", "studies/sod.toml", "--ranks", "1,2"]);
    assert!(!success);
    assert!(
        stderr.contains("--ranks") && stderr.contains("--features mpi"),
        "{stderr}"
    );
}
