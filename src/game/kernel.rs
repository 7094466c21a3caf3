//! The discriminating kernel on a grid over (x, y, φ): from which states the observer keeps
//! the target in view forever, and the escape distance L* read off its boundary.
//!
//! # The game
//!
//! The target picks its velocity v (|v| ≤ Vt: `headings` directions at full speed, and
//! standing still); the observer answers, knowing v, with a rate φ̇ in the feasible interval
//! |v + Lss φ̇ u⊥(φ)| ≤ Vo, whose ends are ω₋(v, φ) < 0 < ω₊(v, φ) (DESIGN.md §2). The target
//! wins when the rod is not free, or when it stands on the escape point E with the rod
//! outside the safe arc; the observer has won once the rod is in the safe arc.
//!
//! # The value function
//!
//! vigil computes V(x) = inf over the play before the rod reaches the safe arc of the
//! target's distance to E (0 once the rod is not free), the target minimising and the
//! observer maximising. V is Lipschitz in free space, V = 0 exactly on the target's capture
//! basin, and the kernel is {V > 0}. It is the fixed point of the semi-Lagrangian operator
//!
//! ```text
//! V(p, φ) = min_v max_ω  { d(E; p, p + λ v Δt)                       if the step reaches the arc at λ ≤ 1
//!                         { min(d(E; p, p + v Δt), Ṽ(p + v Δt, φ + ω Δt)) otherwise
//! ```
//!
//! with d(E; a, b) the distance from E to the segment ab (the target may pass E mid-step),
//! the arc crossing found on the swept interval of φ (the arc may be a single angle), Ṽ the
//! trilinear interpolant (periodic in φ) and nodes on the safe arc holding |p − E|. The
//! observer's candidate rates are ω₋, 0 and ω₊ (the Hamiltonian is linear in φ̇, so the ends
//! suffice; standing is kept for the discrete scheme).
//!
//! # Boundary and iteration
//!
//! Beyond the grid the free-space value is bounded below by
//! L⁰(p, φ) = max(0, |p − E| − Vt·Lss·ρ(φ)/(Vo − Vt)), ρ the smaller rotation to the safe
//! arc: turning at (Vo − Vt)/Lss is always possible. vigil uses L⁰ there (conservative: it
//! can only shrink the kernel); with obstacles, leaving the grid counts as lost. The
//! iteration starts from L⁰ (a true lower bound) and is monotone:
//! V ← max(V, T V), Jacobi-style (deterministic in parallel), recomputing only the columns
//! (all φ at one (x, y)) within one step of a column that changed in the previous sweep,
//! until nothing changes by more than `tolerance`·cell.

use std::f64::consts::{FRAC_PI_2, TAU};

use rayon::prelude::*;
use serde::Serialize;

use super::fixed_sense::SupportTable;
use crate::bounds::{Kinematics, SafeArc, Sense};
use crate::error::{Error, Result};
use crate::path::{unit, Vec2};

/// The workspace as the kernel sees it: which rod configurations are free.
pub trait Arena: Sync {
    /// True when the rod with the target at `p` and rod angle `phi` (radians) lies in free
    /// space.
    fn is_free(&self, p: Vec2, phi: f64) -> bool;

    /// True when every configuration is free (the unbounded plane without obstacles). The
    /// kernel then skips the collision mask and uses the free-space bound beyond the grid.
    fn is_free_space(&self) -> bool {
        false
    }
}

/// The unbounded plane without obstacles.
#[derive(Debug, Clone, Copy, Default)]
pub struct FreeSpace;

impl Arena for FreeSpace {
    fn is_free(&self, _p: Vec2, _phi: f64) -> bool {
        true
    }

    fn is_free_space(&self) -> bool {
        true
    }
}

/// An escape requirement: the target at `point` with the rod outside `safe_arc` has escaped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeRequirement {
    /// The escape point E.
    pub point: Vec2,
    /// Rod angles (absolute) that are safe when the target is at E.
    pub safe_arc: SafeArc,
}

/// The square of target positions the grid covers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridWindow {
    /// Centre of the square.
    pub center: [f64; 2],
    /// Half its side.
    pub half_width: f64,
}

/// Which observer plays the game.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Observer {
    /// The optimal reacting observer: any feasible rate, either sense, knowing v.
    #[default]
    Optimal,
    /// The seed's rotational motion: always the maximal rate in one sense (used to check the
    /// grid against the exact [`fixed_sense`](super::fixed_sense) characterisation).
    MaximalRate(Sense),
}

