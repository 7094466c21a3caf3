//! The discriminating kernel on a grid over (x, y, φ): from which states the observer keeps
//! the target in view, and the escape distance L* read off its boundary.
//!
//! # The game
//!
//! The target picks its velocity v (|v| ≤ Vt: `headings` directions at full speed, the
//! heading straight at the escape point, and standing still), never entering forbidden
//! space; the observer answers, knowing v, with a rate φ̇ in the feasible interval
//! |v + Lss φ̇ u⊥(φ)| ≤ Vo, whose ends are ω₋(v, φ) < 0 < ω₊(v, φ) (docs/design.md §2): the ends
//! themselves, `rates` fractions of them and (with `hold`) φ̇ = 0. Two games are solved:
//!
//! * **An escape requirement** (E, safe arcs S): the target wins when the rod is not free,
//!   or when it reaches E with the rod outside S; the observer has won once the rod is in S
//!   (the seed's rotational motion and its goal). V(x) = inf over the play before the rod
//!   reaches S of the target's distance to E (0 once the rod is not free), the target
//!   minimising and the observer maximising; the kernel is {V > 0} and L* its boundary.
//! * **Viability** (no requirement): the target wins when the rod is not free, ever. The
//!   kernel is the set from which the observer keeps the rod free forever (the first
//!   necessary condition of the decomposition, as a game with finite speeds), computed as a
//!   discrete viability kernel in the manner of Saint-Pierre: V is the indicator of the
//!   kept nodes, and a node stays kept while, for every target action, some answer lands
//!   where the interpolated indicator is at least ½.
//!
//! # The value function
//!
//! V is the fixed point of the semi-Lagrangian operator
//!
//! ```text
//! V(p, φ) = min_v max_ω  { d(E; p, p + λ v Δt)                       if the step reaches S at λ ≤ 1
//!                         { min(d(E; p, p + v Δt), Ṽ(p + v Δt, φ + ω Δt)) otherwise
//! ```
//!
//! with d(E; a, b) the distance from E to the segment ab (the target may pass E mid-step;
//! +∞ for viability), the crossing into S found on the swept interval of φ (an arc may be a
//! single angle), Ṽ the trilinear interpolant (periodic in φ) and nodes on S holding
//! |p − E|.
//!
//! # Obstacles
//!
//! With an arena other than [`FreeSpace`](super::FreeSpace) the kernel masks every node
//! whose rod is not free (V = 0 there) and every column whose target position is forbidden
//! (no value: interpolation renormalises over the allowed corners, and a landing cell with
//! no allowed corner counts as lost). A target action is allowed when its straight move
//! stays in free space. An observer answer counts as lost when a corner of its landing cell
//! is masked (conservative landings) or when the rod sweeps a masked node of its starting
//! column on the way (the swept-rod check).
//!
//! # Boundary and iteration
//!
//! Beyond the window the free-space value is bounded below by the value the maximal-rate
//! observer guarantees in each allowed sense (the fixed-sense support functions): exact for
//! that observer, a sound lower bound for the optimal one in free space. vigil uses it in a
//! ring of fixed nodes around the window and for landings beyond it, with obstacles too
//! (the window must then contain every obstacle that matters: beyond it the plane is taken
//! as empty). For a requirement the iteration starts from a lower bound (that value in free
//! space, 0 off the safe arc with obstacles) and is monotone, V ← max(V, T V), capped by
//! the straight-run envelope S ≥ V (`envelope`: what the target forces by running straight
//! at E, in closed form, where that run is open to it; sound, and it removes most of the
//! interpolation's bias towards the observer at V's kink); for viability
//! it starts from the free nodes and removes those that fail, V ← min(V, [T V ≥ ½]), which
//! ends after finitely many sweeps. Both are Jacobi-style (deterministic in parallel)
//! and recompute only the columns (all φ at one (x, y)) within one step of a column that
//! changed in the previous sweep, until nothing changes by more than `tolerance`·cell.
//!
//! # Parts
//!
//! This file holds the public API: the problem, the settings, [`kernel`] and the result,
//! [`Kernel`], with the value read off it. The computation is in parts, each with its own
//! notes:
//!
//! * `grid` — the (x, y, φ) lattice with its fixed ring, the time step, the cell a position
//!   falls in;
//! * `arcs` — the safe arcs in φ-cell units: on-arc nodes, crossings, turns left to them;
//! * `goal` — reach or viability, the escape point and the value beyond the window;
//! * `envelope` — the straight-run cap on V;
//! * `mask` — which columns are target positions and which rods are free, the swept-rod
//!   check;
//! * `actions` — the target's actions per column and which moves are allowed;
//! * `answers` — the observer's rates and where each takes the rod in one step, tabulated;
//! * `update` — the operator T on one column;
//! * `iterate` — the initial values and the sweeps, on two buffers swapped per sweep.

