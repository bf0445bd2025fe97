//! Summation density, ρ_i = Σ_j m_j W(r_ij, h_i), and the grad-h factor Ω
//! that keeps the momentum and energy equations conservative when h varies.

use crate::kernel::Kernel;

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
