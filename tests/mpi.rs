//! One run shared among MPI processes (`mpirun -np P study run …`, a build
//! with `--features mpi`) gives the bits of the run on one process, and a
//! failure on any process stops them all. Run with
//! `cargo test --release --features mpi --test mpi` on a machine with
//! OpenMPI (`libopenmpi-dev`, `openmpi-bin`).

use blastsph::output;
use blastsph::scene::Scene;
use blastsph::simulation;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

/// `mpirun -np ranks study ARGS` (more ranks than cores allowed; as root
/// too, where the CI machines run).
fn mpirun(ranks: usize, args: &[&str]) -> Command {
    let mut command = Command::new("mpirun");
    command
        .args(["--oversubscribe", "-np", &ranks.to_string()])
        .arg(env!("CARGO_BIN_EXE_study"))
        .args(args)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    command
}

fn run_to_end(command: &mut Command) -> Output {
    command
        .output()
        .expect("mpirun starts (is OpenMPI installed?)")
}

/// The shipped scene `name` (which names no other file) with the line
/// that starts with `key =` replaced by `line`, written to `folder`.
fn scene_with(folder: &Path, name: &str, key: &str, line: &str) -> PathBuf {
    let text = std::fs::read_to_string(studies().join(name)).expect("a shipped scene");
    let text: Vec<&str> = text
        .lines()
        .map(|old| match old.starts_with(&format!("{key} =")) {
            true => line,
            false => old,
        })
        .collect();
    let path = folder.join(name);
    std::fs::write(&path, text.join("\n")).expect("a temporary folder is writable");
    path
}

/// The scene at `path` with `particles`, run in this process (no MPI) and
/// under mpirun on 1, 2, 3 and 4 processes: the final snapshots agree to
/// the bit.
fn same_bits_under_mpirun(path: &Path, particles: usize) {
    let mut scene = Scene::load(path).expect("a valid scene");
    scene.set_particle_count(particles);
    let alone = simulation::with_threads(Some(2), || simulation::run(&scene, &mut |_, _| {}))
        .unwrap()
        .expect("the scene runs");
    let expected = output::snapshot_csv(alone.snapshots.last().unwrap()).unwrap();
    let folder = tempfile::tempdir().unwrap();
    for ranks in 1..=4 {
        let out = folder.path().join(format!("np{ranks}"));
        let output = run_to_end(&mut mpirun(
            ranks,
            &[
                "run",
                path.to_str().unwrap(),
                "--particles",
                &particles.to_string(),
                "--out",
                out.to_str().unwrap(),
                "--no-vtk",
                "--threads",
                "1",
            ],
        ));
        assert!(
            output.status.success(),
            "{} on {ranks}: {}",
            scene.name,
            String::from_utf8_lossy(&output.stderr)
        );
        let csv = std::fs::read(out.join("final.csv")).expect("the first process writes");
        assert!(
            csv == expected,
            "{} on {ranks} processes ends with other numbers than in one",
            scene.name
        );
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["energy_error"], alone.summary.energy_error);
        if ranks > 1 {
            let imbalance = summary["decomposition"]["imbalance"].as_f64().unwrap();
            assert!(
                imbalance <= 1.05,
                "{} on {ranks}: imbalance {imbalance}",
                scene.name
            );
        }
    }
}

#[test]
fn the_2d_blast_at_8000_particles_agrees_to_the_bit_on_1_to_4_processes() {
    same_bits_under_mpirun(&studies().join("sedov.toml"), 8000);
}

#[test]
fn the_slab_with_two_materials_and_kinetics_agrees_to_the_bit() {
    same_bits_under_mpirun(&studies().join("tnt_kinetics.toml"), 1000);
}

#[test]
fn the_walled_tube_agrees_to_the_bit() {
    same_bits_under_mpirun(&studies().join("sod.toml"), 800);
}

#[test]
fn the_periodic_3d_box_agrees_to_the_bit() {
    let folder = tempfile::tempdir().unwrap();
    let path = scene_with(
        folder.path(),
        "bench_box3d.toml",
        "end_time",
        "end_time = 0.05",
    );
    same_bits_under_mpirun(&path, 4096);
}

