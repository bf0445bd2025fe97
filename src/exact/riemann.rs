//! Exact Riemann solver for the 1D Euler equations of an ideal gas, after
//! Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4.
//!
//! The star-region pressure is the root of the pressure function
//! `f(p) = f_L(p) + f_R(p) + (v_R - v_L)`, found by Newton–Raphson; the
//! solution at any `(x, t)` then follows from the self-similar wave pattern.

use std::fmt;

/// Density, velocity and pressure of a gas state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Primitive {
    pub rho: f64,
    pub v: f64,
    pub p: f64,
}

/// The region between the two nonlinear waves: pressure and velocity are
/// shared, density jumps across the contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarRegion {
    pub p: f64,
    pub v: f64,
    pub rho_left: f64,
    pub rho_right: f64,
}

/// Which initial state a validation error refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Left => "left",
            Side::Right => "right",
        })
    }
}

/// Why a Riemann problem has no solution this solver can give.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RiemannError {
    #[error("{side} density must be positive and finite, got {value}")]
    InvalidDensity { side: Side, value: f64 },
    #[error("{side} velocity must be finite, got {value}")]
    InvalidVelocity { side: Side, value: f64 },
    #[error("{side} pressure must be non-negative and finite, got {value}")]
    InvalidPressure { side: Side, value: f64 },
    #[error("ratio of specific heats gamma must be finite and greater than 1, got {value}")]
    InvalidGamma { value: f64 },
    #[error("initial discontinuity position must be finite, got {value}")]
    InvalidPosition { value: f64 },
    #[error("{side} sound speed must be real: c^2 = {c2} at the given density and pressure")]
    InvalidSoundSpeed { side: Side, c2: f64 },
    #[error(
        "the initial states generate vacuum: velocity jump v_R - v_L = {du} reaches the \
         pressure positivity limit {critical} (the two sides' escape speeds, 2 c / (gamma - 1) \
         for an ideal gas)"
    )]
    Vacuum { du: f64, critical: f64 },
    #[error("Newton iteration for the star pressure did not converge in {iterations} iterations")]
    NoConvergence { iterations: usize },
}

/// A 1D ideal-gas Riemann problem with its star region solved up front.
///
/// The fields are public for reading; changing them does not update the
/// cached star region, so build a new problem with [`RiemannProblem::new`].
#[derive(Clone, Debug)]
pub struct RiemannProblem {
    pub left: Primitive,
    pub right: Primitive,
    pub gamma: f64,
    /// Position of the initial discontinuity.
    pub x0: f64,
    star: StarRegion,
}

/// Relative change in p between Newton steps at which the root is accepted;
/// convergence is quadratic, so the accepted iterate is at machine precision.
const PRESSURE_TOLERANCE: f64 = 1e-12;
const MAX_ITERATIONS: usize = 100;
/// Smallest starting pressure, relative to the problem's pressure scale.
const GUESS_FLOOR: f64 = 1e-6;

impl RiemannProblem {
    /// Validates the data and solves for the star region.
    ///
    /// Pressures may be zero (cold gas), densities must be positive, and the
    /// states must not generate vacuum.
    pub fn new(
        left: Primitive,
        right: Primitive,
        gamma: f64,
        x0: f64,
    ) -> Result<Self, RiemannError> {
        if !(gamma > 1.0 && gamma.is_finite()) {
            return Err(RiemannError::InvalidGamma { value: gamma });
        }
        validate(&left, Side::Left)?;
        validate(&right, Side::Right)?;
        if !x0.is_finite() {
            return Err(RiemannError::InvalidPosition { value: x0 });
        }
        let star = solve_star(&left, &right, gamma)?;
        Ok(Self {
            left,
            right,
            gamma,
            x0,
            star,
        })
    }

    pub fn star(&self) -> StarRegion {
        self.star
    }

