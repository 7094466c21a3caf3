//! The free arcs A(p) of the module documentation: the blocked arc of each edge in reach,
//! the half-circle or wedge blocked at a target on an edge or vertex, and their complement as
//! closed arcs labelled with the feature the rod touches at each end ([`Contact`]).

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt;

use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};

use super::environment::{crosses_ray, in_box, EdgeData};
use super::{Contact, Environment, PointLocation, ReflexVertex};
use crate::plane::{on_arc, wrap_2pi, SafeArc, Vec2, ANGLE_EPS};

/// One closed free arc of rod angles, counter-clockwise from `start` to `end`, with
/// `start` in [0, 2π) and `end` in (start, start + 2π]. A full circle is 0 → 2π with no
/// contacts.
///
/// Its output form (`Serialize`) is `start_deg`, `end_deg` ([`FreeArc::start_deg`],
/// [`FreeArc::end_deg`]), `start_contact` and `end_contact`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeArc {
    pub(super) start: f64,
    pub(super) end: f64,
    pub(super) start_contact: Option<Contact>,
    pub(super) end_contact: Option<Contact>,
}

impl FreeArc {
    /// The full circle of angles.
    pub const FULL: FreeArc = FreeArc {
        start: 0.0,
        end: TAU,
        start_contact: None,
        end_contact: None,
    };

    /// Start angle in [0, 2π) (radians).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// End angle in (start, start + 2π] (radians, not wrapped).
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Angular length in (0, 2π].
    pub fn len(&self) -> f64 {
        self.end - self.start
    }

    /// Start angle in degrees, in [0°, 360°).
    pub fn start_deg(&self) -> f64 {
        self.start.to_degrees()
    }

    /// End angle in degrees: the start's plus the length's, so that `end_deg − start_deg`
    /// is the length in degrees.
    pub fn end_deg(&self) -> f64 {
        self.start_deg() + self.len().to_degrees()
    }

    /// Always false: free arcs have positive length. Present for API symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        self.end <= self.start
    }

    /// What the rod touches at the start angle (`None` for the full circle).
    pub fn start_contact(&self) -> Option<Contact> {
        self.start_contact
    }

    /// What the rod touches at the end angle (`None` for the full circle).
    pub fn end_contact(&self) -> Option<Contact> {
        self.end_contact
    }

    /// True for the full circle.
    pub fn is_full(&self) -> bool {
        self.len() >= TAU - ANGLE_EPS
    }

    /// True when `phi` (mod 2π) lies on the closed arc.
    pub fn contains(&self, phi: f64) -> bool {
        on_arc(phi, self.start, self.len())
    }

    /// The arc as an engine goal ([`SafeArc`]).
    pub fn as_safe_arc(&self) -> SafeArc {
        // start < end ≤ start + 2π and both finite, so this cannot fail.
        SafeArc::new(self.start, self.end).unwrap_or_else(|_| unreachable!("free arcs are valid"))
    }

    /// Length of the overlap of two closed arcs (0 when disjoint). For two full circles
    /// it is 2π.
    pub fn overlap(&self, other: &FreeArc) -> f64 {
        arc_overlap(self.start, self.len(), other.start, other.len())
    }
}

impl Serialize for FreeArc {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut arc = s.serialize_struct("FreeArc", 4)?;
        arc.serialize_field("start_deg", &self.start_deg())?;
        arc.serialize_field("end_deg", &self.end_deg())?;
        arc.serialize_field("start_contact", &self.start_contact)?;
        arc.serialize_field("end_contact", &self.end_contact)?;
        arc.end()
    }
}

/// The free arcs A(p) at one target position, counter-clockwise by start angle.
#[derive(Clone, Default)]
pub struct FreeArcs {
    location: Option<PointLocation>,
    arcs: Vec<FreeArc>,
    blocked: Vec<Blocked>,
}

impl fmt::Debug for FreeArcs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FreeArcs")
            .field("location", &self.location())
            .field("arcs", &self.arcs)
            .finish()
    }
}

impl PartialEq for FreeArcs {
    fn eq(&self, other: &Self) -> bool {
        self.location == other.location && self.arcs == other.arcs
    }
}

