//! Labelling a grid of target positions by their exact free-arc labels, connected
//! components of equal labels, and the boundaries between them located by bisection.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use rayon::prelude::*;

use super::DecompositionSettings;
use crate::geometry::{Contact, Environment, FreeArc, FreeArcs, PointLocation};
use crate::plane::Vec2;

/// The label of a target position: the cyclic sequence of (start, end) contacts of its free
/// arcs, rotated to start at the smallest pair. Empty: no free arc.
pub(super) type LabelKey = Vec<(u64, u64)>;

/// Label id of a sample in forbidden space (or on its boundary).
pub(super) const FORBIDDEN: u32 = u32::MAX;

/// Sub-grid offsets of the samples within their grid squares: irrational-looking, so that
/// no sample lands on the lines x = k·Lss/2 or the like that hand-made files are full of.
const OFFSET: (f64, f64) = (0.545_532_421_7, 0.459_131_887_3);

fn code(c: Option<Contact>) -> u64 {
    match c {
        None => u64::MAX,
        Some(Contact::Vertex { polygon, index }) => ((polygon as u64) << 32) | index as u64,
        Some(Contact::Edge { polygon, index }) => {
            (1 << 62) | ((polygon as u64) << 32) | index as u64
        }
    }
}

fn decode(c: u64) -> Option<Contact> {
    if c == u64::MAX {
        return None;
    }
    let polygon = ((c >> 32) & 0x3FFF_FFFF) as usize;
    let index = (c & 0xFFFF_FFFF) as usize;
    Some(if c >> 62 == 1 {
        Contact::Edge { polygon, index }
    } else {
        Contact::Vertex { polygon, index }
    })
}

/// The contacts of a label's arcs, in canonical order.
pub(super) fn label_contacts(key: &LabelKey) -> Vec<(Option<Contact>, Option<Contact>)> {
    key.iter().map(|&(a, b)| (decode(a), decode(b))).collect()
}

/// The canonical label of a set of arcs and the rotation: canonical arc k is `arcs[(k +
/// offset) % n]`.
pub(super) fn label_of(arcs: &[FreeArc]) -> (LabelKey, usize) {
    let pairs: Vec<(u64, u64)> = arcs
        .iter()
        .map(|a| (code(a.start_contact()), code(a.end_contact())))
        .collect();
    let offset = (0..pairs.len()).min_by_key(|&i| pairs[i]).unwrap_or(0);
    let n = pairs.len();
    ((0..n).map(|k| pairs[(k + offset) % n]).collect(), offset)
}

/// The sample grid: sample (i, j) sits at `origin + ((i + ξ)·hx, (j + η)·hy)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleGrid {
    /// Lower-left corner of the sampled box.
    pub origin: Vec2,
    /// Grid spacing (hx, hy).
    pub spacing: (f64, f64),
    /// Number of samples along x and y.
    pub size: (usize, usize),
    /// Region id of each sample, row-major from the bottom row (`None` in forbidden space).
    pub region: Vec<Option<u32>>,
}

impl SampleGrid {
    /// Position of sample (i, j).
    pub fn point(&self, i: usize, j: usize) -> Vec2 {
        sample_point(self.origin, self.spacing, i, j)
    }

    /// The region of the sample nearest to `p`, if it is in the grid and not forbidden.
    pub fn region_near(&self, p: Vec2) -> Option<usize> {
        let i = ((p.x - self.origin.x) / self.spacing.0 - OFFSET.0).round();
        let j = ((p.y - self.origin.y) / self.spacing.1 - OFFSET.1).round();
        if i < 0.0 || j < 0.0 || i >= self.size.0 as f64 || j >= self.size.1 as f64 {
            return None;
        }
        self.region[j as usize * self.size.0 + i as usize].map(|r| r as usize)
    }
}

fn sample_point(origin: Vec2, (hx, hy): (f64, f64), i: usize, j: usize) -> Vec2 {
    origin + Vec2::new((i as f64 + OFFSET.0) * hx, (j as f64 + OFFSET.1) * hy)
}

