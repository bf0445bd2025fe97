//! Reading a study file and checking every variant's scene at every count
//! before anything runs.

use super::spec::{Axis, Point, StudySpec, Tier, VariantSpec};
use super::{Quantity, Study, StudyError, Variant};
use crate::effects::kinetics::check_tolerance;
use crate::exact::lagrangian::{check_same_model, SameModelError};
use crate::scene::{check_name, Scene};
use crate::simulation::{self};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

impl Study {
    /// Reads the study file and checks every variant's scene before anything runs.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let text = crate::table::read_input(path).map_err(|cause| StudyError::Unreadable {
            path: path.to_path_buf(),
            cause,
        })?;
        let fail = |(key, reason): (String, String)| StudyError::Key {
            path: path.to_path_buf(),
            key,
            reason,
        };
        let spec: StudySpec = crate::table::parse(&text).map_err(|e| {
            let key = if e.key.is_empty() { ".".into() } else { e.key };
            fail((key, e.reason))
        })?;
        validate_spec(&spec).map_err(fail)?;
        let variants = variants(&spec, path).map_err(fail)?;
        validate_variants(&spec, &variants).map_err(fail)?;
        Ok(Self {
            spec,
            file: path.to_path_buf(),
            variants,
        })
    }

    /// The cases a variant runs in the sweep of `tier`, in the study file's order.
    pub fn points(&self, variant: &Variant, tier: Tier) -> Vec<Point> {
        match self.spec.axis() {
            Axis::Particles => {
                let counts = match (tier, &variant.counts) {
                    (Tier::Full, Some(counts)) => counts,
                    _ => self.spec.counts(tier),
                };
                counts.iter().map(|&n| Point::Particles(n)).collect()
            }
            Axis::Tolerance => {
                let list = self.spec.tolerances(tier);
                list.iter().map(|&t| Point::Tolerance(t)).collect()
            }
        }
    }
}

/// The fewest particles a case of a sweep may have.
const MIN_COUNT: usize = 2;

/// A list of particle counts is non-empty, each at least `MIN_COUNT`,
/// and each given once.
fn check_counts(counts: &[usize]) -> Result<(), String> {
    if counts.is_empty() {
        return Err("the particle list is empty".into());
    }
    if let Some(n) = counts.iter().find(|&&n| n < MIN_COUNT) {
        return Err(format!(
            "particle counts must be at least {MIN_COUNT} (got {n})"
        ));
    }
    if let Some(n) = repeated(counts) {
        return Err(format!(
            "the count {n} is given twice: each count runs once"
        ));
    }
    Ok(())
}

/// The first value of `list` that an earlier entry already gives.
fn repeated<T: PartialEq + Copy>(list: &[T]) -> Option<T> {
    (1..list.len())
        .find(|&k| list[..k].contains(&list[k]))
        .map(|k| list[k])
}

/// The scene is valid at every count of the list (a deposit or an analysis
/// window may cover too few particles at one, memory not suffice at another).
fn check_scene_at_counts(scene: &Scene, file: &Path, counts: &[usize]) -> Result<(), String> {
    for &count in counts {
        let mut scene = scene.clone();
        scene.set_particle_count(count);
        simulation::check_scene(&scene, file).map_err(|e| format!("N={count}: {e}"))?;
    }
    Ok(())
}

/// The scene with the variant's keys set, validated like a scene file.
fn apply_variant(base: &Scene, variant: &VariantSpec, scene_file: &Path) -> Result<Scene, String> {
    apply_keys(base, &variant.set, scene_file)
        .map_err(|e| format!("variant `{}`: {e}", variant.name))
}

/// The scene with the dotted `keys` set, validated like a scene file.
fn apply_keys(
    base: &Scene,
    keys: &BTreeMap<String, toml::Value>,
    scene_file: &Path,
) -> Result<Scene, String> {
    let mut value = toml::Value::try_from(base).map_err(|e| e.to_string())?;
    for (key, new) in keys {
        let mut slot = &mut value;
        // an array's entries by index: `materials.0.eos.gamma`
        for part in key.split('.') {
            let entry = match (part.parse::<usize>(), slot.is_array()) {
                (Ok(index), true) => slot.get_mut(index),
                _ => slot.get_mut(part),
            };
            slot = entry.ok_or_else(|| format!("the scene has no key `{key}`"))?;
        }
        *slot = new.clone();
    }
    // from the value, not a rewritten text: its line numbers would be of the rewrite
    Scene::from_value(value, scene_file).map_err(|e| e.to_string())
}

