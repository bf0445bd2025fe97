//! The cell-list neighbour search and the neighbour list kept across steps,
//! against brute-force O(N²) oracles that use nothing but `Domain::separation`.

use crate::common;

use blastsph::domain::{Boundary, Domain};
use blastsph::neighbor_list::NeighborList;
use blastsph::neighbors::CellGrid;
use blastsph::solver::Solver;
use blastsph::space::Vector;

/// splitmix64: a tiny deterministic generator, so that every run sees the
/// same particle sets.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A point uniform in the box [lower, upper).
    fn point<const D: usize>(&mut self, lower: &Vector<D>, upper: &Vector<D>) -> Vector<D> {
        let mut x = Vector::zero();
        for k in 0..D {
            x[k] = self.range(lower[k], upper[k]);
            // rounding in range() may land exactly on upper
            if x[k] >= upper[k] {
                x[k] = lower[k];
            }
        }
        x
    }
}

fn domain<const D: usize>(upper: [f64; D], boundary: [Boundary; D]) -> Domain<D> {
    Domain {
        lower: Vector::zero(),
        upper: Vector(upper),
        boundary,
    }
}

fn shifted_domain<const D: usize>(
    lower: [f64; D],
    upper: [f64; D],
    boundary: [Boundary; D],
) -> Domain<D> {
    Domain {
        lower: Vector(lower),
        upper: Vector(upper),
        boundary,
    }
}

fn random_points<const D: usize>(rng: &mut Rng, domain: &Domain<D>, n: usize) -> Vec<Vector<D>> {
    (0..n)
        .map(|_| rng.point(&domain.lower, &domain.upper))
        .collect()
}

/// Every (j, r) with r = |separation(center, x_j)| < radius, in index order.
fn brute_force<const D: usize>(
    positions: &[Vector<D>],
    domain: &Domain<D>,
    center: &Vector<D>,
    radius: f64,
) -> Vec<(usize, f64)> {
    positions
        .iter()
        .enumerate()
        .filter_map(|(j, x)| {
            let r = domain.separation(center, x).norm();
            (r < radius).then_some((j, r))
        })
        .collect()
}

fn query<const D: usize>(
    grid: &CellGrid<D>,
    positions: &[Vector<D>],
    domain: &Domain<D>,
    center: &Vector<D>,
    radius: f64,
) -> Vec<(usize, f64)> {
    let mut found = Vec::new();
    grid.for_each_within(positions, domain, center, radius, |j, _, r| {
        found.push((j, r))
    });
    found
}

/// Pairs whose distance lies within `slack` of the radius may fairly be
/// reported either way (the grid compares r², the oracle r); none of the
/// random sets here has one, but ties on purpose-built lattices do.
const TIE: f64 = 1e-12;

/// Compares one query with the oracle: same set of particles, each once,
/// the same distances to 1e-12, and the same sequence when repeated.
fn check_query<const D: usize>(
    grid: &CellGrid<D>,
    positions: &[Vector<D>],
    domain: &Domain<D>,
    center: &Vector<D>,
    radius: f64,
    context: &str,
) -> usize {
    let found = query(grid, positions, domain, center, radius);
    let again = query(grid, positions, domain, center, radius);
    assert_eq!(
        found, again,
        "{context}: repeating the query changes the sequence"
    );

    let mut seen = vec![false; positions.len()];
    for &(j, r) in &found {
        assert!(j < positions.len(), "{context}: index {j} out of range");
        assert!(
            !seen[j],
            "{context}: particle {j} reported twice around {center:?}"
        );
        seen[j] = true;
        let exact = domain.separation(center, &positions[j]).norm();
        assert!(
            (r - exact).abs() <= 1e-12,
            "{context}: particle {j} reported at r = {r:e}, separation gives {exact:e}"
        );
        assert!(
            r < radius + TIE,
            "{context}: particle {j} at r = {r} is outside radius {radius}"
        );
    }
    let oracle = brute_force(positions, domain, center, radius);
    for &(j, r) in &oracle {
        assert!(
            seen[j] || radius - r <= TIE,
            "{context}: particle {j} at r = {r} (radius {radius}) around {center:?} was missed; \
             found {} of {} neighbours",
            found.len(),
            oracle.len()
        );
    }
    let mut in_oracle = vec![false; positions.len()];
    for &(j, _) in &oracle {
        in_oracle[j] = true;
    }
    for &(j, r) in &found {
        assert!(
            in_oracle[j] || r - radius >= -TIE,
            "{context}: particle {j} at r = {r} reported but not a neighbour"
        );
    }
    found.len()
}

