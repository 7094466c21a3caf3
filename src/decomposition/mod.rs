//! The cell decomposition of the rod's configuration space ([Seed-holonomic] §III–IV,
//! docs/design.md §4): regions of target positions with the same free-arc labels, cells above them, their
//! adjacency, the recursive elimination of escapable cells and the decision of
//! Proposition 1; escape points with their safe arcs and the second and third conditions
//! ([`escape_points`], [`assess`], [`escape_locus`], [`escape_loci`]).
//!
//! # Method
//!
//! A *region* is a connected set of target positions whose free arcs A(p) carry the same
//! cyclic sequence of contact labels; a *cell* (R, a, b) is one arc above region R, named
//! by what the rod touches at its ends. Instead of building the arrangement of critical
//! curves (reach lines, vertex circles, edge extensions, vertex pairs, conchoids — fragile
//! where they are tangent or coincide, as in hand-made files), vigil labels a grid of target
//! positions by their **exact** free-arc labels and takes connected components:
//!
//! 1. Samples at spacing Lss/[`samples_per_lss`](DecompositionSettings::samples_per_lss)
//!    (offset inside their squares so they avoid the lines hand-made files put curves on);
//!    samples in forbidden space are skipped, links crossing an edge do not connect.
//! 2. Components of equal labels over 4-neighbour links. The thin tips of regions near
//!    tangent curves fall apart into lone samples; a component of fewer than
//!    [`fragment_samples`](DecompositionSettings::fragment_samples) samples joins a
//!    same-label component when a straight segment between them carries that label all
//!    along (checked at a quarter of the spacing), which is a proof that they are connected.
//! 3. Every link between different components is bisected down to
//!    [`boundary_tolerance`](DecompositionSettings::boundary_tolerance)·Lss. If the
//!    bisection meets a third label, the link is not a direct adjacency (it is counted as
//!    *indirect*; if that label belongs to no sample the grid has missed a region, counted in
//!    [`Diagnostics::unsampled_labels`]). Otherwise the arcs just either side of the
//!    boundary give the continuation: cell K on one side continues into K' on the other when
//!    their arcs overlap.
//! 4. Links with the same two regions and the same continuation pattern form one
//!    [`Boundary`] stretch.
//!
//! # Escapable cells and the decision
//!
//! Definition 1: K over R is escapable if some region R' adjacent to R has no cell adjacent
//! to K. Adjacency is read per boundary stretch: K is escapable when the target can cross
//! some stretch of R's boundary where K has no surviving continuation (where two regions
//! share one stretch this is the seed's definition; where they share several with different
//! patterns, the target picks the stretch). A region with no free arc at all is lost to the
//! observer: every cell next to it is escapable. Escapable cells are removed until none is
//! left; the surviving set is the greatest fixed point of a monotone operator, so it does not
//! depend on the order of removal. Proposition 1: if every cell over some region is removed
//! (or it has none), no surveillance strategy exists; otherwise one may exist, depending on
//! the initial configuration and the speeds (the other two conditions).
//!
//! ```
//! use vigil::decomposition::{decompose, Decision};
//! use vigil::geometry::Environment;
//! use vigil::plane::Vec2;
//! // The seed's first example: a room whose two parallel sides are shorter than 2·Lss.
//! let room = vec![Vec2::new(0.0, 0.0), Vec2::new(5.0, 0.0), Vec2::new(5.0, 1.6), Vec2::new(0.0, 1.6)];
//! let env = Environment::new(1.0, Some(room), vec![])?;
//! let d = decompose(&env)?;
//! assert!(matches!(d.decision, Decision::NoStrategy { .. }));
//! assert_eq!((d.regions.len(), d.cells.len()), (19, 32));
//! # Ok::<(), vigil::Error>(())
//! ```

mod escape;
mod sample;

use std::collections::BTreeSet;