impl FreeArcs {
    /// The arcs, ordered by start angle. Empty when the target is in forbidden space or no
    /// rod fits.
    pub fn arcs(&self) -> &[FreeArc] {
        &self.arcs
    }

    /// Where the target position lies.
    pub fn location(&self) -> PointLocation {
        self.location.unwrap_or(PointLocation::Forbidden)
    }

    /// True when no rod angle is free.
    pub fn is_empty(&self) -> bool {
        self.arcs.is_empty()
    }

    /// True when `phi` is a free rod angle.
    pub fn contains(&self, phi: f64) -> bool {
        self.arcs.iter().any(|a| a.contains(phi))
    }

    /// The arc containing `phi`, if any (the first one when `phi` is a shared end).
    pub fn arc_containing(&self, phi: f64) -> Option<&FreeArc> {
        self.arcs.iter().find(|a| a.contains(phi))
    }
}

/// A blocked arc [start, start + len] and the features at its ends.
#[derive(Debug, Clone, Copy)]
struct Blocked {
    start: f64,
    len: f64,
    start_contact: Contact,
    end_contact: Contact,
}

impl Environment {
    /// The free arcs A(p) (allocating). See [`Environment::free_arcs_into`].
    pub fn free_arcs(&self, p: Vec2) -> FreeArcs {
        let mut out = FreeArcs::default();
        self.free_arcs_into(p, &mut out);
        out
    }

    /// The free arcs A(p), written into `out` (whose buffers are reused: no allocation in
    /// steady state). Empty when p is forbidden or no rod fits; the full circle with no
    /// contacts when nothing is within reach. Non-finite p is forbidden.
    pub fn free_arcs_into(&self, p: Vec2, out: &mut FreeArcs) {
        out.arcs.clear();
        out.blocked.clear();
        out.location = Some(PointLocation::Forbidden);
        if !(p.x.is_finite() && p.y.is_finite()) {
            return;
        }
        let mut location = PointLocation::Free;
        let mut at_vertex = [usize::MAX; 2];
        for poly in &self.polys {
            if !in_box(p, poly.lo, poly.hi) {
                if poly.boundary {
                    return;
                }
                continue;
            }
            let mut inside = false;
            let mut touching = false;
            for e in &self.edges[poly.first..poly.end] {
                inside ^= crosses_ray(e, p);
                touching |= self.block_edge(p, e, &mut out.blocked, &mut at_vertex);
            }
            if touching {
                location = PointLocation::OnBoundary;
            } else if inside != poly.boundary {
                return;
            }
        }
        for &iv in at_vertex.iter().filter(|&&i| i != usize::MAX) {
            let v = &self.vertices[iv];
            out.blocked.push(Blocked {
                start: v.wedge_start,
                len: v.wedge_len,
                start_contact: v.wedge_contacts.0,
                end_contact: v.wedge_contacts.1,
            });
        }
        out.location = Some(location);
        complement(&mut out.blocked, &mut out.arcs, self.settings.merge_gap);
    }

    /// Adds to `blocked` the rod angles edge `e` blocks at target position `p`, and to
    /// `at_vertex` the vertex of `e` that `p` stands on (within the on-boundary tolerance).
    /// True when `p` is on `e` (its interior or an end).
    fn block_edge(
        &self,
        p: Vec2,
        e: &EdgeData,
        blocked: &mut Vec<Blocked>,
        at_vertex: &mut [usize; 2],
    ) -> bool {
        let (l, tol) = (self.lss, self.tol);
        let d = p - e.a;
        let hs = d.dot(&e.nl);
        let h = hs.abs();
        if h > l {
            return false;
        }
        let s_a = -d.dot(&e.t);
        let s_b = s_a + e.len;
        if s_a > l || s_b < -l {
            return false;
        }
        if h <= tol {
            return on_edge_line(e, (s_a, s_b), tol, blocked, at_vertex);
        }
        if let Some(b) = edge_blocked_arc(e, hs, (s_a, s_b), l * l) {
            blocked.push(b);
        }
        false
    }

    /// True when the rod at target position `p` and angle `phi` is free (the closed rod
    /// segment stays in the closure of the free space).
    pub fn is_free(&self, p: Vec2, phi: f64) -> bool {
        self.free_arcs(p).contains(phi)
    }