/// Settings of the kernel solver, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelSettings {
    /// Grid nodes per side in x and y (default 101, at least 5).
    pub nodes: usize,
    /// Grid nodes in φ over one turn (default 128, at least 8).
    pub angles: usize,
    /// Target headings at full speed (default 64, at least 4), plus standing still.
    pub headings: usize,
    /// Target displacement per time step, in cells (default 4: the scheme's interpolation
    /// error grows as cell²/Δt, its time error as Δt; 4 was the most accurate against the
    /// exact maximal-rate observer, see docs/game.md).
    pub cfl: f64,
    /// Largest rod rotation per time step, in φ cells (default 24); caps Δt when the target
    /// is slow.
    pub max_angle_cells: f64,
    /// The observer.
    pub observer: Observer,
    /// A value change smaller than this times the cell size is no change (default 1e-5).
    pub tolerance: f64,
    /// Sweep limit (default 100 000); the result says whether the iteration converged.
    pub max_sweeps: usize,
}

impl Default for KernelSettings {
    fn default() -> Self {
        KernelSettings {
            nodes: 101,
            angles: 128,
            headings: 64,
            cfl: 4.0,
            max_angle_cells: 24.0,
            observer: Observer::Optimal,
            tolerance: 1e-5,
            max_sweeps: 100_000,
        }
    }
}

impl KernelSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `grid` (nodes), `angles`, `headings`, `cfl`,
    /// `max-angle-cells` or `tolerance` when out of range.
    pub fn validate(&self) -> Result<()> {
        if !(5..=2001).contains(&self.nodes) {
            return Err(Error::invalid(
                "grid",
                "must be between 5 and 2001 nodes per side",
                self.nodes,
            ));
        }
        if !(8..=4096).contains(&self.angles) {
            return Err(Error::invalid(
                "angles",
                "must be between 8 and 4096",
                self.angles,
            ));
        }
        if !(4..=4096).contains(&self.headings) {
            return Err(Error::invalid(
                "headings",
                "must be between 4 and 4096",
                self.headings,
            ));
        }
        for (name, v) in [
            ("cfl", self.cfl),
            ("max-angle-cells", self.max_angle_cells),
            ("tolerance", self.tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, "must be a positive finite number", v));
            }
        }
        Ok(())
    }
}

/// A kernel computation to run.
pub struct KernelProblem<'a> {
    /// Speeds and rod length.
    pub kinematics: Kinematics,
    /// Which configurations are free.
    pub arena: &'a dyn Arena,
    /// The escape requirement.
    pub requirement: EscapeRequirement,
    /// The target positions covered by the grid.
    pub window: GridWindow,
}

/// Table nodes of the maximal-rate observers' support functions used beyond the window.
const OUTER_TABLE: usize = 2048;

/// The resolution a kernel was computed at: state it with every L*.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resolution {
    /// Nodes per side in x and y.
    pub nodes: usize,
    /// Nodes in φ.
    pub angles: usize,
    /// Cell size in x and y (length units).
    pub cell: f64,
    /// Cell size in φ (degrees).
    pub angle_cell_deg: f64,
    /// Time step Δt.
    pub time_step: f64,
    /// Target headings at full speed (standing still comes on top).
    pub headings: usize,
    /// Grid nodes on the safe arc.
    pub safe_arc_nodes: usize,
    /// Width of the safe arc as given (degrees); its crossings are found on the swept
    /// interval of every step, so a single angle (width 0) is resolved.
    pub safe_arc_width_deg: f64,
    /// The square the grid covers.
    pub window: GridWindow,
    /// Sweeps to the fixed point.
    pub sweeps: usize,
    /// Column updates summed over all sweeps (work done, against nodes² × sweeps).
    pub column_updates: u64,
    /// False when `max_sweeps` stopped the iteration first.
    pub converged: bool,
}

/// The computed value function and kernel.
pub struct Kernel {
    grid: Grid,
    values: Vec<f32>,
    resolution: Resolution,
}

