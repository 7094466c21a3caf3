//! The workspace: polygons, their precomputed edges and vertex wedges, validation on
//! construction, point location and the reflex vertices.

use std::f64::consts::{PI, TAU};

use serde::Serialize;

use super::{
    check_layout, check_polygon, curves, sweep, validate, Contact, CriticalCurve, Frame,
    GeometrySettings, PointLocation, RodConfig, SweepOutcome, Units, BOUNDARY,
};
use crate::error::{require_finite, Error, Parameter, Result};
use crate::plane::{wrap_2pi, Vec2};

/// A polygon as given: vertices in file order, either orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vec2>,
}

impl Polygon {
    /// The vertices in the order given.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// Number of vertices (= number of edges).
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// True for a polygon without vertices (never the case for a validated environment).
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Edge j, from vertex j to vertex j + 1 (mod n).
    pub fn edge(&self, j: usize) -> (Vec2, Vec2) {
        let n = self.vertices.len();
        (self.vertices[j % n], self.vertices[(j + 1) % n])
    }

    /// Signed area (positive for counter-clockwise vertices), by the shoelace formula.
    pub fn signed_area(&self) -> f64 {
        signed_area(&self.vertices)
    }
}

/// Shoelace signed area of a closed polygon.
fn signed_area(v: &[Vec2]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        * 0.5
}

/// An obstacle vertex where the free space's interior angle exceeds π (a convex obstacle
/// corner, or a reflex corner of the boundary): the common escape point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReflexVertex {
    /// The vertex.
    pub contact: Contact,
    /// Its position.
    pub position: Vec2,
    /// Interior angle of the free space there (radians, in (π, 2π)).
    pub free_angle: f64,
}

/// One edge, with everything the free-arc query needs precomputed.
#[derive(Debug, Clone, Copy)]
pub(super) struct EdgeData {
    pub(super) a: Vec2,
    pub(super) b: Vec2,
    /// Unit direction a → b.
    pub(super) t: Vec2,
    /// Left normal of t.
    pub(super) nl: Vec2,
    pub(super) len: f64,
    /// (b.x − a.x)/(b.y − a.y) for the crossing-number test (unused when horizontal).
    pub(super) dxdy: f64,
    /// Forbidden space lies to the left of a → b.
    pub(super) forbidden_left: bool,
    pub(super) edge: Contact,
    pub(super) va: Contact,
    pub(super) vb: Contact,
    /// Global vertex ids of a and b.
    pub(super) ia: usize,
    pub(super) ib: usize,
}

/// One polygon's slice of the edge list and its boxes.
#[derive(Debug, Clone, Copy)]
pub(super) struct PolyData {
    pub(super) boundary: bool,
    pub(super) first: usize,
    pub(super) end: usize,
    pub(super) lo: Vec2,
    pub(super) hi: Vec2,
}

/// One vertex: the forbidden wedge of rod directions for a target standing on it.
#[derive(Debug, Clone, Copy)]
pub(super) struct VertexData {
    pub(super) p: Vec2,
    pub(super) contact: Contact,
    pub(super) wedge_start: f64,
    pub(super) wedge_len: f64,
    pub(super) wedge_contacts: (Contact, Contact),
}

impl EdgeData {
    /// Edge j of polygon `id`, whose first vertex has global id `vfirst`.
    fn new(id: usize, poly: &Polygon, j: usize, vfirst: usize, forbidden_left: bool) -> Self {
        let n = poly.len();
        let (a, b) = poly.edge(j);
        let d = b - a;
        let len = d.norm();
        let t = d / len;
        EdgeData {
            a,
            b,
            t,
            nl: Vec2::new(-t.y, t.x),
            len,
            dxdy: if b.y != a.y { d.x / d.y } else { 0.0 },
            forbidden_left,
            edge: Contact::Edge {
                polygon: id,
                index: j,
            },
            va: Contact::Vertex {
                polygon: id,
                index: j,
            },
            vb: Contact::Vertex {
                polygon: id,
                index: (j + 1) % n,
            },
            ia: vfirst + j,
            ib: vfirst + (j + 1) % n,
        }
    }
}

