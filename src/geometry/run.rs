//! The rod along a straight run: for a target running straight at a point E with heading h,
//! its position as a function of the distance still to go, T(ρ) = E − ρ·u(h) (ρ ≥ 0), the
//! exact set of ρ at which the rod at one heading is free, and a conservative subset at which
//! every heading of a fan [φa, φb] is free. The windows of `obstacle` are made of these.
//!
//! # The maths
//!
//! Let P be a convex shape attached to the target (the rod [0, Lss·u(φ)], or a triangle that
//! contains the fan of rods). P(ρ) = T(ρ) + P meets the interior of an edge e = [a, b]
//! transversally exactly when T(ρ) lies in the interior of the convex polygon
//! M_e = e ⊕ (−P) = conv{a − p, b − p : p a vertex of P}; along the ray T(ρ) that is an open
//! ρ-interval (clipping a line against a convex polygon). For the rod, an interior point of
//! M_e is a crossing of e's interior by the rod's interior, which enters forbidden space; the
//! other ways for a free rod to become blocked (the target itself entering forbidden space,
//! a vertex on the rod) happen only where T(ρ) or the rod's tip crosses an edge or on the
//! boundary of some M_e. So on each ρ-interval left after removing the open intervals and cut
//! at the ρ where T(ρ) or the tip crosses an edge (the tip's cuts matter for a rod along the
//! run that passes exactly through a vertex, on ∂M_e all the way), the rod's status is
//! constant and one exact test at its middle decides it ([`Environment::is_free`]). The result is the free set up to its boundary
//! points (isolated free points may be kept): a superset of the free ρ, as a *necessary*
//! window must be.
//!
//! For a fan, P is the triangle T(ρ) + conv{0, ℓ·u(φa), ℓ·u(φb)}, ℓ = Lss / cos((φb − φa)/2):
//! it contains every rod of the fan (the arc lies inside the chord's tangent line). Where no
//! edge meets the triangle's interior, that interior lies in one face of the workspace; if a
//! point of it is free (tested at the middle of each interval), the interior is free space
//! and every rod of the fan, lying in its closure, is in the closed free space (touching a
//! wall along the fan's side is allowed, as for a single rod). The open intervals are widened by
//! 10⁻⁹·Lss so that rounding errs on the blocked side: a subset of the free ρ, as a
//! *sufficient* window must be. An open interval shorter than 10⁻⁹·Lss is dropped instead: no
//! point of a chord is deeper in M_e than half its length, so the fan penetrates the edge by
//! less than 0.5·10⁻⁹·Lss there, a contact within the sweep tolerance (10⁻⁹·Lss), not a block.
//! (Widened, such a touch — the fan's side passing a vertex, the target running along a wall
//! in rounding — cut every fan's set at that instant and left no schedule at all.)

use super::{Environment, PointLocation};
use crate::plane::{unit, Vec2};

/// A closed interval [lo, hi] of distances still to go (hi may be +∞).
pub type RunInterval = (f64, f64);

/// The largest fan handled in one triangle (radians); wider fans are split.
const MAX_FAN: f64 = 0.5;

/// Slack, relative to Lss, by which the blocked intervals are widened (fans) or narrowed
/// (single rods) against rounding.
const SLACK: f64 = 1e-9;

impl Environment {
    /// The distances ρ ≥ 0 still to go at which the rod at angle `phi` is free, for a target
    /// at `end − ρ·u(heading)`: a superset of the exact free set that differs from it at
    /// most by boundary points (module documentation, "The maths").
    pub fn rod_free_along_run(&self, end: Vec2, heading: f64, phi: f64) -> Vec<RunInterval> {
        let shape = [Vec2::zeros(), unit(phi) * self.lss()];
        let blocked = self.blocked_along(end, heading, &shape, -SLACK * self.lss());
        let test = |p: Vec2| self.is_free(p, phi);
        // Also cut where the rod's tip crosses an edge: a rod along the run that passes
        // through a vertex enters forbidden space there without crossing an edge's interior.
        let tip = self.target_crossings(end + shape[1], -unit(heading));
        self.complement_tested(end, heading, &blocked, &tip, &test)
    }

    /// The distances ρ ≥ 0 still to go at which every rod angle of the fan [`phi_a`, `phi_b`]
    /// (counter-clockwise from `phi_a`, `phi_b` ≥ `phi_a`) is free, for a target at
    /// `end − ρ·u(heading)`: a subset of the exact set, erring on the blocked side.
    pub fn fan_free_along_run(
        &self,
        end: Vec2,
        heading: f64,
        phi_a: f64,
        phi_b: f64,
    ) -> Vec<RunInterval> {
        let width = (phi_b - phi_a).max(0.0);
        let parts = (width / MAX_FAN).ceil().max(1.0) as usize;
        let step = width / parts as f64;
        let mut free = vec![(0.0, f64::INFINITY)];
        for k in 0..parts {
            let a = phi_a + step * k as f64;
            free = intersect(&free, &self.fan_part(end, heading, a, a + step));
        }
        free
    }

