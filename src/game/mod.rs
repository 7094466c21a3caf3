//! L* as the value of a differential game (docs/design.md §7): the target picks any path at
//! speed ≤ Vt, the observer reacts without delay. The straight-line numbers of
//! [`bounds`](crate::bounds) bound L* only for a target that runs straight; this module
//! brackets the game value itself and says which numbers are safe against every target.
//!
//! * [`fixed_sense`] — the seed's observer (maximal rate, positive sense) against any target
//!   path: an exact characterisation as the radial function of a convex set, with the
//!   target's optimal path.
//! * [`antagonistic`] — a lower bound on L*: the worst polyline found against an observer
//!   that knows the path (exact, [`clairvoyant`]).
//! * [`ReactiveSolver`] — a lower bound on L* from a two-phase target that reads the rod
//!   angle once (a straight run, then one open-loop path per piece of the reachable rod
//!   interval), certified by the clairvoyant observer at the pieces' ends.
//! * [`kernel`] — the discriminating kernel on a grid over (x, y, φ) and L* read off its
//!   boundary, with its resolution.
//! * [`evaluate`] — all of them, with the paper's bound, the exact straight-line distance
//!   and the guaranteed bound Vt·Lss·Δ/(Vo − Vt), for the free-space requirement of
//!   `vigil bound` (`vigil game`).
//! * [`surveillance()`] — the surveillance kernel of a whole room: the largest clearance the
//!   observer keeps from each rod configuration against any target, the margin the kernel
//!   policy climbs (`vigil synthesize`).
//! * [`compare`] — every escape point of a problem file: the straight-line numbers beside
//!   L* from the kernel with the file's obstacles, flagged where they fall below it
//!   (`vigil game FILE --compare`).
//!
//! In every case straight ≤ antagonistic ≤ L* ≤ fixed_sense ≤ guaranteed, up to the
//! kernel's grid error.
//!
//! ```
//! use vigil::bounds::Kinematics;
//! use vigil::game::{self, GameSettings, KernelSettings};
//! let k = Kinematics::new(0.5, 1.0, 1.0)?;
//! let settings = GameSettings {
//!     kernel: KernelSettings { nodes: 31, angles: 64, headings: 16, ..KernelSettings::default() },
//!     ..GameSettings::default()
//! };
//! let g = game::evaluate(&k, 0.0, 90f64.to_radians(), &settings)?;
//! assert!(g.straight.distance <= g.fixed_sense.distance);
//! assert!(g.fixed_sense.distance <= g.guaranteed_upper);
//! # Ok::<(), vigil::Error>(())
//! ```

mod antagonistic;
mod antagonistic_obs;
mod arena;
mod bracket;
pub mod clairvoyant;
mod compare;
mod fixed_sense;
mod kernel;
mod reactive;
mod surveillance;
mod switching;

pub use antagonistic::{
    antagonistic, antagonistic_seeded, antagonistic_to_arc, Antagonistic, AntagonisticSettings,
    Seed,
};
pub use antagonistic_obs::{
    antagonistic_among_walls, WallAntagonistic, WallApproach, WallSettings,
};
pub use arena::{Arena, FreeSpace};
pub use bracket::{BracketSettings, BracketTable, LStarBracket, Upper};
pub use compare::{
    compare, Approach, ApproachState, CompareSettings, Comparison, LocusPair, PointComparison,
};
pub use fixed_sense::{
    fixed_sense, fixed_sense_with, FixedSense, FixedSenseSettings, FixedSenseSolver, PathPoint,
};
pub use kernel::{
    kernel, EscapeRequirement, GridWindow, Kernel, KernelProblem, KernelSettings, Observer, Ray,
    Resolution, WATCH_SWEEPS,
};
pub use reactive::{Piece, Reactive, ReactiveSettings, ReactiveSolver};
pub use surveillance::{
    surveillance, Fingerprint, KernelStart, Rule, Surveillance, SurveillanceResolution,
    SurveillanceSettings, KERNEL_FILE_VERSION, MAX_NODES, START_TOLERANCE_CELLS,
};
pub use switching::{Switching, SwitchingSettings};

use std::f64::consts::{PI, TAU};

use serde::Serialize;

use crate::bounds::{Goal, Kinematics, Rotation};
use crate::error::{require_finite, Parameter, Result};
use crate::plane::ccw_delta;
use crate::plane::Vec2;