impl VertexData {
    /// Vertex j of polygon `id` with its forbidden wedge, counter-clockwise from the
    /// direction of one edge to the other's.
    fn new(id: usize, poly: &Polygon, j: usize, forbidden_left: bool) -> Self {
        let n = poly.len();
        let v = poly.vertices[j];
        let next = poly.vertices[(j + 1) % n];
        let prev = poly.vertices[(j + n - 1) % n];
        let d_next = wrap_2pi((next.y - v.y).atan2(next.x - v.x));
        let d_prev = wrap_2pi((prev.y - v.y).atan2(prev.x - v.x));
        let e_next = Contact::Edge {
            polygon: id,
            index: j,
        };
        let e_prev = Contact::Edge {
            polygon: id,
            index: (j + n - 1) % n,
        };
        let (start, end, contacts) = if forbidden_left {
            (d_next, d_prev, (e_next, e_prev))
        } else {
            (d_prev, d_next, (e_prev, e_next))
        };
        VertexData {
            p: v,
            contact: Contact::Vertex {
                polygon: id,
                index: j,
            },
            wedge_start: start,
            wedge_len: wrap_2pi(end - start),
            wedge_contacts: contacts,
        }
    }
}

/// The workspace: an optional boundary and obstacles, and the rod length Lss. Free space F
/// is inside the boundary (the whole plane without one) and outside every obstacle.
#[derive(Debug, Clone)]
pub struct Environment {
    pub(super) lss: f64,
    boundary: Option<Polygon>,
    obstacles: Vec<Polygon>,
    pub(super) settings: GeometrySettings,
    /// Absolute on-boundary tolerance.
    pub(super) tol: f64,
    /// The vertices' bounding box (origin, length scale, coordinate magnitude).
    frame: Frame,
    pub(super) edges: Vec<EdgeData>,
    pub(super) polys: Vec<PolyData>,
    pub(super) vertices: Vec<VertexData>,
}

impl Environment {
    /// Validates and builds an environment with default [`GeometrySettings`].
    ///
    /// # Errors
    /// See [`Environment::with_settings`].
    pub fn new(lss: f64, boundary: Option<Vec<Vec2>>, obstacles: Vec<Vec<Vec2>>) -> Result<Self> {
        Self::with_settings(lss, boundary, obstacles, GeometrySettings::default())
    }

    /// Validates and builds an environment. Either orientation of each polygon is accepted.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `lss`, `boundary` or `obstacles[i]` when Lss is not
    /// a positive finite number, a coordinate is not finite, a polygon breaks a rule of
    /// [`check_polygon`], or the layout breaks a rule of [`check_layout`] (obstacles must lie
    /// strictly inside the boundary and strictly apart from each other).
    pub fn with_settings(
        lss: f64,
        boundary: Option<Vec<Vec2>>,
        obstacles: Vec<Vec<Vec2>>,
        settings: GeometrySettings,
    ) -> Result<Self> {
        require_finite(Parameter::Lss, lss)?;
        if lss <= 0.0 {
            return Err(Error::invalid(Parameter::Lss, "must be positive", lss));
        }
        settings.validate()?;
        let named = boundary.iter().map(|b| (Parameter::Boundary, b)).chain(
            obstacles
                .iter()
                .enumerate()
                .map(|(i, o)| (Parameter::Obstacle(i), o)),
        );
        for (name, poly) in named {
            for v in poly {
                if !(v.x.is_finite() && v.y.is_finite()) {
                    return Err(Error::invalid(
                        name,
                        "must have finite coordinates",
                        format!("({}, {})", v.x, v.y),
                    ));
                }
            }
            if let Some(issue) = check_polygon(poly, &settings) {
                return Err(Error::invalid(
                    name,
                    format!("is not a simple polygon: {issue}"),
                    format!("{} vertices", poly.len()),
                ));
            }
        }
        if let Some(issue) = check_layout(boundary.as_deref(), &obstacles) {
            return Err(Error::invalid(
                Parameter::Obstacles,
                format!("break the layout rules: {issue}"),
                format!("{} obstacles", obstacles.len()),
            ));
        }
        Ok(Self::build(lss, boundary, obstacles, settings))
    }

    /// Builds without validating (the caller has validated).
    pub(crate) fn build(
        lss: f64,
        boundary: Option<Vec<Vec2>>,
        obstacles: Vec<Vec<Vec2>>,
        settings: GeometrySettings,
    ) -> Self {
        let boundary = boundary.map(|vertices| Polygon { vertices });
        let obstacles: Vec<Polygon> = obstacles
            .into_iter()
            .map(|vertices| Polygon { vertices })
            .collect();
        let vertices = boundary.iter().chain(&obstacles).flat_map(|p| &p.vertices);
        let frame = Frame::of(vertices).unwrap_or(Frame {
            origin: Vec2::zeros(),
            length: lss,
            magnitude: 0.0,
        });
        let mut env = Environment {
            lss,
            boundary,
            obstacles,
            settings,
            tol: frame.tolerance(settings.on_boundary),
            frame,
            edges: Vec::new(),
            polys: Vec::new(),
            vertices: Vec::new(),
        };
        let polygons: Vec<(usize, Polygon)> = env.polygons().map(|(i, p)| (i, p.clone())).collect();
        for (id, poly) in polygons {
            env.add_polygon(id, &poly);
        }
        env
    }