    /// [`Environment::fan_free_along_run`] for a fan no wider than [`MAX_FAN`].
    fn fan_part(&self, end: Vec2, heading: f64, a: f64, b: f64) -> Vec<RunInterval> {
        let reach = self.lss() / (0.5 * (b - a)).cos();
        let shape = [Vec2::zeros(), unit(a) * reach, unit(b) * reach];
        let inner = (shape[1] + shape[2]) / 3.0;
        let blocked = self.blocked_along(end, heading, &shape, SLACK * self.lss());
        // The shape's interior (its centroid) must be free space; the target may touch.
        let test = |p: Vec2| {
            self.locate(p + inner) == PointLocation::Free
                && self.locate(p) != PointLocation::Forbidden
        };
        self.complement_tested(end, heading, &blocked, &[], &test)
    }

    /// Per edge (in the order of [`Environment::polygons`]), the open ρ-interval at which
    /// the rod at angle `phi` crosses the edge's interior transversally, narrowed by 10⁻⁹·Lss
    /// at both ends; `None` where it never does. The input of
    /// [`Environment::some_rod_free_along_run`].
    pub fn rod_crossings_along_run(
        &self,
        end: Vec2,
        heading: f64,
        phi: f64,
    ) -> Vec<Option<RunInterval>> {
        let shape = [Vec2::zeros(), unit(phi) * self.lss()];
        self.crossings_along(end, heading, &shape, -SLACK * self.lss())
    }

    /// A superset of the distances ρ ≥ 0 still to go at which *some* rod angle of a fan of
    /// width below π is free, given the fan's two side rods' [`rod_crossings_along_run`]
    /// (`a`, `b`): [0, ∞) minus the ρ at which one edge crosses both side rods, and minus
    /// the ρ at which the target is inside forbidden space.
    ///
    /// # The maths
    /// If one edge e crosses the interiors of both side rods, at p and q, the segment pq lies
    /// in e's relative interior and in the (convex) sector of the fan, at distance below Lss
    /// from the target and not through it; every rod between the sides meets pq, not
    /// parallel to it, so it crosses e's interior transversally and is blocked. Up to
    /// boundary points, which no motion of positive duration can use.
    ///
    /// [`rod_crossings_along_run`]: Environment::rod_crossings_along_run
    pub fn some_rod_free_along_run(
        &self,
        end: Vec2,
        heading: f64,
        a: &[Option<RunInterval>],
        b: &[Option<RunInterval>],
    ) -> Vec<RunInterval> {
        let blocked: Vec<RunInterval> = a
            .iter()
            .zip(b)
            .filter_map(|(x, y)| {
                let ((a0, a1), (b0, b1)) = ((*x)?, (*y)?);
                let (lo, hi) = (a0.max(b0), a1.min(b1));
                (lo < hi).then_some((lo, hi))
            })
            .collect();
        let test = |p: Vec2| self.locate(p) != PointLocation::Forbidden;
        self.complement_tested(end, heading, &blocked, &[], &test)
    }

    /// The open ρ-intervals at which `shape` (attached to the target) meets an edge's
    /// interior transversally, each widened by `slack` at both ends (narrowed if negative).
    fn blocked_along(
        &self,
        end: Vec2,
        heading: f64,
        shape: &[Vec2],
        slack: f64,
    ) -> Vec<RunInterval> {
        self.crossings_along(end, heading, shape, slack)
            .into_iter()
            .flatten()
            .collect()
    }

    /// [`Environment::blocked_along`] per edge, `None` for an edge never met.
    fn crossings_along(
        &self,
        end: Vec2,
        heading: f64,
        shape: &[Vec2],
        slack: f64,
    ) -> Vec<Option<RunInterval>> {
        let dir = -unit(heading);
        let mut out = Vec::new();
        for (_, poly) in self.polygons() {
            for j in 0..poly.len() {
                let (a, b) = poly.edge(j);
                let pts: Vec<Vec2> = shape.iter().flat_map(|p| [a - p, b - p]).collect();
                // Narrowed: kept if still open. Widened (a fan): an interval shorter than
                // `slack` is a penetration below slack/2 (no point of a chord is deeper than
                // half its length), a contact within the sweep tolerance, not a block.
                out.push(
                    clip_open(&hull(&pts), end, dir)
                        .filter(|(lo, hi)| hi - lo > (-2.0 * slack).max(slack))
                        .map(|(lo, hi)| (lo - slack, hi + slack)),
                );
            }
        }
        out
    }