/// Builds a grid and checks queries around every particle and around extra
/// centres, for each radius. Returns the total number of pairs found, so
/// callers can make sure the case was not vacuous.
fn check_all<const D: usize>(
    positions: &[Vector<D>],
    domain: &Domain<D>,
    cell_size: f64,
    radii: &[f64],
    extra_centers: &[Vector<D>],
    label: &str,
) -> usize {
    let grid = CellGrid::build(positions, domain, cell_size);
    // A second grid from the same input gives the same sequences.
    let rebuilt = CellGrid::build(positions, domain, cell_size);
    let mut pairs = 0;
    for &radius in radii {
        for (i, center) in positions.iter().chain(extra_centers).enumerate() {
            let context = format!("{label}, cell size {cell_size}, radius {radius}, centre #{i}");
            pairs += check_query(&grid, positions, domain, center, radius, &context);
            if i % 7 == 0 {
                assert_eq!(
                    query(&grid, positions, domain, center, radius),
                    query(&rebuilt, positions, domain, center, radius),
                    "{context}: a rebuilt grid gives another sequence"
                );
            }
        }
    }
    pairs
}

/// Random particles in a box, all boundaries `boundary`; radii from well
/// below the cell size to several cells (and, on periodic boxes, to just
/// under half the shortest side).
fn random_case<const D: usize>(
    seed: u64,
    upper: [f64; D],
    boundary: [Boundary; D],
    n: usize,
    label: &str,
) {
    let mut rng = Rng(seed);
    let domain = domain(upper, boundary);
    let positions = random_points(&mut rng, &domain, n);
    let extra: Vec<Vector<D>> = (0..20)
        .map(|_| rng.point(&domain.lower, &domain.upper))
        .collect();
    let shortest = upper.iter().copied().fold(f64::INFINITY, f64::min);
    let any_periodic = boundary.contains(&Boundary::Periodic);
    for cell_size in [
        0.1 * shortest,
        0.23 * shortest,
        0.4 * shortest,
        1.3 * shortest,
    ] {
        let mut radii = vec![
            0.03 * shortest,
            cell_size,
            0.17 * shortest,
            2.6 * cell_size,
            0.3 * shortest,
        ];
        if any_periodic {
            radii.push(0.4999 * shortest);
            radii.retain(|&r| r < 0.5 * shortest);
        } else {
            radii.push(0.8 * shortest);
        }
        let pairs = check_all(&positions, &domain, cell_size, &radii, &extra, label);
        assert!(
            pairs > 10 * n,
            "{label}: only {pairs} pairs found, the test is too weak"
        );
    }
}

use Boundary::{Open, Periodic, Wall};

#[test]
fn brute_force_1d() {
    random_case(1, [1.0], [Open], 300, "1D open");
    random_case(2, [1.0], [Periodic], 300, "1D periodic");
    random_case(3, [2.7], [Wall], 200, "1D wall");
}

#[test]
fn brute_force_2d() {
    random_case(11, [1.0, 0.7], [Open, Open], 400, "2D open");
    random_case(12, [1.0, 0.7], [Periodic, Periodic], 400, "2D periodic");
    random_case(
        13,
        [1.0, 0.7],
        [Periodic, Open],
        400,
        "2D periodic x, open y",
    );
    random_case(
        14,
        [0.6, 1.1],
        [Open, Periodic],
        300,
        "2D open x, periodic y",
    );
}