    /// The exact solution at position `x` and time `t`.
    ///
    /// At `t == 0` this is the initial state (left for `x <= x0`); points
    /// exactly on a wave belong to the state on its left.
    ///
    /// # Panics
    /// If `t` is negative or NaN.
    pub fn sample(&self, x: f64, t: f64) -> Primitive {
        assert!(t >= 0.0, "sample time must be non-negative, got {t}");
        if t == 0.0 {
            return if x <= self.x0 { self.left } else { self.right };
        }
        let s = (x - self.x0) / t;
        let star = self.star;
        if s <= star.v {
            let star_left = Primitive {
                rho: star.rho_left,
                v: star.v,
                p: star.p,
            };
            sample_left_wave(&self.left, &star_left, s, self.gamma)
        } else {
            // Mirroring x -> -x turns the right wave into a left wave.
            let star_right = Primitive {
                rho: star.rho_right,
                v: -star.v,
                p: star.p,
            };
            mirror(sample_left_wave(
                &mirror(self.right),
                &star_right,
                -s,
                self.gamma,
            ))
        }
    }
}

pub(crate) fn validate(state: &Primitive, side: Side) -> Result<(), RiemannError> {
    if !(state.rho > 0.0 && state.rho.is_finite()) {
        return Err(RiemannError::InvalidDensity {
            side,
            value: state.rho,
        });
    }
    if !state.v.is_finite() {
        return Err(RiemannError::InvalidVelocity {
            side,
            value: state.v,
        });
    }
    if !(state.p >= 0.0 && state.p.is_finite()) {
        return Err(RiemannError::InvalidPressure {
            side,
            value: state.p,
        });
    }
    Ok(())
}

fn mirror(state: Primitive) -> Primitive {
    Primitive {
        v: -state.v,
        ..state
    }
}

fn sound_speed(state: &Primitive, gamma: f64) -> f64 {
    (gamma * state.p / state.rho).sqrt()
}

fn solve_star(left: &Primitive, right: &Primitive, gamma: f64) -> Result<StarRegion, RiemannError> {
    let (c_left, c_right) = (sound_speed(left, gamma), sound_speed(right, gamma));
    let du = right.v - left.v;
    // Pressure positivity condition: beyond this jump the two rarefactions
    // cannot meet and a vacuum opens between them.
    let critical = 2.0 / (gamma - 1.0) * (c_left + c_right);
    // Cold gas at rest on both sides (critical = 0) has no waves at all.
    if du == 0.0 && critical == 0.0 {
        return Ok(StarRegion {
            p: 0.0,
            v: left.v,
            rho_left: left.rho,
            rho_right: right.rho,
        });
    }
    if du >= critical {
        return Err(RiemannError::Vacuum { du, critical });
    }

    let mut p = initial_guess(left, right, c_left, c_right, gamma);
    for _ in 0..MAX_ITERATIONS {
        let (f_left, df_left) = wave_curve(left, c_left, p, gamma);
        let (f_right, df_right) = wave_curve(right, c_right, p, gamma);
        let newton = p - (f_left + f_right + du) / (df_left + df_right);
        // f is increasing and concave, so Newton from below the root never
        // overshoots it; a step to p <= 0 can only start above the root, and
        // shrinking p eventually lands below it.
        let next = if newton > 0.0 { newton } else { 0.1 * p };
        if (next - p).abs() <= PRESSURE_TOLERANCE * next {
            let (f_left, _) = wave_curve(left, c_left, next, gamma);
            let (f_right, _) = wave_curve(right, c_right, next, gamma);
            return Ok(StarRegion {
                p: next,
                v: 0.5 * (left.v + right.v) + 0.5 * (f_right - f_left),
                rho_left: star_density(left, next, gamma),
                rho_right: star_density(right, next, gamma),
            });
        }
        p = next;
    }
    Err(RiemannError::NoConvergence {
        iterations: MAX_ITERATIONS,
    })
}