/// Settings of [`evaluate`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct GameSettings {
    /// The kernel grid (default [`KernelSettings::default`]: 101 × 101 × 128). The φ nodes
    /// are raised so that the rotation spans at least `min_rotation_cells` of them.
    pub kernel: KernelSettings,
    /// At least this many φ cells across the rotation (default 24, at most 2048 nodes).
    pub min_rotation_cells: usize,
    /// The φ nodes are also raised (a multiple of 8, at most [`BASIN_ANGLES_MAX`]) until one
    /// φ cell moves the capture basin's edge by at most this many x, y cells (default 1):
    /// the edge moves by at most Vt·Lss/(Vo − Vt) per radian of rotation left (the
    /// guaranteed bound's slope), so the rule is nphi ≥ 2π·Vt·Lss / ((Vo − Vt) ·
    /// `basin_cells` · h). At Vt/Vo = 0.9 the edge moves up to 9 Lss per radian, and 128 φ
    /// nodes left the interpolation in φ, not in x, y, as the kernel's largest error
    /// (−1.13 % at θ₀ = 20°, Δ = 120°, −0.32 % with the rule's 272 nodes; refining x, y
    /// alone made it worse; docs/game.md "Kernel accuracy"). Positive and finite.
    pub basin_cells: f64,
    /// The largest rod rotation per time step, as a fraction of a turn, for rotations
    /// Δ ≤ 120° (default 0.49: 176°): the kernel's `max_angle_cells` is raised to this
    /// fraction of its φ nodes there, blending linearly back to `max_angle_cells` as Δ grows
    /// to 180° (and kept beyond). A cap in φ cells made Δt shrink at high Vt/Vo, where the
    /// fastest rate (Vo + Vt)/Lss turns the rod far within a step, and the extra steps'
    /// interpolation diffusion tripled the kernel's error there; for the strongly curved
    /// paths of a half turn the longer step costs more (the observer knows the target's
    /// velocity over the whole step) than it saves (docs/game.md). Less than ½.
    pub step_turn: f64,
    /// The window's half width, relative to the farthest the fixed-sense optimal path gets
    /// from the escape point, its reach (default 1.05, for the signed value; at least
    /// [`WINDOW_MARGIN_CELLS`] beyond the reach on coarse grids). Beyond the window the
    /// maximal-rate observers' value is the sound lower bound, exact for them; a tighter
    /// window leaves fewer cells between the plays and those values and makes the cell
    /// finer at the same nodes (it moved L* both ways on the rows measured). The signed
    /// kernel's error is a fixed fraction of a cell (about 0.36 cell high
    /// at Vt/Vo = 0.9, θ₀ ≥ 60°), so at 1.3 × reach it read up to +1.008 % from fixed sense
    /// (0.9 / 90° / 60°), at 1.05 +0.58 % (docs/game.md "A tighter window"). The unsigned
    /// value (`signed: false`) wants 1.3: its read-out fits a secant up to 3 cells beyond
    /// L\*. Positive and finite.
    pub window_factor: f64,
    /// A signed value for the kernel (default true): sets [`KernelSettings::signed`], so
    /// that V has no kink at the capture basin's edge and L* is V's zero crossing, with the
    /// terminal payoff's rate taken at the fixed-sense optimal path's arrival heading
    /// ([`KernelSettings::arrival_heading`]; the arriving step's own rate let the target
    /// choose it, which made L* read 0.8–3.4 % high at 41 nodes). The unsigned value
    /// (false) reads up to 1.3 % below fixed sense at Vt/Vo = 0.9, Δ = 120°, below the
    /// certified lower end of L*; the signed one reads within 1 % of fixed sense wherever
    /// Δ ≤ 120° on the rows measured (docs/game.md "The signed value as the default").
    pub signed: bool,
    /// The exact fixed-sense computation.
    pub fixed_sense: FixedSenseSettings,
    /// The antagonistic search.
    pub antagonistic: AntagonisticSettings,
}

impl Default for GameSettings {
    fn default() -> Self {
        GameSettings {
            kernel: KernelSettings::default(),
            min_rotation_cells: 24,
            basin_cells: 1.0,
            step_turn: 0.49,
            window_factor: 1.05,
            signed: true,
            fixed_sense: FixedSenseSettings::default(),
            antagonistic: AntagonisticSettings::default(),
        }
    }
}

/// L* from the kernel, with the resolution it was computed at.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KernelDistance {
    /// L* read off the kernel's boundary along the approach ray (`None` if the target wins
    /// all the way to the window's edge).
    pub distance: Option<f64>,
    /// The grid it was read from; `None` for a zero rotation, answered L* = 0 exactly
    /// without a grid (there is nothing to resolve).
    pub resolution: Option<Resolution>,
}

/// Everything vigil knows about one free-space requirement as a game.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GameReport {
    /// The exact straight-line minimum (both senses), as `vigil bound`'s `exact`.
    pub straight: Rotation,
    /// The seed's bound (positive sense).
    pub paper: Rotation,
    /// The seed's observer against any target path.
    pub fixed_sense: FixedSense,
    /// A lower bound on L* from polylines against a path-knowing observer.
    pub antagonistic: Antagonistic,
    /// L* from the kernel.
    pub kernel: KernelDistance,
    /// Vt·Lss·Δ/(Vo − Vt), Δ the positive-sense rotation: safe against every target.
    pub guaranteed_upper: f64,
    /// True when the paper's distance is below the fixed-sense one by more than
    /// [`UNSAFE_MARGIN`] (relative): the seed's own strategy started at the paper's distance
    /// loses to a target that curves its path. See [`paper_beaten`].
    pub paper_unsafe: bool,
}