#[test]
fn brute_force_3d() {
    random_case(21, [1.0, 0.8, 1.3], [Open, Open, Open], 500, "3D open");
    random_case(
        22,
        [1.0, 0.8, 1.3],
        [Periodic, Periodic, Periodic],
        500,
        "3D periodic",
    );
    random_case(23, [1.0, 0.8, 1.3], [Periodic, Wall, Open], 400, "3D mixed");
}

/// A box that does not start at the origin, and periodic sides that the
/// cell size does not divide.
#[test]
fn brute_force_offset_box() {
    let mut rng = Rng(31);
    let domain = shifted_domain([-3.2, 5.0], [-1.1, 6.3], [Periodic, Periodic]);
    let positions = random_points(&mut rng, &domain, 400);
    let extra = random_points(&mut rng, &domain, 20);
    for cell_size in [0.07, 0.3, 0.61] {
        check_all(
            &positions,
            &domain,
            cell_size,
            &[0.05, 0.3, 0.64],
            &extra,
            "offset periodic box",
        );
    }
    let domain = shifted_domain([-3.2, 5.0], [-1.1, 6.3], [Open, Periodic]);
    for cell_size in [0.07, 0.3] {
        check_all(
            &positions,
            &domain,
            cell_size,
            &[0.05, 0.3, 0.64, 1.5],
            &extra,
            "offset mixed box",
        );
    }
}

/// Particles on a regular lattice, so that many lie exactly on cell faces
/// and on the periodic seam at `lower`, and many pairs sit exactly at the
/// radius (which the strict `<` excludes).
#[test]
fn brute_force_lattice() {
    let side = 12;
    let spacing = 1.0 / side as f64;
    let mut positions = Vec::new();
    for i in 0..side {
        for j in 0..side {
            positions.push(Vector([i as f64 * spacing, j as f64 * spacing]));
        }
    }
    for boundary in [[Periodic, Periodic], [Open, Open], [Periodic, Open]] {
        let domain = domain([1.0, 1.0], boundary);
        for cell_size in [spacing, 2.0 * spacing, 0.25] {
            // radii between lattice shells, and exactly on them
            let radii = [
                1.5 * spacing,
                2.5 * spacing,
                2.0 * spacing,
                3.0 * spacing,
                0.45,
            ];
            check_all(
                &positions,
                &domain,
                cell_size,
                &radii,
                &[],
                &format!("lattice {boundary:?}"),
            );
        }
    }
}

/// Most particles crowd one corner of an open domain, and a few strays are
/// far away: the grid must cap its cell count and still find everything.
fn clustered_case<const D: usize>(seed: u64, strays: &[[f64; D]]) {
    let mut rng = Rng(seed);
    let boundary = [Open; D];
    let domain = domain([1.0; D], boundary);
    let corner = domain_with(Vector::zero(), [0.05; D]);
    let mut positions = random_points(&mut rng, &corner, 600);
    // a second, denser knot inside the first
    positions.extend(random_points(
        &mut rng,
        &domain_with(Vector::zero(), [0.004; D]),
        100,
    ));
    let first_stray = positions.len();
    positions.extend(strays.iter().map(|&s| Vector(s)));
    // a few strays near each other, so that they have neighbours too
    positions.extend(strays.iter().map(|&s| {
        let mut x = Vector(s);
        x[0] += 0.003;
        x
    }));
    let mut extra: Vec<Vector<D>> = strays.iter().map(|&s| Vector(s) * 0.5).collect();
    extra.push(Vector([-1e4; D]));
    extra.push(Vector([2e4; D]));
    let label = format!("{D}D clustered");
    for cell_size in [0.004, 0.02] {
        let radii = [0.002, 0.01, 0.03, 0.2, 80.0];
        let pairs = check_all(&positions, &domain, cell_size, &radii, &extra, &label);
        assert!(pairs > 600 * 50);
        // each stray sees its twin
        let grid = CellGrid::build(&positions, &domain, cell_size);
        for s in first_stray..first_stray + strays.len() {
            let found = query(&grid, &positions, &domain, &positions[s], 0.01);
            let mut js: Vec<usize> = found.iter().map(|&(j, _)| j).collect();
            js.sort_unstable();
            assert_eq!(js, vec![s, s + strays.len()], "{label}: stray {s}");
        }
    }
}