use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::geometry::{Contact, Environment, FreeArc, Units};
use crate::plane::Vec2;
use sample::Labelled;

pub use escape::{
    assess, assess_triggered, assess_with, escape_loci, escape_locus, escape_points,
    fastest_rotation, ConditionSettings, DeclaredEscape, EscapeDistance, EscapeKind, EscapePoint,
    EscapeStatus, Incompatibility, Locus, Motion, ObstacleSummary, StateAssessment, TriggerFn,
};
pub use sample::SampleGrid;

/// Settings of the sampled decomposition, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecompositionSettings {
    /// Samples per rod length along each axis (default 64: spacing Lss/64). The decision
    /// and the counts of the shipped problem files are unchanged at twice this.
    pub samples_per_lss: f64,
    /// Largest number of grid samples accepted (default 16 000 000, about 2 GB of work
    /// arrays at most); beyond it lower `samples_per_lss`.
    pub max_samples: usize,
    /// Without a boundary, the sampled box is the obstacles' box grown by this many Lss
    /// (default 2): beyond Lss from every obstacle the rod turns freely, one region.
    pub margin: f64,
    /// Boundaries are located to within this fraction of Lss (default 1e-7).
    pub boundary_tolerance: f64,
    /// Arcs either side of a boundary continue each other when they overlap by more than
    /// this many radians (default 1e-9).
    pub min_overlap: f64,
    /// Components with fewer samples are checked for being fragments of a larger one
    /// (default 16).
    pub fragment_samples: usize,
    /// How far (in grid steps) a fragment looks for the component it belongs to (default
    /// 12; doubled with the resolution).
    pub fragment_radius: usize,
}

impl Default for DecompositionSettings {
    fn default() -> Self {
        DecompositionSettings {
            samples_per_lss: 64.0,
            max_samples: 16_000_000,
            margin: 2.0,
            boundary_tolerance: 1e-7,
            min_overlap: 1e-9,
            fragment_samples: 16,
            fragment_radius: 12,
        }
    }
}

impl DecompositionSettings {
    /// The same settings at twice the resolution.
    pub fn doubled(&self) -> Self {
        DecompositionSettings {
            samples_per_lss: 2.0 * self.samples_per_lss,
            fragment_radius: 2 * self.fragment_radius,
            ..*self
        }
    }

    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `samples-per-lss` (not a finite number ≥ 2) or the
    /// offending field.
    pub fn validate(&self) -> Result<()> {
        if !(self.samples_per_lss.is_finite() && self.samples_per_lss >= 2.0) {
            return Err(Error::invalid(
                Parameter::SamplesPerLss,
                "must be a finite number of at least 2",
                self.samples_per_lss,
            ));
        }
        for (name, v) in [
            (Parameter::Margin, self.margin),
            (Parameter::BoundaryTolerance, self.boundary_tolerance),
            (Parameter::MinOverlap, self.min_overlap),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, "must be a positive finite number", v));
            }
        }
        Ok(())
    }
}

/// A region: a connected set of target positions with one label.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Region {
    /// Index (R0, R1, … in order of the first sample, from the bottom-left).
    pub id: usize,
    /// The cells above it, in canonical order.
    pub cells: Vec<usize>,
    /// Number of grid samples in it.
    pub samples: usize,
    /// Its area, estimated from the samples.
    pub area: f64,
    /// Its most interior sample.
    pub representative: Vec2,
}

/// A cell (R, a, b): one free arc above a region.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// Index.
    pub id: usize,
    /// The region below.
    pub region: usize,
    /// What the rod touches at the arc's start (`None` for a full circle).
    pub start_contact: Option<Contact>,
    /// What the rod touches at the arc's end.
    pub end_contact: Option<Contact>,
    /// The arc at the region's representative point.
    pub arc: FreeArc,
    /// Survives the elimination.
    pub alive: bool,
    /// The elimination round (1, 2, …) that removed it: round r removes every cell
    /// escapable once rounds 1…r−1 are done.
    pub eliminated_in_round: Option<usize>,
}