/// One located boundary crossing between two components.
#[derive(Debug, Clone)]
pub(super) struct Link {
    /// Components on either side.
    pub comps: (u32, u32),
    /// Points within the bisection tolerance of the boundary, on either side.
    pub inner: (Vec2, Vec2),
    /// Continuation pairs (canonical arc index on side 0, on side 1), sorted.
    pub pairs: Vec<(u32, u32)>,
}

/// What a link between adjacent samples in different components turned out to be.
enum LinkKind {
    Direct(Link),
    /// The segment passes through a third, sampled label: not a direct adjacency.
    Indirect,
    /// The segment passes through a label no sample carries: a region too small for the grid.
    Unsampled(LabelKey),
}

/// The labelled grid with its components.
pub(super) struct Labelled {
    pub grid: SampleGrid,
    /// Interned labels, by id.
    pub labels: Vec<LabelKey>,
    /// Label id of each component (= region).
    pub comp_label: Vec<u32>,
    /// Sample count of each component.
    pub comp_samples: Vec<usize>,
    /// Most interior sample of each component.
    pub comp_rep: Vec<Vec2>,
    pub links: Vec<Link>,
    pub indirect_links: usize,
    pub unsampled: BTreeSet<LabelKey>,
    pub fragments_merged: usize,
}

struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut x: u32) -> u32 {
        let mut root = x;
        while self.parent[root as usize] != root {
            root = self.parent[root as usize];
        }
        while self.parent[x as usize] != root {
            let next = self.parent[x as usize];
            self.parent[x as usize] = root;
            x = next;
        }
        root
    }

    fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] {
            (ra, rb)
        } else {
            (rb, ra)
        };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
        true
    }
}

/// The sample lattice: `nx × ny` samples from `lo` at `spacing`, sample k = j·nx + i at
/// (i, j).
#[derive(Debug, Clone, Copy)]
struct Lattice {
    lo: Vec2,
    spacing: (f64, f64),
    nx: usize,
    ny: usize,
}

impl Lattice {
    /// The lattice over [lo, hi] at about `step` (at least two samples each way).
    fn new(lo: Vec2, hi: Vec2, step: f64) -> Self {
        let nx = (((hi.x - lo.x) / step).ceil() as usize).max(2);
        let ny = (((hi.y - lo.y) / step).ceil() as usize).max(2);
        let spacing = ((hi.x - lo.x) / nx as f64, (hi.y - lo.y) / ny as f64);
        Lattice {
            lo,
            spacing,
            nx,
            ny,
        }
    }

    /// Number of samples.
    fn len(self) -> usize {
        self.nx * self.ny
    }

    /// Position of sample k.
    fn point(self, k: usize) -> Vec2 {
        sample_point(self.lo, self.spacing, k % self.nx, k / self.nx)
    }
}

/// Links between neighbouring samples that an edge crosses: horizontal (k, k+1) in `h`,
/// vertical (k, k+nx) in `v`.
struct Cuts {
    h: Vec<bool>,
    v: Vec<bool>,
}

/// The samples' label ids (or [`FORBIDDEN`]), the interned labels and the interner.
type SampleLabels = (Vec<u32>, Vec<LabelKey>, HashMap<LabelKey, u32>);

/// Components of equal labels: each sample's component (or [`FORBIDDEN`]), each
/// component's label id and sample count.
struct Components {
    comp: Vec<u32>,
    label: Vec<u32>,
    samples: Vec<usize>,
}

/// The located boundary crossings, the number of indirect links and the unsampled labels.
type Crossings = (Vec<Link>, usize, BTreeSet<LabelKey>);

