//! The Gresho–Chan vortex (P. M. Gresho and S. T. Chan, Int. J. Numer.
//! Methods Fluids 11 (1990) 621–659; in the form of Liska and Wendroff,
//! SIAM J. Sci. Comput. 25 (2003) 995–1017, §4.8): a steady 2D vortex of
//! uniform density whose pressure gradient balances the centripetal
//! acceleration, dp/dr = ρ v_φ²/r. The same functions give the initial
//! conditions and the reference profile.

/// The vortex with pressure `p_center` on its axis, in gas of ρ = 1 (the
/// pressure below balances v_φ(r) for that density only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GreshoVortex {
    pub p_center: f64,
}

/// The ring's inner and outer radii.
const INNER: f64 = 0.2;
const OUTER: f64 = 0.4;

impl GreshoVortex {
    /// The azimuthal velocity at distance `r` from the axis: a solid-body
    /// core, a ring where it falls linearly, and rest beyond.
    pub fn velocity(&self, r: f64) -> f64 {
        if r < INNER {
            5.0 * r
        } else if r < OUTER {
            2.0 - 5.0 * r
        } else {
            0.0
        }
    }

    /// The pressure at distance `r`: p_c plus ∫₀^r v_φ²/r' dr'.
    pub fn pressure(&self, r: f64) -> f64 {
        self.p_center
            + if r < INNER {
                12.5 * r * r
            } else if r < OUTER {
                4.0 - 20.0 * r + 12.5 * r * r + 4.0 * (5.0 * r).ln()
            } else {
                -2.0 + 4.0 * 2f64.ln()
            }
    }
}