fn domain_with<const D: usize>(lower: Vector<D>, upper: [f64; D]) -> Domain<D> {
    Domain {
        lower,
        upper: Vector(upper),
        boundary: [Open; D],
    }
}

#[test]
fn clustered_with_strays() {
    clustered_case::<1>(41, &[[50.0], [-30.0], [1234.5]]);
    clustered_case::<2>(42, &[[50.0, 0.0], [-30.0, 20.0], [1e3, 1e3], [0.02, 60.0]]);
    clustered_case::<3>(
        43,
        &[
            [50.0, 0.0, 0.0],
            [-30.0, 20.0, 7.0],
            [1e3, 1e3, 1e3],
            [0.0, 0.0, -75.0],
        ],
    );
}

/// Degenerate inputs: no particles, one particle, all particles at one point.
#[test]
fn degenerate_sets() {
    let domain = domain([1.0, 1.0], [Open, Open]);
    let empty: Vec<Vector<2>> = Vec::new();
    let grid = CellGrid::build(&empty, &domain, 0.1);
    assert!(query(&grid, &empty, &domain, &Vector([0.5, 0.5]), 0.3).is_empty());

    let one = vec![Vector([0.25, 0.75])];
    let grid = CellGrid::build(&one, &domain, 0.1);
    assert_eq!(
        query(&grid, &one, &domain, &Vector([0.25, 0.75]), 0.1),
        vec![(0, 0.0)]
    );
    assert!(query(&grid, &one, &domain, &Vector([0.5, 0.5]), 0.1).is_empty());

    let same = vec![Vector([0.3, 0.3]); 50];
    check_all(
        &same,
        &domain,
        0.1,
        &[1e-9, 0.1, 5.0],
        &[Vector([0.0, 0.0])],
        "coincident",
    );

    let periodic = self::domain([1.0, 1.0], [Periodic, Periodic]);
    let grid = CellGrid::build(&empty, &periodic, 0.1);
    assert!(query(&grid, &empty, &periodic, &Vector([0.5, 0.5]), 0.3).is_empty());
    check_all(
        &same,
        &periodic,
        0.1,
        &[1e-9, 0.1, 0.49],
        &[Vector([0.0, 0.0])],
        "coincident periodic",
    );
}

/// An open domain whose extent divided by the cell size makes the cell
/// count overflow `usize`: here 2²² cells per axis in 3D, 2⁶⁶ in all,
/// which wraps to 0 and passes the cap on the number of cells.
#[test]
fn huge_open_extent_does_not_overflow_the_cell_count() {
    let domain = domain([1.0; 3], [Open; 3]);
    let cell_size = 0.01;
    let far = ((1u64 << 22) as f64 - 0.5) * cell_size;
    let positions = vec![
        Vector([0.0; 3]),
        Vector([0.001, 0.0, 0.0]),
        Vector([far; 3]),
    ];
    let pairs = check_all(
        &positions,
        &domain,
        cell_size,
        &[0.005, 0.02, 1e9],
        &[],
        "huge extent",
    );
    // two close particles see each other and themselves, the far one itself
    assert_eq!(pairs, 2 * (2 * 2 + 1) + 3 * 3);
}

/// Each particle's reach: mostly alike, with a few wide ones (like the hot
/// particles of a blast) so that many pairs are covered by one side only.
fn random_reach(rng: &mut Rng, n: usize, typical: f64, widest: f64) -> Vec<f64> {
    (0..n)
        .map(|j| {
            if j % 37 == 0 {
                rng.range(2.0 * typical, widest)
            } else {
                rng.range(0.7 * typical, 1.3 * typical)
            }
        })
        .collect()
}

