//! The rod's clearance c on the lattice: how far a configuration is from every blocked one.
//!
//! # Definition
//!
//! A configuration (T, φ) is blocked when T is a target position (in the free space or on
//! its boundary) and the rod there is not free. The clearance is the distance to the
//! nearest blocked configuration in the metric √(|ΔT|² + (Lss Δφ)²), capped:
//!
//! ```text
//! c(T, φ) = min(cap, min over blocked (T', φ') of √(|T − T'|² + Lss² d(φ, φ')²))
//! ```
//!
//! with d the angular distance. It is 0 exactly on the blocked set, 1-Lipschitz, and, unlike
//! the Euclidean distance from the rod to the walls, positive for a target standing on a
//! wall with its rod pointing away (that configuration is free: the target wins only when
//! the rod is not free).
//!
//! # Computation
//!
//! Per column T' the blocked rod angles are the complement of the exact free arcs
//! ([`Arena::free_angles`]), so g(T', φⱼ) = Lss · (angular distance from φⱼ to them) is
//! exact at every node (∞ when every angle is free; columns that are not target positions
//! hold no configuration, ∞ too). Minimising over T' on the lattice is then, per φ node, a
//! two-dimensional squared Euclidean distance transform of g², done exactly and separably
//! (Felzenszwalb and Huttenlocher's lower envelope of parabolas, along x then along y): the
//! blocked set is taken at the lattice's columns, so c is exact to within half a cell's
//! diagonal in T.
//!
//! # Robust freedom
//!
//! The lattice target stands on columns a cell apart, but a real target can walk at a gap
//! ε → 0 along a wall, where the rod must stay in the wall's outward half-plane, and round a
//! convex vertex in no time, where it must lie in the quadrant of the two edges' half-planes.
//! A column up to a cell from a wall sees neither (next to a vertex its free arc is the
//! vertex's wide one, 270° at a square's corner), so the lattice played a weaker target than
//! the real one and kept boxes that a hugging target wins (docs/synthesis.md, *A small
//! box*). Each column p therefore stands for the wall points a target at p reaches by
//! walking at most r = `hug` cells ([`hug_points`]: the nearest point of every edge within r
//! and the ends of the edge's chord in the disc, vertices within r and the points r − |v − p|
//! along their two edges, each only when the walk is free), and the rod at φ counts as free
//! at p only when it is free at p and at every such point:
//!
//! ```text
//! g(p, φⱼ) = min over q ∈ {p} ∪ hug_points(p, r) of Lss · (angular distance from φⱼ to the blocked angles at q)
//! ```
//!
//! **It errs towards lost.** g only decreases as points are added, c is the distance
//! transform of g (monotone), and the value iteration is monotone in c (V₀ = c, and the
//! operator takes minima of c and of V), so every node kept with `hug` > 0 is kept with
//! `hug` = 0 (tested). It samples the walls, where the free arcs shrink fastest as the target
//! moves, not the whole disc: a position in the disc's open part whose rod's far end reaches
//! a wall is covered by the threshold τ on V (c is 1-Lipschitz) as before. The radius is one
//! cell (not h/√2, the farthest any position lies from a column) because the lattice target
//! turning a corner passes columns up to about a cell from the vertex: measured with h/√2 and
//! straight walks only, boxes below the hugged side a* were still kept.

use rayon::prelude::*;

use super::lattice::Lattice;
use crate::game::arena::Arena;
use crate::geometry::Environment;
use crate::plane::{wrap_2pi, SafeArc, Vec2, ANGLE_EPS};

/// The clearance field: per column whether it is a target position, per node c (f32).
pub(super) struct Field {
    /// Per column: a target position (free space or its boundary).
    pub allowed: Vec<bool>,
    /// Per node: the clearance c, capped.
    pub clearance: Vec<f32>,
}

/// The clearance of every node of `lattice` in `arena` for rod length `lss`, capped at
/// `cap` (see the module docs).
pub(super) fn field(env: &Environment, lattice: &Lattice, lss: f64, cap: f64, hug: f64) -> Field {
    let nphi = lattice.nphi;
    let scale = lss / lattice.h;
    let columns: Vec<(bool, Vec<f64>)> = (0..lattice.columns())
        .into_par_iter()
        .map(|c| {
            let p = lattice.point(c);
            match env.free_angles(p) {
                None => (false, vec![f64::INFINITY; nphi]),
                Some(arcs) => (true, robust_gaps(env, p, &arcs, lattice, scale, hug)),
            }
        })
        .collect();
    let allowed = columns.iter().map(|c| c.0).collect();
    let squared: Vec<f64> = columns
        .into_iter()
        .flat_map(|c| c.1.into_iter().map(|g| g * g))
        .collect();
    let along_x = transform_rows(&squared, lattice);
    let both = transform_columns(&along_x, lattice);
    let h = lattice.h;
    let clearance = both
        .into_par_iter()
        .map(|d2| (h * d2.sqrt()).min(cap) as f32)
        .collect();
    Field { allowed, clearance }
}