    /// [0, ∞) minus the open `blocked` intervals, cut where the target crosses an edge and
    /// at `extra` cuts, each piece kept when `test` holds at its middle target position.
    fn complement_tested(
        &self,
        end: Vec2,
        heading: f64,
        blocked: &[RunInterval],
        extra: &[f64],
        test: &dyn Fn(Vec2) -> bool,
    ) -> Vec<RunInterval> {
        let dir = -unit(heading);
        let mut cuts = self.target_crossings(end, dir);
        cuts.extend_from_slice(extra);
        cuts.sort_by(f64::total_cmp);
        let mut pieces = subtract_open(&[(0.0, f64::INFINITY)], blocked);
        pieces = split_at(&pieces, &cuts);
        let mut out: Vec<RunInterval> = Vec::new();
        for (lo, hi) in pieces {
            let mid = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                lo + self.lss()
            };
            if test(end + dir * mid) {
                match out.last_mut() {
                    Some(last) if last.1 >= lo => last.1 = last.1.max(hi),
                    _ => out.push((lo, hi)),
                }
            }
        }
        out
    }

    /// The ρ > 0 at which the target `end + ρ·dir` crosses (or touches) an edge.
    fn target_crossings(&self, end: Vec2, dir: Vec2) -> Vec<f64> {
        let mut out = Vec::new();
        for (_, poly) in self.polygons() {
            for j in 0..poly.len() {
                let (a, b) = poly.edge(j);
                let e = b - a;
                let den = cross(dir, e);
                if den.abs() < 1e-300 {
                    continue;
                }
                let w = a - end;
                let rho = cross(w, e) / den;
                let mu = cross(w, dir) / den;
                if rho > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&mu) {
                    out.push(rho);
                }
            }
        }
        out
    }
}