/// The particles a row must hold: j ≠ i closer than the wider of the two reaches.
fn oracle_row<const D: usize>(
    positions: &[Vector<D>],
    domain: &Domain<D>,
    reach: &[f64],
    i: usize,
) -> Vec<(usize, f64)> {
    let mut row: Vec<(usize, f64)> = (0..positions.len())
        .filter(|&j| j != i)
        .filter_map(|j| {
            let r = domain.separation(&positions[i], &positions[j]).norm();
            (r < reach[i].max(reach[j])).then_some((j, r))
        })
        .collect();
    row.sort_by_key(|&(j, _)| j);
    row
}

fn sorted_row<const D: usize>(
    list: &NeighborList<D>,
    positions: &[Vector<D>],
    domain: &Domain<D>,
    i: usize,
) -> Vec<(usize, f64)> {
    let mut row: Vec<(usize, f64)> = list
        .row(i, positions, domain)
        .map(|(j, dx, r)| {
            assert_eq!(dx, domain.separation(&positions[i], &positions[j]));
            (j, r)
        })
        .collect();
    row.sort_by_key(|&(j, _)| j);
    row
}

fn same_rows(found: &[(usize, f64)], expected: &[(usize, f64)], context: &str) {
    let indices = |row: &[(usize, f64)]| row.iter().map(|&(j, _)| j).collect::<Vec<_>>();
    assert_eq!(indices(found), indices(expected), "{context}: rows differ");
    for (&(j, r), &(_, exact)) in found.iter().zip(expected) {
        assert!(
            (r - exact).abs() <= 1e-12,
            "{context}: r_{j} = {r}, not {exact}"
        );
    }
}

/// Builds a list on random particles, checks every row against the oracle,
/// then moves the particles a little and a lot and checks what `update` says.
fn check_neighbor_list<const D: usize>(
    seed: u64,
    upper: [f64; D],
    boundary: [Boundary; D],
    n: usize,
    typical_reach: f64,
) {
    let mut rng = Rng(seed);
    let domain = domain(upper, boundary);
    let shortest = upper.iter().copied().fold(f64::INFINITY, f64::min);
    let positions = random_points(&mut rng, &domain, n);
    let reach = random_reach(&mut rng, n, typical_reach * shortest, 0.3 * shortest);
    let mut list = NeighborList::build(&positions, &domain, reach.clone());
    let label = format!("{D}D {boundary:?}");
    let mut pairs = 0;
    let mut one_sided = 0;
    for i in 0..n {
        assert_eq!(list.radius(i), reach[i]);
        let expected = oracle_row(&positions, &domain, &reach, i);
        pairs += expected.len();
        one_sided += expected.iter().filter(|&&(_, r)| r >= reach[i]).count();
        same_rows(
            &sorted_row(&list, &positions, &domain, i),
            &expected,
            &format!("{label}, row {i}"),
        );
    }
    assert!(
        pairs > 5 * n && one_sided > n / 10,
        "{label}: too few pairs to test"
    );
    // A segment's rows alone (a process's) are the whole list's, in order.
    for rows in [0..n / 3, n / 3..n / 2 + 7, n - 1..n, n / 2..n / 2] {
        let segment = NeighborList::build_rows(&positions, &domain, reach.clone(), rows.clone());
        assert_eq!(segment.rows(), rows);
        for i in rows {
            assert_eq!(
                segment.candidates(i),
                list.candidates(i),
                "{label}: row {i} of a segment"
            );
        }
    }

    // A small motion: every particle within `radius(i)` of i now is still in its row.
    let step = 0.1 * typical_reach * shortest;
    let moved: Vec<Vector<D>> = positions
        .iter()
        .map(|x| {
            let mut y = *x;
            for k in 0..D {
                y[k] += rng.range(-step, step) / (D as f64).sqrt();
            }
            let mut v = Vector::zero();
            domain.confine(&mut y, &mut v);
            y
        })
        .collect();
    let needed = |i: usize| 0.5 * reach[i];
    assert!(
        list.update(&moved, &domain, needed),
        "{label}: a small motion rebuilds"
    );
    for i in 0..n {
        assert!(list.radius(i) >= reach[i] - 2.0 * step && list.radius(i) < reach[i]);
        let found = sorted_row(&list, &moved, &domain, i);
        for &(j, r) in &found {
            let exact = domain.separation(&moved[i], &moved[j]).norm();
            assert!(
                (r - exact).abs() <= 1e-12,
                "{label}: stale distance in row {i}"
            );
        }
        for (j, x) in moved.iter().enumerate() {
            let r = domain.separation(&moved[i], x).norm();
            if j != i && r < list.radius(i) {
                assert!(
                    found.iter().any(|&(k, _)| k == j),
                    "{label}: {j} at {r} < radius {} is missing from row {i}",
                    list.radius(i)
                );
            }
        }
    }
    // A point (a gauge's) is covered, after the motion, only by the
    // particles `reaching` names: every j with |x_j − point| < needed(j).
    for _ in 0..20 {
        let point = rng.point(&domain.lower, &domain.upper);
        let reaching = list.reaching(&point, &domain);
        for (j, x) in moved.iter().enumerate() {
            if domain.separation(&point, x).norm() < needed(j) {
                assert!(
                    reaching.contains(&(j as u32)),
                    "{label}: {j} covers the point but is not among those reaching it"
                );
            }
        }
    }
    // A support wider than what is left of a reach needs a new list.
    assert!(!list.update(&moved, &domain, |i| reach[i]));
    // So does one particle moving across its skin.
    let mut jumped = moved.clone();
    jumped[n / 2][0] =
        domain.lower[0] + (jumped[n / 2][0] - domain.lower[0] + 0.2 * shortest) % upper[0];
    assert!(
        !list.update(&jumped, &domain, needed),
        "{label}: a jump went unnoticed"
    );
}

