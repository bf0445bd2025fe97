//! Summation density, ρ_i = Σ_j m_j W(r_ij, h_i), and the grad-h factor Ω
//! that keeps the momentum and energy equations conservative when h varies.
//! The sums may instead weigh each particle by one, counting particles: the
//! number density n_i = Σ_j W(r_ij, h_i), with ρ_i = m_i n_i.

use crate::kernel::Kernel;
use serde::{Deserialize, Serialize};

/// What the density sums weigh each particle by (a scene's `density`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityEstimate {
    /// Its mass: ρ = Σ m W, standard SPH.
    #[default]
    Mass,
    /// One: ρ_i = m_i Σ_j W, so that each side of a contact reads its own
    /// density whatever the particles' mass ratio, and the pressure terms
    /// weigh by volumes, m_i a_i = −Σ_j [p_i/(Ω_i n_i²) ∇W_i + p_j/(Ω_j n_j²) ∇W_j]
    /// (Hu & Adams 2006, J. Comput. Phys. 213, 844; Hopkins 2013, MNRAS
    /// 428, 2840, with particle weights x = 1).
    Number,
}

impl DensityEstimate {
    /// The weight x of a particle of mass m in the sums.
    #[inline]
    pub fn weight(self, m: f64) -> f64 {
        match self {
            DensityEstimate::Mass => m,
            DensityEstimate::Number => 1.0,
        }
    }

    /// x/m of a particle of mass m: the kernel sum it reads is this times
    /// its density (1 with mass weights).
    #[inline]
    pub fn weight_per_mass(self, m: f64) -> f64 {
        self.weight(m) / m
    }
}

/// One particle's density state at smoothing length h.
#[derive(Clone, Copy, Debug)]
pub struct DensityState {
    /// The smoothing length.
    pub h: f64,
    /// The summation density ρ at h.
    pub rho: f64,
    /// The grad-h factor Ω at h.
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