/// Toro's adaptive starting value: the linearised (PVRS) estimate where it
/// is reliable, else the two-rarefaction or two-shock approximation.
fn initial_guess(
    left: &Primitive,
    right: &Primitive,
    c_left: f64,
    c_right: f64,
    gamma: f64,
) -> f64 {
    let du = right.v - left.v;
    let (p_min, p_max) = (left.p.min(right.p), left.p.max(right.p));
    // Newton needs p > 0; for cold gas the kinetic term sets the scale. The
    // scale is positive because the all-cold, no-collision case is vacuum.
    let floor = GUESS_FLOOR * p_max.max(0.5 * (left.rho + right.rho) * du * du);
    let p_pv = (0.5 * (left.p + right.p)
        - 0.125 * du * (left.rho + right.rho) * (c_left + c_right))
        .max(0.0);

    let guess = if p_max <= 2.0 * p_min && (p_min..=p_max).contains(&p_pv) {
        p_pv
    } else if p_pv < p_min {
        // Exact when both waves are rarefactions; p_min > 0 here.
        let z = (gamma - 1.0) / (2.0 * gamma);
        let numerator = c_left + c_right - 0.5 * (gamma - 1.0) * du;
        let denominator = c_left / left.p.powf(z) + c_right / right.p.powf(z);
        (numerator / denominator).powf(1.0 / z)
    } else {
        let p0 = p_pv.max(floor);
        let g = |state: &Primitive| {
            let (a, b) = shock_constants(state, gamma);
            (a / (p0 + b)).sqrt()
        };
        let (g_left, g_right) = (g(left), g(right));
        (g_left * left.p + g_right * right.p - du) / (g_left + g_right)
    };
    guess.max(floor)
}

/// Toro's A_K and B_K for the shock branch of the pressure function.
fn shock_constants(state: &Primitive, gamma: f64) -> (f64, f64) {
    (
        2.0 / ((gamma + 1.0) * state.rho),
        (gamma - 1.0) / (gamma + 1.0) * state.p,
    )
}

/// Toro's f_K and its derivative: the velocity change across the wave that
/// takes `state` to pressure `p` (a shock if p rises, else a rarefaction).
fn wave_curve(state: &Primitive, c: f64, p: f64, gamma: f64) -> (f64, f64) {
    if p > state.p {
        let (a, b) = shock_constants(state, gamma);
        let q = (a / (p + b)).sqrt();
        let jump = p - state.p;
        (jump * q, q * (1.0 - 0.5 * jump / (p + b)))
    } else {
        let ratio = p / state.p;
        let z = (gamma - 1.0) / (2.0 * gamma);
        (
            2.0 * c / (gamma - 1.0) * (ratio.powf(z) - 1.0),
            ratio.powf(-(gamma + 1.0) / (2.0 * gamma)) / (state.rho * c),
        )
    }
}

fn star_density(state: &Primitive, p_star: f64, gamma: f64) -> f64 {
    if p_star > state.p {
        // Shock Hugoniot, written without dividing by p_K so that cold gas
        // (p_K = 0) gives the strong-shock compression (gamma+1)/(gamma-1).
        let g = (gamma - 1.0) / (gamma + 1.0);
        state.rho * (p_star + g * state.p) / (g * p_star + state.p)
    } else {
        state.rho * (p_star / state.p).powf(1.0 / gamma)
    }
}