/// Labels the grid, finds components, merges fragments and locates boundaries.
pub(super) fn label_grid(
    env: &Environment,
    lo: Vec2,
    hi: Vec2,
    s: &DecompositionSettings,
) -> Labelled {
    let l = env.lss();
    let lat = Lattice::new(lo, hi, l / s.samples_per_lss);
    // 1. Labels, row by row in parallel, interned in row order (deterministic ids).
    let (ids, labels, interner) = label_samples(env, lat);
    // 2. Links that cross an edge (a thin wall between two samples) do not connect.
    let cuts = cut_links(env, lat);
    // 3. Components of equal labels over uncut links.
    let mut uf = join_equal_neighbours(&ids, &cuts, lat);
    // 4. Fragments: the thin tips of regions (near tangencies) fall apart into a few lone
    // samples. A small component joins a same-label component when a straight segment
    // between them carries that label all along.
    let fragments_merged = merge_fragments(env, &ids, &mut uf, lat, s);
    // 5. Components in row-major order of first sample.
    let comps = components(&ids, &mut uf);
    let comp_rep = representatives(&comps.comp, comps.label.len(), lat);
    // 6. Boundaries: bisect every link between different components.
    let (links, indirect_links, unsampled) =
        locate_boundaries(env, &interner, &ids, &comps.comp, &cuts, lat, s);
    let region = comps
        .comp
        .iter()
        .map(|&c| (c != FORBIDDEN).then_some(c))
        .collect();
    Labelled {
        grid: SampleGrid {
            origin: lo,
            spacing: lat.spacing,
            size: (lat.nx, lat.ny),
            region,
        },
        labels,
        comp_label: comps.label,
        comp_samples: comps.samples,
        comp_rep,
        links,
        indirect_links,
        unsampled,
        fragments_merged,
    }
}

/// Labels every sample (rows in parallel, each with its own table) and interns the rows'
/// labels in row order, so that label ids do not depend on the scheduling.
fn label_samples(env: &Environment, lat: Lattice) -> SampleLabels {
    let (nx, ny) = (lat.nx, lat.ny);
    let rows: Vec<(Vec<u32>, Vec<LabelKey>)> = (0..ny)
        .into_par_iter()
        .map(|j| {
            let mut arcs = FreeArcs::default();
            let mut local: HashMap<LabelKey, u32> = HashMap::new();
            let mut table = Vec::new();
            let ids = (0..nx)
                .map(|i| {
                    env.free_arcs_into(sample_point(lat.lo, lat.spacing, i, j), &mut arcs);
                    if arcs.location() != PointLocation::Free {
                        return FORBIDDEN;
                    }
                    let (key, _) = label_of(arcs.arcs());
                    *local.entry(key.clone()).or_insert_with(|| {
                        table.push(key);
                        (table.len() - 1) as u32
                    })
                })
                .collect();
            (ids, table)
        })
        .collect();
    let mut interner: HashMap<LabelKey, u32> = HashMap::new();
    let mut labels: Vec<LabelKey> = Vec::new();
    let mut ids = Vec::with_capacity(lat.len());
    for (row, table) in rows {
        let global: Vec<u32> = table
            .into_iter()
            .map(|key| {
                *interner.entry(key.clone()).or_insert_with(|| {
                    labels.push(key);
                    (labels.len() - 1) as u32
                })
            })
            .collect();
        ids.extend(row.into_iter().map(|id| {
            if id == FORBIDDEN {
                FORBIDDEN
            } else {
                global[id as usize]
            }
        }));
    }
    (ids, labels, interner)
}

/// Joins every sample with its right and upper neighbours of the same label over uncut links.
fn join_equal_neighbours(ids: &[u32], cuts: &Cuts, lat: Lattice) -> UnionFind {
    let (nx, ny) = (lat.nx, lat.ny);
    let mut uf = UnionFind::new(lat.len());
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            if ids[k] == FORBIDDEN {
                continue;
            }
            if i + 1 < nx && ids[k + 1] == ids[k] && !cuts.h[k] {
                uf.union(k as u32, (k + 1) as u32);
            }
            if j + 1 < ny && ids[k + nx] == ids[k] && !cuts.v[k] {
                uf.union(k as u32, (k + nx) as u32);
            }
        }
    }
    uf
}