#[test]
fn a_bad_scene_stops_every_process_with_one_message() {
    let bad = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_inputs/adaptive_h_tolerance_zero.toml");
    let folder = tempfile::tempdir().unwrap();
    let started = Instant::now();
    let output = run_to_end(&mut mpirun(
        3,
        &[
            "run",
            bad.to_str().unwrap(),
            "--out",
            folder.path().to_str().unwrap(),
        ],
    ));
    assert!(!output.status.success());
    assert!(started.elapsed() < Duration::from_secs(30), "the job hung");
    let stderr = String::from_utf8_lossy(&output.stderr);
    let named = stderr.matches("effects.adaptive_h.tolerance").count();
    assert_eq!(named, 1, "one message naming the key:\n{stderr}");
}

#[test]
fn a_process_that_dies_stops_the_job() {
    let folder = tempfile::tempdir().unwrap();
    let sedov = studies().join("sedov.toml");
    let out = folder.path().join("out");
    let mut job = mpirun(
        2,
        &[
            "run",
            sedov.to_str().unwrap(),
            "--particles",
            "32000",
            "--out",
            out.to_str().unwrap(),
            "--no-vtk",
        ],
    )
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .expect("mpirun starts");
    // the job's processes are mpirun's children: one of them is killed
    std::thread::sleep(Duration::from_secs(3));
    let children = Command::new("pgrep")
        .args(["-P", &job.id().to_string()])
        .output()
        .expect("pgrep runs");
    let child = String::from_utf8_lossy(&children.stdout)
        .lines()
        .next()
        .expect("a process of the job runs")
        .to_string();
    let killed = Command::new("kill").args(["-9", &child]).status().unwrap();
    assert!(killed.success());
    let started = Instant::now();
    let status = loop {
        if let Some(status) = job.try_wait().unwrap() {
            break status;
        }
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "the job hung after a process died"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(!status.success());
    assert!(!out.join("final.csv").exists());
}

#[test]
fn a_wall_clock_limit_stops_every_process_together() {
    // each process reads its own clock: they agree to stop at once
    let folder = tempfile::tempdir().unwrap();
    let limited = "courant = 0.3\nmax_wall_seconds = 1.0";
    let path = scene_with(folder.path(), "sedov.toml", "courant", limited);
    let started = Instant::now();
    let output = run_to_end(&mut mpirun(
        2,
        &[
            "run",
            path.to_str().unwrap(),
            "--particles",
            "8000",
            "--out",
            folder.path().join("out").to_str().unwrap(),
            "--no-vtk",
        ],
    ));
    assert!(!output.status.success());
    assert!(started.elapsed() < Duration::from_secs(60), "the job hung");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        stderr.matches("max_wall_seconds reached").count(),
        1,
        "{stderr}"
    );
}

/// A one-variant study of the walled tube in `dir`, with `extra` appended.
fn write_study(dir: &Path, extra: &str) -> PathBuf {
    let scene = studies().join("sod.toml");
    let text = format!(
        "name = \"shared\"\ntitle = \"shared Sod\"\nscene = {:?}\n\
         counts = [400, 800]\nquick_counts = [400, 800]\nquantities = [\"rho\"]\n\
         [[variants]]\nname = \"cubic\"\nset = {{ \"kernel.kind\" = \"cubic\" }}\n\
         [gate]\nmin_order = {{ rho = 0.5 }}\nmax_energy_error = 1e-3\n{extra}",
        scene.to_string_lossy()
    );
    let path = dir.join("shared.study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_sweeps_case_shared_among_processes_is_the_case_run_on_one() {
    let (one, many) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let (alone, shared) = (write_study(one.path(), ""), write_study(many.path(), ""));
    let study = |dir: &Path| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_study"));
        command.current_dir(dir);
        command
    };
    let listed = study(one.path())
        .args(["sweep", alone.to_str().unwrap(), "--list"])
        .output()
        .unwrap();
    let ids = String::from_utf8(listed.stdout).unwrap();
    let id = ids.lines().last().expect("the study's cases");
    let on_one = study(one.path())
        .args(["sweep", alone.to_str().unwrap(), "--case", id, "--no-vtk"])
        .output()
        .unwrap();
    assert!(
        on_one.status.success(),
        "{}",
        String::from_utf8_lossy(&on_one.stderr)
    );
    let mut on_three = mpirun(
        3,
        &["sweep", shared.to_str().unwrap(), "--case", id, "--no-vtk"],
    );
    let output = run_to_end(on_three.current_dir(many.path()));
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let case = |dir: &Path| dir.join("reports/shared/cases").join(id);
    let snapshots = |dir: &Path| {
        let mut files: Vec<PathBuf> = std::fs::read_dir(case(dir))
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|ext| ext == "csv"))
            .collect();
        files.sort();
        files
    };
    let (expected, got) = (snapshots(one.path()), snapshots(many.path()));
    assert!(!expected.is_empty());
    assert_eq!(expected.len(), got.len());
    for (expected, got) in expected.iter().zip(&got) {
        assert!(
            std::fs::read(expected).unwrap() == std::fs::read(got).unwrap(),
            "{} differs",
            got.display()
        );
    }
    // run again, the case is kept: every process reuses it, and one says so
    let again = run_to_end(
        mpirun(
            3,
            &["sweep", shared.to_str().unwrap(), "--case", id, "--no-vtk"],
        )
        .current_dir(many.path()),
    );
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let said = String::from_utf8_lossy(&again.stdout).to_string()
        + &String::from_utf8_lossy(&again.stderr);
    assert_eq!(
        said.matches("kept from an earlier run").count(),
        1,
        "{said}"
    );
}