impl Cell {
    /// The seed's label `(R, a, b)`, e.g. `(R3, E0.1, V1.2)`; `-` for no contact.
    pub fn label(&self) -> String {
        let c = |x: Option<Contact>| x.map_or("-".to_string(), |c| c.to_string());
        format!(
            "(R{}, {}, {})",
            self.region,
            c(self.start_contact),
            c(self.end_contact)
        )
    }
}

/// A stretch of boundary between two regions with one continuation pattern.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Boundary {
    /// The two regions (smaller id first).
    pub regions: (usize, usize),
    /// Cell pairs (over `regions.0`, over `regions.1`) whose arcs continue across it.
    pub continuation: Vec<(usize, usize)>,
    /// Located boundary points (one per grid link crossing it).
    pub points: Vec<Vec2>,
    /// The located point nearest the stretch's mean.
    pub representative: Vec2,
    /// Just inside `regions.0` and `regions.1` at the representative point.
    pub sides: (Vec2, Vec2),
}

/// The outcome of the first necessary condition (Proposition 1).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "decision", rename_all = "kebab-case")]
pub enum Decision {
    /// Some cell survives over every region: a strategy may exist (for suitable initial
    /// configurations and speeds).
    StrategyMayExist,
    /// Every cell over these regions was eliminated (or they have none): no surveillance
    /// strategy exists.
    NoStrategy {
        /// The regions lost to the observer.
        lost_regions: Vec<usize>,
    },
}

impl Decision {
    /// `"strategy-may-exist"` or `"no-strategy"`.
    pub fn name(&self) -> &'static str {
        match self {
            Decision::StrategyMayExist => "strategy-may-exist",
            Decision::NoStrategy { .. } => "no-strategy",
        }
    }
}

/// How well the grid resolved the decomposition.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Diagnostics {
    /// Labels met by bisection that no sample carries: regions smaller than the grid
    /// spacing. Zero for a resolved decomposition; raise the resolution otherwise.
    pub unsampled_labels: usize,
    /// Links between samples of different regions that pass through a third region.
    pub indirect_links: usize,
    /// Boundary crossings located (direct links).
    pub direct_links: usize,
    /// Fragments merged into their region.
    pub fragments_merged: usize,
}

/// The decomposition of an environment's configuration space.
#[derive(Debug, Clone)]
pub struct Decomposition {
    /// Settings used.
    pub settings: DecompositionSettings,
    /// The regions, R0, R1, ….
    pub regions: Vec<Region>,
    /// The cells, in region order.
    pub cells: Vec<Cell>,
    /// The boundary stretches.
    pub boundaries: Vec<Boundary>,
    /// Proposition 1.
    pub decision: Decision,
    /// Resolution diagnostics.
    pub diagnostics: Diagnostics,
    /// The sample grid with each sample's region, for plotting.
    pub grid: SampleGrid,
    /// Per cell, every escape route: a boundary stretch and the cells the cell continues
    /// into across it (none when the stretch leads where it has no continuation at all).
    routes: Vec<Vec<Route>>,
}

/// Decomposes with default settings. See [`decompose_with`].
///
/// # Errors
/// As [`decompose_with`].
pub fn decompose(env: &Environment) -> Result<Decomposition> {
    decompose_with(env, &DecompositionSettings::default())
}

/// Decomposes the configuration space of `env` (see the module documentation), eliminates
/// escapable cells and decides Proposition 1.
///
/// The work is done in the environment's local units ([`Environment::normalised`]:
/// lengths in Lss from the corner of its bounding box), where the samples and the
/// bisections land at the same relative places whatever the file's units and origin; the
/// result's positions, spacings and areas are mapped back to the file's units (angles and
/// counts need no map). For the shipped files the map is the identity.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings, or naming `samples-per-lss` when the grid
/// would exceed [`DecompositionSettings::max_samples`].
pub fn decompose_with(
    env: &Environment,
    settings: &DecompositionSettings,
) -> Result<Decomposition> {
    let (local, units) = env.normalised();
    Ok(decompose_local(&local, settings)?.into_file_units(&units))
}