/// Numbers the components in row-major order of their first sample.
fn components(ids: &[u32], uf: &mut UnionFind) -> Components {
    let n = ids.len();
    let mut comp_of_root: HashMap<u32, u32> = HashMap::new();
    let mut comp = vec![FORBIDDEN; n];
    let mut comp_label = Vec::new();
    let mut comp_samples: Vec<usize> = Vec::new();
    for k in 0..n {
        if ids[k] == FORBIDDEN {
            continue;
        }
        let root = uf.find(k as u32);
        let c = *comp_of_root.entry(root).or_insert_with(|| {
            comp_label.push(ids[k]);
            comp_samples.push(0);
            (comp_label.len() - 1) as u32
        });
        comp[k] = c;
        comp_samples[c as usize] += 1;
    }
    Components {
        comp,
        label: comp_label,
        samples: comp_samples,
    }
}

/// Bisects every uncut link between samples of different components (in parallel) and
/// sorts the outcomes into direct crossings, indirect links and unsampled labels.
fn locate_boundaries(
    env: &Environment,
    interner: &HashMap<LabelKey, u32>,
    ids: &[u32],
    comp: &[u32],
    cuts: &Cuts,
    lat: Lattice,
    s: &DecompositionSettings,
) -> Crossings {
    let pairs = crossing_links(comp, cuts, lat);
    let tol = s.boundary_tolerance * env.lss();
    let kinds: Vec<LinkKind> = pairs
        .par_iter()
        .map(|&(a, b)| {
            bisect_link(
                env,
                interner,
                (lat.point(a), ids[a], comp[a]),
                (lat.point(b), ids[b], comp[b]),
                tol,
                s.min_overlap,
            )
        })
        .collect();
    let mut links = Vec::new();
    let mut indirect_links = 0;
    let mut unsampled = BTreeSet::new();
    for k in kinds {
        match k {
            LinkKind::Direct(l) => links.push(l),
            LinkKind::Indirect => indirect_links += 1,
            LinkKind::Unsampled(key) => {
                unsampled.insert(key);
            }
        }
    }
    (links, indirect_links, unsampled)
}

/// The uncut links (k, k+1) and (k, k+nx) between samples of different components, in
/// row-major order.
fn crossing_links(comp: &[u32], cuts: &Cuts, lat: Lattice) -> Vec<(usize, usize)> {
    let (nx, ny) = (lat.nx, lat.ny);
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .flat_map(|(i, j)| {
            let k = j * nx + i;
            let mut v = Vec::with_capacity(2);
            if i + 1 < nx && !cuts.h[k] {
                v.push((k, k + 1));
            }
            if j + 1 < ny && !cuts.v[k] {
                v.push((k, k + nx));
            }
            v
        })
        .filter(|&(a, b)| comp[a] != FORBIDDEN && comp[b] != FORBIDDEN && comp[a] != comp[b])
        .collect()
}

/// Marks the horizontal links (k, k+1) and vertical links (k, k+nx) that an edge crosses.
fn cut_links(env: &Environment, lat: Lattice) -> Cuts {
    let (lo, (hx, hy), nx, ny) = (lat.lo, lat.spacing, lat.nx, lat.ny);
    let mut cut_h = vec![false; nx * ny];
    let mut cut_v = vec![false; nx * ny];
    for (_, poly) in env.polygons() {
        for j in 0..poly.len() {
            let (a, b) = poly.edge(j);
            // Rows: horizontal links at y_r.
            for r in 0..ny {
                let y = lo.y + (r as f64 + OFFSET.1) * hy;
                if (a.y - y) * (b.y - y) < 0.0 {
                    let x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
                    let i = ((x - lo.x) / hx - OFFSET.0).floor();
                    if i >= 0.0 && (i as usize) + 1 < nx {
                        cut_h[r * nx + i as usize] = true;
                    }
                }
            }
            for c in 0..nx {
                let x = lo.x + (c as f64 + OFFSET.0) * hx;
                if (a.x - x) * (b.x - x) < 0.0 {
                    let y = a.y + (x - a.x) * (b.y - a.y) / (b.x - a.x);
                    let r = ((y - lo.y) / hy - OFFSET.1).floor();
                    if r >= 0.0 && (r as usize) + 1 < ny {
                        cut_v[r as usize * nx + c] = true;
                    }
                }
            }
        }
    }
    Cuts { h: cut_h, v: cut_v }
}