mod actions;
mod answers;
mod arcs;
mod envelope;
mod goal;
mod grid;
mod iterate;
mod mask;
mod units;
mod update;

use serde::Serialize;

use self::actions::Actions;
use self::answers::Tables;
use self::arcs::ArcCells;
use self::envelope::Envelope;
use self::goal::{Goal, Mode};
use self::grid::Grid;
use self::mask::Mask;
use self::units::{Scaled, Units};
use self::update::Sweep;
use super::arena::Arena;
use crate::bounds::Kinematics;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::plane::{SafeArc, Sense, Vec2};

/// An escape requirement: the target at `point` with the rod outside every safe arc has
/// escaped.
#[derive(Debug, Clone, PartialEq)]
pub struct EscapeRequirement {
    /// The escape point E.
    pub point: Vec2,
    /// Rod angles (absolute) that are safe when the target is at E; none: the escape
    /// cannot be prevented.
    pub safe_arcs: Vec<SafeArc>,
}

impl EscapeRequirement {
    /// The requirement that the rod reach the single angle `goal` (radians) before the
    /// target reaches `point`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite angle.
    pub fn at_angle(point: Vec2, goal: f64) -> Result<Self> {
        Ok(EscapeRequirement {
            point,
            safe_arcs: vec![SafeArc::new(goal, goal)?],
        })
    }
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
    /// Observer rates per sense, the fractions k/`rates` (k = 1…`rates`) of the maximal rate
    /// (default 1: the maximal rates only, enough in free space where the Hamiltonian is
    /// linear in φ̇; at most 16).
    pub rates: usize,
    /// Also let the observer hold the rod still, φ̇ = 0 (default false; with obstacles the
    /// observer must be able to follow a wall, and a step turns many φ cells).
    pub hold: bool,
    /// Target displacement per time step, in cells (default 4: the scheme's interpolation
    /// error grows as cell²/Δt, its time error as Δt; 4 was the most accurate against the
    /// exact maximal-rate observer, see docs/game.md).
    pub cfl: f64,
    /// Largest rod rotation per time step, in φ cells (default 24, less than half a turn);
    /// caps Δt when the target is slow or the observer fast.
    pub max_angle_cells: f64,
    /// The observer.
    pub observer: Observer,
    /// A value change smaller than this times the cell size is no change (default 1e-5).
    pub tolerance: f64,
    /// Sweep limit (default 100 000); the result says whether the iteration converged.
    pub max_sweeps: usize,
    /// A signed value (default false; used only for a requirement with safe arcs in free
    /// space, ignored otherwise): a target reaching E with the rod off the goal scores the
    /// terminal payoff P(φ) ≤ 0 instead of 0, so V has no kink at the capture basin's edge
    /// for the interpolation to bias, and L* is V's zero crossing (module `goal`;
    /// docs/game.md "A signed value").
    pub signed: bool,
    /// For a signed V, the target's heading ψ* at arrival (radians, absolute) whose maximal
    /// rates set the terminal payoff's time left, P = −Vt·Δ_σ/|ω_σ(Vt·(cos ψ*, sin ψ*), φ)|
    /// (default `None`: the arriving step's own rate, which the target games by choosing
    /// its last step's heading; module `goal`, docs/game.md "A signed value").
    pub arrival_heading: Option<f64>,
    /// For a signed V, a ray whose escape distance ends the sweeps once it has settled
    /// (default `None`): every [`WATCH_SWEEPS`] sweeps L\* is read along it
    /// ([`Kernel::escape_distance`]), and the sweeps stop when it moved by at most
    /// `tolerance`·cell since the last reading, though values elsewhere may still be
    /// rising ([`Resolution::settled_on_ray`]). The sweeps raise V from a lower bound, so L\*
    /// only falls as they go on: stopping early errs towards a larger L\*, the safe side.
    /// At Vt/Vo = 0.9 the deep capture basin and states far from the ray creep up by ever
    /// smaller amounts for hundreds of sweeps after L\* has settled (docs/game.md "The
    /// signed value as the default"). Ignored for an unsigned V.
    pub watch: Option<Ray>,
}