    /// This environment in its local units and the map to them: lengths in Lss, from the
    /// lower-left corner of the vertices' bounding box (the origin when there are none), so
    /// the local rod length is 1 and the local coordinates are O(1) and do not depend on
    /// the file's units or origin (up to the rounding of its coordinates). The shipped files
    /// (Lss = 1, a corner at the origin) map by the identity, exactly.
    ///
    /// The polygons were validated in their unit frames when `self` was built, so the local
    /// copy is built without validating again; its contacts (polygon and vertex indices) are
    /// `self`'s.
    pub fn normalised(&self) -> (Environment, Units) {
        let units = Units {
            origin: self.frame.origin,
            length: self.lss,
        };
        let local = |p: &Polygon| p.vertices.iter().map(|&v| units.to_local(v)).collect();
        let env = Self::build(
            1.0,
            self.boundary.as_ref().map(local),
            self.obstacles.iter().map(local).collect(),
            self.settings,
        );
        (env, units)
    }

    /// Appends polygon `id`'s edges, vertices and box to the precomputed lists.
    fn add_polygon(&mut self, id: usize, poly: &Polygon) {
        let boundary = id == BOUNDARY;
        let ccw = poly.signed_area() > 0.0;
        // Obstacles: forbidden inside (left of a counter-clockwise edge). Boundary: forbidden
        // outside (right of a counter-clockwise edge).
        let forbidden_left = ccw != boundary;
        let n = poly.len();
        let first = self.edges.len();
        let vfirst = self.vertices.len();
        let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
        for j in 0..n {
            let (a, _) = poly.edge(j);
            lo = lo.inf(&a);
            hi = hi.sup(&a);
            self.edges
                .push(EdgeData::new(id, poly, j, vfirst, forbidden_left));
        }
        for j in 0..n {
            self.vertices
                .push(VertexData::new(id, poly, j, forbidden_left));
        }
        let reach = Vec2::repeat(self.lss + self.tol);
        self.polys.push(PolyData {
            boundary,
            first,
            end: self.edges.len(),
            lo: lo - reach,
            hi: hi + reach,
        });
    }

    /// Rod length Lss.
    pub fn lss(&self) -> f64 {
        self.lss
    }

    /// Checks that `lss` (the rod length of the speeds or the drive an algorithm is given with
    /// this environment) is this environment's rod length, to a relative 1e-12.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `lss` when it differs.
    pub fn require_lss(&self, lss: f64) -> Result<()> {
        if (self.lss - lss).abs() <= 1e-12 * lss {
            Ok(())
        } else {
            Err(Error::invalid(
                Parameter::Lss,
                format!("must equal the environment's rod length {}", self.lss),
                lss,
            ))
        }
    }

    /// The boundary, if any (none: the unbounded plane).
    pub fn boundary(&self) -> Option<&Polygon> {
        self.boundary.as_ref()
    }

    /// The obstacles in file order (polygon indices 1, 2, …).
    pub fn obstacles(&self) -> &[Polygon] {
        &self.obstacles
    }

    /// Every polygon with its index (0 = boundary, 1… = obstacles).
    pub fn polygons(&self) -> impl Iterator<Item = (usize, &Polygon)> {
        self.boundary
            .iter()
            .map(|b| (BOUNDARY, b))
            .chain(self.obstacles.iter().enumerate().map(|(i, o)| (i + 1, o)))
    }

    /// The polygon with index `id` (0 = boundary).
    pub fn polygon(&self, id: usize) -> Option<&Polygon> {
        if id == BOUNDARY {
            self.boundary.as_ref()
        } else {
            self.obstacles.get(id - 1)
        }
    }

    /// The settings in use.
    pub fn settings(&self) -> &GeometrySettings {
        &self.settings
    }

    /// The environment's length scale, that of its relative tolerances: the largest side of
    /// its vertices' bounding box (Lss when it has none). It follows a change of units and
    /// ignores the origin; the on-boundary tolerance is
    /// [`on_boundary`](GeometrySettings::on_boundary) times it, plus the rounding of the
    /// coordinates (64 ε times their largest magnitude).
    pub fn scale(&self) -> f64 {
        self.frame.length
    }

    /// The frame of the vertices (see [`scale`](Self::scale)).
    pub(crate) fn frame(&self) -> &Frame {
        &self.frame
    }

    /// Number of edges of all polygons.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Position of a vertex contact, or the endpoints of an edge contact's edge (the same
    /// point twice for a vertex).
    pub fn feature_points(&self, c: Contact) -> Option<(Vec2, Vec2)> {
        match c {
            Contact::Vertex { polygon, index } => {
                let v = *self.polygon(polygon)?.vertices.get(index)?;
                Some((v, v))
            }
            Contact::Edge { polygon, index } => {
                let p = self.polygon(polygon)?;
                (index < p.len()).then(|| p.edge(index))
            }
        }
    }