#[test]
fn a_sweep_runs_the_cases_its_study_shares_as_mpi_jobs() {
    let (one, many) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let alone = write_study(one.path(), "");
    let shared = write_study(
        many.path(),
        "[processes]\nfrom_particles = 800\ncount = 2\n",
    );
    let sweep = |dir: &Path, study: &Path| {
        let output = Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["sweep", study.to_str().unwrap(), "--quick", "--no-vtk"])
            .current_dir(dir)
            .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let printed = String::from_utf8(output.stdout).unwrap();
        // the golden table, after the cases' progress lines
        let table = printed
            .find("variant,")
            .expect("the sweep prints its golden table");
        printed[table..].to_string()
    };
    // the same golden table: the shared case gave the bits of the one run alone
    assert_eq!(sweep(one.path(), &alone), sweep(many.path(), &shared));
    let processes = |id: &str| {
        let summary = many
            .path()
            .join("reports/shared/cases")
            .join(id)
            .join("summary.json");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(summary).unwrap()).unwrap();
        summary["decomposition"]["ranks"].as_u64()
    };
    assert_eq!(processes("cubic-400"), None);
    assert_eq!(processes("cubic-800"), Some(2));
    let without_mpirun = |dir: &Path| {
        Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["sweep", dir.join("shared.study.toml").to_str().unwrap()])
            .args(["--quick", "--no-vtk"])
            .current_dir(dir)
            .env("PATH", dir)
            .output()
            .unwrap()
    };
    // a kept case is not run again: the sweep needs no mpirun
    let again = without_mpirun(many.path());
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    // a case to run without mpirun: the sweep names the study, the key and the case
    let elsewhere = tempfile::tempdir().unwrap();
    write_study(
        elsewhere.path(),
        "[processes]\nfrom_particles = 800\ncount = 2\n",
    );
    let output = without_mpirun(elsewhere.path());
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("shared.study.toml: key `processes`: case `cubic-800` as an MPI job"),
        "{message}"
    );
    assert!(message.contains("mpirun could not be started"), "{message}");
}

#[test]
fn the_bench_over_process_counts_measures_each() {
    let output = Command::new(env!("CARGO_BIN_EXE_study"))
        .args([
            "bench",
            studies().join("bench_box3d.toml").to_str().unwrap(),
        ])
        .args(["--particles", "4096", "--steps", "2", "--ranks", "1,2"])
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .output()
        .expect("the study binary starts");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let rows: Vec<Vec<&str>> = stdout
        .lines()
        .filter(|line| line.starts_with("| 1 | 4096 |") || line.starts_with("| 2 | 4096 |"))
        .map(|line| line.split('|').map(str::trim).collect())
        .collect();
    assert_eq!(rows.len(), 2, "a row per count:\n{stdout}");
    // | processes | N | s per step | speed-up | exchanges | received | halo | imbalance |
    assert_eq!(rows[0][4], "1.00", "the first count is the speed-ups' base");
    let halo: u64 = rows[1][7].parse().expect("a halo count");
    // two half-boxes of 16³: two or three layers beyond each face
    assert!((4 * 256..=6 * 256).contains(&halo), "halo {halo}");
    assert!(rows[1][6].ends_with("MB") && rows[1][6] != "0.0 MB");
    // and the model of many processes those two give
    assert!(
        stdout.contains("By the model, the replicated form's efficiency"),
        "{stdout}"
    );

    let bad = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["bench", "--ranks", "2,0"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && stderr.contains("--ranks: `0` processes"),
        "{stderr}"
    );
}