/// The relative margin by which the paper's distance must fall below the fixed-sense one for
/// [`GameReport::paper_unsafe`]: 10⁻⁹, ten times the fixed-sense distance's relative error
/// (its table interpolates to about 10⁻¹⁰).
pub const UNSAFE_MARGIN: f64 = 1e-9;

/// Whether the paper's distance `paper` is beaten by a distance `fixed` that a curving target
/// forces on the seed's observer: paper < fixed · (1 − [`UNSAFE_MARGIN`]).
///
/// The two are equal in exact arithmetic wherever the straight run is the target's best
/// against the fixed-sense observer (in the limit Vt → 0, for example), and there a plain
/// `paper < fixed` would be decided by rounding, differently in other units. With the margin
/// the flag is a claim beyond the computation's error, the same in every unit.
pub fn paper_beaten(paper: f64, fixed: f64) -> bool {
    paper < fixed * (1.0 - UNSAFE_MARGIN)
}

/// Evaluates the free-space requirement of `vigil bound` as a game: the escape point lies
/// ahead of a target that starts heading straight at it with relative angle θ₀; the rod
/// must reach the absolute angle that corresponds to θ₁, the positive-sense rotation being
/// Δ = θ₁ − θ₀ mod 2π (the optimal observer may turn either way).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for non-finite angles or bad
/// settings; errors of the SOCP layer.
pub fn evaluate(
    k: &Kinematics,
    theta0: f64,
    theta1: f64,
    settings: &GameSettings,
) -> Result<GameReport> {
    require_finite(Parameter::Theta0Deg, theta0)?;
    require_finite(Parameter::Theta1Deg, theta1)?;
    settings.kernel.validate()?;
    let delta = ccw_delta(theta0, theta1);
    let paper = k.paper(theta0, theta1);
    let straight = k.exact(theta0, Goal::Angle(theta1));
    let fixed = fixed_sense_with(k, theta0, delta, &settings.fixed_sense)?;
    let anta = if delta > 0.0 {
        let bracket = BracketSettings {
            fixed_sense: settings.fixed_sense.clone(),
            antagonistic: settings.antagonistic.clone(),
            ..BracketSettings::default()
        };
        BracketTable::new(k, &bracket)?.antagonistic(theta0, delta)?
    } else {
        antagonistic(k, theta0, delta, &fixed.path, &settings.antagonistic)?
    };
    let guaranteed_upper = k.vt() * k.lss() * delta / (k.vo() - k.vt());
    let kernel = if delta == 0.0 {
        // No rotation: L* = 0 at once, without a grid (whose window would shrink to nothing).
        KernelDistance {
            distance: Some(0.0),
            resolution: None,
        }
    } else {
        kernel_distance(k, theta0, delta, &fixed, settings)?
    };
    Ok(GameReport {
        paper_unsafe: paper_beaten(paper.distance, fixed.distance),
        straight,
        paper,
        fixed_sense: fixed,
        antagonistic: anta,
        kernel,
        guaranteed_upper,
    })
}

/// L* from the kernel of the free-space requirement of [`evaluate`] (Δ > 0), in
/// coordinates with E at the origin and the target approaching along +y (as fixed_sense:
/// target at the origin, E at (0, D)).
fn kernel_distance(
    k: &Kinematics,
    theta0: f64,
    delta: f64,
    fixed: &FixedSense,
    settings: &GameSettings,
) -> Result<KernelDistance> {
    let (ks, problem) = game_kernel(k, theta0, delta, fixed, settings)?;
    let grid = kernel(&problem, &ks)?;
    Ok(KernelDistance {
        distance: grid.escape_distance(Vec2::new(0.0, 1.0), theta0),
        resolution: Some(grid.resolution().clone()),
    })
}

/// The kernel settings and problem [`kernel_distance`] solves: [`game_grid`]'s, and for a
/// signed V the arrival heading ([`arrival_heading`]) and the approach ray watched
/// ([`KernelSettings::watch`]).
///
/// # Errors
/// Those of [`game_grid`], [`arrival_heading`] and [`EscapeRequirement::at_angle`].
fn game_kernel(
    k: &Kinematics,
    theta0: f64,
    delta: f64,
    fixed: &FixedSense,
    settings: &GameSettings,
) -> Result<(KernelSettings, KernelProblem<'static>)> {
    let (mut ks, half) = game_grid(k, delta, fixed, settings)?;
    if ks.signed {
        ks.arrival_heading = arrival_heading(k, theta0, delta, fixed, &settings.fixed_sense)?;
        ks.watch = Some(Ray {
            direction: Vec2::new(0.0, 1.0),
            phi: theta0,
        });
    }
    let problem = KernelProblem {
        kinematics: *k,
        arena: &FreeSpace,
        requirement: Some(EscapeRequirement::at_angle(Vec2::zeros(), theta0 + delta)?),
        window: GridWindow {
            center: [0.0, 0.0],
            half_width: half,
        },
    };
    Ok((ks, problem))
}