/// The solution at similarity coordinate `s = (x - x0) / t` left of the
/// contact, given the undisturbed `state` and the adjacent `star` state.
fn sample_left_wave(state: &Primitive, star: &Primitive, s: f64, gamma: f64) -> Primitive {
    if star.p > state.p {
        let shock_speed = state.v
            - (((gamma + 1.0) * star.p + (gamma - 1.0) * state.p) / (2.0 * state.rho)).sqrt();
        return if s <= shock_speed { *state } else { *star };
    }
    let c = sound_speed(state, gamma);
    let head = state.v - c;
    let tail = star.v - sound_speed(star, gamma);
    if s <= head {
        *state
    } else if s >= tail {
        *star
    } else {
        // Inside the fan the left-going characteristic through (x, t) has
        // speed v - c = s, and the Riemann invariant v + 2c/(gamma-1) is that
        // of the undisturbed state; the flow is isentropic.
        let c_fan = (2.0 * c + (gamma - 1.0) * (state.v - s)) / (gamma + 1.0);
        let ratio = c_fan / c;
        Primitive {
            rho: state.rho * ratio.powf(2.0 / (gamma - 1.0)),
            v: s + c_fan,
            p: state.p * ratio.powf(2.0 * gamma / (gamma - 1.0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GAMMA: f64 = 1.4;

    fn state(rho: f64, v: f64, p: f64) -> Primitive {
        Primitive { rho, v, p }
    }

    fn problem(left: Primitive, right: Primitive) -> RiemannProblem {
        RiemannProblem::new(left, right, GAMMA, 0.0).unwrap()
    }

    fn sod() -> RiemannProblem {
        RiemannProblem::new(state(1.0, 0.0, 1.0), state(0.125, 0.0, 0.1), GAMMA, 0.5).unwrap()
    }

    /// Asserts `actual` rounds to `quoted` in its last quoted decimal.
    fn assert_quoted(what: &str, actual: f64, quoted: &str) {
        let decimals = quoted.split_once('.').map_or(0, |(_, frac)| frac.len());
        let expected: f64 = quoted.parse().unwrap();
        let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
        assert!(
            (actual - expected).abs() <= half_unit,
            "{what}: {actual} does not round to {quoted}"
        );
    }

    fn assert_rel(what: &str, actual: f64, expected: f64, tol: f64) {
        assert!(
            (actual - expected).abs() <= tol * expected.abs().max(1e-300),
            "{what}: {actual} vs {expected} (relative tolerance {tol})"
        );
    }

    fn assert_star(name: &str, star: StarRegion, [p, v, rho_left, rho_right]: [&str; 4]) {
        assert_quoted(&format!("{name} p*"), star.p, p);
        assert_quoted(&format!("{name} u*"), star.v, v);
        assert_quoted(&format!("{name} rho*L"), star.rho_left, rho_left);
        assert_quoted(&format!("{name} rho*R"), star.rho_right, rho_right);
    }

    #[test]
    fn star_states_match_toro_tests_1_to_4() {
        // Toro Table 4.1 (initial data) and Table 4.3 (exact star values).
        let cases = [
            (
                "test 1",
                state(1.0, 0.0, 1.0),
                state(0.125, 0.0, 0.1),
                ["0.30313", "0.92745", "0.42632", "0.26557"],
            ),
            (
                "test 2",
                state(1.0, -2.0, 0.4),
                state(1.0, 2.0, 0.4),
                ["0.00189", "0.00000", "0.02185", "0.02185"],
            ),
            (
                "test 3",
                state(1.0, 0.0, 1000.0),
                state(1.0, 0.0, 0.01),
                ["460.894", "19.5975", "0.57506", "5.99924"],
            ),
            (
                "test 4",
                state(1.0, 0.0, 0.01),
                state(1.0, 0.0, 100.0),
                ["46.0950", "-6.19633", "5.99242", "0.57511"],
            ),
        ];
        for (name, left, right, quoted) in cases {
            assert_star(name, problem(left, right).star(), quoted);
        }
    }

    #[test]
    fn star_state_matches_toro_test_5() {
        let quoted = ["1691.64", "8.68975", "14.2823", "31.0426"];
        // Test 5 collides the shocked states of tests 3 and 4. Toro's star
        // values come from the unrounded states: his 6-digit inputs give
        // p* = 1691.647 and u* = 8.68977 instead.
        let test_3 = problem(state(1.0, 0.0, 1000.0), state(1.0, 0.0, 0.01)).star();
        let test_4 = problem(state(1.0, 0.0, 0.01), state(1.0, 0.0, 100.0)).star();
        let left = state(test_3.rho_right, test_3.v, test_3.p);
        let right = state(test_4.rho_left, test_4.v, test_4.p);
        assert_star("test 5", problem(left, right).star(), quoted);

        let tabulated = problem(
            state(5.99924, 19.5975, 460.894),
            state(5.99242, -6.19633, 46.0950),
        )
        .star();
        assert_rel("test 5 p*, tabulated input", tabulated.p, 1691.64, 1e-5);
        assert_rel("test 5 u*, tabulated input", tabulated.v, 8.68975, 1e-5);
    }

    #[test]
    fn star_pressure_is_a_root_of_the_pressure_function() {
        let sod = sod();
        let star = sod.star();
        let f = |s: &Primitive| wave_curve(s, sound_speed(s, GAMMA), star.p, GAMMA).0;
        let residual = f(&sod.left) + f(&sod.right) + sod.right.v - sod.left.v;
        assert!(residual.abs() < 1e-14, "residual {residual}");
    }

    #[test]
    fn uniform_state_is_its_own_star_state() {
        let uniform = state(2.0, 0.3, 1.5);
        let star = problem(uniform, uniform).star();
        assert_rel("p*", star.p, 1.5, 1e-14);
        assert_rel("u*", star.v, 0.3, 1e-14);
        assert_rel("rho*L", star.rho_left, 2.0, 1e-14);
        assert_rel("rho*R", star.rho_right, 2.0, 1e-14);
    }

    #[test]
    fn cold_gas_collision_gives_two_strong_shocks() {
        let (left, right) = (state(1.0, 1.0, 0.0), state(2.0, -1.0, 0.0));
        let star = problem(left, right).star();
        // With p_K = 0 each shock obeys p* = (v_K - u*)^2 rho_K (gamma+1)/2.
        let a = |s: &Primitive| 2.0 / ((GAMMA + 1.0) * s.rho);
        let du = right.v - left.v;
        let p_exact = du * du / (a(&left).sqrt() + a(&right).sqrt()).powi(2);
        assert_rel("p*", star.p, p_exact, 1e-12);
        let compression = (GAMMA + 1.0) / (GAMMA - 1.0);
        assert_rel("rho*L", star.rho_left, compression * left.rho, 1e-12);
        assert_rel("rho*R", star.rho_right, compression * right.rho, 1e-12);
    }

    #[test]
    fn far_field_and_initial_time_give_the_initial_states() {
        let sod = sod();
        assert_eq!(sod.sample(-10.0, 0.2), sod.left);
        assert_eq!(sod.sample(10.0, 0.2), sod.right);
        assert_eq!(sod.sample(0.4, 0.0), sod.left);
        assert_eq!(sod.sample(0.5, 0.0), sod.left);
        assert_eq!(sod.sample(0.6, 0.0), sod.right);
    }

    #[test]
    fn contact_has_continuous_pressure_and_velocity() {
        let sod = sod();
        let star = sod.star();
        let t = 0.2;
        let contact = sod.x0 + star.v * t;
        let (before, after) = (sod.sample(contact - 1e-6, t), sod.sample(contact + 1e-6, t));
        assert_eq!((before.p, before.v), (star.p, star.v));
        assert_eq!((after.p, after.v), (star.p, star.v));
        assert_eq!(before.rho, star.rho_left);
        assert_eq!(after.rho, star.rho_right);
    }

    /// Samples the fan between `head` and `tail` (similarity speeds) that
    /// connects `outer` to `inner`, checking it is a simple isentropic wave.
    fn check_fan(
        problem: &RiemannProblem,
        outer: Primitive,
        inner: Primitive,
        head: f64,
        tail: f64,
    ) {
        let t = 0.15;
        let entropy = |s: &Primitive| s.p / s.rho.powf(GAMMA);
        let between = |v: f64, a: f64, b: f64| a.min(b) < v && v < a.max(b);
        // Left fans carry the invariant v + 2c/(gamma-1), right fans v - 2c/(gamma-1).
        let sign = if head < tail { 1.0 } else { -1.0 };
        let invariant = |s: &Primitive| s.v + sign * 2.0 * sound_speed(s, GAMMA) / (GAMMA - 1.0);
        for k in 1..10 {
            let speed = head + (tail - head) * k as f64 / 10.0;
            let w = problem.sample(problem.x0 + speed * t, t);
            assert!(
                between(w.rho, outer.rho, inner.rho),
                "rho {} at speed {speed}",
                w.rho
            );
            assert!(between(w.p, outer.p, inner.p), "p {} at speed {speed}", w.p);
            assert!(between(w.v, outer.v, inner.v), "v {} at speed {speed}", w.v);
            assert_rel("p / rho^gamma", entropy(&w), entropy(&outer), 1e-12);
            assert_rel("Riemann invariant", invariant(&w), invariant(&outer), 1e-12);
            // The fan's characteristics pass through the origin.
            assert_rel(
                "characteristic speed",
                w.v - sign * sound_speed(&w, GAMMA),
                speed,
                1e-12,
            );
        }
        let edge = 1e-9;
        let near_tail = problem.sample(problem.x0 + (tail - (tail - head) * edge) * t, t);
        assert_rel("fan tail continuity", near_tail.rho, inner.rho, 1e-6);
    }

    #[test]
    fn sod_rarefaction_fan_is_isentropic_between_head_and_tail() {
        let sod = sod();
        let star = sod.star();
        let inner = state(star.rho_left, star.v, star.p);
        let head = -sound_speed(&sod.left, GAMMA);
        let tail = star.v - sound_speed(&inner, GAMMA);
        check_fan(&sod, sod.left, inner, head, tail);
    }

    #[test]
    fn both_fans_of_the_123_problem_are_isentropic() {
        let p = problem(state(1.0, -2.0, 0.4), state(1.0, 2.0, 0.4));
        let star = p.star();
        let left_inner = state(star.rho_left, star.v, star.p);
        let right_inner = state(star.rho_right, star.v, star.p);
        check_fan(
            &p,
            p.left,
            left_inner,
            p.left.v - sound_speed(&p.left, GAMMA),
            star.v - sound_speed(&left_inner, GAMMA),
        );
        check_fan(
            &p,
            p.right,
            right_inner,
            p.right.v + sound_speed(&p.right, GAMMA),
            star.v + sound_speed(&right_inner, GAMMA),
        );
    }

    #[test]
    fn sod_shock_satisfies_rankine_hugoniot() {
        let sod = sod();
        let star = sod.star();
        let t = 0.2;
        // Locate the shock from the sampler alone, by bisection on the jump.
        let (mut lo, mut hi) = (sod.x0 + star.v * t + 1e-9, sod.x0 + 10.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if sod.sample(mid, t) == sod.right {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let speed = (hi - sod.x0) / t;
        let (behind, ahead) = (sod.sample(lo, t), sod.sample(hi, t));
        assert_eq!(behind, state(star.rho_right, star.v, star.p));
        assert_eq!(ahead, sod.right);

        let mass = |w: &Primitive| w.rho * (w.v - speed);
        let momentum = |w: &Primitive| w.rho * w.v * (w.v - speed) + w.p;
        let energy = |w: &Primitive| {
            let e = w.p / (GAMMA - 1.0) + 0.5 * w.rho * w.v * w.v;
            e * (w.v - speed) + w.p * w.v
        };
        assert_rel("mass flux", mass(&behind), mass(&ahead), 1e-12);
        assert_rel("momentum flux", momentum(&behind), momentum(&ahead), 1e-12);
        assert_rel("energy flux", energy(&behind), energy(&ahead), 1e-12);
    }

    #[test]
    fn mirrored_problem_gives_mirrored_solution() {
        // Toro test 3 puts a rarefaction left and a shock right; its mirror
        // image exercises the opposite branches of the sampler.
        let (left, right) = (state(1.0, 0.0, 1000.0), state(1.0, 0.0, 0.01));
        let original = problem(left, right);
        let mirrored = problem(mirror(right), mirror(left));
        let (a, b) = (original.star(), mirrored.star());
        assert_eq!(
            (a.p, a.rho_left, a.rho_right),
            (b.p, b.rho_right, b.rho_left)
        );
        assert_eq!(a.v, -b.v);
        let t = 0.012;
        for k in -50..=50 {
            let x = 0.01 * k as f64 + 0.001;
            let (w, m) = (original.sample(x, t), mirror(mirrored.sample(-x, t)));
            assert_rel("rho", m.rho, w.rho, 1e-12);
            assert_rel("p", m.p, w.p, 1e-12);
            assert!(
                (m.v - w.v).abs() <= 1e-12 * a.v,
                "v at {x}: {} vs {}",
                m.v,
                w.v
            );
        }
    }

    #[test]
    fn vacuum_generating_states_are_rejected() {
        let err = RiemannProblem::new(state(1.0, -4.0, 0.4), state(1.0, 4.0, 0.4), GAMMA, 0.0)
            .unwrap_err();
        let RiemannError::Vacuum { du, critical } = err else {
            panic!("expected a vacuum error, got {err:?}");
        };
        assert_eq!(du, 8.0);
        assert_rel(
            "critical jump",
            critical,
            10.0 * (GAMMA * 0.4_f64).sqrt(),
            1e-14,
        );
        assert!(err_message(state(1.0, -4.0, 0.4), state(1.0, 4.0, 0.4)).contains("vacuum"));
    }

    fn err_message(left: Primitive, right: Primitive) -> String {
        RiemannProblem::new(left, right, GAMMA, 0.0)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn non_physical_input_is_rejected_with_the_offending_value() {
        let good = state(1.0, 0.0, 1.0);
        let new = |left, right, gamma, x0| RiemannProblem::new(left, right, gamma, x0).unwrap_err();
        assert_eq!(
            new(state(0.0, 0.0, 1.0), good, GAMMA, 0.0),
            RiemannError::InvalidDensity {
                side: Side::Left,
                value: 0.0
            }
        );
        assert_eq!(
            new(good, state(-1.0, 0.0, 1.0), GAMMA, 0.0),
            RiemannError::InvalidDensity {
                side: Side::Right,
                value: -1.0
            }
        );
        assert_eq!(
            new(good, state(1.0, 0.0, -0.5), GAMMA, 0.0),
            RiemannError::InvalidPressure {
                side: Side::Right,
                value: -0.5
            }
        );
        assert_eq!(
            new(state(1.0, f64::INFINITY, 1.0), good, GAMMA, 0.0),
            RiemannError::InvalidVelocity {
                side: Side::Left,
                value: f64::INFINITY
            }
        );
        assert!(matches!(
            new(state(1.0, 0.0, f64::NAN), good, GAMMA, 0.0),
            RiemannError::InvalidPressure { side: Side::Left, value } if value.is_nan()
        ));
        assert_eq!(
            new(good, good, 1.0, 0.0),
            RiemannError::InvalidGamma { value: 1.0 }
        );
        assert_eq!(
            new(good, good, GAMMA, f64::NEG_INFINITY),
            RiemannError::InvalidPosition {
                value: f64::NEG_INFINITY
            }
        );

        assert_eq!(
            err_message(good, state(1.0, 0.0, -0.5)),
            "right pressure must be non-negative and finite, got -0.5"
        );
        assert_eq!(
            err_message(state(0.0, 0.0, 1.0), good),
            "left density must be positive and finite, got 0"
        );
        assert_eq!(
            new(good, good, 0.9, 0.0).to_string(),
            "ratio of specific heats gamma must be finite and greater than 1, got 0.9"
        );
    }

    #[test]
    #[should_panic(expected = "non-negative")]
    fn sampling_before_the_initial_time_panics() {
        sod().sample(0.5, -1.0);
    }
}