/// A ray along which [`KernelSettings::watch`] reads L\*: the target starts at
/// E − D·`direction` with the rod at `phi` (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// From the target towards E (normalised when read).
    pub direction: Vec2,
    /// The rod angle.
    pub phi: f64,
}

/// Sweeps between two readings of a watched ray's L\* ([`KernelSettings::watch`]).
pub const WATCH_SWEEPS: usize = 25;

impl Default for KernelSettings {
    fn default() -> Self {
        KernelSettings {
            nodes: 101,
            angles: 128,
            headings: 64,
            rates: 1,
            hold: false,
            cfl: 4.0,
            max_angle_cells: 24.0,
            observer: Observer::Optimal,
            tolerance: 1e-5,
            max_sweeps: 100_000,
            signed: false,
            arrival_heading: None,
            watch: None,
        }
    }
}

impl KernelSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `grid` (nodes), `angles` (also when not more than
    /// twice `max_angle_cells`), `headings`, `rates`, `cfl`, `max-angle-cells` or
    /// `tolerance` when out of range.
    pub fn validate(&self) -> Result<()> {
        if !(5..=2001).contains(&self.nodes) {
            return Err(Error::invalid(
                Parameter::Grid,
                "must be between 5 and 2001 nodes per side",
                self.nodes,
            ));
        }
        if !(8..=4096).contains(&self.angles) {
            return Err(Error::invalid(
                Parameter::Angles,
                "must be between 8 and 4096",
                self.angles,
            ));
        }
        if !(4..=4096).contains(&self.headings) {
            return Err(Error::invalid(
                Parameter::Headings,
                "must be between 4 and 4096",
                self.headings,
            ));
        }
        if !(1..=16).contains(&self.rates) {
            return Err(Error::invalid(
                Parameter::Rates,
                "must be between 1 and 16",
                self.rates,
            ));
        }
        for (name, v) in [
            (Parameter::Cfl, self.cfl),
            (Parameter::MaxAngleCells, self.max_angle_cells),
            (Parameter::Tolerance, self.tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, "must be a positive finite number", v));
            }
        }
        if self.max_angle_cells >= 0.5 * self.angles as f64 {
            return Err(Error::invalid(
                Parameter::Angles,
                format!(
                    "must be more than twice the largest rotation per step, {} φ cells (a step turns less than half a turn): at least {}",
                    self.max_angle_cells,
                    (2.0 * self.max_angle_cells).floor() as usize + 1
                ),
                self.angles,
            ));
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
    /// The escape requirement, or `None` for the viability kernel of the free
    /// configurations.
    pub requirement: Option<EscapeRequirement>,
    /// The target positions covered by the grid.
    pub window: GridWindow,
}

impl KernelProblem<'_> {
    /// The requirement's safe arcs (none for viability).
    fn safe_arcs(&self) -> &[SafeArc] {
        self.requirement
            .as_ref()
            .map_or(&[][..], |r| r.safe_arcs.as_slice())
    }
}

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
    /// Observer rates per sense (fractions of the maximal rate).
    pub rates: usize,
    /// Whether the observer may hold the rod still.
    pub hold: bool,
    /// Whether a collision mask was used (an arena with obstacles).
    pub obstacles: bool,
    /// Grid nodes on the safe arcs.
    pub safe_arc_nodes: usize,
    /// Total width of the safe arcs as given (degrees); their crossings are found on the
    /// swept interval of every step, so a single angle (width 0) is resolved.
    pub safe_arc_width_deg: f64,
    /// The square the grid covers.
    pub window: GridWindow,
    /// Sweeps to the fixed point.
    pub sweeps: usize,
    /// Column updates summed over all sweeps (work done, against nodes² × sweeps).
    pub column_updates: u64,
    /// False when `max_sweeps` stopped the iteration first.
    pub converged: bool,
    /// True when the sweeps stopped because the watched ray's L\* had settled
    /// ([`KernelSettings::watch`]), before every value had; not serialised when false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub settled_on_ray: bool,
    /// Whether V was signed ([`KernelSettings::signed`] in effect); not serialised when
    /// false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub signed: bool,
}