/// [`decompose_with`] in the units of `env` itself.
fn decompose_local(env: &Environment, settings: &DecompositionSettings) -> Result<Decomposition> {
    settings.validate()?;
    let (lo, hi) = sample_box(env, settings)?;
    let lab = sample::label_grid(env, lo, hi, settings);
    let (regions, mut cells, first_cell) = regions_and_cells(env, &lab);
    let (boundaries, routes) = boundaries_and_routes(&lab, &regions, &first_cell, cells.len());
    let decision = eliminate_and_decide(&routes, &regions, &mut cells);
    let diagnostics = Diagnostics {
        unsampled_labels: lab.unsampled.len(),
        indirect_links: lab.indirect_links,
        direct_links: lab.links.len(),
        fragments_merged: lab.fragments_merged,
    };
    Ok(Decomposition {
        settings: *settings,
        regions,
        cells,
        boundaries,
        decision,
        diagnostics,
        grid: lab.grid,
        routes,
    })
}

/// The box to sample: the environment's bounding box grown by the margin.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `samples-per-lss` when the grid would exceed
/// [`DecompositionSettings::max_samples`].
fn sample_box(env: &Environment, settings: &DecompositionSettings) -> Result<(Vec2, Vec2)> {
    let l = env.lss();
    let (lo, hi) = env.bounding_box(settings.margin * l);
    let step = l / settings.samples_per_lss;
    let count = ((hi.x - lo.x) / step).ceil() * ((hi.y - lo.y) / step).ceil();
    if count > settings.max_samples as f64 {
        // The cause is the ratio of the sampled box to Lss, whichever side it comes from:
        // say it, and the largest sampling that fits (from the box in rod lengths, so that
        // it stays finite when the count overflows).
        let area = ((hi.x - lo.x) / l) * ((hi.y - lo.y) / l);
        let fits = (settings.max_samples as f64 / area).sqrt();
        let count = if count.is_finite() {
            format!("{count:.3e}")
        } else {
            format!("more than {:e}", f64::MAX)
        };
        // Below 2 samples per Lss (the least accepted) only a longer rod helps: by the
        // factor that brings the least sampling within the limit.
        let remedy = if fits >= 2.0 {
            format!("use at most {fits:.3e} samples per Lss (or a longer rod)")
        } else {
            format!(
                "even the least sampling, 2 per Lss, does not fit: the rod must be at least {:.3e} times longer",
                2.0 / fits
            )
        };
        return Err(Error::invalid(
            Parameter::SamplesPerLss,
            format!(
                "gives {count} samples for a sampled box {:.3e} × {:.3e} rod lengths wide, more than the limit of {}; {remedy}",
                (hi.x - lo.x) / l,
                (hi.y - lo.y) / l,
                settings.max_samples
            ),
            settings.samples_per_lss,
        ));
    }
    Ok((lo, hi))
}