    /// The rod angles that stay free for every target position near the reflex vertex `v`
    /// (the limit of the intersection of A(p) over shrinking discs about it): the free arcs
    /// at the vertex intersected with the closed half-circles of directions on the free side
    /// of its two edges' lines. For a convex obstacle corner of interior angle α this is the
    /// corner's wedge reflected through the vertex (width α, between the two edges'
    /// extensions), cut by other obstacles in reach.
    pub fn vertex_safe_arcs(&self, v: &ReflexVertex) -> Vec<FreeArc> {
        let Some((ws, wl)) = self.vertex_wedge(v.contact) else {
            return Vec::new();
        };
        // The forbidden wedge runs counter-clockwise from one edge's direction d₁ = ws to the
        // other's, d₂ = ws + wl. The free side of d₁'s line is [d₁ + π, d₁ + 2π], of d₂'s line
        // [d₂, d₂ + π]; with wl < π they meet in [ws + π, ws + wl + π].
        let safe_start = wrap_2pi(ws + PI);
        let safe_len = wl;
        let at = self.free_arcs(v.position);
        let mut out = Vec::new();
        for a in at.arcs() {
            intersect_arcs(a, safe_start, safe_len, &mut out);
        }
        out.sort_by(|a, b| a.start.total_cmp(&b.start));
        out
    }
}

/// A target on the line of edge `e` (at coordinates `s_a`, `s_b` of its ends): on the edge's
/// interior it blocks the open half-circle into forbidden space; on an end it is at that
/// vertex (recorded in `at_vertex`, whose wedge is blocked later); on the line beyond the
/// edge it sees a zero-width arc, which blocks nothing. True when it is on the edge.
fn on_edge_line(
    e: &EdgeData,
    (s_a, s_b): (f64, f64),
    tol: f64,
    blocked: &mut Vec<Blocked>,
    at_vertex: &mut [usize; 2],
) -> bool {
    if s_a < -tol && s_b > tol {
        let n = if e.forbidden_left { e.nl } else { -e.nl };
        blocked.push(Blocked {
            start: wrap_2pi(n.y.atan2(n.x) - FRAC_PI_2),
            len: PI,
            start_contact: e.edge,
            end_contact: e.edge,
        });
        true
    } else if s_a.abs() <= tol || s_b.abs() <= tol {
        let iv = if s_a.abs() <= tol { e.ia } else { e.ib };
        if !at_vertex.contains(&iv) {
            if at_vertex[0] == usize::MAX {
                at_vertex[0] = iv;
            } else {
                at_vertex[1] = iv;
            }
        }
        true
    } else {
        false
    }
}

/// The arc B_e(p) of the module documentation that edge `e` blocks for a target at signed
/// distance `hs` off its line (|hs| above the tolerance) and coordinates `s_a`, `s_b` of its
/// ends, `l2` = Lss²; `None` when the part of `e` in reach is empty.
fn edge_blocked_arc(e: &EdgeData, hs: f64, (s_a, s_b): (f64, f64), l2: f64) -> Option<Blocked> {
    let h = hs.abs();
    let w = (l2 - h * h).sqrt();
    let lo = s_a.max(-w);
    let hi = s_b.min(w);
    if hi <= lo {
        return None;
    }
    let v_lo = e.t * lo - e.nl * hs;
    let v_hi = e.t * hi - e.nl * hs;
    let c_lo = if s_a >= -w { e.va } else { e.edge };
    let c_hi = if s_b <= w { e.vb } else { e.edge };
    // Angle swept from v_lo to v_hi: counter-clockwise when p is left of a → b.
    let len = (h * (hi - lo)).atan2(lo * hi + h * h);
    let (v0, c0, c1) = if hs > 0.0 {
        (v_lo, c_lo, c_hi)
    } else {
        (v_hi, c_hi, c_lo)
    };
    Some(Blocked {
        start: wrap_2pi(v0.y.atan2(v0.x)),
        len,
        start_contact: c0,
        end_contact: c1,
    })
}