/// The computed value function and kernel, computed in units of Lss (`units`) and read in
/// the caller's.
pub struct Kernel {
    game: Game,
    values: Vec<f32>,
    resolution: Resolution,
    /// The kernel's units in the caller's.
    units: Units,
    /// The escape point as the caller gave it.
    point: Option<Vec2>,
}

/// The discretised game, fixed before the sweeps: the grid, the goal and the mask.
struct Game {
    grid: Grid,
    goal: Goal,
    mask: Mask,
    /// The straight-run cap on V (a requirement with safe arcs).
    envelope: Envelope,
}

impl Game {
    /// Discretises `problem` with `settings`.
    fn new(problem: &KernelProblem, settings: &KernelSettings) -> Self {
        let k = &problem.kinematics;
        let (mode, e) = match &problem.requirement {
            Some(r) => (Mode::Reach, r.point),
            None => (Mode::Viability, Vec2::zeros()),
        };
        let arcs = problem.safe_arcs();
        let grid = Grid::new(&problem.window, settings, k, arcs);
        let arcs = ArcCells::new(arcs, &grid);
        let signed = (settings.signed && problem.arena.is_free_space())
            .then_some((&grid, settings.arrival_heading));
        let goal = Goal::new(mode, e, arcs, k, settings.observer, signed);
        let mask = Mask::new(problem.arena, &grid);
        let envelope = Envelope::new(&grid, &goal, k, problem.arena);
        Game {
            grid,
            goal,
            mask,
            envelope,
        }
    }
}

impl GridWindow {
    /// Checks the window.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `window` unless it is a positive finite square.
    fn validate(&self) -> Result<()> {
        for v in [self.center[0], self.center[1], self.half_width] {
            require_finite(Parameter::Window, v)?;
        }
        if self.half_width <= 0.0 {
            return Err(Error::invalid(
                Parameter::Window,
                "must have a positive half width",
                self.half_width,
            ));
        }
        Ok(())
    }
}

/// Computes the kernel of `problem`.
///
/// ```
/// use vigil::bounds::Kinematics;
/// use vigil::game::{self, EscapeRequirement, FreeSpace, GridWindow, KernelProblem, KernelSettings};
/// use vigil::plane::Vec2;
/// let k = Kinematics::new(0.5, 1.0, 1.0)?;
/// let goal = 90f64.to_radians();
/// let problem = KernelProblem {
///     kinematics: k,
///     arena: &FreeSpace,
///     requirement: Some(EscapeRequirement::at_angle(Vec2::zeros(), goal)?),
///     window: GridWindow { center: [0.0, 0.0], half_width: 3.0 },
/// };
/// let settings = KernelSettings { nodes: 31, angles: 64, headings: 16, ..KernelSettings::default() };
/// let kernel = game::kernel(&problem, &settings)?;
/// // With the rod on the safe arc the observer keeps the target anywhere but at E itself.
/// assert!(kernel.keeps(Vec2::new(0.5, 0.0), goal));
/// // Far from the arc and next to E, the target wins.
/// assert!(!kernel.keeps(Vec2::new(0.0, -0.05), goal + 3.0));
/// # Ok::<(), vigil::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings, a window that is not a positive finite
/// square or an escape point that is not finite.
pub fn kernel(problem: &KernelProblem, settings: &KernelSettings) -> Result<Kernel> {
    settings.validate()?;
    problem.window.validate()?;
    if let Some(req) = &problem.requirement {
        require_finite(Parameter::EscapePoint, req.point.x)?;
        require_finite(Parameter::EscapePoint, req.point.y)?;
    }
    let units = Units::of(&problem.kinematics);
    let scaled = Scaled {
        inner: problem.arena,
        scale: units.length,
    };
    let unit = units.problem(problem, &scaled);
    let k = &unit.kinematics;
    check_memory(&Grid::new(&unit.window, settings, k, unit.safe_arcs()))?;
    let game = Game::new(&unit, settings);
    let aim = (game.goal.mode == Mode::Reach).then_some(game.goal.e);
    let actions = Actions::new(&game, unit.arena, settings.headings, k.vt(), aim);
    let tables = Tables::new(&game, &actions, settings, k);
    let sweep = Sweep {
        game: &game,
        actions: &actions,
        tables: &tables,
    };
    let tol = (settings.tolerance * game.grid.h) as f32;
    let watch = settings.watch.filter(|_| game.goal.is_signed()).map(|ray| {
        let game = &game;
        move |values: &[f32]| signed_distance_on(game, values, ray, f64::INFINITY)
    });
    let watch = watch.as_ref().map(|w| w as iterate::Watch);
    let run = iterate::iterate(&sweep, tol, settings.max_sweeps, watch);
    let resolution = Resolution::new(problem, settings, &game, &run, units);
    Ok(Kernel {
        game,
        values: run.values,
        resolution,
        units,
        point: problem.requirement.as_ref().map(|r| r.point),
    })
}