    /// The bounding box of the boundary, or of the obstacles grown by `margin` when there is
    /// no boundary (a box of half-width `margin` about the origin when there is nothing).
    pub fn bounding_box(&self, margin: f64) -> (Vec2, Vec2) {
        let pts: Vec<Vec2> = match &self.boundary {
            Some(b) => b.vertices.clone(),
            None => self
                .obstacles
                .iter()
                .flat_map(|o| o.vertices.clone())
                .collect(),
        };
        if pts.is_empty() {
            return (Vec2::repeat(-margin), Vec2::repeat(margin));
        }
        let lo = pts
            .iter()
            .fold(Vec2::repeat(f64::INFINITY), |m, v| m.inf(v));
        let hi = pts
            .iter()
            .fold(Vec2::repeat(f64::NEG_INFINITY), |m, v| m.sup(v));
        if self.boundary.is_some() {
            (lo, hi)
        } else {
            (lo - Vec2::repeat(margin), hi + Vec2::repeat(margin))
        }
    }

    /// Where `p` lies: free, on the boundary of an obstacle or of the workspace, or forbidden
    /// (the location the free-arc query reports).
    pub fn locate(&self, p: Vec2) -> PointLocation {
        // The same tests as the location part of `free_arcs_into` (crossing number and the
        // on-boundary tolerance), without the arcs.
        if !(p.x.is_finite() && p.y.is_finite()) {
            return PointLocation::Forbidden;
        }
        let tol = self.tol;
        let mut location = PointLocation::Free;
        for poly in &self.polys {
            if !in_box(p, poly.lo, poly.hi) {
                if poly.boundary {
                    return PointLocation::Forbidden;
                }
                continue;
            }
            let mut inside = false;
            let mut touching = false;
            for e in &self.edges[poly.first..poly.end] {
                inside ^= crosses_ray(e, p);
                let d = p - e.a;
                if d.dot(&e.nl).abs() <= tol {
                    let s_a = -d.dot(&e.t);
                    if s_a <= tol && s_a + e.len >= -tol {
                        touching = true;
                    }
                }
            }
            if touching {
                location = PointLocation::OnBoundary;
            } else if inside != poly.boundary {
                return PointLocation::Forbidden;
            }
        }
        location
    }

    /// Vertices where the free space's interior angle exceeds π, in polygon order.
    pub fn reflex_vertices(&self) -> Vec<ReflexVertex> {
        self.vertices
            .iter()
            .filter(|v| v.wedge_len < PI)
            .map(|v| ReflexVertex {
                contact: v.contact,
                position: v.p,
                free_angle: TAU - v.wedge_len,
            })
            .collect()
    }

    /// The forbidden wedge of rod directions at a vertex: counter-clockwise from the
    /// returned start through the returned length (radians).
    pub fn vertex_wedge(&self, vertex: Contact) -> Option<(f64, f64)> {
        self.vertices
            .iter()
            .find(|v| v.contact == vertex)
            .map(|v| (v.wedge_start, v.wedge_len))
    }

    /// True when the straight segment from `a` to `b` stays in the closure of the free
    /// space (it may run along edges and through vertices, never into forbidden space).
    pub fn segment_is_free(&self, a: Vec2, b: Vec2) -> bool {
        validate::segment_in_closure(self, a, b)
    }

    /// Whether the rod stays free along the motion from `from` to `to` (target position
    /// and rod angle interpolated linearly; the angle as given, not wrapped). See
    /// [`SweepOutcome`] for the tolerance and the exactness of the answer.
    pub fn sweep(&self, from: RodConfig, to: RodConfig) -> SweepOutcome {
        sweep::sweep(self, from, to)
    }

    /// The candidate critical curves of docs/design.md §4 (see [`CriticalCurve`]): every curve
    /// across which the free-arc labels can change. Conchoids are sampled with `samples`
    /// points each.
    pub fn critical_curves(&self, samples: usize) -> Vec<CriticalCurve> {
        curves::critical_curves(self, samples)
    }
}

#[inline]
pub(super) fn in_box(p: Vec2, lo: Vec2, hi: Vec2) -> bool {
    p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y
}

/// Crossing-number step: does the horizontal ray from p to +x cross edge e?
#[inline]
pub(super) fn crosses_ray(e: &EdgeData, p: Vec2) -> bool {
    (e.a.y > p.y) != (e.b.y > p.y) && p.x < e.a.x + (p.y - e.a.y) * e.dxdy
}
