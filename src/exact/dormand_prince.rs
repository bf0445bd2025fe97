//! The Dormand–Prince 5(4) step with its error estimate and step-size
//! control, for the similarity ODEs (`sedov`).

/// Relative and absolute step tolerances of the integration.
const RTOL: f64 = 1e-12;
const ATOL: f64 = 1e-12;

/// Step-size control of the 5th-order pair, err ~ h⁵: shrink a rejected
/// step (by a quarter when the error is not even finite)...
pub fn step_factor_after_rejection(err: f64) -> f64 {
    if err.is_finite() {
        (0.9 * err.powf(-0.2)).clamp(0.1, 0.9)
    } else {
        0.25
    }
}

/// ...and let an accepted one grow, at most fivefold.
pub fn step_factor_after_acceptance(err: f64) -> f64 {
    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
}

/// One Dormand–Prince 5(4) step of size `h` from `(t, y)` with `k1 = f(t, y)`:
/// the 5th-order solution, `f` at its end (for the next step) and the error
/// estimate scaled by the tolerances (accept when ≤ 1).
pub fn dormand_prince<F>(
    f: &F,
    t: f64,
    y: &[f64; 4],
    k1: &[f64; 4],
    h: f64,
) -> ([f64; 4], [f64; 4], f64)
where
    F: Fn(f64, &[f64; 4]) -> [f64; 4],
{
    let stage = |coef: &[(f64, &[f64; 4])]| -> [f64; 4] {
        std::array::from_fn(|i| y[i] + h * coef.iter().map(|(c, k)| c * k[i]).sum::<f64>())
    };
    let k2 = f(t + h / 5.0, &stage(&[(1.0 / 5.0, k1)]));
    let k3 = f(
        t + 3.0 * h / 10.0,
        &stage(&[(3.0 / 40.0, k1), (9.0 / 40.0, &k2)]),
    );
    let k4 = f(
        t + 4.0 * h / 5.0,
        &stage(&[(44.0 / 45.0, k1), (-56.0 / 15.0, &k2), (32.0 / 9.0, &k3)]),
    );
    let k5 = f(
        t + 8.0 * h / 9.0,
        &stage(&[
            (19372.0 / 6561.0, k1),
            (-25360.0 / 2187.0, &k2),
            (64448.0 / 6561.0, &k3),
            (-212.0 / 729.0, &k4),
        ]),
    );
    let k6 = f(
        t + h,
        &stage(&[
            (9017.0 / 3168.0, k1),
            (-355.0 / 33.0, &k2),
            (46732.0 / 5247.0, &k3),
            (49.0 / 176.0, &k4),
            (-5103.0 / 18656.0, &k5),
        ]),
    );
    let y_new = stage(&[
        (35.0 / 384.0, k1),
        (500.0 / 1113.0, &k3),
        (125.0 / 192.0, &k4),
        (-2187.0 / 6784.0, &k5),
        (11.0 / 84.0, &k6),
    ]);
    let k7 = f(t + h, &y_new);
    let mut err = 0.0_f64;
    for i in 0..4 {
        let e = h
            * (71.0 / 57600.0 * k1[i] - 71.0 / 16695.0 * k3[i] + 71.0 / 1920.0 * k4[i]
                - 17253.0 / 339200.0 * k5[i]
                + 22.0 / 525.0 * k6[i]
                - 1.0 / 40.0 * k7[i]);
        let scale = ATOL + RTOL * y[i].abs().max(y_new[i].abs());
        err = err.max((e / scale).abs());
    }
    if y_new.iter().chain(k7.iter()).any(|v| !v.is_finite()) {
        err = f64::NAN;
    }
    (y_new, k7, err)
}
