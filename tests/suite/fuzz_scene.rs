//! The scene, mechanism and study parsers never panic: mutated shipped
//! files (numbers replaced by extreme values, lines dropped or repeated,
//! random bytes, deep nesting) are parsed, and every few scenes and
//! mechanisms that parse are laid out and run for a few steps, which must
//! end in a result or an error, never a panic.

use blastsph::effects::kinetics::mechanism::Mechanism;
use blastsph::init;
use blastsph::scene::Scene;
use blastsph::simulation;
use blastsph::study::Study;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::{Path, PathBuf};

/// Values that break careless code: zero, signs, overflow, NaN, infinities.
const EXTREMES: [&str; 16] = [
    "0",
    "-1",
    "-0.0",
    "1e300",
    "-1e300",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "18446744073709551615",
    "99999999999999999999999",
    "1e6",
    "0.5",
    "2",
    "3",
    "1.0000001",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the k-th number (modulo their count) by an extreme value.
    Number(usize, &'static str),
    /// Drop the k-th line.
    Drop(usize),
    /// Repeat the k-th line (a duplicate key or table).
    Repeat(usize),
    /// Insert bytes at the k-th character.
    Bytes(usize, Vec<u8>),
    /// Nest arrays `depth` deep as the value of a new key.
    Nest(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<usize>(), proptest::sample::select(&EXTREMES[..]))
            .prop_map(|(k, v)| Mutation::Number(k, v)),
        2 => any::<usize>().prop_map(Mutation::Drop),
        2 => any::<usize>().prop_map(Mutation::Repeat),
        1 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(k, b)| Mutation::Bytes(k, b)),
        1 => (1usize..5000).prop_map(Mutation::Nest),
    ]
}