/// A variant's scene at the smoke tier: `scene` with the study's
/// `smoke_set`, checked at the smoke counts.
fn smoke_scene(spec: &StudySpec, scene: &Scene, file: &Path) -> Result<Scene, (String, String)> {
    if spec.smoke_set.is_empty() {
        return Ok(scene.clone());
    }
    let smoke = apply_keys(scene, &spec.smoke_set, file)
        .map_err(|reason| ("smoke_set".to_string(), reason))?;
    check_scene_at_counts(&smoke, file, spec.counts(Tier::Smoke))
        .map_err(|reason| ("smoke_set".to_string(), reason))?;
    Ok(smoke)
}

/// The first rule the study file breaks on its own, as (key, reason).
fn validate_spec(spec: &StudySpec) -> Result<(), (String, String)> {
    let fail = |key: &str, reason: String| Err((key.to_string(), reason));
    check_name(&spec.name).map_err(|reason| ("name".to_string(), reason))?;
    validate_points(spec)?;
    for (k, peer) in spec.peer_errors.iter().enumerate() {
        peer.validate(&spec.quantities)
            .map_err(|(key, reason)| (format!("peer_errors[{k}].{key}"), reason))?;
    }
    validate_thresholds(spec)?;
    if let Some(scan) = &spec.scan {
        if spec.variants.is_empty() {
            return fail("scan", "scans the variants: name at least one".into());
        }
        if scan.values.is_empty() || scan.values.iter().any(|v| !v.is_finite()) {
            return fail("scan.values", "needs one or more finite values".into());
        }
        if let Some(value) = repeated(&scan.values) {
            return fail(
                "scan.values",
                format!("{value} is given twice: each value runs once"),
            );
        }
        // a scanned variant's name is its cases' folder name
        for variant in &spec.variants {
            for &value in &scan.values {
                check_name(&scan.variant_name(&variant.name, value))
                    .map_err(|reason| ("scan.values".to_string(), reason))?;
            }
        }
    }
    for (k, variant) in spec.variants.iter().enumerate() {
        let key = format!("variants[{k}].name");
        check_name(&variant.name).map_err(|reason| (key.clone(), reason))?;
        if spec.variants[..k].iter().any(|v| v.name == variant.name) {
            return fail(
                &key,
                format!(
                    "`{}` is named twice (their cases would overwrite each other)",
                    variant.name
                ),
            );
        }
    }
    Ok(())
}

/// The swept counts or tolerances: given, in range, each once.
fn validate_points(spec: &StudySpec) -> Result<(), (String, String)> {
    let fail = |key: &str, reason: String| Err((key.to_string(), reason));
    match spec.axis() {
        Axis::Particles => {
            let variant_counts =
                spec.variants.iter().enumerate().filter_map(|(k, v)| {
                    Some((format!("variants[{k}].counts"), v.counts.as_ref()?))
                });
            let lists = [
                ("counts".to_string(), &spec.counts),
                ("quick_counts".to_string(), &spec.quick_counts),
            ];
            for (key, list) in lists.into_iter().chain(variant_counts) {
                check_counts(list).map_err(|reason| (key, reason))?;
            }
            if !spec.smoke_counts.is_empty() {
                check_counts(&spec.smoke_counts)
                    .map_err(|reason| ("smoke_counts".to_string(), reason))?;
            }
            if let Some(shared) = spec.processes {
                if shared.count < 2 {
                    return fail(
                        "processes.count",
                        format!(
                            "{}: give at least 2 processes (every other case runs on one)",
                            shared.count
                        ),
                    );
                }
                if shared.from_particles == 0 {
                    return fail(
                        "processes.from_particles",
                        "give a count of at least 1".into(),
                    );
                }
            }
        }
        Axis::Tolerance => {
            if spec.processes.is_some() {
                return fail(
                    "processes",
                    "shares the large cases of a sweep of the particle count (counts), not of the tolerance".into(),
                );
            }
            if !(spec.counts.is_empty()
                && spec.quick_counts.is_empty()
                && spec.smoke_counts.is_empty())
            {
                return fail(
                    "tolerances",
                    "a study sweeps either the particle count (counts) or the kinetics' tolerance (tolerances), not both".into(),
                );
            }
            let smoke = Some(("smoke_tolerances", &spec.smoke_tolerances))
                .filter(|(_, list)| !list.is_empty());
            let lists = [
                ("tolerances", &spec.tolerances),
                ("quick_tolerances", &spec.quick_tolerances),
            ];
            for (key, list) in lists.into_iter().chain(smoke) {
                if list.is_empty() {
                    return fail(key, "the tolerance list is empty".into());
                }
                if list.len() < 2 {
                    return fail(
                        key,
                        "a sweep needs at least two tolerances to fit an order".into(),
                    );
                }
                for &t in list {
                    check_tolerance(t).map_err(|reason| (key.to_string(), reason))?;
                }
                if let Some(t) = repeated(list) {
                    return fail(key, format!("{t} is given twice: each tolerance runs once"));
                }
            }
        }
    }
    let tolerance_only = [
        (
            "gate.max_error_over_tolerance",
            !spec.gate.max_error_over_tolerance.is_empty(),
        ),
        ("gate.max_substeps", !spec.gate.max_substeps.is_empty()),
    ];
    for (key, given) in tolerance_only {
        if given && spec.axis() != Axis::Tolerance {
            return fail(key, "bounds a sweep of the tolerance (tolerances)".into());
        }
    }
    Ok(())
}