/// One region per component and one cell per arc of its label, with the arcs at the
/// region's representative point; also each region's first cell id.
fn regions_and_cells(env: &Environment, lab: &Labelled) -> (Vec<Region>, Vec<Cell>, Vec<usize>) {
    let cell_area = lab.grid.spacing.0 * lab.grid.spacing.1;
    let mut regions = Vec::with_capacity(lab.comp_label.len());
    let mut cells = Vec::new();
    let mut first_cell = Vec::with_capacity(lab.comp_label.len());
    for (r, &label) in lab.comp_label.iter().enumerate() {
        let key = &lab.labels[label as usize];
        let rep = lab.comp_rep[r];
        let arcs = env.free_arcs(rep);
        let (_, offset) = sample::label_of(arcs.arcs());
        let n = key.len();
        first_cell.push(cells.len());
        let contacts = sample::label_contacts(key);
        let ids: Vec<usize> = (0..n).map(|k| cells.len() + k).collect();
        for (k, &(start_contact, end_contact)) in contacts.iter().enumerate() {
            cells.push(Cell {
                id: cells.len(),
                region: r,
                start_contact,
                end_contact,
                arc: arcs.arcs()[(k + offset) % n],
                alive: true,
                eliminated_in_round: None,
            });
        }
        regions.push(Region {
            id: r,
            cells: ids,
            samples: lab.comp_samples[r],
            area: lab.comp_samples[r] as f64 * cell_area,
            representative: rep,
        });
    }
    (regions, cells, first_cell)
}

/// The boundary stretches (one per group of links with the same regions and continuation
/// pattern) and every cell's escape routes across them.
fn boundaries_and_routes(
    lab: &Labelled,
    regions: &[Region],
    first_cell: &[usize],
    cell_count: usize,
) -> (Vec<Boundary>, Vec<Vec<Route>>) {
    let mut boundaries = Vec::new();
    let mut routes: Vec<Vec<Route>> = vec![Vec::new(); cell_count];
    for ((a, b, pairs), members) in sample::group_links(&lab.links) {
        let id = boundaries.len();
        let (a, b) = (a as usize, b as usize);
        let continuation: Vec<(usize, usize)> = pairs
            .iter()
            .map(|&(x, y)| (first_cell[a] + x as usize, first_cell[b] + y as usize))
            .collect();
        for &k in &regions[a].cells {
            let to = continuation
                .iter()
                .filter(|p| p.0 == k)
                .map(|p| p.1)
                .collect();
            routes[k].push(Route { boundary: id, to });
        }
        for &k in &regions[b].cells {
            let to = continuation
                .iter()
                .filter(|p| p.1 == k)
                .map(|p| p.0)
                .collect();
            routes[k].push(Route { boundary: id, to });
        }
        boundaries.push(stretch(lab, (a, b), continuation, &members));
    }
    (boundaries, routes)
}

/// The boundary stretch between regions `a` and `b` made of the links `members`: its points
/// (the midpoints of the located crossings) and the one nearest their mean.
fn stretch(
    lab: &Labelled,
    (a, b): (usize, usize),
    continuation: Vec<(usize, usize)>,
    members: &[usize],
) -> Boundary {
    let inner: Vec<(Vec2, Vec2)> = members
        .iter()
        .map(|&i| {
            let l = &lab.links[i];
            if l.comps.0 as usize == a {
                l.inner
            } else {
                (l.inner.1, l.inner.0)
            }
        })
        .collect();
    let points: Vec<Vec2> = inner.iter().map(|(p, q)| (p + q) * 0.5).collect();
    let mean = points.iter().fold(Vec2::zeros(), |s, p| s + p) / points.len() as f64;
    let best = (0..points.len())
        .min_by(|&i, &j| {
            (points[i] - mean)
                .norm()
                .total_cmp(&(points[j] - mean).norm())
        })
        .unwrap_or(0);
    Boundary {
        regions: (a, b),
        continuation,
        representative: points[best],
        sides: inner[best],
        points,
    }
}

/// Runs the recursive elimination, marks the cells it removes and decides Proposition 1.
fn eliminate_and_decide(routes: &[Vec<Route>], regions: &[Region], cells: &mut [Cell]) -> Decision {
    let rounds = eliminate_rounds(routes);
    for (c, round) in cells.iter_mut().zip(&rounds) {
        c.alive = round.is_none();
        c.eliminated_in_round = *round;
    }
    let lost: Vec<usize> = regions
        .iter()
        .filter(|r| r.cells.iter().all(|&k| !cells[k].alive))
        .map(|r| r.id)
        .collect();
    if lost.is_empty() {
        Decision::StrategyMayExist
    } else {
        Decision::NoStrategy { lost_regions: lost }
    }
}