/// The byte ranges of the numbers in `text` (not digits inside names like `c2`).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let part = |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'-' | b'+');
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = (bytes[i].is_ascii_digit() || bytes[i] == b'-')
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if starts {
            let end = (i..bytes.len())
                .find(|&j| !part(bytes[j]))
                .unwrap_or(bytes.len());
            if text[i..end].bytes().any(|b| b.is_ascii_digit()) {
                spans.push((i, end));
            }
            i = end.max(i + 1);
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(text: &str, mutation: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match mutation {
        Mutation::Number(k, value) => {
            let spans = numbers(text);
            let (start, end) = spans[k % spans.len()];
            format!("{}{value}{}", &text[..start], &text[end..])
        }
        Mutation::Drop(k) => {
            let k = k % lines.len();
            lines
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != k)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        Mutation::Repeat(k) => {
            let k = k % lines.len();
            let mut out = lines.clone();
            out.insert(k, lines[k]);
            out.join("\n")
        }
        Mutation::Bytes(k, bytes) => {
            let mut out = text.as_bytes().to_vec();
            let at = k % (out.len() + 1);
            out.splice(at..at, bytes.iter().copied());
            String::from_utf8_lossy(&out).into_owned()
        }
        Mutation::Nest(depth) => format!(
            "deep = {}{}\n{text}",
            "[".repeat(*depth),
            "]".repeat(*depth)
        ),
    }
}

/// Lays out a parsed scene at a few particles and runs a few steps of it.
fn lay_out_and_step(scene: &Scene, file: &Path) {
    let mut scene = scene.clone();
    scene.particles.count = scene.particles.count.min(100);
    scene.time_step.max_steps = Some(3);
    if scene.revalidate(file).is_err() {
        return;
    }
    let materials = scene.materials();
    // a valid scene lays out particles, or says why it cannot (an empty region)
    let count = match scene.dim {
        1 => init::initial_particles::<1>(&scene, &materials, &init::glass::Relaxed)
            .map(|i| i.particles.len()),
        2 => init::initial_particles::<2>(&scene, &materials, &init::glass::Relaxed)
            .map(|i| i.particles.len()),
        _ => init::initial_particles::<3>(&scene, &materials, &init::glass::Relaxed)
            .map(|i| i.particles.len()),
    };
    if let Ok(count) = count {
        assert!(count > 0, "a valid scene lays out particles");
    }
    // an error (the step limit, a breakdown) is a fine outcome; a panic is not
    let _ = simulation::with_threads(Some(1), || simulation::run(&scene, &mut |_, _| {}));
}

/// Runs `check` on `cases` mutations of the texts of `bases` (text, file),
/// with a die of 0 to 9 for the check to throw; the number it says parsed.
fn fuzz(bases: &[(String, PathBuf)], cases: u32, check: impl Fn(&str, &Path, u8) -> bool) -> usize {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = (
        0..bases.len(),
        proptest::collection::vec(mutation(), 1..4),
        0u8..10,
    );
    let parsed = std::cell::Cell::new(0);
    runner
        .run(&strategy, |(base, mutations, dice)| {
            let (text, file) = &bases[base];
            let text = mutations.iter().fold(text.clone(), |t, m| apply(&t, m));
            if check(&text, file, dice) {
                parsed.set(parsed.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    parsed.get()
}

/// The texts and paths of files in studies/.
fn shipped(names: &[&str]) -> Vec<(String, PathBuf)> {
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    names
        .iter()
        .map(|name| {
            let file = studies.join(name);
            (std::fs::read_to_string(&file).unwrap(), file)
        })
        .collect()
}

#[test]
fn mutated_scenes_never_panic() {
    let parsed = fuzz(
        &shipped(&["sod.toml", "sedov.toml"]),
        1000,
        |text, file, dice| {
            let Ok(scene) = Scene::parse(text, file) else {
                return false;
            };
            // one in ten of those that parse is laid out and stepped
            if dice == 0 {
                lay_out_and_step(&scene, file);
            }
            true
        },
    );
    eprintln!("{parsed} of 1000 mutated scenes parsed");
}

/// Mutated mechanism files are parsed, and those that parse drive the
/// reactor scene's kinetics for a few steps: a result or an error, never a
/// panic.
#[test]
fn mutated_mechanisms_never_panic() {
    let bases = shipped(&["mechanisms/two_step.toml", "mechanisms/jwlpp_tnt.toml"]);
    let folder = tempfile::tempdir().unwrap();
    let reactor = shipped(&["reactor_two_step.toml"]).remove(0).0;
    let parsed = fuzz(&bases, 300, |text, file, dice| {
        if Mechanism::parse(text, file).is_err() {
            return false;
        }
        if dice < 3 {
            let mechanism = folder.path().join("mechanism.toml");
            std::fs::write(&mechanism, text).unwrap();
            let scene = reactor.replace("mechanisms/two_step.toml", "mechanism.toml");
            let scene_file = folder.path().join("scene.toml");
            if let Ok(scene) = Scene::parse(&scene, &scene_file) {
                lay_out_and_step(&scene, &scene_file);
            }
        }
        true
    });
    eprintln!("{parsed} of 300 mutated mechanisms parsed");
}

/// Mutated study files are loaded (every variant's scene checked at every
/// count): a study or an error naming its key, never a panic.
#[test]
fn mutated_studies_never_panic() {
    let mut bases = shipped(&[
        "sod.study.toml",
        "reactor.study.toml",
        "sedov_eta.study.toml",
    ]);
    let folder = tempfile::tempdir().unwrap();
    // the studies name their scenes by absolute paths, so that they load from the scratch folder
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    for (text, _) in &mut bases {
        *text = text
            .replace("scene = \"", &format!("scene = \"{}/", studies.display()))
            .replace("mechanisms/", &format!("{}/mechanisms/", studies.display()));
    }
    let file = folder.path().join("fuzzed.study.toml");
    let parsed = fuzz(&bases, 200, |text, _, _| {
        std::fs::write(&file, text).unwrap();
        Study::load(&file).is_ok()
    });
    eprintln!("{parsed} of 200 mutated studies loaded");
    assert!(parsed > 0, "some mutations leave a study that loads");
}