/// Per φ node of the column at `p` with free arcs `arcs`: the angular gaps of
/// [`angular_gaps`] at `p` and at every wall point within `hug` of it that the target at `p`
/// can walk to ([`hug_points`]), the least of them per node (module docs, *Robust freedom*).
fn robust_gaps(
    env: &Environment,
    p: Vec2,
    arcs: &[SafeArc],
    lattice: &Lattice,
    scale: f64,
    hug: f64,
) -> Vec<f64> {
    let mut gaps = angular_gaps(arcs, lattice, scale);
    for q in hug_points(env, p, hug) {
        if let Some(there) = env.free_angles(q) {
            let at_q = angular_gaps(&there, lattice, scale);
            gaps.iter_mut().zip(at_q).for_each(|(g, h)| *g = g.min(h));
        }
    }
    gaps
}

/// The wall points a target at `p` reaches by walking at most `r`: per edge of the boundary
/// and the obstacles, its nearest point q to `p` when within `r`, and the two ends of the
/// edge's chord in the disc of radius `r` about `p`, q ± √(r² − d²) along the edge (d the
/// distance to the edge's line, clamped to the edge), each when the straight walk from `p`
/// to it is free; per vertex v within `r` in a free straight walk, v and the points
/// r − |v − p| along each of its two edges (round the corner). Empty for `r` ≤ 0; `p`
/// itself is not listed.
pub(super) fn hug_points(env: &Environment, p: Vec2, r: f64) -> Vec<Vec2> {
    let mut out = Vec::new();
    if r <= 0.0 {
        return out;
    }
    let mut keep = |q: Vec2| {
        if q != p && env.segment_is_free(p, q) {
            out.push(q);
        }
    };
    for (_, poly) in env.polygons() {
        let n = poly.len();
        for j in 0..n {
            let (a, b) = poly.edge(j);
            let len = (b - a).norm();
            if len == 0.0 {
                continue;
            }
            let t = (b - a) / len;
            let along = (p - a).dot(&t);
            let foot = along.clamp(0.0, len);
            if (a + t * foot - p).norm() > r {
                continue;
            }
            let d = (p - a).perp(&t).abs();
            let half = (r * r - d * d).max(0.0).sqrt();
            for s in [
                foot,
                (along - half).clamp(0.0, len),
                (along + half).clamp(0.0, len),
            ] {
                keep(a + t * s);
            }
        }
    }
    for (_, poly) in env.polygons() {
        let n = poly.len();
        for j in 0..n {
            let (v, next) = poly.edge(j);
            let prev = poly.edge(j + n - 1).0;
            let left = r - (v - p).norm();
            if left < 0.0 || !env.segment_is_free(p, v) {
                continue;
            }
            for w in [prev, next] {
                let len = (w - v).norm();
                if len > 0.0 {
                    out.push(v + (w - v) * (left.min(len) / len));
                }
            }
        }
    }
    out
}

/// Per φ node of one column with free arcs `arcs`: the angular distance to the nearest
/// blocked angle times `scale` (in cells), ∞ when every angle is free.
fn angular_gaps(arcs: &[SafeArc], lattice: &Lattice, scale: f64) -> Vec<f64> {
    (0..lattice.nphi)
        .map(|j| {
            let phi = lattice.angle(j);
            arcs.iter().find(|a| a.contains(phi)).map_or(0.0, |a| {
                if a.len() >= std::f64::consts::TAU - ANGLE_EPS {
                    f64::INFINITY
                } else {
                    let from = wrap_2pi(phi - a.start()).min(a.len());
                    scale * from.min(a.len() - from)
                }
            })
        })
        .collect()
}

/// The squared distance transform along x of every row and φ node of `f` (node layout).
fn transform_rows(f: &[f64], lattice: &Lattice) -> Vec<f64> {
    let (nx, nphi) = (lattice.nx, lattice.nphi);
    f.par_chunks(nx * nphi)
        .flat_map_iter(|row| {
            let mut out = vec![0.0; nx * nphi];
            let mut line = Envelope::new(nx);
            for j in 0..nphi {
                let input: Vec<f64> = (0..nx).map(|ix| row[ix * nphi + j]).collect();
                for (ix, d) in line.transform(&input).iter().enumerate() {
                    out[ix * nphi + j] = *d;
                }
            }
            out
        })
        .collect()
}

/// The squared distance transform along y of every column line and φ node of `f`.
fn transform_columns(f: &[f64], lattice: &Lattice) -> Vec<f64> {
    let (nx, ny, nphi) = (lattice.nx, lattice.ny, lattice.nphi);
    let lines: Vec<Vec<f64>> = (0..nx)
        .into_par_iter()
        .map(|ix| {
            let mut out = vec![0.0; ny * nphi];
            let mut line = Envelope::new(ny);
            for j in 0..nphi {
                let input: Vec<f64> = (0..ny).map(|iy| f[(iy * nx + ix) * nphi + j]).collect();
                for (iy, d) in line.transform(&input).iter().enumerate() {
                    out[iy * nphi + j] = *d;
                }
            }
            out
        })
        .collect();
    let mut out = vec![0.0; f.len()];
    for (ix, line) in lines.iter().enumerate() {
        for iy in 0..ny {
            let c = iy * nx + ix;
            out[c * nphi..(c + 1) * nphi].copy_from_slice(&line[iy * nphi..(iy + 1) * nphi]);
        }
    }
    out
}