/// The target's heading on reaching E on the fixed-sense optimal play of the sense that
/// turns the rod less than half a turn, for a signed kernel's terminal payoff
/// ([`KernelSettings::arrival_heading`]): `fixed`'s last heading when Δ ≤ π; else the
/// mirror image (x → −x, ψ → π − ψ) of the positive-sense play of (−θ₀, 2π − Δ), which is
/// the negative-sense play of (θ₀, Δ). `None` for an empty path.
///
/// # Errors
/// Those of [`fixed_sense_with`].
fn arrival_heading(
    k: &Kinematics,
    theta0: f64,
    delta: f64,
    fixed: &FixedSense,
    settings: &FixedSenseSettings,
) -> Result<Option<f64>> {
    if delta <= PI {
        return Ok(fixed.path.last().map(|p| p.heading));
    }
    let mirror = fixed_sense_with(k, -theta0, TAU - delta, settings)?;
    Ok(mirror.path.last().map(|p| PI - p.heading))
}

/// The kernel settings and the window's half width [`kernel_distance`] uses for a rotation
/// `delta`: the window `window_factor` × the fixed-sense reach, the φ nodes raised for the
/// rotation ([`angles_for`]) and the basin ([`angles_for_basin`]), the step cap of
/// [`step_cells`].
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for bad settings.
fn game_grid(
    k: &Kinematics,
    delta: f64,
    fixed: &FixedSense,
    settings: &GameSettings,
) -> Result<(KernelSettings, f64)> {
    let mut ks = settings.kernel.clone();
    let half = window_half(
        fixed.reach().max(k.lss() * 1e-3),
        ks.nodes,
        settings.window_factor,
    )?;
    ks.angles = angles_for(ks.angles, delta, settings.min_rotation_cells);
    let h = 2.0 * half / (ks.nodes - 1) as f64;
    ks.angles = angles_for_basin(ks.angles, k, h, settings.basin_cells)?;
    ks.max_angle_cells = step_cells(&ks, delta, settings.step_turn);
    ks.signed = settings.signed;
    ks.validate()?;
    Ok((ks, half))
}

/// Cells the game's window keeps beyond the fixed-sense reach at the least, whatever
/// [`GameSettings::window_factor`] says: the approach ray's zero crossing, a little above the
/// reach where the kernel errs high, must lie inside the window (the read-out stops at its
/// edge). It binds below 97 nodes (41 nodes: 1.11 × reach).
pub const WINDOW_MARGIN_CELLS: f64 = 2.0;

/// The window's half width for a fixed-sense `reach` on `nodes` nodes per side: `factor` ×
/// `reach`, and at least [`WINDOW_MARGIN_CELLS`] cells h = 2·half/(nodes − 1) beyond it,
/// half ≥ reach / (1 − 2m/(nodes − 1)) (at most 2 × reach).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `window factor` unless
/// `factor` is positive and finite.
fn window_half(reach: f64, nodes: usize, factor: f64) -> Result<f64> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(crate::Error::invalid(
            Parameter::WindowFactor,
            "must be a positive finite number",
            factor,
        ));
    }
    let cells = (nodes.max(2) - 1) as f64;
    let margin = 1.0 / (1.0 - (2.0 * WINDOW_MARGIN_CELLS / cells).min(0.5));
    Ok(factor.max(margin) * reach)
}

/// The largest rod rotation per step in φ cells for a rotation `delta`: `turn` of the φ
/// nodes up to 120°, blending linearly to the kernel's own cap at 180° (see
/// [`GameSettings::step_turn`]), never below that cap.
fn step_cells(ks: &KernelSettings, delta: f64, turn: f64) -> f64 {
    let blend = ((PI - delta) / (PI / 3.0)).clamp(0.0, 1.0);
    let raised = turn * ks.angles as f64;
    ks.max_angle_cells + blend * (raised - ks.max_angle_cells).max(0.0)
}

/// φ nodes: at least `base`, and enough (a multiple of 8, at most [`BASIN_ANGLES_MAX`])
/// that one φ cell moves the capture basin's edge by at most `basin_cells` cells `h` (see
/// [`GameSettings::basin_cells`]): 2π·Vt·Lss / ((Vo − Vt)·`basin_cells`·h).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `basin-cells` unless
/// `basin_cells` is positive and finite.
fn angles_for_basin(base: usize, k: &Kinematics, h: f64, basin_cells: f64) -> Result<usize> {
    if !(basin_cells.is_finite() && basin_cells > 0.0) {
        return Err(crate::Error::invalid(
            Parameter::BasinCells,
            "must be a positive finite number",
            basin_cells,
        ));
    }
    let slope = k.vt() * k.lss() / (k.vo() - k.vt());
    let want = TAU * slope / (basin_cells * h);
    let want = if want.is_finite() {
        ((want / 8.0).ceil() as usize).saturating_mul(8)
    } else {
        BASIN_ANGLES_MAX
    };
    Ok(base.max(want.min(BASIN_ANGLES_MAX)))
}