struct Grid {
    /// Nodes per side inside the window, and the fixed ring around it.
    n: usize,
    pad: usize,
    /// n + 2·pad.
    nt: usize,
    nphi: usize,
    origin: Vec2,
    h: f64,
    hphi: f64,
    phi0: f64,
    /// Safe arc in φ-cell units: [0, arc_cells].
    arc_cells: f64,
    arc_nodes: usize,
    e: Vec2,
    /// The maximal-rate observer's value in each sense the observer may use (free space
    /// only; empty: leaving the grid is lost).
    outer: Vec<SupportTable>,
}

impl Grid {
    fn point(&self, i: usize, k: usize) -> Vec2 {
        self.origin + Vec2::new(i as f64 * self.h, k as f64 * self.h)
    }

    /// The lower bound used beyond the window at position `q` and φ-cell coordinate `u`:
    /// the best maximal-rate observer's value (exact for it, a lower bound for the optimal
    /// observer), or 0 (lost) outside free space.
    fn outer(&self, q: Vec2, u: f64) -> f64 {
        let y = self.e - q;
        if u <= self.arc_cells + 1e-9 {
            return y.norm();
        }
        let phi = self.phi0 + u * self.hphi;
        self.outer
            .iter()
            .map(|t| {
                let cells = match t.sense() {
                    Sense::Positive => self.nphi as f64 - u,
                    Sense::Negative => u - self.arc_cells,
                };
                t.distance(y, phi, cells * self.hphi)
            })
            .fold(0.0, f64::max)
    }

    fn inner(&self, i: usize, k: usize) -> bool {
        (self.pad..self.pad + self.n).contains(&i) && (self.pad..self.pad + self.n).contains(&k)
    }

    fn cell_coord(&self, phi: f64) -> f64 {
        let u = crate::angle::wrap_2pi(phi - self.phi0) / self.hphi;
        if u >= self.nphi as f64 {
            0.0
        } else {
            u
        }
    }
}

/// The observer's answers to one target action with one rate rule (ω₊ or ω₋), for every
/// φ node: where the step lands (node below and weight of the node above, or the φ-cell
/// coordinate for the outer bound), and the few nodes whose step reaches the safe arc.
#[derive(Debug, Clone, Default)]
struct Answers {
    lo: Vec<u32>,
    w: Vec<f32>,
    land: Vec<f32>,
    /// (node, fraction of the step at which the arc is reached).
    hits: Vec<(u32, f32)>,
}

impl Answers {
    fn new(nphi: usize) -> Self {
        Answers {
            lo: vec![0; nphi],
            w: vec![0.0; nphi],
            land: vec![0.0; nphi],
            hits: Vec::new(),
        }
    }

    /// Fills the answers for target velocity `v` and the rate rule `sign` (+1: ω₊, −1: ω₋):
    /// the rod angle follows φ̇ = ω(v, φ) over the step, integrated with `RK4_STEPS`
    /// classical Runge–Kutta steps, the arc crossing interpolated within its sub-step.
    fn fill(&mut self, grid: &Grid, v: Vec2, k: &Kinematics, dt: f64, sign: f64) {
        let (vo, lss) = (k.vo(), k.lss());
        let nphi = grid.nphi;
        let speed = v.norm();
        let heading = if speed > 0.0 { v.y.atan2(v.x) } else { 0.0 };
        // Rate in φ cells per unit time.
        let rate = |u: f64| {
            let phi = grid.phi0 + u * grid.hphi;
            let (s, c) = (phi + FRAC_PI_2 - heading).sin_cos();
            let root = (vo * vo - speed * speed * s * s).sqrt();
            let omega = if sign > 0.0 {
                (root - speed * c) / lss
            } else {
                -(root + speed * c) / lss
            };
            omega / grid.hphi
        };
        let h = dt / RK4_STEPS as f64;
        self.hits.clear();
        for j in grid.arc_nodes..nphi {
            let start = j as f64;
            let mut u = start;
            let mut hit = None;
            for step in 0..RK4_STEPS {
                let k1 = rate(u);
                let k2 = rate(u + 0.5 * h * k1);
                let k3 = rate(u + 0.5 * h * k2);
                let k4 = rate(u + h * k3);
                let next = u + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
                // The arc is [0, arc_cells] (mod nphi); the start lies outside it.
                let edge = if sign > 0.0 {
                    nphi as f64
                } else {
                    grid.arc_cells
                };
                if (sign > 0.0 && next >= edge) || (sign < 0.0 && next <= edge) {
                    let frac = (edge - u) / (next - u);
                    hit = Some((step as f64 + frac) / RK4_STEPS as f64);
                    break;
                }
                u = next;
            }
            if let Some(lam) = hit {
                self.hits.push((j as u32, lam as f32));
            }
            let land = u.rem_euclid(nphi as f64);
            let lo = (land.floor() as usize).min(nphi - 1);
            self.lo[j] = lo as u32;
            self.w[j] = (land - lo as f64) as f32;
            self.land[j] = land as f32;
        }
    }
}

