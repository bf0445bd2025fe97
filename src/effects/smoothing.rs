//! Summation density with the smoothing length tied to it,
//! h = η (m/ρ)^(1/D), solved per particle by Newton–Raphson, and the grad-h
//! factor Ω that keeps the momentum and energy equations conservative.

use crate::kernel::Kernel;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSmoothing {
    /// Relative change of h at which the iteration stops.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
}

fn default_tolerance() -> f64 {
    1e-6
}

/// Iterations before a particle's h is declared unsolvable.
pub const MAX_ITERATIONS: usize = 60;

/// One particle's density state at smoothing length h.
#[derive(Clone, Copy, Debug)]
pub struct DensityState {
    pub h: f64,
    pub rho: f64,
    pub omega: f64,
}

/// Σ_j m_j W(r_j, h) and Σ_j m_j ∂W/∂h over (mass, distance) pairs, the
/// particle itself included at r = 0.
#[inline]
pub fn density_sums<const D: usize>(
    kernel: &Kernel<D>,
    own_mass: f64,
    neighbours: impl Iterator<Item = (f64, f64)>,
    h: f64,
) -> (f64, f64) {
    let kernel = kernel.at(h);
    let (w0, dw0) = kernel.value_and_h_derivative(0.0);
    let mut rho = own_mass * w0;
    let mut drho_dh = own_mass * dw0;
    for (m, r) in neighbours {
        let (w, dw) = kernel.value_and_h_derivative(r);
        rho += m * w;
        drho_dh += m * dw;
    }
    (rho, drho_dh)
}

/// Ω = 1 + (h / (D ρ)) ∂ρ/∂h.
#[inline]
pub fn omega<const D: usize>(h: f64, rho: f64, drho_dh: f64) -> f64 {
    1.0 + h / (D as f64 * rho) * drho_dh
}

impl AdaptiveSmoothing {
    /// Solves ρ_sum(h) = m (η/h)^D for h, starting from `h0`; `sums(h)`
    /// returns (ρ, ∂ρ/∂h) at h. Returns the state and the iterations used,
    /// or `None` when the iteration does not settle.
    pub fn solve<const D: usize>(
        &self,
        mass: f64,
        eta: f64,
        h0: f64,
        mut sums: impl FnMut(f64) -> (f64, f64),
    ) -> Option<(DensityState, usize)> {
        let target = |h: f64| mass * (eta / h).powi(D as i32);
        let mut h = h0;
        for iteration in 1..=MAX_ITERATIONS {
            let (rho, drho_dh) = sums(h);
            let f = rho - target(h);
            let slope = drho_dh + D as f64 * target(h) / h;
            // The target falls as h^-D, faster than the sum, so slope > 0;
            // limit the step to keep a poor start from overshooting.
            let h_new = if slope > 0.0 {
                (h - f / slope).clamp(0.7 * h, 1.3 * h)
            } else if f > 0.0 {
                1.3 * h
            } else {
                0.7 * h
            };
            if (h_new - h).abs() <= self.tolerance * h {
                let state = DensityState {
                    h,
                    rho,
                    omega: omega::<D>(h, rho, drho_dh),
                };
                return Some((state, iteration));
            }
            h = h_new;
        }
        None
    }
}