/// The 2-D cross product a × b.
fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The convex hull of `pts`, counter-clockwise (Andrew's monotone chain).
fn hull(pts: &[Vec2]) -> Vec<Vec2> {
    let mut p = pts.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut h: Vec<Vec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        for &q in &p {
            while h.len() >= start + 2
                && cross(h[h.len() - 1] - h[h.len() - 2], q - h[h.len() - 2]) <= 0.0
            {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
        if pass == 0 {
            p.reverse();
        }
    }
    h
}

/// The open ρ-interval at which `origin + ρ·dir` (ρ ≥ 0) lies in the interior of the convex
/// polygon `h` (counter-clockwise), if any.
fn clip_open(h: &[Vec2], origin: Vec2, dir: Vec2) -> Option<RunInterval> {
    if h.len() < 3 {
        return None;
    }
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..h.len() {
        let (p, q) = (h[k], h[(k + 1) % h.len()]);
        let e = q - p;
        // Inside: cross(e, x − p) > 0, i.e. c0 + ρ·c1 > 0. A ray parallel to a side within
        // rounding of it runs along the boundary: not inside.
        let c0 = cross(e, origin - p);
        let c1 = cross(e, dir);
        let scale = e.norm() * (origin - p).norm().max(e.norm());
        if c1.abs() <= 1e-13 * e.norm() {
            if c0 <= 1e-13 * scale {
                return None;
            }
        } else if c1 > 0.0 {
            lo = lo.max(-c0 / c1);
        } else {
            hi = hi.min(-c0 / c1);
        }
    }
    (hi > lo && hi > 0.0).then_some((lo, hi))
}

/// The intersection of two sorted lists of disjoint closed intervals.
pub(crate) fn intersect(a: &[RunInterval], b: &[RunInterval]) -> Vec<RunInterval> {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let lo = a[i].0.max(b[j].0);
        let hi = a[i].1.min(b[j].1);
        if lo <= hi {
            out.push((lo, hi));
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

/// `set` (sorted, disjoint, closed) minus the union of the open intervals `holes`.
fn subtract_open(set: &[RunInterval], holes: &[RunInterval]) -> Vec<RunInterval> {
    let mut holes = holes.to_vec();
    holes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    for &(lo, hi) in set {
        let mut cur = lo;
        for &(a, b) in &holes {
            if b <= cur || a >= hi {
                continue;
            }
            if a >= cur {
                out.push((cur, a));
            }
            cur = cur.max(b);
        }
        if cur <= hi {
            out.push((cur, hi));
        }
    }
    out
}

/// Each interval of `set` cut at the sorted `cuts` inside it.
fn split_at(set: &[RunInterval], cuts: &[f64]) -> Vec<RunInterval> {
    let mut out = Vec::new();
    for &(lo, hi) in set {
        let mut cur = lo;
        for &c in cuts.iter().filter(|&&c| c > lo && c < hi) {
            out.push((cur, c));
            cur = c;
        }
        out.push((cur, hi));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A unit square obstacle [2, 3] × [−0.5, 0.5], rod length 1, in the open plane.
    fn square() -> Environment {
        let sq = vec![
            Vec2::new(2.0, -0.5),
            Vec2::new(3.0, -0.5),
            Vec2::new(3.0, 0.5),
            Vec2::new(2.0, 0.5),
        ];
        Environment::new(1.0, None, vec![sq]).unwrap()
    }

    /// Brute force: the rod's status on a fine grid of ρ agrees with the intervals away from
    /// their ends, for several headings and rod angles.
    #[test]
    fn rod_intervals_match_brute_force() {
        let env = square();
        let end = Vec2::new(0.0, 0.2);
        for hk in 0..12 {
            let heading = PI + 0.3 * hk as f64;
            for pk in 0..16 {
                let phi = 0.4 * pk as f64;
                let iv = env.rod_free_along_run(end, heading, phi);
                for k in 0..2000 {
                    let rho = 0.0031 * k as f64;
                    let p = end - unit(heading) * rho;
                    let inside = iv.iter().any(|&(a, b)| rho >= a - 1e-7 && rho <= b + 1e-7);
                    let near = iv
                        .iter()
                        .any(|&(a, b)| (rho - a).abs() < 1e-6 || (rho - b).abs() < 1e-6);
                    if !near {
                        assert_eq!(inside, env.is_free(p, phi), "h {heading} φ {phi} ρ {rho}");
                    }
                }
            }
        }
    }

    /// Every rod of a fan is free wherever the fan's set says so (brute force over the fan's
    /// angles), and the fan's set lies inside the single rod's set.
    #[test]
    fn fan_intervals_are_sufficient() {
        let env = square();
        let end = Vec2::new(0.0, 0.2);
        let mut kept = 0usize;
        for hk in 0..12 {
            let heading = PI + 0.3 * hk as f64;
            for pk in 0..16 {
                let (a, b) = (0.4 * pk as f64, 0.4 * pk as f64 + 0.05);
                let fan = env.fan_free_along_run(end, heading, a, b);
                for k in 0..1500 {
                    let rho = 0.004 * k as f64;
                    if fan.iter().any(|&(lo, hi)| rho >= lo && rho <= hi) {
                        kept += 1;
                        let p = end - unit(heading) * rho;
                        for m in 0..=20 {
                            assert!(env.is_free(p, a + (b - a) * m as f64 / 20.0));
                        }
                    }
                }
            }
        }
        assert!(
            kept > 100_000,
            "the fan sets are not trivially empty: {kept}"
        );
    }

    /// The some-rod set is necessary: wherever one of 21 rods of a fan is free, ρ is in it
    /// (brute force); and it excludes something (the square blocks whole fans).
    #[test]
    fn some_rod_intervals_are_necessary() {
        let env = square();
        let end = Vec2::new(0.0, 0.2);
        let mut excluded = 0usize;
        for hk in 0..12 {
            let heading = PI + 0.3 * hk as f64;
            for pk in 0..16 {
                let (a, b) = (0.4 * pk as f64, 0.4 * pk as f64 + 0.3);
                let set = env.some_rod_free_along_run(
                    end,
                    heading,
                    &env.rod_crossings_along_run(end, heading, a),
                    &env.rod_crossings_along_run(end, heading, b),
                );
                for k in 0..1500 {
                    let rho = 0.004 * k as f64;
                    if set
                        .iter()
                        .any(|&(lo, hi)| rho >= lo - 1e-7 && rho <= hi + 1e-7)
                    {
                        continue;
                    }
                    excluded += 1;
                    let p = end - unit(heading) * rho;
                    for m in 0..=20 {
                        let phi = a + (b - a) * m as f64 / 20.0;
                        assert!(!env.is_free(p, phi), "h {heading} φ {phi} ρ {rho}");
                    }
                }
            }
        }
        assert!(
            excluded > 1000,
            "the sets exclude almost nothing: {excluded}"
        );
    }

    /// A fan pointing into the square from its left is blocked from where the rod reaches it.
    #[test]
    fn fan_blocked_exactly_where_the_rod_reaches() {
        let env = square();
        // Target running at (1.5, 0) with heading 0, T(ρ) = (1.5 − ρ, 0); rods toward +x.
        let fan = env.fan_free_along_run(Vec2::new(1.5, 0.0), 0.0, -0.01, 0.01);
        // The rod reaches x = 2 when the target is at x ≥ 1 (ρ ≤ 0.5); the enclosing
        // triangle reaches exactly 1 along the middle rod.
        assert_eq!(fan.len(), 1);
        assert!((fan[0].0 - 0.5).abs() < 1e-8, "{fan:?}");
        assert!(fan[0].1.is_infinite());
        let rod = env.rod_free_along_run(Vec2::new(1.5, 0.0), 0.0, 0.0);
        assert_eq!(rod.len(), 1);
        assert!((rod[0].0 - 0.5).abs() < 1e-8, "{rod:?}");
    }
}
