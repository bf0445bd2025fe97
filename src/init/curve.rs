//! The order particles are stored in: along a Morton (Z-order) curve
//! through the domain, so that particles near in space are near in memory
//! and a particle's neighbours share the cache lines of its own data (the
//! glass comes out of its relaxation in random order).

/// Bits per axis of the curve's key: 64 bits shared by the axes, at most
/// 32 (4e9 cells along a line are plenty).
fn bits(dim: usize) -> u32 {
    (64 / dim as u32).min(32)
}

/// The Morton key of `x` in the box [lower, upper]: each coordinate's cell
/// index at 2^bits cells per axis, bits interleaved (axis 0 lowest).
pub fn morton_key(x: &[f64], lower: &[f64], upper: &[f64]) -> u64 {
    let dim = x.len();
    let bits = bits(dim);
    let cells = (1u64 << bits) as f64;
    let mut key = 0u64;
    for (axis, (&x, (&lo, &hi))) in x.iter().zip(lower.iter().zip(upper)).enumerate() {
        let cell = ((x - lo) / (hi - lo) * cells).clamp(0.0, cells - 1.0) as u64;
        for bit in 0..bits {
            key |= ((cell >> bit) & 1) << (bit as usize * dim + axis);
        }
    }
    key
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_axis_keeps_the_order_of_x() {
        let keys: Vec<u64> = [0.0, 0.1, 0.5, 0.99]
            .iter()
            .map(|&x| morton_key(&[x], &[0.0], &[1.0]))
            .collect();
        assert!(keys.windows(2).all(|w| w[0] < w[1]), "{keys:?}");
    }

    #[test]
    fn two_axes_visit_the_quadrants_in_z_order() {
        let quadrant = |x: f64, y: f64| morton_key(&[x, y], &[0.0, 0.0], &[1.0, 1.0]);
        let keys = [
            quadrant(0.25, 0.25),
            quadrant(0.75, 0.25),
            quadrant(0.25, 0.75),
            quadrant(0.75, 0.75),
        ];
        assert!(keys.windows(2).all(|w| w[0] < w[1]), "{keys:?}");
        // points outside the box fall in its edge cells
        assert_eq!(quadrant(-1.0, -1.0), 0);
        assert_eq!(quadrant(2.0, 2.0), u64::MAX);
    }
}
