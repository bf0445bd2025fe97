//! Every malformed input of the corpus in tests/bad_inputs/ is refused by
//! the driver with a clear message: no panic, hang, signal or success.
//!
//! Each file's first line is `# expect: A | B | ...`, the parts the error
//! message must contain. Scenes (`*.toml`) run as `study run FILE`,
//! studies (`*.study.toml`) as `study sweep FILE --quick`, and both
//! messages must also name the file; command lines (`*.args`: one argument
//! a line, `{root}` standing for the repository and `{tmp}` for a scratch
//! folder) run as given.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How long one input may take before it counts as a hang.
const TIMEOUT: Duration = Duration::from_secs(30);

fn corpus() -> Vec<PathBuf> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&folder)
        .expect("tests/bad_inputs exists")
        .map(|entry| entry.expect("a listable entry").path())
        .collect();
    files.sort();
    files
}

/// The driver's arguments for a corpus file, and what its message must contain.
fn case(file: &Path, tmp: &Path) -> Result<(Vec<String>, Vec<String>), String> {
    let text =
        String::from_utf8_lossy(&std::fs::read(file).map_err(|e| e.to_string())?).into_owned();
    let expect = text
        .lines()
        .next()
        .and_then(|line| line.strip_prefix("# expect:"))
        .ok_or("the first line is not `# expect: ...`")?;
    let mut parts: Vec<String> = expect.split('|').map(|p| p.trim().to_string()).collect();
    let name = file.file_name().unwrap().to_string_lossy().into_owned();
    let path = file.to_string_lossy().into_owned();
    let out = tmp.join("out").to_string_lossy().into_owned();
    let args = if name.ends_with(".args") {
        let root = env!("CARGO_MANIFEST_DIR");
        let tmp = tmp.to_string_lossy();
        text.lines()
            .filter(|line| !line.starts_with('#'))
            .map(|line| line.replace("{root}", root).replace("{tmp}", &tmp))
            .collect()
    } else if name.ends_with(".study.toml") {
        parts.push(name);
        vec!["sweep".into(), path, "--quick".into()]
    } else if name.ends_with(".toml") {
        parts.push(name);
        vec!["run".into(), path, "--out".into(), out]
    } else {
        return Err("not a .toml, .study.toml or .args file".into());
    };
    Ok((args, parts))
}

/// Runs one corpus file in its own scratch folder (a sweep writes
/// reports/ there); None when it is refused as it should be.
fn check(file: &Path) -> Option<String> {
    let tmp = tempfile::tempdir().expect("a scratch folder");
    let (args, expected) = match case(file, tmp.path()) {
        Ok(case) => case,
        Err(reason) => return Some(reason),
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(&args)
        .current_dir(tmp.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the driver starts");
    // stderr is read on its own thread, so that a long message cannot block the child
    let mut pipe = child.stderr.take().expect("piped");
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut pipe, &mut text).ok();
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child can be waited for") {
            break Some(status);
        }
        if started.elapsed() > TIMEOUT {
            child.kill().ok();
            child.wait().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = reader.join().expect("the reader ends");
    let Some(status) = status else {
        return Some(format!("hangs: still running after {TIMEOUT:?}"));
    };
    let missing: Vec<&String> = expected.iter().filter(|p| !stderr.contains(*p)).collect();
    match status.code() {
        _ if stderr.contains("panicked") => Some(format!("panics:\n{stderr}")),
        None => Some(format!("killed by a signal ({status}):\n{stderr}")),
        Some(0) => Some("succeeds".into()),
        Some(101) => Some(format!("exits with 101 (a panic):\n{stderr}")),
        Some(_) if !missing.is_empty() => {
            Some(format!("the message does not name {missing:?}:\n{stderr}"))
        }
        Some(_) => None,
    }
}

#[test]
fn every_bad_input_is_refused_with_a_clear_message() {
    let files = corpus();
    assert!(files.len() >= 60, "the corpus has {} files", files.len());
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    // most inputs fail at once; a few threads overlap the process start-ups
    std::thread::scope(|scope| {
        for _ in 0..4 {
            scope.spawn(|| {
                while let Some(file) = files.get(next.fetch_add(1, Ordering::Relaxed)) {
                    if let Some(failure) = check(file) {
                        let name = file.file_name().unwrap().to_string_lossy().into_owned();
                        failures.lock().unwrap().push(format!("{name}: {failure}"));
                    }
                }
            });
        }
    });
    let mut failures = failures.into_inner().unwrap();
    failures.sort();
    assert!(
        failures.is_empty(),
        "{} of {} bad inputs are not refused cleanly:\n\n{}",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
}

/// The checks that refuse the corpus accept every shipped scene and study.
#[test]
fn the_shipped_inputs_are_still_accepted() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    for entry in std::fs::read_dir(&folder).expect("studies/ exists") {
        let path = entry.expect("a listable entry").path();
        let name = path.to_string_lossy();
        if name.ends_with(".study.toml") {
            if let Err(e) = blastsph::study::Study::load(&path) {
                panic!("{e}");
            }
        } else if name.ends_with(".toml") {
            if let Err(e) = blastsph::scene::Scene::load(&path) {
                panic!("{e}");
            }
        }
    }
}
