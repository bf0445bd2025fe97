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

/// The Gresho–Chan vortex (Gresho & Chan 1990; Liska & Wendroff 2003;
/// Springel 2010) at ρ = 1: a steady rotation whose centrifugal force the
/// pressure gradient balances, dp/dr = ρ v_φ²/r. The standard set-up has
/// the centre's pressure p_c = 5.
pub struct GreshoVortex;

impl GreshoVortex {
    /// The azimuthal speed v_φ at distance r from the centre.
    pub fn velocity(r: f64) -> f64 {
        if r < 0.2 {
            5.0 * r
        } else if r < 0.4 {
            2.0 - 5.0 * r
        } else {
            0.0
        }
    }

    /// The pressure at distance r for the centre's pressure `p_c`
    /// (continuous at 0.2 and 0.4, where it is p_c + 0.5 and
    /// p_c − 2 + 4 ln 2).
    pub fn pressure(r: f64, p_c: f64) -> f64 {
        if r < 0.2 {
            p_c + 12.5 * r * r
        } else if r < 0.4 {
            p_c + 4.0 - 20.0 * r + 12.5 * r * r + 4.0 * (5.0 * r).ln()
        } else {
            p_c - 2.0 + 4.0 * 2f64.ln()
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
                let v = GreshoVortex::velocity(r) / r;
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
                GreshoVortex::pressure(super::distance(x, center), p)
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