/// Runge–Kutta steps per time step for the rod angle.
const RK4_STEPS: usize = 4;

/// Headings of the precomputed table for the action aimed straight at E.
const AIM_HEADINGS: usize = 1024;

/// Distance from the origin to the segment a → a + d.
#[inline]
fn seg_dist(a: [f32; 2], d: [f32; 2]) -> f32 {
    let dd = d[0] * d[0] + d[1] * d[1];
    let s = if dd > 0.0 {
        (-(a[0] * d[0] + a[1] * d[1]) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = a[0] + s * d[0];
    let y = a[1] + s * d[1];
    (x * x + y * y).sqrt()
}

/// Computes the kernel of `problem`.
///
/// ```
/// use vigil::bounds::{Kinematics, SafeArc};
/// use vigil::game::{self, EscapeRequirement, FreeSpace, GridWindow, KernelProblem, KernelSettings};
/// use vigil::path::Vec2;
/// let k = Kinematics::new(0.5, 1.0, 1.0)?;
/// let goal = 90f64.to_radians();
/// let problem = KernelProblem {
///     kinematics: k,
///     arena: &FreeSpace,
///     requirement: EscapeRequirement { point: Vec2::zeros(), safe_arc: SafeArc::new(goal, goal)? },
///     window: GridWindow { center: [0.0, 0.0], half_width: 3.0 },
/// };
/// let settings = KernelSettings { nodes: 31, angles: 32, headings: 16, ..KernelSettings::default() };
/// let kernel = game::kernel(&problem, &settings)?;
/// // With the rod on the safe arc the observer keeps the target anywhere but at E itself.
/// assert!(kernel.keeps(Vec2::new(0.5, 0.0), goal));
/// // Far from the arc and next to E, the target wins.
/// assert!(!kernel.keeps(Vec2::new(0.0, -0.05), goal + 3.0));
/// # Ok::<(), vigil::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings or a window that is not a positive finite
/// square.
pub fn kernel(problem: &KernelProblem, settings: &KernelSettings) -> Result<Kernel> {
    settings.validate()?;
    let w = problem.window;
    for v in [w.center[0], w.center[1], w.half_width] {
        crate::error::require_finite("window", v)?;
    }
    if w.half_width <= 0.0 {
        return Err(Error::invalid(
            "window",
            "must have a positive half width",
            w.half_width,
        ));
    }
    let k = &problem.kinematics;
    let (vt, vo, lss) = (k.vt(), k.vo(), k.lss());
    let n = settings.nodes;
    let nphi = settings.angles;
    let h = 2.0 * w.half_width / (n - 1) as f64;
    let hphi = TAU / nphi as f64;
    // A step moves the target `cfl` cells or turns the rod `cfl` φ cells at the standing
    // target's rate Vo/Lss, whichever is longer (semi-Lagrangian interpolation errors grow
    // as cell²/Δt), but never more than `max_angle_cells` φ cells at the fastest rate.
    let dt = (settings.cfl * (h / vt).max(hphi * lss / vo))
        .min(settings.max_angle_cells * hphi * lss / (vo + vt));
    // The ring of fixed values beyond the window is as wide as one step reaches.
    let pad = (vt * dt / h).ceil() as usize + 1;
    let nt = n + 2 * pad;
    let arc = problem.requirement.safe_arc;
    let arc_cells = arc.len() / hphi;
    let arc_nodes = ((arc_cells + 1e-9).floor() as usize + 1).min(nphi);
    let free_space = problem.arena.is_free_space();
    let outer = if free_space {
        let senses: &[Sense] = match settings.observer {
            Observer::Optimal => &[Sense::Positive, Sense::Negative],
            Observer::MaximalRate(s) => match s {
                Sense::Positive => &[Sense::Positive],
                Sense::Negative => &[Sense::Negative],
            },
        };
        senses
            .iter()
            .map(|&s| SupportTable::new(k, s, OUTER_TABLE))
            .collect()
    } else {
        Vec::new()
    };
    let grid = Grid {
        n,
        pad,
        nt,
        nphi,
        origin: Vec2::new(
            w.center[0] - w.half_width - pad as f64 * h,
            w.center[1] - w.half_width - pad as f64 * h,
        ),
        h,
        hphi,
        phi0: arc.start(),
        arc_cells,
        arc_nodes,
        e: problem.requirement.point,
        outer,
    };

    // Target actions: headings at full speed, then standing still (the heading straight at
    // E is added per column).
    let actions: Vec<Vec2> = (0..settings.headings)
        .map(|a| unit(TAU * a as f64 / settings.headings as f64) * vt)
        .chain(std::iter::once(Vec2::zeros()))
        .collect();
    let signs: &[f64] = match settings.observer {
        Observer::Optimal => &[1.0, -1.0],
        Observer::MaximalRate(sense) => match sense {
            Sense::Positive => &[1.0],
            Sense::Negative => &[-1.0],
        },
    };
    let table = |v: Vec2| -> Vec<Answers> {
        signs
            .iter()
            .map(|&sign| {
                let mut a = Answers::new(nphi);
                a.fill(&grid, v, k, dt, sign);
                a
            })
            .collect()
    };
    let answers: Vec<Vec<Answers>> = actions.par_iter().map(|&v| table(v)).collect();
    let aim: Vec<Vec<Answers>> = (0..AIM_HEADINGS)
        .into_par_iter()
        .map(|i| table(unit(TAU * i as f64 / AIM_HEADINGS as f64) * vt))
        .collect();

    // Collision mask (empty in free space): 1 = free.
    let free: Vec<u8> = if free_space {
        Vec::new()
    } else {
        (0..nt * nt * nphi)
            .into_par_iter()
            .map(|idx| {
                let c = idx / nphi;
                let (i, kk) = (c / nt, c % nt);
                let phi = grid.phi0 + (idx % nphi) as f64 * hphi;
                u8::from(grid.inner(i, kk) && problem.arena.is_free(grid.point(i, kk), phi))
            })
            .collect()
    };

    // Initial values, a lower bound everywhere: the maximal-rate observers' value (0 outside
    // free space), |p − E| on the arc, 0 where not free. The ring keeps them.
    let mut values: Vec<f32> = (0..nt * nt * nphi)
        .into_par_iter()
        .map(|idx| {
            let c = idx / nphi;
            let j = idx % nphi;
            if !free.is_empty() && free[idx] == 0 {
                return 0.0;
            }
            let p = grid.point(c / nt, c % nt);
            grid.outer(p, j as f64) as f32
        })
        .collect();

    let reach = pad;
    let tol = (settings.tolerance * h) as f32;
    let mut dirty: Vec<bool> = (0..nt * nt).map(|c| grid.inner(c / nt, c % nt)).collect();
    let mut sweeps = 0;
    let mut column_updates = 0u64;
    let mut converged = false;
    let ctx = Sweep {
        grid: &grid,
        kinematics: k,
        actions: &actions,
        answers: &answers,
        aim: &aim,
        signs,
        dt,
        free: &free,
    };
    while sweeps < settings.max_sweeps {
        let mut active = dilate(&dirty, nt, reach);
        for (c, a) in active.iter_mut().enumerate() {
            *a = *a && grid.inner(c / nt, c % nt);
        }
        let count = active.iter().filter(|&&a| a).count();
        if count == 0 {
            converged = true;
            break;
        }
        column_updates += count as u64;
        sweeps += 1;
        let old = &values;
        let mut next = old.clone();
        let changed: Vec<bool> = next
            .par_chunks_mut(nphi)
            .enumerate()
            .map_init(
                || Scratch::new(nphi, signs.len()),
                |scratch, (c, out)| active[c] && ctx.update_column(old, c, out, scratch, tol),
            )
            .collect();
        values = next;
        dirty = changed;
    }
    let resolution = Resolution {
        nodes: n,
        angles: nphi,
        cell: h,
        angle_cell_deg: hphi.to_degrees(),
        time_step: dt,
        headings: settings.headings,
        safe_arc_nodes: arc_nodes,
        safe_arc_width_deg: arc.len().to_degrees(),
        window: w,
        sweeps,
        column_updates,
        converged,
    };
    Ok(Kernel {
        grid,
        values,
        resolution,
    })
}

/// Everything one sweep reads.
struct Sweep<'a> {
    grid: &'a Grid,
    kinematics: &'a Kinematics,
    actions: &'a [Vec2],
    /// For each action, the answers of each rate rule the observer may use.
    answers: &'a [Vec<Answers>],
    /// The same for `AIM_HEADINGS` headings at full speed (the action aimed at E).
    aim: &'a [Vec<Answers>],
    signs: &'a [f64],
    dt: f64,
    /// Collision mask (empty in free space): 1 = free.
    free: &'a [u8],
}

/// Per-thread scratch space of a sweep.
struct Scratch {
    /// Bilinear column at the landing position, with the first value repeated at the end.
    column: Vec<f32>,
    /// A landing corner is not free (masked arenas).
    blocked: Vec<bool>,
    /// Value of one rate rule, the observer's best, the target's best.
    option: Vec<f32>,
    observer: Vec<f32>,
    target: Vec<f32>,
    /// Answers to the aiming action, recomputed per column.
    aim: Vec<Answers>,
}

impl Scratch {
    fn new(nphi: usize, rules: usize) -> Self {
        Scratch {
            column: vec![0.0; nphi + 1],
            blocked: vec![false; nphi + 1],
            option: vec![0.0; nphi],
            observer: vec![0.0; nphi],
            target: vec![0.0; nphi],
            aim: (0..rules).map(|_| Answers::new(nphi)).collect(),
        }
    }
}

impl Sweep<'_> {
    /// Recomputes column `c` from `old` into `out`; true when a value moved by more than
    /// `tol`.
    fn update_column(
        &self,
        old: &[f32],
        c: usize,
        out: &mut [f32],
        s: &mut Scratch,
        tol: f32,
    ) -> bool {
        let g = self.grid;
        let (nt, nphi) = (g.nt, g.nphi);
        let p = g.point(c / nt, c % nt);
        let r = p - g.e;
        s.target.fill(f32::INFINITY);
        // The fixed headings and standing still, then the heading straight at E (at the
        // speed that lands on E when it is within one step).
        for a in 0..=self.actions.len() {
            let mut answers = std::mem::take(&mut s.aim);
            let (v, rules): (Vec2, &[Answers]) = if a < self.actions.len() {
                (self.actions[a], &self.answers[a])
            } else {
                let dist = r.norm();
                let vt = self.kinematics.vt();
                if dist == 0.0 {
                    s.aim = answers;
                    continue;
                }
                if dist >= vt * self.dt {
                    // Snap to the nearest tabulated heading (it passes within
                    // |p − E|·π/1024 of E).
                    let heading = (-r.y).atan2(-r.x);
                    let idx = ((heading / TAU * AIM_HEADINGS as f64).round() as i64)
                        .rem_euclid(AIM_HEADINGS as i64) as usize;
                    let snapped = TAU * idx as f64 / AIM_HEADINGS as f64;
                    (unit(snapped) * vt, &self.aim[idx])
                } else {
                    // Within one step of E: land on it.
                    let v = -r / self.dt;
                    for (ans, &sign) in answers.iter_mut().zip(self.signs) {
                        ans.fill(g, v, self.kinematics, self.dt, sign);
                    }
                    (v, &answers)
                }
            };
            self.action(old, c, p, r, v, rules, s);
            s.aim = answers;
        }
        let base = c * nphi;
        let mut changed = false;
        for j in g.arc_nodes..nphi {
            let was = old[base + j];
            let now = if !self.free.is_empty() && self.free[base + j] == 0 {
                0.0
            } else {
                was.max(s.target[j])
            };
            if now - was > tol {
                changed = true;
            }
            out[j] = now;
        }
        changed
    }

    /// Folds one target action into `s.target`: the observer's best answer at every node.
    #[allow(clippy::too_many_arguments)]
    fn action(
        &self,
        old: &[f32],
        c: usize,
        p: Vec2,
        r: Vec2,
        v: Vec2,
        rules: &[Answers],
        s: &mut Scratch,
    ) {
        let g = self.grid;
        let (n, nphi) = (g.nt, g.nphi);
        let d = v * self.dt;
        let (r32, d32) = ([r.x as f32, r.y as f32], [d.x as f32, d.y as f32]);
        let seg = seg_dist(r32, d32);
        let q = p + d;
        let gx = (q.x - g.origin.x) / g.h;
        let gy = (q.y - g.origin.y) / g.h;
        let last = (n - 1) as f64;
        let inside = (0.0..=last).contains(&gx) && (0.0..=last).contains(&gy);
        let masked = !self.free.is_empty();
        if inside {
            let (xi, yi) = (
                (gx.floor() as usize).min(n - 2),
                (gy.floor() as usize).min(n - 2),
            );
            let (fx, fy) = ((gx - xi as f64) as f32, (gy - yi as f64) as f32);
            let base = |ii: usize, kk: usize| (ii * n + kk) * nphi;
            let b = [
                base(xi, yi),
                base(xi, yi + 1),
                base(xi + 1, yi),
                base(xi + 1, yi + 1),
            ];
            let w = [
                (1.0 - fx) * (1.0 - fy),
                (1.0 - fx) * fy,
                fx * (1.0 - fy),
                fx * fy,
            ];
            let (c0, c1, c2, c3) = (
                &old[b[0]..b[0] + nphi],
                &old[b[1]..b[1] + nphi],
                &old[b[2]..b[2] + nphi],
                &old[b[3]..b[3] + nphi],
            );
            for j in 0..nphi {
                s.column[j] = w[0] * c0[j] + w[1] * c1[j] + w[2] * c2[j] + w[3] * c3[j];
            }
            s.column[nphi] = s.column[0];
            if masked {
                for j in 0..nphi {
                    s.blocked[j] = b.iter().any(|&bb| self.free[bb + j] == 0);
                }
                s.blocked[nphi] = s.blocked[0];
            }
        }
        let from = g.arc_nodes;
        s.observer[from..].fill(f32::NEG_INFINITY);
        for rule in rules {
            if inside {
                for j in from..nphi {
                    let lo = rule.lo[j] as usize;
                    let (a, b) = (s.column[lo], s.column[lo + 1]);
                    s.option[j] = seg.min(a + rule.w[j] * (b - a));
                }
                if masked {
                    for j in from..nphi {
                        let lo = rule.lo[j] as usize;
                        if s.blocked[lo]
                            || s.blocked[lo + 1]
                            || !self.swept_free(c, j, rule.land[j] as f64)
                        {
                            s.option[j] = 0.0;
                        }
                    }
                }
            } else {
                for j in from..nphi {
                    s.option[j] = seg.min(g.outer(q, rule.land[j] as f64) as f32);
                }
            }
            for &(j, lam) in &rule.hits {
                let j = j as usize;
                s.option[j] = if masked && !self.swept_free(c, j, 0.0) {
                    0.0
                } else {
                    seg_dist(r32, [d32[0] * lam, d32[1] * lam])
                };
            }
            for j in from..nphi {
                s.observer[j] = s.observer[j].max(s.option[j]);
            }
        }
        for j in from..nphi {
            s.target[j] = s.target[j].min(s.observer[j]);
        }
    }

    /// True when the rod sweeps only free nodes of column `c` from node `j` to the φ-cell
    /// coordinate `land`, the shorter way round (a step turns less than half a turn).
    fn swept_free(&self, c: usize, j: usize, land: f64) -> bool {
        let nphi = self.grid.nphi as f64;
        let base = c * self.grid.nphi;
        let mut off = land - j as f64;
        if off > nphi / 2.0 {
            off -= nphi;
        } else if off < -nphi / 2.0 {
            off += nphi;
        }
        let steps = off.abs().ceil() as usize;
        let sign = if off >= 0.0 { 1i64 } else { -1 };
        (0..=steps).all(|st| {
            let jj = (j as i64 + sign * st as i64).rem_euclid(self.grid.nphi as i64) as usize;
            self.free[base + jj] != 0
        })
    }
}