/// The most memory a kernel's grid may take: 4 GiB.
pub const MAX_KERNEL_BYTES: f64 = 4.0 * (1u64 << 30) as f64;

/// Bytes per grid node: the two `f32` value arrays of the sweeps and the obstacle mask.
const BYTES_PER_NODE: f64 = 9.0;

/// Refuses a grid whose nodes (the window and its ring) would take more than
/// [`MAX_KERNEL_BYTES`], before anything is allocated.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `grid`, with the memory the grid would take.
fn check_memory(grid: &Grid) -> Result<()> {
    let side = grid.n as f64 + 2.0 * grid.pad as f64;
    let bytes = side * side * grid.nphi as f64 * BYTES_PER_NODE;
    if bytes <= MAX_KERNEL_BYTES {
        return Ok(());
    }
    Err(Error::invalid(
        Parameter::Grid,
        format!(
            "and --angles must fit the kernel's memory budget of {:.0} GiB: {side}×{side}×{} nodes (the window and its ring of {} cells) would take {:.3e} bytes; lower --grid or --angles",
            MAX_KERNEL_BYTES / f64::from(1u32 << 30),
            grid.nphi,
            grid.pad,
            bytes
        ),
        format!("--grid {}, --angles {}", grid.n, grid.nphi),
    ))
}

impl Resolution {
    /// The resolution of `game`, discretising `problem` with `settings`, after `run`.
    fn new(
        problem: &KernelProblem,
        settings: &KernelSettings,
        game: &Game,
        run: &iterate::Iteration,
        units: Units,
    ) -> Self {
        let optimal = settings.observer == Observer::Optimal;
        Resolution {
            nodes: game.grid.n,
            angles: game.grid.nphi,
            cell: game.grid.h * units.length,
            angle_cell_deg: game.grid.hphi.to_degrees(),
            time_step: game.grid.dt * units.time,
            headings: settings.headings,
            rates: if optimal { settings.rates } else { 1 },
            hold: settings.hold && optimal,
            obstacles: game.mask.is_masked(),
            safe_arc_nodes: game.goal.arcs.nodes(),
            safe_arc_width_deg: problem
                .safe_arcs()
                .iter()
                .map(|a| a.len().to_degrees())
                .sum(),
            window: problem.window,
            sweeps: run.sweeps,
            column_updates: run.column_updates,
            converged: run.converged,
            settled_on_ray: run.settled_on_ray,
            signed: game.goal.is_signed(),
        }
    }
}

impl Kernel {
    /// The resolution this kernel was computed at.
    pub fn resolution(&self) -> &Resolution {
        &self.resolution
    }

    /// The escape point the kernel was computed for (`None` for a viability kernel).
    pub fn escape_point(&self) -> Option<Vec2> {
        self.point
    }

    /// The escape point in kernel units.
    fn unit_escape_point(&self) -> Option<Vec2> {
        let goal = &self.game.goal;
        (goal.mode == Mode::Reach).then_some(goal.e)
    }

    /// A value in kernel units in the caller's: a distance (a requirement) × Lss, an
    /// indicator (viability) as it is.
    fn value_out(&self, v: f64) -> f64 {
        match self.game.goal.mode {
            Mode::Reach => v * self.units.length,
            Mode::Viability => v,
        }
    }

    /// The value V(p, φ): for a requirement the distance to E the target can still force
    /// (0: the target wins; negative inside the capture basin for a signed V,
    /// [`KernelSettings::signed`]), for viability the indicator of the kept nodes; trilinear
    /// between nodes over the corners whose target position is allowed (0 when none is),
    /// the outer bound beyond the grid.
    pub fn value(&self, p: Vec2, phi: f64) -> f64 {
        self.value_out(self.unit_value(self.units.point_in(p), phi))
    }