/// Length of the overlap of closed arcs [s1, s1 + l1] and [s2, s2 + l2] (lengths in [0, 2π]).
fn arc_overlap(s1: f64, l1: f64, s2: f64, l2: f64) -> f64 {
    if l1 >= TAU - ANGLE_EPS {
        return l2;
    }
    if l2 >= TAU - ANGLE_EPS {
        return l1;
    }
    // Arc 2 relative to arc 1's start; it may also wrap back onto arc 1's start.
    let d = wrap_2pi(s2 - s1);
    let first = (l1.min(d + l2) - d).max(0.0);
    let second = ((d + l2 - TAU).min(l1)).max(0.0);
    first + second
}

/// Appends the intersection of free arc `a` with the arc [s, s + len] to `out`; the new arcs'
/// ends take `a`'s contacts where they coincide with `a`'s ends, none elsewhere.
pub(crate) fn intersect_arcs(a: &FreeArc, s: f64, len: f64, out: &mut Vec<FreeArc>) {
    if len <= 0.0 {
        return;
    }
    if len >= TAU - ANGLE_EPS {
        out.push(*a);
        return;
    }
    if a.is_full() {
        out.push(FreeArc {
            start: wrap_2pi(s),
            end: wrap_2pi(s) + len,
            start_contact: None,
            end_contact: None,
        });
        return;
    }
    // Work relative to the start of `a`: a = [0, la], b = [d, d + len] and [d − 2π, d + len − 2π].
    let la = a.len();
    let d = wrap_2pi(s - a.start);
    for shift in [0.0, -TAU] {
        let lo = (d + shift).max(0.0);
        let hi = (d + shift + len).min(la);
        if hi > lo + ANGLE_EPS {
            let start_contact = if lo == 0.0 { a.start_contact } else { None };
            let end_contact = if hi == la { a.end_contact } else { None };
            let start = wrap_2pi(a.start + lo);
            out.push(FreeArc {
                start,
                end: start + (hi - lo),
                start_contact,
                end_contact,
            });
        }
    }
}

/// The closed free arcs: the complement of the interior of the union of `blocked`, merging
/// blocked arcs whose gap is at most `gap`. `blocked` is reordered and overwritten.
fn complement(blocked: &mut [Blocked], out: &mut Vec<FreeArc>, gap: f64) {
    if blocked.is_empty() {
        out.push(FreeArc::FULL);
        return;
    }
    blocked.sort_unstable_by(|a, b| a.start.total_cmp(&b.start));
    // Merge on the line, in place: blocked[..k] become disjoint intervals [start, start+len].
    let mut k = 0;
    let mut cur = blocked[0];
    for i in 1..blocked.len() {
        let b = blocked[i];
        let cur_end = cur.start + cur.len;
        if b.start <= cur_end + gap {
            let b_end = b.start + b.len;
            if b_end > cur_end {
                cur.len = b_end - cur.start;
                cur.end_contact = b.end_contact;
            }
        } else {
            blocked[k] = cur;
            k += 1;
            cur = b;
        }
    }
    blocked[k] = cur;
    k += 1;
    // The last interval may wrap past 2π onto the first ones.
    let mut head = 0;
    while k - head > 1 {
        let first = blocked[head];
        let last = &mut blocked[k - 1];
        let last_end = last.start + last.len;
        if last_end + gap < first.start + TAU {
            break;
        }
        let first_end = first.start + first.len + TAU;
        if first_end > last_end {
            last.len = first_end - last.start;
            last.end_contact = first.end_contact;
        }
        head += 1;
    }
    let merged = &blocked[head..k];
    if merged.len() == 1 && merged[0].len >= TAU - gap {
        return;
    }
    for (i, cur) in merged.iter().enumerate() {
        let (next_start, next_contact) = match merged.get(i + 1) {
            Some(n) => (n.start, n.start_contact),
            None => (merged[0].start + TAU, merged[0].start_contact),
        };
        let from = cur.start + cur.len;
        let len = next_start - from;
        if len > gap {
            let start = wrap_2pi(from);
            out.push(FreeArc {
                start,
                end: start + len,
                start_contact: Some(cur.end_contact),
                end_contact: Some(next_contact),
            });
        }
    }
    out.sort_unstable_by(|a, b| a.start.total_cmp(&b.start));
}