/// Columns within `reach` (Chebyshev) of a dirty column.
fn dilate(dirty: &[bool], n: usize, reach: usize) -> Vec<bool> {
    // Separable: rows, then columns.
    let mut rows = vec![false; n * n];
    for i in 0..n {
        for k in 0..n {
            if dirty[i * n + k] {
                let (lo, hi) = (k.saturating_sub(reach), (k + reach).min(n - 1));
                for kk in lo..=hi {
                    rows[i * n + kk] = true;
                }
            }
        }
    }
    let mut out = vec![false; n * n];
    for i in 0..n {
        for k in 0..n {
            if rows[i * n + k] {
                let (lo, hi) = (i.saturating_sub(reach), (i + reach).min(n - 1));
                for ii in lo..=hi {
                    out[ii * n + k] = true;
                }
            }
        }
    }
    out
}

impl Kernel {
    /// The resolution this kernel was computed at.
    pub fn resolution(&self) -> &Resolution {
        &self.resolution
    }

    /// The escape point the kernel was computed for.
    pub fn escape_point(&self) -> Vec2 {
        self.grid.e
    }

    /// The value V(p, φ): the distance to E the target can still force (0: it escapes),
    /// trilinear between nodes; the outer bound beyond the grid.
    pub fn value(&self, p: Vec2, phi: f64) -> f64 {
        let g = &self.grid;
        let u = g.cell_coord(phi);
        let gx = (p.x - g.origin.x) / g.h;
        let gy = (p.y - g.origin.y) / g.h;
        let last = (g.nt - 1) as f64;
        if !(0.0..=last).contains(&gx) || !(0.0..=last).contains(&gy) {
            return g.outer(p, u);
        }
        let (xi, yi) = (
            (gx.floor() as usize).min(g.nt - 2),
            (gy.floor() as usize).min(g.nt - 2),
        );
        let (fx, fy) = (gx - xi as f64, gy - yi as f64);
        let lo = (u.floor() as usize).min(g.nphi - 1);
        let hi = (lo + 1) % g.nphi;
        let fw = u - lo as f64;
        let at = |ii: usize, kk: usize| {
            let b = (ii * g.nt + kk) * g.nphi;
            let (a, c) = (self.values[b + lo] as f64, self.values[b + hi] as f64);
            a + fw * (c - a)
        };
        (1.0 - fx) * (1.0 - fy) * at(xi, yi)
            + (1.0 - fx) * fy * at(xi, yi + 1)
            + fx * (1.0 - fy) * at(xi + 1, yi)
            + fx * fy * at(xi + 1, yi + 1)
    }