/// The one-dimensional squared distance transform d(q) = min over p of (q − p)² + f(p), by
/// the lower envelope of the parabolas rooted at the finite f(p), with its scratch space.
struct Envelope {
    /// Roots of the envelope's parabolas.
    roots: Vec<usize>,
    /// Where each parabola starts to be the lowest.
    from: Vec<f64>,
    /// The transform.
    out: Vec<f64>,
}

impl Envelope {
    /// Scratch for lines of `n` samples.
    fn new(n: usize) -> Self {
        Envelope {
            roots: vec![0; n],
            from: vec![0.0; n + 1],
            out: vec![0.0; n],
        }
    }

    /// The transform of `f` (∞ entries hold no parabola; all ∞ gives ∞).
    fn transform(&mut self, f: &[f64]) -> &[f64] {
        let n = f.len();
        let mut k = 0usize;
        let mut any = false;
        for q in 0..n {
            if !f[q].is_finite() {
                continue;
            }
            if !any {
                any = true;
                self.roots[0] = q;
                self.from[0] = f64::NEG_INFINITY;
                self.from[1] = f64::INFINITY;
                continue;
            }
            let meet = |p: usize| {
                let (qf, pf) = (q as f64, p as f64);
                ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf))
            };
            let mut s = meet(self.roots[k]);
            while s <= self.from[k] {
                k -= 1;
                s = meet(self.roots[k]);
            }
            k += 1;
            self.roots[k] = q;
            self.from[k] = s;
            self.from[k + 1] = f64::INFINITY;
        }
        if !any {
            self.out.fill(f64::INFINITY);
            return &self.out;
        }
        let mut k = 0;
        for q in 0..n {
            while self.from[k + 1] < q as f64 {
                k += 1;
            }
            let d = q as f64 - self.roots[k] as f64;
            self.out[q] = d * d + f[self.roots[k]];
        }
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::Kinematics;

    /// Next to a square box's corner the robust freedom is the quadrant of the two edges'
    /// outward half-planes (by hand: box [0, 1]², the column (1.1, 0.95) right of the right
    /// edge and 0.11 from the vertex (1, 1), r = 0.25 reaches round it onto the top edge),
    /// while the column's own free arcs also hold the rod pointing north-west over the
    /// corner (free there: the rod's line x + y = 2.05 passes outside the vertex).
    #[test]
    fn a_column_next_to_a_corner_sees_the_quadrant() {
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(x, y)| Vec2::new(x, y));
        let env = Environment::new(1.0, None, vec![square.to_vec()]).unwrap();
        let k = Kinematics::new(1.0, 2.0, 1.0).unwrap();
        let lattice = Lattice::new(&env, &k, 0.25, 48, 1.0, 0.25);
        let p = Vec2::new(1.1, 0.95);
        let arcs = env.free_angles(p).unwrap();
        let scale = 1.0 / lattice.h;
        let plain = robust_gaps(&env, p, &arcs, &lattice, scale, 0.0);
        let robust = robust_gaps(&env, p, &arcs, &lattice, scale, 0.25);
        assert_eq!(plain, angular_gaps(&arcs, &lattice, scale));
        let north_west = 18; // 135°
        assert!(plain[north_west] > 0.0 && robust[north_west] == 0.0);
        for j in 0..lattice.nphi {
            let deg = lattice.angle(j).to_degrees();
            if deg > 1.0 && deg < 89.0 {
                assert!(robust[j] > 0.0, "{deg}° blocked");
            } else if deg > 91.0 && deg < 359.0 {
                assert_eq!(robust[j], 0.0, "{deg}° free");
            }
            assert!(robust[j] <= plain[j]);
        }
    }

    /// The envelope against brute force on lines with gaps (∞) and zeros.
    #[test]
    fn envelope_matches_brute_force() {
        let inf = f64::INFINITY;
        let lines: [Vec<f64>; 4] = [
            vec![inf, 0.0, inf, inf, 4.0, inf, 0.25, inf],
            vec![inf; 5],
            vec![9.0, 1.0, 0.0, 16.0, 2.5],
            vec![0.0],
        ];
        for f in &lines {
            let mut e = Envelope::new(f.len());
            let got = e.transform(f).to_vec();
            for (q, g) in got.iter().enumerate() {
                let want = f
                    .iter()
                    .enumerate()
                    .map(|(p, v)| (q as f64 - p as f64).powi(2) + v)
                    .fold(inf, f64::min);
                assert!(
                    (g - want).abs() < 1e-12 || (g.is_infinite() && want.is_infinite()),
                    "{f:?} at {q}: {g} vs {want}"
                );
            }
        }
    }
}
