//! The Chapman–Jouguet state of a JWL explosive: the detonation speed and
//! the products' state at the sonic point of the Hugoniot.
//!
//! The products' Hugoniot from the unreacted explosive at rest
//! (v₀ = 1/ρ₀, p₀ = 0, internal energy e₀) is
//! `e − e₀ = ½ p (v₀ − v)` with `p = p_JWL(ρ, e)`. The JWL pressure is linear
//! in e (`p = p_cold(ρ) + ωρe`), so on the Hugoniot e is explicit in ρ:
//! `e = (e₀ + ½ p_cold Δv) / (1 − ½ ω (ρ/ρ₀ − 1))`. The Rayleigh line gives
//! `D² = v₀² p / (v₀ − v)`; the CJ point is its tangency with the Hugoniot
//! (minimum D), where the products leave the front at sound speed,
//! `D − u = c`. The sonic residual `(D ρ₀/ρ)² − c²` is positive on the weak
//! branch and negative on the strong one; it is scanned for sign changes on
//! a grid of compressions up to the Hugoniot's limit `ρ/ρ₀ = 1 + 2/ω` and each
//! bracket is bisected to round-off. The root with the smallest D wins.

use super::jwl::Jwl;

/// The Chapman–Jouguet state of a detonation from the unreacted explosive
/// at rest (ρ₀, p = 0), with detonation energy e₀ in its internal energy.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CjState {
    /// D, the speed of the front into the explosive at rest.
    pub detonation_speed: f64,
    /// Pressure of the products.
    pub p: f64,
    /// Density of the products.
    pub rho: f64,
    /// Particle velocity behind the front, lab frame, explosive at rest.
    pub u: f64,
    /// Specific internal energy of the products (J/kg).
    pub e: f64,
    /// Sound speed of the products.
    pub c: f64,
}

/// Why there is no CJ state or Taylor wave for the given data.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CjError {
    /// A JWL parameter out of its range.
    #[error("JWL parameter {name} must be {requirement}, got {value}")]
    InvalidParameter {
        /// The parameter's key (`a`, `r1`, `omega`, ...).
        name: &'static str,
        /// The range it must lie in.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// The detonation energy e₀ is not positive and finite.
    #[error("detonation energy e0 must be positive and finite, got {value}")]
    InvalidEnergy {
        /// The e₀ given.
        value: f64,
    },
    /// No CJ point: no Rayleigh line from the unreacted state touches the Hugoniot.
    #[error("no Rayleigh line from the unreacted state is tangent to the products' Hugoniot")]
    NoTangency,
    /// The CJ isentrope has no real sound speed, or u + c does not fall with ρ,
    /// where the Taylor wave needs it.
    #[error(
        "the CJ isentrope is unusable at rho = {rho}: no real sound speed, or u + c not \
         decreasing with rho"
    )]
    BadIsentrope {
        /// The density at which it fails.
        rho: f64,
    },
    /// The Taylor wave expands to the density floor without the products stopping.
    #[error("the Taylor wave does not bring the products to rest above rho = {rho}")]
    NoPlateau {
        /// The density below the floor that ended the integration.
        rho: f64,
    },
}

/// Grid points in the scan of the Hugoniot for brackets of the CJ point.
const HUGONIOT_SCAN: usize = 512;

fn validate(jwl: &Jwl, e0: f64) -> Result<(), CjError> {
    let checks: [(&'static str, f64, bool, &'static str); 6] = [
        ("a", jwl.a, jwl.a >= 0.0, "non-negative and finite"),
        ("b", jwl.b, jwl.b >= 0.0, "non-negative and finite"),
        ("r1", jwl.r1, jwl.r1 > 0.0, "positive and finite"),
        ("r2", jwl.r2, jwl.r2 > 0.0, "positive and finite"),
        ("omega", jwl.omega, jwl.omega > 0.0, "positive and finite"),
        ("rho0", jwl.rho0, jwl.rho0 > 0.0, "positive and finite"),
    ];
    for (name, value, ok, requirement) in checks {
        if !(ok && value.is_finite()) {
            return Err(CjError::InvalidParameter {
                name,
                requirement,
                value,
            });
        }
    }
    if !(e0 > 0.0 && e0.is_finite()) {
        return Err(CjError::InvalidEnergy { value: e0 });
    }
    Ok(())
}

/// A point of the products' Hugoniot at compression η = ρ/ρ₀.
#[derive(Clone, Copy, Debug)]
struct HugoniotPoint {
    rho: f64,
    e: f64,
    p: f64,
    /// D² of the Rayleigh line through this point.
    d2: f64,
    c2: f64,
}

impl HugoniotPoint {
    fn new(jwl: &Jwl, e0: f64, eta: f64) -> Self {
        let rho = eta * jwl.rho0;
        let cold = jwl.pressure(rho, 0.0);
        // v₀ − v
        let dv = (eta - 1.0) / (jwl.rho0 * eta);
        let e = (e0 + 0.5 * cold * dv) / (1.0 - 0.5 * jwl.omega * (eta - 1.0));
        let p = jwl.pressure(rho, e);
        let d2 = p * eta / (jwl.rho0 * (eta - 1.0));
        let c2 = jwl.sound_speed_squared(rho, e);
        Self { rho, e, p, d2, c2 }
    }

    /// (D − u)² − c² with D − u = D ρ₀/ρ: positive where the products leave
    /// the front supersonically (weak branch), negative on the strong one.
    fn sonic_residual(&self, eta: f64) -> f64 {
        self.d2 / (eta * eta) - self.c2
    }
}

/// The CJ state of `jwl` detonating with energy `e0` (J/kg).
pub fn chapman_jouguet(jwl: &Jwl, e0: f64) -> Result<CjState, CjError> {
    validate(jwl, e0)?;
    let eta_max = 1.0 + 2.0 / jwl.omega;
    let eta_at = |k: usize| 1.0 + (eta_max - 1.0) * k as f64 / HUGONIOT_SCAN as f64;
    let residual = |eta: f64| HugoniotPoint::new(jwl, e0, eta).sonic_residual(eta);

    let mut best: Option<(f64, HugoniotPoint)> = None;
    let mut previous = (eta_at(1), residual(eta_at(1)));
    for k in 2..HUGONIOT_SCAN {
        let eta = eta_at(k);
        let g = residual(eta);
        let (eta_prev, g_prev) = previous;
        previous = (eta, g);
        // A minimum of D² along the Hugoniot: supersonic below, subsonic above.
        if !(g_prev > 0.0 && g <= 0.0) {
            continue;
        }
        let (mut lo, mut hi) = (eta_prev, eta);
        if g < 0.0 {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if residual(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        // The end of the bracket whose residual is closer to zero.
        let eta_root = if residual(lo).abs() < residual(hi).abs() {
            lo
        } else {
            hi
        };
        let point = HugoniotPoint::new(jwl, e0, eta_root);
        if !(point.d2 > 0.0 && point.p > 0.0 && point.c2 > 0.0 && point.d2.is_finite()) {
            continue;
        }
        if best.is_none_or(|(_, b)| point.d2 < b.d2) {
            best = Some((eta_root, point));
        }
    }
    let (eta, point) = best.ok_or(CjError::NoTangency)?;
    let detonation_speed = point.d2.sqrt();
    Ok(CjState {
        detonation_speed,
        p: point.p,
        rho: point.rho,
        u: detonation_speed * (1.0 - 1.0 / eta),
        e: point.e,
        c: point.c2.sqrt(),
    })
}