/// Merges each component of fewer than `fragment_samples` samples into a same-label
/// component within `fragment_radius` when the straight segment to it carries the label all
/// along and is free; returns the number of merges.
fn merge_fragments(
    env: &Environment,
    ids: &[u32],
    uf: &mut UnionFind,
    lat: Lattice,
    s: &DecompositionSettings,
) -> usize {
    let (lo, spacing, nx, ny) = (lat.lo, lat.spacing, lat.nx, lat.ny);
    let n = ids.len();
    let mut merged = 0;
    let radius = s.fragment_radius as isize;
    // Candidate offsets by increasing distance.
    let mut offsets: Vec<(isize, isize)> = (-radius..=radius)
        .flat_map(|dj| (-radius..=radius).map(move |di| (di, dj)))
        .filter(|&(di, dj)| (di, dj) != (0, 0) && di * di + dj * dj <= radius * radius)
        .collect();
    offsets.sort_by_key(|&(di, dj)| (di * di + dj * dj, dj, di));
    let h = spacing.0.min(spacing.1);
    let mut arcs = FreeArcs::default();
    let mut label_at = |p: Vec2| -> Option<LabelKey> {
        env.free_arcs_into(p, &mut arcs);
        (arcs.location() == PointLocation::Free).then(|| label_of(arcs.arcs()).0)
    };
    let mut small: Vec<usize> = (0..n)
        .filter(|&k| ids[k] != FORBIDDEN)
        .filter(|&k| {
            let root = uf.find(k as u32);
            (uf.size[root as usize] as usize) < s.fragment_samples
        })
        .collect();
    small.sort_unstable();
    for k in small {
        let root = uf.find(k as u32);
        if uf.size[root as usize] as usize >= s.fragment_samples {
            continue; // already absorbed
        }
        let (i, j) = ((k % nx) as isize, (k / nx) as isize);
        let p = sample_point(lo, spacing, i as usize, j as usize);
        let key = label_at(p);
        for &(di, dj) in &offsets {
            let (ti, tj) = (i + di, j + dj);
            if ti < 0 || tj < 0 || ti >= nx as isize || tj >= ny as isize {
                continue;
            }
            let t = tj as usize * nx + ti as usize;
            if ids[t] != ids[k] || uf.find(t as u32) == uf.find(k as u32) {
                continue;
            }
            let q = sample_point(lo, spacing, ti as usize, tj as usize);
            let pieces = (((q - p).norm() / (0.25 * h)).ceil() as usize).max(2);
            let along =
                (1..pieces).all(|m| label_at(p + (q - p) * (m as f64 / pieces as f64)) == key);
            if along && env.segment_is_free(p, q) {
                uf.union(k as u32, t as u32);
                merged += 1;
                break;
            }
        }
    }
    merged
}