/// The most φ nodes [`GameSettings::basin_cells`] asks for: 1024, eight times the default
/// 128 (the kernel's time and memory grow linearly with them). The cap binds where the
/// basin is small against the guaranteed bound's slope (Vt/Vo = 0.9, θ₀ ≥ 60°: 560–3032
/// wanted), and there the edge moves less than that slope says. At 0.9, θ₀ = 90°, Δ = 90°
/// (1192 wanted) L* read −1.05 % from fixed sense at 512 nodes, −0.92 % at 1024
/// (docs/game.md "Kernel accuracy").
pub const BASIN_ANGLES_MAX: usize = 1024;

/// φ nodes: at least `base`, and enough (a multiple of 8, at most 2048) for a rotation of
/// `delta` to span `min_cells` of them.
fn angles_for(base: usize, delta: f64, min_cells: usize) -> usize {
    if delta > 0.0 {
        let want = (min_cells as f64 * TAU / delta / 8.0).ceil() as usize * 8;
        base.max(want.min(2048))
    } else {
        base
    }
}

#[cfg(test)]
mod limit_tests;

#[cfg(test)]
mod tests {
    use std::sync::OnceLock;

    use super::*;

    /// The test cases (Vt/Vo, θ₀, θ₁ in degrees), each evaluated once and shared by the
    /// tests below: a 41-node grid with 32 headings and the unsigned value (its read-out
    /// error, `BELOW` and `ABOVE` cells, is checked in `ordering_of_every_bound`).
    const CASES: [(f64, f64, f64); 3] =
        [(0.5, 0.0, 90.0), (0.75, 90.0, 270.0), (0.25, -15.0, 15.0)];