    /// True when the observer keeps the target from (p, φ). The scheme smears V's kink at
    /// the capture basin over about a cell, and V at the exact boundary is about half a
    /// cell, so the kernel is taken as {V > cell/2}.
    pub fn keeps(&self, p: Vec2, phi: f64) -> bool {
        self.value(p, phi) > 0.5 * self.grid.h
    }

    /// Node values V at the φ node nearest `phi` over the window, row-major in y then x:
    /// `out[k * nodes + i]` is at x = centre − half width + i·cell, y likewise with k.
    pub fn slice(&self, phi: f64) -> Vec<f64> {
        let g = &self.grid;
        let j = (g.cell_coord(phi).round() as usize) % g.nphi;
        let mut out = vec![0.0; g.n * g.n];
        for i in 0..g.n {
            for k in 0..g.n {
                let c = (i + g.pad) * g.nt + k + g.pad;
                out[k * g.n + i] = self.values[c * g.nphi + j] as f64;
            }
        }
        out
    }

    /// The escape distance L* along a ray: the boundary of the capture basin for a target
    /// starting at E − D·`direction` (unit vector from the target towards E) with rod angle
    /// `phi`. Beyond the basin V grows linearly (it is the distance the target falls short
    /// by), while the scheme smears its kink over a couple of cells; so vigil locates the
    /// first D at which V reaches 3 cells, fits the secant there and extrapolates to V = 0,
    /// then repeats 3 cells beyond that estimate. V is convex along the ray in free space,
    /// so the secant errs towards larger L* (the safe side). `None` when V stays below
    /// 3 cells to the window's edge.
    pub fn escape_distance(&self, direction: Vec2, phi: f64) -> Option<f64> {
        let g = &self.grid;
        let dir = direction.normalize();
        let at = |d: f64| self.value(g.e - dir * d, phi);
        let extent = g.h * (g.n - 1) as f64 / 2.0 / dir.x.abs().max(dir.y.abs());
        let level = 3.0 * g.h;
        let step = g.h / 8.0;
        let mut d = step;
        while d <= extent && at(d) < level {
            d += step;
        }
        if d > extent {
            return None;
        }
        let secant = |d: f64| {
            let (a, b) = (at(d), at(d + g.h));
            let slope = (b - a) / g.h;
            (slope > 0.0).then(|| d - a / slope)
        };
        let first = secant(d - g.h)?;
        let again = first + level;
        if again + g.h > extent {
            return Some(first);
        }
        secant(again).map(|l| l.max(0.0))
    }
}

#[cfg(test)]
mod tests;