/// For each component, its sample farthest (in grid steps) from any other component,
/// forbidden space or the grid's edge; ties go to the first in row-major order.
fn representatives(comp: &[u32], count: usize, lat: Lattice) -> Vec<Vec2> {
    let (nx, ny) = (lat.nx, lat.ny);
    let n = lat.len();
    let big = u32::MAX / 2;
    let mut d = vec![big; n];
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let c = comp[k];
            let edge = i == 0 || j == 0 || i + 1 == nx || j + 1 == ny;
            let differs = |m: usize| comp[m] != c;
            if c == FORBIDDEN
                || edge
                || differs(k - 1)
                || differs(k + 1)
                || differs(k - nx)
                || differs(k + nx)
            {
                d[k] = if c == FORBIDDEN { 0 } else { 1 };
            }
        }
    }
    // Two-pass city-block distance transform within components.
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            if i > 0 && comp[k - 1] == comp[k] {
                d[k] = d[k].min(d[k - 1] + 1);
            }
            if j > 0 && comp[k - nx] == comp[k] {
                d[k] = d[k].min(d[k - nx] + 1);
            }
        }
    }
    for j in (0..ny).rev() {
        for i in (0..nx).rev() {
            let k = j * nx + i;
            if i + 1 < nx && comp[k + 1] == comp[k] {
                d[k] = d[k].min(d[k + 1] + 1);
            }
            if j + 1 < ny && comp[k + nx] == comp[k] {
                d[k] = d[k].min(d[k + nx] + 1);
            }
        }
    }
    let mut best = vec![(0u32, usize::MAX); count];
    for k in 0..n {
        let c = comp[k];
        if c != FORBIDDEN && (best[c as usize].1 == usize::MAX || d[k] > best[c as usize].0) {
            best[c as usize] = (d[k], k);
        }
    }
    best.into_iter().map(|(_, k)| lat.point(k)).collect()
}

/// Bisects the segment between two samples of different components down to `tol`.
fn bisect_link(
    env: &Environment,
    interner: &HashMap<LabelKey, u32>,
    (mut pa, la, ca): (Vec2, u32, u32),
    (mut pb, lb, cb): (Vec2, u32, u32),
    tol: f64,
    min_overlap: f64,
) -> LinkKind {
    let mut arcs = FreeArcs::default();
    while (pb - pa).norm() > tol {
        let m = (pa + pb) * 0.5;
        env.free_arcs_into(m, &mut arcs);
        if arcs.location() != PointLocation::Free {
            return LinkKind::Indirect;
        }
        let (key, _) = label_of(arcs.arcs());
        match interner.get(&key) {
            Some(&id) if id == la => pa = m,
            Some(&id) if id == lb => pb = m,
            Some(_) => return LinkKind::Indirect,
            None => return LinkKind::Unsampled(key),
        }
    }
    let arcs_a = env.free_arcs(pa);
    let arcs_b = env.free_arcs(pb);
    let (_, oa) = label_of(arcs_a.arcs());
    let (_, ob) = label_of(arcs_b.arcs());
    let (na, nb) = (arcs_a.arcs().len(), arcs_b.arcs().len());
    let mut pairs = Vec::new();
    for (ia, a) in arcs_a.arcs().iter().enumerate() {
        for (ib, b) in arcs_b.arcs().iter().enumerate() {
            if a.overlap(b) > min_overlap {
                let ka = (ia + na - oa) % na;
                let kb = (ib + nb - ob) % nb;
                pairs.push((ka as u32, kb as u32));
            }
        }
    }
    pairs.sort_unstable();
    LinkKind::Direct(Link {
        comps: (ca, cb),
        inner: (pa, pb),
        pairs,
    })
}

/// A boundary stretch's key: the two components (smaller first) and the continuation pairs.
pub(super) type StretchKey = (u32, u32, Vec<(u32, u32)>);

/// Groups links by (component pair, continuation pairs), normalised so the first
/// component is the smaller. Each group is one boundary stretch with one continuation
/// pattern; the values are indices into `links`.
pub(super) fn group_links(links: &[Link]) -> BTreeMap<StretchKey, Vec<usize>> {
    let mut groups: BTreeMap<StretchKey, Vec<usize>> = BTreeMap::new();
    for (i, l) in links.iter().enumerate() {
        let (a, b) = l.comps;
        let key = if a < b {
            (a, b, l.pairs.clone())
        } else {
            let mut swapped: Vec<(u32, u32)> = l.pairs.iter().map(|&(x, y)| (y, x)).collect();
            swapped.sort_unstable();
            (b, a, swapped)
        };
        groups.entry(key).or_default().push(i);
    }
    groups
}