/// The gate's thresholds and the cost targets: of quantities, finite, ≥ 0.
fn validate_thresholds(spec: &StudySpec) -> Result<(), (String, String)> {
    let fail = |key: String, reason: String| Err((key, reason));
    for (name, value) in &spec.gate.max_figure {
        if !(value.is_finite() && *value >= 0.0) {
            return fail(
                format!("gate.max_figure.{name}"),
                format!("the bound must be a finite number ≥ 0 (got {value})"),
            );
        }
    }
    let thresholds = [
        ("gate.min_order", &spec.gate.min_order),
        ("gate.max_error", &spec.gate.max_error),
        (
            "gate.max_error_over_tolerance",
            &spec.gate.max_error_over_tolerance,
        ),
        ("cost_target", &spec.cost_target),
    ];
    for (table, entries) in thresholds {
        for (name, value) in entries {
            let key = format!("{table}.{name}");
            if Quantity::from_name(name).is_none() {
                return fail(key, "not a quantity: use rho, v, p or y".into());
            }
            if !(value.is_finite() && *value >= 0.0) {
                return fail(
                    key,
                    format!("the threshold must be a finite number ≥ 0 (got {value})"),
                );
            }
        }
    }
    let energy = spec.gate.max_energy_error;
    if !(energy.is_finite() && energy >= 0.0) {
        return fail(
            "gate.max_energy_error".into(),
            format!("the threshold must be a finite number ≥ 0 (got {energy})"),
        );
    }
    Ok(())
}

/// A scene file named by the study at `study` (relative to its folder),
/// read as the harness runs it, and its path; errors keyed `key`.
fn read_scene(study: &Path, key: &str, file: &Path) -> Result<(Scene, PathBuf), (String, String)> {
    let scene_file = study.parent().unwrap_or(Path::new(".")).join(file);
    let fail = |reason: String| (key.to_string(), reason);
    let scene_text = crate::table::read_input(&scene_file).map_err(|e| {
        fail(format!(
            "cannot read the scene file {}: {e}",
            scene_file.display()
        ))
    })?;
    let scene =
        simulation::parse_scene(&scene_text, &scene_file).map_err(|e| fail(e.to_string()))?;
    Ok((scene, scene_file))
}

