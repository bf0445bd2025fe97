//! Velocity fields of a region beyond a uniform `v`: radial flow about a
//! centre (Noh's inflow) and the Gresho–Chan vortex, with the pressure that
//! balances it.

use serde::{Deserialize, Serialize};

/// A region's `velocity` table, e.g.
/// `velocity = { kind = "radial", speed = -1.0, center = [0.0, 0.0] }` or
/// `velocity = { kind = "gresho_vortex", center = [0.5, 0.5] }`. Distances
/// from `center` are Euclidean (not wrapped on periodic axes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum VelocityField {
    /// |v| = |speed| along the line through `center`: away from it when
    /// `speed` is positive (outflow), toward it when negative (inflow, Noh's
    /// problem); the particle at the centre is at rest.
    Radial { speed: f64, center: Vec<f64> },
    /// The Gresho–Chan vortex about `center` (2D only; [`GreshoVortex`]),
    /// counter-clockwise; the region's `p` is the pressure at the centre.
    GreshoVortex { center: Vec<f64> },
}

/// The Gresho–Chan vortex (P. M. Gresho and S. T. Chan, Int. J. Numer.
/// Methods Fluids 11 (1990) 621–659; in the form of Liska and Wendroff,
/// SIAM J. Sci. Comput. 25 (2003) 995–1017, §4.8): a steady 2D vortex of
/// uniform density whose pressure gradient balances the centripetal
/// acceleration, dp/dr = ρ v_φ²/r. The same functions give the initial
/// conditions and the reference profile (`exact::reference::Vortex`).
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

impl VelocityField {
    fn center(&self) -> &[f64] {
        match self {
            VelocityField::Radial { center, .. } | VelocityField::GreshoVortex { center } => center,
        }
    }

    /// The velocity at `x`.
    pub fn velocity(&self, x: &[f64]) -> Vec<f64> {
        let offset: Vec<f64> = x.iter().zip(self.center()).map(|(x, c)| x - c).collect();
        let r = offset.iter().map(|d| d * d).sum::<f64>().sqrt();
        if r == 0.0 {
            return vec![0.0; x.len()];
        }
        match self {
            VelocityField::Radial { speed, .. } => offset.iter().map(|d| speed * d / r).collect(),
            VelocityField::GreshoVortex { .. } => {
                // the velocity profile does not depend on the centre's pressure
                let v = GreshoVortex { p_center: 0.0 }.velocity(r) / r;
                vec![-v * offset[1], v * offset[0]]
            }
        }
    }

    /// The pressure at `x` of a region whose `p` is `p`: the vortex's
    /// balancing profile, else uniform.
    pub fn pressure(&self, p: f64, x: &[f64]) -> f64 {
        match self {
            VelocityField::Radial { .. } => p,
            VelocityField::GreshoVortex { center } => {
                GreshoVortex { p_center: p }.pressure(super::distance(x, center))
            }
        }
    }

    /// The first violated rule, with keys inside the `velocity` table; `rho`
    /// and `p` are the region's.
    pub(super) fn validate(
        &self,
        dim: usize,
        rho: f64,
        p: Option<f64>,
    ) -> Result<(), (String, String)> {
        super::check_axes(self.center(), dim, "center")?;
        match self {
            VelocityField::Radial { speed, .. } if !speed.is_finite() => {
                Err(("speed".into(), format!("must be finite (got {speed})")))
            }
            VelocityField::Radial { .. } => Ok(()),
            VelocityField::GreshoVortex { .. } if dim != 2 => Err((
                "kind".into(),
                format!("gresho_vortex is 2D only (dim = {dim})"),
            )),
            // the pressure grows outward from the centre's p, which is non-negative
            VelocityField::GreshoVortex { .. } if p.is_none() => Err((
                "kind".into(),
                "a gresho_vortex region gives p (the centre's pressure), not e".into(),
            )),
            VelocityField::GreshoVortex { .. } if rho != 1.0 => Err((
                "kind".into(),
                format!("the vortex's pressure balances it at rho = 1 only (got {rho})"),
            )),
            VelocityField::GreshoVortex { .. } => Ok(()),
        }
    }
}