#[test]
fn neighbor_list_rows_against_brute_force() {
    check_neighbor_list(71, [1.0], [Open], 400, 0.02);
    check_neighbor_list(72, [1.0], [Periodic], 400, 0.02);
    check_neighbor_list(73, [1.0, 0.7], [Periodic, Periodic], 900, 0.06);
    check_neighbor_list(74, [1.0, 0.7], [Periodic, Open], 900, 0.06);
    check_neighbor_list(75, [1.0, 0.8, 1.3], [Open, Open, Open], 1500, 0.15);
    check_neighbor_list(
        76,
        [1.0, 0.8, 1.3],
        [Periodic, Periodic, Periodic],
        1500,
        0.15,
    );
}

#[test]
fn a_smoothing_length_that_outgrows_its_row_rebuilds_the_list_and_solves_again() {
    let dx = 1.0 / 200.0;
    // The list is built for the starting h; from half the solution the
    // Newton iteration must reach beyond it.
    let start = |h| {
        let (config, effects, particles) = common::gas_line(h);
        Solver::new(config, effects, particles).expect("a line of gas sets up")
    };
    let outgrowing = start(0.6 * dx);
    let settled = start(1.2 * dx);
    assert!(
        outgrowing.neighbor_list_builds() >= 2,
        "the list was built {} times",
        outgrowing.neighbor_list_builds()
    );
    assert_eq!(settled.neighbor_list_builds(), 1);
    let (a, b) = (outgrowing.particles(), settled.particles());
    for i in 0..a.len() {
        assert!(
            (a.h[i] - b.h[i]).abs() <= 1e-6 * b.h[i] && (a.rho[i] - b.rho[i]).abs() <= 1e-6,
            "particle {i}: h {} vs {}, rho {} vs {}",
            a.h[i],
            b.h[i],
            a.rho[i],
            b.rho[i]
        );
    }
}