/// Every variant of the study at `path` with its scene, checked at every
/// count it runs.
fn variants(spec: &StudySpec, path: &Path) -> Result<Vec<Variant>, (String, String)> {
    let (base, scene_file) = read_scene(path, "scene", &spec.scene)?;
    if spec.variants.is_empty() {
        for (list, counts) in [
            ("smoke_counts", &spec.smoke_counts),
            ("quick_counts", &spec.quick_counts),
            ("counts", &spec.counts),
        ] {
            check_scene_at_counts(&base, &scene_file, counts)
                .map_err(|reason| (list.to_string(), reason))?;
        }
        return Ok(vec![Variant {
            name: base.kernel.kind.name().to_string(),
            smoke_scene: smoke_scene(spec, &base, &scene_file)?,
            scene: base,
            gated: true,
            counts: None,
        }]);
    }
    let variant_specs = match &spec.scan {
        Some(scan) => scan.expand(&spec.variants),
        None => spec.variants.clone(),
    };
    let scanned = spec.scan.as_ref().map_or(1, |scan| scan.values.len());
    variant_specs
        .iter()
        .enumerate()
        .map(|(k, variant)| {
            // a scanned variant's errors are those of the study file's entry
            let k = k / scanned;
            let (own, own_file) = match &variant.scene {
                Some(file) => read_scene(path, &format!("variants[{k}].scene"), file)?,
                None => (base.clone(), scene_file.clone()),
            };
            let scene = apply_variant(&own, variant, &own_file)
                .map_err(|reason| (format!("variants[{k}].set"), reason))?;
            let counts = [
                ("smoke_counts", &spec.smoke_counts),
                ("quick_counts", &spec.quick_counts),
                ("counts", variant.counts.as_ref().unwrap_or(&spec.counts)),
            ];
            for (list, counts) in counts {
                check_scene_at_counts(&scene, &own_file, counts).map_err(|reason| {
                    (
                        list.to_string(),
                        format!("variant `{}`: {reason}", variant.name),
                    )
                })?;
            }
            if spec.axis() == Axis::Tolerance && variant.counts.is_some() {
                return Err((
                    format!("variants[{k}].counts"),
                    "a sweep of the tolerance runs at the scene's particle count".into(),
                ));
            }
            Ok(Variant {
                name: variant.name.clone(),
                smoke_scene: smoke_scene(spec, &scene, &own_file)?,
                scene,
                gated: variant.gated,
                counts: variant.counts.clone(),
            })
        })
        .collect()
}

/// What the study asks of its variants: an exact solution for the L1
/// errors of its quantities (or, without quantities, gauges to study),
/// kinetics to sweep the tolerance of, the variants its substep bounds
/// name, and a first variant whose scene, at every tier, has the same model
/// its `same_model` zoning asks for.
fn validate_variants(spec: &StudySpec, variants: &[Variant]) -> Result<(), (String, String)> {
    if let (Some(zoning), Some(first)) = (spec.same_model, variants.first()) {
        if !spec.quantities.is_empty() || spec.axis() == Axis::Tolerance {
            return Err((
                "same_model".into(),
                "only a study of gauges (quantities = [], a sweep of the particle count) \
                 shows the same model"
                    .into(),
            ));
        }
        for scene in [&first.scene, &first.smoke_scene] {
            check_same_model(scene, zoning).map_err(|error| match error {
                SameModelError::Zoning { key, reason } => (format!("same_model.{key}"), reason),
                other => ("same_model".to_string(), other.to_string()),
            })?;
        }
    }
    for v in variants {
        let (exact, gauges) = (v.scene.exact.is_some(), !v.scene.gauges.is_empty());
        if spec.quantities.is_empty() && !gauges {
            return Err((
                "quantities".into(),
                format!(
                    "variant `{}`: name at least one of rho, v, p, y (none only in a study of \
                     the scene's [[gauges]], which compares them with the Kingery–Bulmash \
                     fits where the scene names [kingery_bulmash])",
                    v.name
                ),
            ));
        }
        if !spec.quantities.is_empty() && !exact {
            return Err((
                "quantities".into(),
                format!(
                    "variant `{}`: its scene names no exact solution ([exact]) to measure \
                     L1 errors against",
                    v.name
                ),
            ));
        }
    }
    if spec.axis() == Axis::Tolerance {
        if let Some(v) = variants.iter().find(|v| v.scene.effects.kinetics.is_none()) {
            return Err((
                "tolerances".into(),
                format!(
                    "variant `{}`: its scene has no [effects.kinetics] whose tolerance to sweep",
                    v.name
                ),
            ));
        }
    }
    for (k, bound) in spec.gate.max_substeps.iter().enumerate() {
        let key = format!("gate.max_substeps[{k}]");
        for name in [&bound.variant, &bound.relative_to] {
            if !variants.iter().any(|v| &v.name == name) {
                return Err((key, format!("no variant named `{name}`")));
            }
        }
        if !(bound.factor > 0.0 && bound.factor.is_finite()) {
            return Err((
                format!("{key}.factor"),
                format!("must be positive and finite (got {})", bound.factor),
            ));
        }
    }
    Ok(())
}