impl Decomposition {
    /// The decomposition with its positions (representatives, boundary points, the grid's
    /// origin), spacings and areas mapped from local units to the file's by `units`.
    fn into_file_units(mut self, units: &Units) -> Self {
        let (at, len) = (|p: Vec2| units.to_file(p), |l| units.length_to_file(l));
        for r in &mut self.regions {
            r.representative = at(r.representative);
            r.area = len(len(r.area));
        }
        for b in &mut self.boundaries {
            b.points.iter_mut().for_each(|p| *p = at(*p));
            b.representative = at(b.representative);
            b.sides = (at(b.sides.0), at(b.sides.1));
        }
        self.grid.origin = at(self.grid.origin);
        self.grid.spacing = (len(self.grid.spacing.0), len(self.grid.spacing.1));
        self
    }

    /// Number of cells the recursive elimination removed.
    pub fn escapable(&self) -> usize {
        self.cells.iter().filter(|c| !c.alive).count()
    }

    /// Number of elimination rounds that removed something.
    pub fn rounds(&self) -> usize {
        self.cells
            .iter()
            .filter_map(|c| c.eliminated_in_round)
            .max()
            .unwrap_or(0)
    }

    /// The round after which the first region had lost every cell (0 for a region without
    /// cells): where the seed's procedure stops. `None` when no region is lost.
    pub fn first_loss_round(&self) -> Option<usize> {
        self.regions
            .iter()
            .filter(|r| r.cells.iter().all(|&k| !self.cells[k].alive))
            .map(|r| {
                r.cells
                    .iter()
                    .filter_map(|&k| self.cells[k].eliminated_in_round)
                    .max()
                    .unwrap_or(0)
            })
            .min()
    }

    /// How many cells had been removed when the first region was lost (the seed stops
    /// there; vigil continues to the fixed point, which gives the same decision).
    pub fn escapable_at_first_loss(&self) -> Option<usize> {
        let r = self.first_loss_round()?;
        Some(
            self.cells
                .iter()
                .filter(|c| c.eliminated_in_round.is_some_and(|x| x <= r))
                .count(),
        )
    }

    /// The surviving graph's edges: pairs of surviving cells (smaller id first) that
    /// continue each other across some boundary stretch, sorted.
    pub fn surviving_edges(&self) -> Vec<(usize, usize)> {
        let set: BTreeSet<(usize, usize)> = self
            .boundaries
            .iter()
            .flat_map(|b| b.continuation.iter())
            .filter(|&&(x, y)| self.cells[x].alive && self.cells[y].alive)
            .map(|&(x, y)| (x.min(y), x.max(y)))
            .collect();
        set.into_iter().collect()
    }

    /// The region containing `p`, judged by the nearest grid sample (`None` outside the grid
    /// or in forbidden space).
    pub fn region_near(&self, p: Vec2) -> Option<usize> {
        self.grid.region_near(p)
    }

    /// The cell containing the configuration (p, φ): the arc of A(p) containing φ, matched
    /// to the nearest sample's region by its canonical position. `None` when p is not
    /// near a sampled region of the same label or φ is not free.
    pub fn cell_of(&self, env: &Environment, p: Vec2, phi: f64) -> Option<usize> {
        let arcs = env.free_arcs(p);
        let i = arcs.arcs().iter().position(|a| a.contains(phi))?;
        let (key, offset) = sample::label_of(arcs.arcs());
        let contacts = sample::label_contacts(&key);
        let region = &self.regions[self.region_near(p)?];
        let n = contacts.len();
        let same = region.cells.len() == n
            && region
                .cells
                .iter()
                .zip(&contacts)
                .all(|(&k, &c)| (self.cells[k].start_contact, self.cells[k].end_contact) == c);
        same.then(|| region.cells[(i + n - offset) % n])
    }