    /// [`Kernel::value`] in kernel units, at `p` in kernel units.
    fn unit_value(&self, p: Vec2, phi: f64) -> f64 {
        value_of(&self.game, &self.values, p, phi)
    }

    /// True when the observer keeps the target from (p, φ). For a requirement the scheme
    /// smears V's kink at the capture basin over about a cell, and V at the exact boundary
    /// is about half a cell, so the kernel is taken as {V > cell/2} ({V > 0} for a signed
    /// V, [`KernelSettings::signed`], which has no kink); for viability it is {V > ½}.
    pub fn keeps(&self, p: Vec2, phi: f64) -> bool {
        self.unit_value(self.units.point_in(p), phi) > self.unit_threshold()
    }

    /// The level of [`Kernel::value`] above which a state is kept.
    pub fn threshold(&self) -> f64 {
        self.value_out(self.unit_threshold())
    }

    /// [`Kernel::threshold`] in kernel units.
    fn unit_threshold(&self) -> f64 {
        self.game.goal.threshold(self.game.grid.h)
    }

    /// Node values V at the φ node nearest `phi` over the window, row-major in y then x:
    /// `out[k * nodes + i]` is at x = centre − half width + i·cell, y likewise with k; NaN
    /// where the target position is forbidden.
    pub fn slice(&self, phi: f64) -> Vec<f64> {
        let g = &self.game.grid;
        let j = (g.cell_coord(phi).round() as usize) % g.nphi;
        let mut out = vec![0.0; g.n * g.n];
        for i in 0..g.n {
            for k in 0..g.n {
                let c = (i + g.pad) * g.nt + k + g.pad;
                out[k * g.n + i] = if self.game.mask.column_allowed(c) {
                    self.value_out(self.values[c * g.nphi + j] as f64)
                } else {
                    f64::NAN
                };
            }
        }
        out
    }

    /// The escape distance L* along a ray, see [`Kernel::escape_distance_within`]; the ray
    /// runs to the window's edge.
    pub fn escape_distance(&self, direction: Vec2, phi: f64) -> Option<f64> {
        self.escape_distance_within(direction, phi, f64::INFINITY)
    }

    /// The escape distance L* along a ray: the outer boundary of the capture basin for a
    /// target starting at E − D·`direction` (unit vector from the target towards E) with
    /// rod angle `phi`, for D up to `reach` (where the ray leaves free space, say) and the
    /// window's edge. Beyond the basin V grows linearly (it is the distance the target
    /// falls short by), while the scheme smears its kink over a couple of cells; so vigil
    /// finds the last D at which V is still below 3 cells, fits the secant just beyond it
    /// and extrapolates to V = 0, then repeats 3 cells beyond that estimate. V is convex
    /// along the ray in free space, so the secant errs towards larger L* (the safe side);
    /// with obstacles V may flatten, so the estimate is never taken below the last state on
    /// the ray the kernel loses ([`Kernel::keeps`]'s level; under the straight-run envelope,
    /// for a requirement with safe arcs, the last state with V = 0, which in free space is
    /// at least the straight-line distance to within the interpolation between nodes). When the ray ends before V
    /// reaches 3 cells but some state on it is kept, L* is that last lost state (to a cell).
    ///
    /// For a signed V ([`KernelSettings::signed`]) L* is instead V's last upward zero
    /// crossing on the ray (samples every cell/8, then bisection on the interpolant).
    ///
    /// `None` for a viability kernel, or when the last sample of the ray is lost (the
    /// target wins from every start on it).
    pub fn escape_distance_within(&self, direction: Vec2, phi: f64, reach: f64) -> Option<f64> {
        let unit = self.unit_escape_distance(direction, phi, reach / self.units.length)?;
        Some(unit * self.units.length)
    }