    fn reports() -> &'static [GameReport] {
        static REPORTS: OnceLock<Vec<GameReport>> = OnceLock::new();
        REPORTS.get_or_init(|| {
            let settings = GameSettings {
                kernel: KernelSettings {
                    nodes: 41,
                    headings: 32,
                    ..KernelSettings::default()
                },
                signed: false,
                window_factor: 1.3,
                ..GameSettings::default()
            };
            CASES
                .iter()
                .map(|&(ratio, t0, t1)| {
                    let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
                    evaluate(&k, t0.to_radians(), t1.to_radians(), &settings).unwrap()
                })
                .collect()
        })
    }

    /// The kernel's read-out error, in its own cells h: below the true L* by at most h/4 (the
    /// interpolation's bias towards the observer; h/4 is the stated resolution of the
    /// straight-run envelope's read-out, docs/game.md "Kernel accuracy"), above it by at
    /// most h/8 (the read-out's sampling step; its secant errs towards larger L*).
    const BELOW: f64 = 0.25;
    const ABOVE: f64 = 0.125;

    /// straight ≤ antagonistic ≤ kernel L* ≤ fixed_sense ≤ guaranteed: the exact bounds to
    /// the SOCP's 1e-3, the kernel within its own read-out error of the exact bracket
    /// [antagonistic, fixed sense] (`BELOW`, `ABOVE`; measured at 41 nodes, 32 headings:
    /// 0.071 h below antagonistic at Vt/Vo = 0.5, Δ = 90°, where the bracket is 0.002 h
    /// wide; 0.007 h at 0.25; inside the 4.7 h wide bracket at 0.75, Δ = 180°).
    #[test]
    fn ordering_of_every_bound() {
        for (&(ratio, ..), g) in CASES.iter().zip(reports()) {
            let l = g.kernel.distance.unwrap();
            let h = g.kernel.resolution.as_ref().unwrap().cell;
            let s = g.straight.distance;
            assert!(s <= g.antagonistic.lower * (1.0 + 1e-3), "{ratio}: {g:?}");
            assert!(
                g.antagonistic.lower <= l + BELOW * h,
                "{ratio}: anta {} kernel {l} (cell {h})",
                g.antagonistic.lower
            );
            assert!(
                l <= g.fixed_sense.distance + ABOVE * h,
                "{ratio}: kernel {l} fixed {} (cell {h})",
                g.fixed_sense.distance
            );
            assert!(g.fixed_sense.distance <= g.guaranteed_upper * (1.0 + 1e-9));
            assert_eq!(
                g.paper_unsafe,
                g.paper.distance < g.fixed_sense.distance * (1.0 - 1e-9)
            );
            assert!(g.kernel.resolution.as_ref().unwrap().converged);
        }
    }

    /// Refinement: the kernel's L* at Vt/Vo = 0.5, θ₀ = 0°, Δ = 90° (the bracket
    /// [antagonistic, fixed sense] = [1.32590, 1.32606] is 1.2e-4 wide) on 17, 25, 33 and 41
    /// nodes per side (cells 0.215 … 0.086; 32 headings, the game's φ nodes and time step,
    /// both shrinking with the cell), each within its own read-out error of the bracket:
    /// at most h/4 below it and h/8 above, so the admitted error falls with the cell, by 2.5
    /// times over these grids. (An extrapolated limit is not tested: the measured sequence,
    /// 1.33332, 1.31985, 1.31311, 1.31980, is not monotone — its errors, −0.03 to +0.12 h,
    /// are the read-out's and change sign — so no order > 0 fits it.)
    #[test]
    fn refinement_keeps_l_star_within_a_shrinking_error_of_the_bracket() {
        let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
        let g = &reports()[0];
        let (t0, delta) = (0.0, 0.5 * PI);
        let (lo, hi) = (g.antagonistic.lower, g.fixed_sense.distance);
        let mut seq: Vec<(usize, f64, f64)> = [17, 25, 33]
            .iter()
            .map(|&nodes| {
                let settings = GameSettings {
                    kernel: KernelSettings {
                        nodes,
                        headings: 32,
                        ..KernelSettings::default()
                    },
                    signed: false,
                    window_factor: 1.3,
                    ..GameSettings::default()
                };
                let kd = kernel_distance(&k, t0, delta, &g.fixed_sense, &settings).unwrap();
                assert!(kd.resolution.as_ref().unwrap().converged);
                (
                    nodes,
                    kd.distance.unwrap(),
                    kd.resolution.as_ref().unwrap().cell,
                )
            })
            .collect();
        seq.push((
            41,
            g.kernel.distance.unwrap(),
            g.kernel.resolution.as_ref().unwrap().cell,
        ));
        for w in seq.windows(2) {
            assert!(w[1].2 < w[0].2, "{seq:?}");
        }
        assert!(seq[0].2 > 2.4 * seq[3].2, "{seq:?}");
        for &(nodes, l, h) in &seq {
            assert!(
                l >= lo - BELOW * h,
                "{nodes}: L* {l} below [{lo}, {hi}] by > h/4, h = {h}"
            );
            assert!(
                l <= hi + ABOVE * h,
                "{nodes}: L* {l} above [{lo}, {hi}] by > h/8, h = {h}"
            );
        }
    }

    /// Small rotation, slow target: the best path is straight and the kernel reproduces the
    /// straight-line L; Vt/Vo = 0.75 and 180° from θ₀ = 90°: curved paths win and the kernel
    /// exceeds it by far more than its grid error.
    #[test]
    fn kernel_reproduces_straight_where_straight_is_best_and_exceeds_it_elsewhere() {
        let g = &reports()[2];
        let l = g.kernel.distance.unwrap();
        assert!(
            (l - g.straight.distance).abs() < 0.03 * l,
            "{l} vs {}",
            g.straight.distance
        );
        let g = &reports()[1];
        let l = g.kernel.distance.unwrap();
        assert!(
            l > 1.15 * g.straight.distance,
            "{l} vs {}",
            g.straight.distance
        );
        assert!(g.paper_unsafe);
    }

    /// The reactive (two-phase) lower bound stays below the kernel's L* within one cell at
    /// Vt/Vo = 0.75, θ₀ = 90°, Δ = 180° (the case where the open-loop bound is weakest),
    /// and lies above the open-loop bound.
    #[test]
    fn reactive_bound_below_the_kernel() {
        let g = &reports()[1];
        let k = Kinematics::new(0.75, 1.0, 1.0).unwrap();
        let (t0, d) = (90f64.to_radians(), 180f64.to_radians());
        let table = BracketTable::new(&k, &BracketSettings::default()).unwrap();
        let upper = table.upper(t0, t0 + d).unwrap().distance;
        let open = g.antagonistic.lower;
        let r = table.reactive(t0, d, open, upper).unwrap().unwrap();
        let (l, cell) = (
            g.kernel.distance.unwrap(),
            g.kernel.resolution.as_ref().unwrap().cell,
        );
        assert!(
            r.lower > open && r.lower <= l + cell,
            "{} vs kernel {l} ± {cell}",
            r.lower
        );
        assert_eq!(table.bracket(t0, t0 + d).unwrap().lower, r.lower);
    }

    /// The kernel's accuracy (issue 15 item 6) at 41 nodes, the coarse grid of the tests
    /// above, and one case at the default grid: L* never below the straight-line distance by
    /// more than a quarter cell (the straight-run envelope is exact at the nodes; between
    /// them V is interpolated, measured worst −0.03 cell), and within 1 % of fixed_sense for
    /// rotations up to 120° (measured worst at 41 nodes 0.87 %, at 101 nodes 0.9 %, see
    /// docs/game.md; the true L* lies between the antagonistic lower bound, within 0.5 % of
    /// fixed_sense there, and fixed_sense). The first case, Vt/Vo = 0.9, θ₀ = 20°,
    /// Δ = 120°, checks the φ nodes' basin rule ([`GameSettings::basin_cells`]) where it
    /// alone sets them: measured −0.65 % with it (112 nodes), −2.68 % without (24).
    /// The φ nodes the default grid gets at Vt/Vo = 0.9, θ₀ = 90°, Δ = 90°, where the basin
    /// rule wants 1192: at least 1024, the count measured to bring L* within 1 % of fixed
    /// sense there (512: −1.05 %, 1024: −0.92 %; docs/game.md "Kernel accuracy", too slow
    /// for a test: 6–17 min). With the cap at 512 this fails; it runs no kernel.
    #[test]
    fn steep_rows_get_the_phi_nodes_their_accuracy_needs() {
        let k = Kinematics::new(0.9, 1.0, 1.0).unwrap();
        let (t0, delta) = (f64::to_radians(90.0), f64::to_radians(90.0));
        let settings = GameSettings::default();
        let fixed = fixed_sense_with(&k, t0, delta, &settings.fixed_sense).unwrap();
        let (ks, half) = game_grid(&k, delta, &fixed, &settings).unwrap();
        assert_eq!(ks.nodes, 101);
        let h = 2.0 * half / 100.0;
        let want = TAU * 9.0 / h;
        assert!(want > 1100.0, "the rule wants {want}");
        assert!(ks.angles >= 1024, "{} φ nodes", ks.angles);
        assert!(ks.angles as f64 <= want + 8.0, "{} φ nodes", ks.angles);
    }

    /// The window is `window_factor` × the reach, widened on coarse grids to keep
    /// `WINDOW_MARGIN_CELLS` cells beyond it: at 101 nodes 1.05 × reach (2.4 cells), at 41
    /// nodes reach/(1 − 4/40), at 5 nodes at most 2 × reach; a bad factor is refused.
    #[test]
    fn the_window_keeps_its_margin_in_cells_beyond_the_reach() {
        let cells = |half: f64, nodes: usize| (half - 2.0) / (2.0 * half / (nodes - 1) as f64);
        let h101 = window_half(2.0, 101, 1.05).unwrap();
        assert!((h101 - 2.1).abs() < 1e-12 && cells(h101, 101) > WINDOW_MARGIN_CELLS);
        let h41 = window_half(2.0, 41, 1.05).unwrap();
        assert!((cells(h41, 41) - WINDOW_MARGIN_CELLS).abs() < 1e-9, "{h41}");
        assert!((window_half(2.0, 5, 1.05).unwrap() - 4.0).abs() < 1e-12);
        assert!((window_half(2.0, 101, 1.3).unwrap() - 2.6).abs() < 1e-12);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(window_half(2.0, 101, bad).is_err());
        }
    }

    /// The signed value (`GameSettings::signed`) has a smaller read-out error
    /// than the unsigned one, and its terminal payoff's rate at the arrival heading keeps
    /// its overshoot small: at 41 nodes (32 headings), Vt/Vo = 0.5, θ₀ = 0°, Δ = 90° and
    /// Vt/Vo = 0.75, θ₀ = −60°, Δ = 120°, L* lies within h/16 below the antagonistic lower
    /// bound and h/8 above fixed sense, and within 1 % of fixed sense. Measured: +0.080 h
    /// and −0.007 h from fixed sense; with `signed: false` −0.073 h (0.071 h below the
    /// antagonistic bound) and −0.134 h; with the arriving step's own rate
    /// (`arrival_heading: None`) +0.100 h and +0.173 h (+1.13 %). Fails with either.
    #[test]
    fn signed_kernel_reads_within_a_sixteenth_cell_below_and_an_eighth_above_the_bracket() {
        let settings = GameSettings {
            kernel: KernelSettings {
                nodes: 41,
                headings: 32,
                ..KernelSettings::default()
            },
            signed: true,
            // The window these figures were measured on; the default's tighter window moves
            // the second row to −0.065 h (docs/game.md "A tighter window").
            window_factor: 1.3,
            ..GameSettings::default()
        };
        for (ratio, t0, t1) in [(0.5, 0.0, 90.0), (0.75, -60.0, 60.0)] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let (t0, t1) = (f64::to_radians(t0), f64::to_radians(t1));
            let g = evaluate(&k, t0, t1, &settings).unwrap();
            let res = g.kernel.resolution.unwrap();
            assert!(res.signed && res.converged);
            let (l, h) = (g.kernel.distance.unwrap(), res.cell);
            let (lo, hi) = (g.antagonistic.lower, g.fixed_sense.distance);
            assert!(
                l >= lo - h / 16.0 && l <= hi + h / 8.0 && l <= 1.01 * hi,
                "{ratio}: L* {l} vs [{lo}, {hi}], h {h}"
            );
        }
    }

    /// The watched ray ([`KernelSettings::watch`], which `vigil game` sets for a signed V)
    /// stops the sweeps once L* has settled, before every value has, and on the safe side:
    /// at Vt/Vo = 0.9, θ₀ = 180°, Δ = 120° on 25 nodes the watch stops after 50 sweeps, a
    /// run without it and twice the sweeps has not converged and reads an L* no larger (the
    /// sweeps raise V from below, so L* only falls) by at most 1e-3 cell, and after 2 sweeps
    /// L* is still more than 0.1 cell higher (measured 3.3807 against 3.1983; from sweep 4
    /// on it is the same to 16 digits, so a stop at the first reading would pass here too).
    /// Fails when the watch never stops, or when L* rises with the sweeps.
    #[test]
    fn a_watched_ray_stops_the_sweeps_on_the_safe_side_of_a_longer_run() {
        let k = Kinematics::new(0.9, 1.0, 1.0).unwrap();
        let (t0, delta) = (PI, f64::to_radians(120.0));
        let settings = GameSettings {
            kernel: KernelSettings {
                nodes: 25,
                headings: 32,
                ..KernelSettings::default()
            },
            // The window these figures were measured on: in the default's tighter one the
            // outer bound starts the sweeps closer, and 2 sweeps read only 0.01 cell high.
            window_factor: 1.3,
            ..GameSettings::default()
        };
        let fixed = fixed_sense_with(&k, t0, delta, &settings.fixed_sense).unwrap();
        let (ks, problem) = game_kernel(&k, t0, delta, &fixed, &settings).unwrap();
        assert!(ks.signed && ks.watch.is_some());
        let read = |ks: &KernelSettings| {
            let g = kernel(&problem, ks).unwrap();
            let l = g.escape_distance(Vec2::new(0.0, 1.0), t0).unwrap();
            (l, g.resolution().clone())
        };
        let (watched, rw) = read(&ks);
        let longer = KernelSettings {
            watch: None,
            max_sweeps: 2 * rw.sweeps,
            ..ks
        };
        let (l, rl) = read(&longer);
        let (early, _) = read(&KernelSettings {
            max_sweeps: 2,
            ..longer.clone()
        });
        assert!(rw.settled_on_ray && rw.converged, "{rw:?}");
        assert!(!rl.converged && !rl.settled_on_ray, "{rl:?}");
        assert!(
            early > watched + 0.1 * rw.cell,
            "2 sweeps {early}, watched {watched}"
        );
        assert!(
            l <= watched + 1e-9 && watched - l <= 1e-3 * rw.cell,
            "watched {watched}, longer {l}, cell {}",
            rw.cell
        );
    }

    #[test]
    fn kernel_is_within_one_percent_of_fixed_sense_and_never_below_straight() {
        let coarse = GameSettings {
            kernel: KernelSettings {
                nodes: 41,
                headings: 32,
                ..KernelSettings::default()
            },
            signed: false,
            window_factor: 1.3,
            ..GameSettings::default()
        };
        // φ nodes left to the basin rule alone (`basin_cells`: 112 here; 8 cells across the
        // rotation would give 24): without it L* reads 2.7 % below fixed sense, and 1.8 %
        // with 40 nodes, because the φ interpolation's bias, not the cell's, dominates.
        let thin = GameSettings {
            kernel: KernelSettings {
                angles: 8,
                ..coarse.kernel.clone()
            },
            min_rotation_cells: 8,
            ..coarse.clone()
        };
        let cases = [
            (0.9, 20.0, 140.0, &thin),
            (0.25, 0.0, 90.0, &coarse),
            (0.5, -60.0, 30.0, &coarse),
            (0.75, -60.0, 60.0, &coarse),
            (0.75, 20.0, 65.0, &coarse),
            (0.9, 0.0, 90.0, &coarse),
            (0.5, 0.0, 90.0, &GameSettings::default()),
        ];
        for (ratio, t0, t1, settings) in cases {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let (t0, t1) = (f64::to_radians(t0), f64::to_radians(t1));
            let delta = ccw_delta(t0, t1);
            let fixed = fixed_sense_with(&k, t0, delta, &settings.fixed_sense).unwrap();
            let kd = kernel_distance(&k, t0, delta, &fixed, settings).unwrap();
            let l = kd.distance.unwrap();
            let straight = k.exact(t0, Goal::Angle(t1)).distance;
            let cell = kd.resolution.unwrap().cell;
            assert!(
                l >= straight - 0.25 * cell,
                "{ratio}: {l} vs straight {straight}"
            );
            let err = l / fixed.distance - 1.0;
            assert!(
                err.abs() <= 0.01,
                "{ratio}: {l} vs fixed {}",
                fixed.distance
            );
        }
    }
}