    /// Runs the elimination again removing one escapable cell at a time, examining cells in
    /// `order` (a permutation of cell ids; cells whose status may have changed are examined
    /// again in first-in first-out order). Returns which cells survive. The result is the
    /// same for every order, and equal to [`Cell::alive`].
    pub fn eliminate_in_order(&self, order: &[usize]) -> Vec<bool> {
        eliminate_ordered(&self.routes, order)
    }

    /// The escape routes of an eliminated cell that lead strictly toward a loss: boundary
    /// stretches across which the cell continues only into cells eliminated in earlier
    /// rounds (or into none). A cell removed in round r has one (that is why it was
    /// removed), so following them from cell to cell reaches, within r crossings, a region
    /// where the rod has no continuation at all: the target's escape plan of Proposition 1.
    pub fn descending_escape_routes(&self, cell: usize) -> Vec<usize> {
        let Some(round) = self.cells.get(cell).and_then(|c| c.eliminated_in_round) else {
            return Vec::new();
        };
        self.routes[cell]
            .iter()
            .filter(|r| {
                r.to.iter().all(|&k| {
                    self.cells[k]
                        .eliminated_in_round
                        .is_some_and(|rk| rk < round)
                })
            })
            .map(|r| r.boundary)
            .collect()
    }

    /// The boundary stretches through which eliminated cell `cell` escapes: those where it
    /// has no surviving continuation.
    pub fn escape_routes(&self, cell: usize) -> Vec<usize> {
        self.routes[cell]
            .iter()
            .filter(|r| r.to.iter().all(|&k| !self.cells[k].alive))
            .map(|r| r.boundary)
            .collect()
    }
}

/// One way out of a cell's region: a boundary stretch and the cells it continues into there.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Route {
    boundary: usize,
    to: Vec<usize>,
}

fn escapable(routes: &[Route], alive: &[bool]) -> bool {
    routes.iter().any(|r| r.to.iter().all(|&k| !alive[k]))
}

/// Synchronous rounds: round r removes every cell escapable w.r.t. the cells alive after
/// round r − 1.
fn eliminate_rounds(routes: &[Vec<Route>]) -> Vec<Option<usize>> {
    let mut alive = vec![true; routes.len()];
    let mut round_of = vec![None; routes.len()];
    for round in 1.. {
        let out: Vec<usize> = (0..routes.len())
            .filter(|&k| alive[k] && escapable(&routes[k], &alive))
            .collect();
        if out.is_empty() {
            break;
        }
        for k in out {
            alive[k] = false;
            round_of[k] = Some(round);
        }
    }
    round_of
}

fn eliminate_ordered(routes: &[Vec<Route>], order: &[usize]) -> Vec<bool> {
    let n = routes.len();
    let mut dependents: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (k, rs) in routes.iter().enumerate() {
        for &m in rs.iter().flat_map(|r| &r.to) {
            dependents[m].push(k);
        }
    }
    let mut alive = vec![true; n];
    let mut queued = vec![false; n];
    let mut queue: std::collections::VecDeque<usize> = std::collections::VecDeque::new();
    for &k in order.iter().filter(|&&k| k < n) {
        if !queued[k] {
            queued[k] = true;
            queue.push_back(k);
        }
    }
    // Cells missing from `order` are examined last.
    for (k, q) in queued.iter_mut().enumerate() {
        if !*q {
            *q = true;
            queue.push_back(k);
        }
    }
    while let Some(k) = queue.pop_front() {
        queued[k] = false;
        if alive[k] && escapable(&routes[k], &alive) {
            alive[k] = false;
            for &d in &dependents[k] {
                if alive[d] && !queued[d] {
                    queued[d] = true;
                    queue.push_back(d);
                }
            }
        }
    }
    alive
}

#[cfg(test)]
mod tests;