    /// [`Kernel::escape_distance_within`] in kernel units (`reach` too).
    fn unit_escape_distance(&self, direction: Vec2, phi: f64, reach: f64) -> Option<f64> {
        let e = self.unit_escape_point()?;
        if self.game.goal.is_signed() {
            return signed_distance_on(&self.game, &self.values, Ray { direction, phi }, reach);
        }
        let g = &self.game.grid;
        let dir = direction.normalize();
        let at = |d: f64| self.unit_value(e - dir * d, phi);
        let extent = ray_extent(g, dir, reach);
        let level = 3.0 * g.h;
        let step = g.h / 8.0;
        let samples: Vec<(f64, f64)> = (1..)
            .map(|i| i as f64 * step)
            .take_while(|&d| d <= extent)
            .map(|d| (d, at(d)))
            .collect();
        let lost = |v: f64| v <= self.unit_threshold();
        if samples.last().is_none_or(|s| lost(s.1)) {
            return None;
        }
        // The last lost sample up to `d`: L* is not below it. Under the straight-run
        // envelope V is 0 up to the straight-line distance and no longer smeared upwards
        // there, so the floor is V ≤ cell/8 (the kernel's level, a cell/2, would lift L* by
        // up to half a cell; V = 0 itself is fragile, since S at the φ nodes either side of
        // the ray's angle may be just above 0 short of the straight-line distance).
        let floor_level = if self.game.envelope.is_active() {
            0.125 * g.h
        } else {
            self.unit_threshold()
        };
        let last_lost = |d: f64| {
            samples
                .iter()
                .take_while(|s| s.0 <= d)
                .filter(|s| s.1 <= floor_level)
                .last()
                .map_or(0.0, |s| s.0 + 0.5 * step)
        };
        let d = match samples.iter().rposition(|s| s.1 < level) {
            None => step,
            Some(b) if b + 1 == samples.len() => return Some(last_lost(extent)),
            Some(b) => samples[b + 1].0,
        };
        let secant = |d: f64| {
            let (a, b) = (at(d), at(d + g.h));
            let slope = (b - a) / g.h;
            (slope > 0.0).then(|| d - a / slope)
        };
        let floor = last_lost(d);
        let first = secant(d - g.h)?;
        let again = first + level;
        let estimate = if again + g.h > extent {
            first
        } else {
            secant(again).unwrap_or(first)
        };
        Some(estimate.max(floor).max(0.0))
    }
}

/// V at `p` (kernel units) and `phi` from `values` (see [`Kernel::value`]).
fn value_of(game: &Game, values: &[f32], p: Vec2, phi: f64) -> f64 {
    let (g, mask) = (&game.grid, &game.mask);
    let u = g.cell_coord(phi);
    let Some(cell) = g.cell(p) else {
        return game.goal.outer(g, p, u);
    };
    let lo = (u.floor() as usize).min(g.nphi - 1);
    let hi = (lo + 1) % g.nphi;
    let fw = u - lo as f64;
    let (mut sum, mut weight) = (0.0, 0.0);
    for (c, wk) in cell.columns.into_iter().zip(cell.weights()) {
        if !mask.column_allowed(c) {
            continue;
        }
        let b = c * g.nphi;
        let (a, v) = (values[b + lo] as f64, values[b + hi] as f64);
        sum += wk * (a + fw * (v - a));
        weight += wk;
    }
    if weight > 0.0 {
        sum / weight
    } else {
        0.0
    }
}

/// How far a ray from E along −`dir` (normalised) stays in the window, up to `reach`.
fn ray_extent(g: &Grid, dir: Vec2, reach: f64) -> f64 {
    (g.h * (g.n - 1) as f64 / 2.0 / dir.x.abs().max(dir.y.abs())).min(reach.max(0.0))
}

/// A signed V's L\* along `ray` up to `reach` (kernel units; [`Kernel::escape_distance_within`]):
/// V's last upward zero crossing, samples every cell/8, then bisection.
fn signed_distance_on(game: &Game, values: &[f32], ray: Ray, reach: f64) -> Option<f64> {
    let (g, e) = (&game.grid, game.goal.e);
    let dir = ray.direction.normalize();
    let at = |d: f64| value_of(game, values, e - dir * d, ray.phi);
    zero_crossing(at, g.h / 8.0, ray_extent(g, dir, reach))
}

/// The last upward zero crossing of `at` on [0, `extent`]: the samples every `step` find
/// the last one with a value ≤ 0, and bisection (60 halvings) the crossing between it and
/// the next; 0 when none is, `None` when the last sample is ≤ 0 (the target wins all along
/// the ray).
fn zero_crossing(at: impl Fn(f64) -> f64, step: f64, extent: f64) -> Option<f64> {
    let n = (extent / step).floor() as usize;
    let Some(last) = (0..=n).rev().find(|&i| at(i as f64 * step) <= 0.0) else {
        return Some(0.0);
    };
    if last == n {
        return None;
    }
    let (mut a, mut b) = (last as f64 * step, (last + 1) as f64 * step);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if at(m) <= 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

#[cfg(test)]
mod tests;
