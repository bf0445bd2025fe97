//! What a run of a scene would take, estimated before it starts: its
//! memory against this machine's (`memory::Estimate`), and its time steps
//! from the initial signal speeds. The scene itself is valid on any
//! machine; whether a run of it is feasible is the harness's to say.

use crate::exact;
use crate::materials::MaterialState;
use crate::memory;
use crate::scene::Scene;

/// The most time steps a scene's initial state may need (estimated from
/// its signal speeds): beyond it a run takes days, or never ends.
const MAX_ESTIMATED_STEPS: f64 = 1e8;

/// The Courant number the shipped scenes run at, against which a small
/// one is named as the reason for a step count.
const USUAL_COURANT: f64 = 0.3;

/// Refuses a scene whose initial signal speeds (sound speed, flow and
/// perturbation) would need an absurd number of Courant steps.
fn check_step_count(scene: &Scene) -> Result<(), (String, String)> {
    let materials = &scene.materials();
    let h = scene.kernel.eta * scene.spacing();
    for (r, region) in scene.regions.iter().enumerate() {
        let id = region.material_id(materials).expect("validated material");
        let state = MaterialState::new(region.rho, region.energy(materials));
        let c = materials.evaluate(id, &state).c;
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let flow = region.v.as_deref().map_or(0.0, norm);
        let wiggle = region
            .perturbation
            .as_ref()
            .map_or(0.0, |p| p.amplitude.abs() * (scene.dim as f64).sqrt());
        let steps = scene.end_time * (c + flow + wiggle) / (scene.time_step.courant * h);
        // NaN (a material without a sound speed at rest) is not refused here
        if steps > MAX_ESTIMATED_STEPS {
            // the dominant factor: a Courant number far below the usual,
            // else the region's fastest signal
            let key = if steps * scene.time_step.courant / USUAL_COURANT <= MAX_ESTIMATED_STEPS {
                "time_step.courant".to_string()
            } else if wiggle > c.max(flow) {
                format!("regions[{r}].perturbation.amplitude")
            } else if flow > c {
                format!("regions[{r}].v")
            } else {
                format!("regions[{r}].rho")
            };
            return Err((
                key,
                format!(
                    "signal speed {:e} (sound speed {c:e}) needs about {steps:.1e} time steps \
                     to reach end_time, more than {MAX_ESTIMATED_STEPS:e}",
                    c + flow + wiggle
                ),
            ));
        }
    }
    Ok(())
}

/// The first estimate a run of `scene` fails, as (key, reason): its memory
/// on this machine, then its step count, then the memory of the runs its
/// reference makes; a warning where the run takes most of the memory.
pub fn check(scene: &Scene) -> Result<Option<String>, (String, String)> {
    let warning = memory::Estimate::of(scene).check(scene, memory::available_bytes())?;
    check_step_count(scene)?;
    // the runs the reference makes (a refined run) are sized by its own key
    for (run, key) in exact::runs(scene)? {
        memory::Estimate::of(&run)
            .check(&run, memory::available_bytes())
            .map_err(|(_, reason)| (key.to_string(), format!("the reference's run: {reason}")))?;
    }
    Ok(warning)
}
