//! Programmed burn: the detonation front runs out from the origin at the
//! detonation speed D, and lights each particle at t_l = |x − origin| / D;
//! from then on the products' pressure acts, scaled by the reacted fraction F.
//!
//! The instantaneous switch sets F = 1 at t_l. The ramp (after Wilkins) lets
//! F grow as (t − t_l) D / (w h), over w smoothing lengths of front travel:
//! it spreads the pressure rise over a few particles, which keeps the front
//! from ringing at the cost of a slightly thicker reaction zone.
//!
//! The smoothed front pushes on explosive a kernel width ahead of it, so the
//! unreacted explosive must resist compression. It gets the products' JWL
//! less its pressure at the initial state, p_u = max(p(ρ, e) − p(ρ₀, e₀), 0):
//! zero at rest, as stiff as the products (sound speed 4.1 km/s for TNT,
//! below D, so no precursor outruns the front), and it cannot pull. A
//! particle's pressure is F p + (1 − F) p_u. Both modes also burn by
//! compression (Wilkins' beta burn): F ≥ (1 − V)/(1 − V_CJ), V = ρ₀/ρ, so a
//! particle squeezed towards the CJ volume reacts instead of piling up.
//! Without the stiff unreacted state the beta burn alone runs the front
//! ahead (over-driven at high N); without the beta burn the stiff state
//! alone lets compressed particles light late with a pressure spike.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BurnMode {
    Instant,
    Ramp,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burn {
    /// The detonation point, padded with zeros beyond the scene's dimension.
    pub origin: [f64; 3],
    pub speed: f64,
    pub mode: BurnMode,
    /// w, the ramp width in smoothing lengths (ramp mode only).
    pub ramp_width: f64,
    /// ρ₀ and V_CJ = ρ₀/ρ_CJ of the compression burn.
    pub rho0: f64,
    pub cj_volume: f64,
    /// p(ρ₀, e₀), the products' pressure at the explosive's initial state,
    /// which the unreacted explosive's pressure is measured from.
    pub initial_pressure: f64,
}

impl Burn {
    pub fn light_time(&self, position: &[f64]) -> f64 {
        let distance2: f64 = position
            .iter()
            .zip(&self.origin)
            .map(|(x, o)| (x - o).powi(2))
            .sum();
        distance2.sqrt() / self.speed
    }

    /// The reacted fraction at time t of a particle lit at `light_time`, at density ρ.
    #[inline]
    pub fn fraction(&self, t: f64, light_time: f64, h: f64, rho: f64) -> f64 {
        let compression = ((1.0 - self.rho0 / rho) / (1.0 - self.cj_volume)).clamp(0.0, 1.0);
        let programmed = match self.mode {
            BurnMode::Instant => {
                if t >= light_time {
                    1.0
                } else {
                    0.0
                }
            }
            BurnMode::Ramp => {
                ((t - light_time) * self.speed / (self.ramp_width * h)).clamp(0.0, 1.0)
            }
        };
        programmed.max(compression)
    }

    /// The pressure of a particle with reacted fraction F whose products
    /// would have pressure `products`.
    #[inline]
    pub fn pressure(&self, products: f64, fraction: f64) -> f64 {
        let unreacted = (products - self.initial_pressure).max(0.0);
        fraction * products + (1.0 - fraction) * unreacted
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tnt_burn() -> Burn {
        Burn {
            origin: [0.0; 3],
            speed: 6918.0,
            mode: BurnMode::Ramp,
            ramp_width: 3.0,
            rho0: 1630.0,
            cj_volume: 1630.0 / 2228.0,
            initial_pressure: 8.36e9,
        }
    }

    #[test]
    fn unreacted_explosive_is_stiff_but_cannot_pull() {
        let burn = tnt_burn();
        // reacted: the products' pressure, whatever its sign
        assert_eq!(burn.pressure(21e9, 1.0), 21e9);
        assert_eq!(burn.pressure(-1e8, 1.0), -1e8);
        // unreacted at its initial state: no pressure; compressed: the excess
        assert_eq!(burn.pressure(8.36e9, 0.0), 0.0);
        assert_eq!(burn.pressure(10.36e9, 0.0), 2e9);
        // expanded: no tension
        assert_eq!(burn.pressure(5e9, 0.0), 0.0);
        // half reacted: the mean
        assert_eq!(burn.pressure(10.36e9, 0.5), 0.5 * 10.36e9 + 0.5 * 2e9);
    }

    #[test]
    fn fraction_ramps_after_lighting_and_burns_on_compression() {
        let burn = tnt_burn();
        let h = 1e-4;
        let lit = 1e-6;
        assert_eq!(burn.fraction(0.5e-6, lit, h, 1630.0), 0.0);
        // a third of the ramp: one smoothing length of front travel
        let third = lit + h / burn.speed;
        assert!((burn.fraction(third, lit, h, 1630.0) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(burn.fraction(lit + 1e-6, lit, h, 1630.0), 1.0);
        // squeezed halfway to the CJ volume before lighting: half reacted
        let rho = 1630.0 / (1.0 - 0.5 * (1.0 - burn.cj_volume));
        assert!((burn.fraction(0.0, lit, h, rho) - 0.5).abs() < 1e-12);
        let instant = Burn {
            mode: BurnMode::Instant,
            ..burn
        };
        assert_eq!(instant.fraction(lit, lit, h, 1630.0), 1.0);
        assert_eq!(instant.fraction(0.99 * lit, lit, h, 1630.0), 0.0);
    }
}
