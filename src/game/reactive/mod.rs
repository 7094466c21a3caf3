//! A lower bound on L* from a target that reacts to the rod angle: a two-phase target, and
//! where that leaves the bracket wide one that reacts again (docs/game.md, "The reactive
//! lower bound", "More than one reaction").
//!
//! An open-loop path cannot threaten both senses of rotation at once: the observer that
//! knows it turns whichever way the path favours. A target that *sees* the rod can.
//!
//! * **Phase 1.** A straight run at full speed, heading h₁ for a time t₁. Against it the
//!   rod angles an observer can hold at t₁ lie in the interval [φ⁻, φ⁺] between the two
//!   maximal-rate rotations (the comparison theorem, module
//!   [`clairvoyant`](super::clairvoyant)), computed in closed form and rounded outwards.
//!   Neither reaches the goal during the run (checked), so no observer does.
//! * **Phase 2.** [φ⁻, φ⁺] is split into K pieces [a, b]; for each the target commits to
//!   an open-loop polyline to the escape point E. The maximal-rate solutions from two
//!   starts never cross, so from any start in [a, b] the positive sense reaches the goal
//!   no sooner than from b, and the negative one no sooner than from a: if the clairvoyant
//!   observer is too late from both ends (T₊(b) and T₋(a) beyond the arrival, with the
//!   margin), it is too late from every start in the piece, whatever it did in phase 1.
//!
//! The target wins from D when every piece is won; D is found by bisection between the
//! open-loop bound (a win) and the fixed-sense upper end, keeping only verified wins, to a
//! relative resolution; each attempt (one phase-1 configuration at one D) may try a
//! bounded number of pieces ([`ReactiveSettings::budget`]), so the cost is bounded and the
//! bound stays certified (a budget only makes it less tight).
//! Phase-2 paths are blends of the straight chord with the fixed-sense optimal path of the
//! sense that threatens more, then of the other (sketched from the tabulated maximiser,
//! each candidate verified exactly; the fixed-sense distances only screen pieces that no
//! path can win), and last the two optimal paths themselves at a finer resampling
//! ([`ReactiveSettings::fine_stages`]).
//!
//! Everything runs in unit scale (lengths in Lss, times in Lss/Vo) and is scaled back.

use std::cell::Cell;
use std::f64::consts::FRAC_PI_2;

use rayon::prelude::*;
use serde::Serialize;

use super::clairvoyant::{advance, time_in_sense, Progress, Stage};
use super::fixed_sense::{FixedSenseSettings, FixedSenseSolver, PathPoint};
use crate::bounds::{Goal, Kinematics};
use crate::error::{Error, Parameter, Result};
use crate::plane::{unit, SafeArc, Sense, Vec2};

/// Settings of the reactive lower bound, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ReactiveSettings {
    /// Halvings of the phase-1 interval of rod angles: a piece that no phase-2 path wins
    /// is split in two, at most this many times (default 4: up to 16 pieces).
    pub depth: usize,
    /// Equal-length stages of a phase-2 polyline (default 16).
    pub stages: usize,
    /// Equal-length stages of the last phase-2 candidates: where no `stages`-leg blend
    /// wins a piece, the two senses' fixed-sense optimal paths themselves (blend weight 1)
    /// resampled to this many legs (default 128; 0: none). Where one sense alone
    /// threatens, the 16-leg polyline of its optimal path loses up to about 2.5e-3 of the
    /// time to the curve it follows, more than the distance the piece has in hand (issue
    /// 14, sixth round: docs/game.md).
    pub fine_stages: usize,
    /// Phase-1 headings searched, spread evenly over ±90° about the direction to E
    /// (default 9: every 22.5°).
    pub headings: usize,
    /// Phase-1 durations searched: t₁ = (i/n)·`longest`·D/Vt, i = 1…n (default 4).
    pub durations: usize,
    /// The longest phase-1 run as a fraction of D/Vt (default 0.5).
    pub longest: f64,
    /// Curved phase-1 runs: the fixed-sense optimal path (scaled to end at E) of the sense
    /// with the smaller fixed-sense distance, resampled to n equal legs, and its first i
    /// legs, i = 1…n − 1, tried besides the straight runs (default 32; 0 or 1: none);
    /// where none wins at a D, the width is still above `again_above` and the rotation is
    /// at most `refine_within`, the prefixes ending within one leg of the last winning
    /// one, in steps of an eighth of a leg.
    pub prefixes: usize,
    /// The smaller of the two senses' rotations (radians) up to which the prefixes are
    /// refined between legs (default 2π/3, 120°: where issue 14 asks for a width under
    /// 1e-3; beyond it they cost 2–4 times the time for widths that stay above it; 0:
    /// never).
    pub refine_within: f64,
    /// Blend weights tried between the straight chord and a fixed-sense path, i/n for
    /// i = 1…n (default 8).
    pub blends: usize,
    /// Bisection steps on D, at most (default 10).
    pub bisection: usize,
    /// The bisection on D stops once the bracket (hi − lo) it has left is at most this
    /// fraction of hi (default 1e-5, a tenth of the win margin: at 1e-4 cells of width
    /// 9e-4 rose to 1e-3; 0: always `bisection` steps). Only tightness depends on it:
    /// every D returned is a verified win.
    pub resolution: f64,
    /// Work allowed to one phase-1 attempt (one configuration at one D): the pieces it
    /// may try to win, counting every piece of every reaction (default 400). An attempt
    /// that runs out fails, so the bound stays certified whatever the budget, only less
    /// tight; the count, not a clock, keeps the result deterministic.
    pub budget: usize,
    /// Integration steps of the fixed-sense optimal paths that seed the candidate runs
    /// (default 64; they are resampled to `stages`, `prefixes` or `inner_prefixes` legs,
    /// and every candidate is verified exactly, so this sets only their shape).
    pub path_steps: usize,
    /// Further reactions inside phase 2 (default 1, as `vigil table`): a smallest piece that
    /// no path wins may run an intermediate path and read the rod again, up to this many
    /// times. The
    /// search with r + 1 reactions runs only where the one with r leaves a relative width
    /// (ceiling − bound)/ceiling above `again_above`, from that bound up.
    pub reactions: usize,
    /// See `reactions` (default 9e-4, a tenth below the goal of issue 14, as
    /// [`BracketSettings::reactive_above`](crate::game::BracketSettings::reactive_above)).
    pub again_above: f64,
    /// Halvings of the interval after an inner reaction (default 3).
    pub inner_depth: usize,
    /// Straight inner runs: headings spread evenly over ±90° about the chord to E
    /// (default 5: every 45°) × lengths (i/n)·`longest` of the chord, i = 1…n (default 2).
    pub inner_runs: [usize; 2],
    /// Curved inner runs: the first i of n legs of the threatening sense's fixed-sense
    /// path to E, i = 1…n − 1 (default 16; 0 or 1: none).
    pub inner_prefixes: usize,
    /// Relative time margin of every win (default 1e-4, as the antagonistic search).
    pub margin: f64,
}

impl Default for ReactiveSettings {
    fn default() -> Self {
        ReactiveSettings {
            depth: 4,
            stages: 16,
            fine_stages: 128,
            headings: 9,
            durations: 4,
            longest: 0.5,
            prefixes: 32,
            refine_within: 2.0 * std::f64::consts::FRAC_PI_3,
            blends: 8,
            bisection: 10,
            resolution: 1e-5,
            budget: 400,
            path_steps: 64,
            reactions: 1,
            again_above: 9e-4,
            inner_depth: 3,
            inner_runs: [5, 2],
            inner_prefixes: 16,
            margin: 1e-4,
        }
    }
}

impl ReactiveSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a depth above 16, more than 4 reactions, stages,
    /// headings, durations, blends or inner runs outside 1…1024, more than 1024 prefixes,
    /// path steps outside 1…2²⁰, fine stages above 4096, a budget of 0, a negative or NaN
    /// `again_above`,
    /// `refine_within` or
    /// `resolution`, a resolution of 1 or more, or a margin outside [0, 1).
    pub fn validate(&self) -> Result<()> {
        if self.depth > 16 || self.inner_depth > 16 || self.reactions > 4 {
            return Err(Error::invalid(
                Parameter::Pieces,
                "depths must be at most 16 and reactions at most 4",
                self.depth.max(self.inner_depth).max(self.reactions),
            ));
        }
        for (p, n) in [
            (Parameter::Stages, self.stages),
            (Parameter::Pieces, self.headings),
            (Parameter::Pieces, self.durations),
            (Parameter::Pieces, self.blends),
            (Parameter::Pieces, self.inner_runs[0]),
            (Parameter::Pieces, self.inner_runs[1]),
        ] {
            if n == 0 || n > 1024 {
                return Err(Error::invalid(p, "must be between 1 and 1024", n));
            }
        }
        if !(self.longest > 0.0 && self.longest < 1.0) {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the longest phase-1 run must lie in (0, 1) of D/Vt",
                self.longest,
            ));
        }
        if self.prefixes.max(self.inner_prefixes) > 1024 {
            return Err(Error::invalid(
                Parameter::Pieces,
                "at most 1024 prefixes",
                self.prefixes.max(self.inner_prefixes),
            ));
        }
        if self.fine_stages > 4096 {
            return Err(Error::invalid(
                Parameter::Stages,
                "fine stages must be at most 4096",
                self.fine_stages,
            ));
        }
        if self.path_steps == 0 || self.path_steps > 1 << 20 {
            return Err(Error::invalid(
                Parameter::Stages,
                "path steps must be between 1 and 2^20",
                self.path_steps,
            ));
        }
        if self.budget == 0 {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the budget of pieces per attempt must be at least 1",
                self.budget,
            ));
        }
        if !(0.0..1.0).contains(&self.resolution) {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the bisection's relative resolution must lie in [0, 1)",
                self.resolution,
            ));
        }
        if self.refine_within.is_nan() || self.refine_within < 0.0 {
            return Err(Error::invalid(
                Parameter::Rotation,
                "the rotation up to which prefixes are refined must be at least 0",
                self.refine_within,
            ));
        }
        if self.again_above.is_nan() || self.again_above < 0.0 {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the width above which to react again must be at least 0",
                self.again_above,
            ));
        }
        if !(0.0..1.0).contains(&self.margin) {
            return Err(Error::invalid(
                Parameter::WinMargin,
                "must lie in [0, 1)",
                self.margin,
            ));
        }
        Ok(())
    }
}

/// One piece of the phase-1 interval and the target's answer to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Piece {
    /// Rod angles [a, b] (radians, in the frame where E lies on +y from the start).
    pub rod: [f64; 2],
    /// Vertices of the target's run for this piece, from the previous run's end
    /// (caller's units): to E when `then` is empty, otherwise an intermediate run after
    /// which the target reads the rod again.
    pub path: Vec<[f64; 2]>,
    /// The pieces of the reaction at the end of `path` (empty: `path` ends at E), in
    /// order of rod angle, covering the angles reachable from [a, b] during it.
    pub then: Vec<Piece>,
}

/// A verified two-phase target strategy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reactive {
    /// D from which the strategy beats every observer (caller's units).
    pub lower: f64,
    /// Heading of phase 1's first leg (radians, absolute, E on +y from the start).
    pub heading: f64,
    /// Phase-1 duration (caller's time unit).
    pub duration: f64,
    /// Vertices of the phase-1 path from the start (the origin), caller's units: two for
    /// a straight run, more for a prefix of a fixed-sense optimal path.
    pub phase1: Vec<[f64; 2]>,
    /// The pieces, in order of rod angle, covering [φ⁻, φ⁺].
    pub pieces: Vec<Piece>,
}

/// The reactive search for one speed ratio: coarse fixed-sense solvers (their paths seed
/// phase 2, their distances screen pieces) in unit scale.
#[derive(Debug, Clone)]
pub struct ReactiveSolver {
    unit: Kinematics,
    lss: f64,
    time_unit: f64,
    positive: FixedSenseSolver,
    negative: FixedSenseSolver,
    settings: ReactiveSettings,
}

impl ReactiveSolver {
    /// Tabulates both senses for `kinematics` in unit scale.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad settings.
    pub fn new(kinematics: &Kinematics, settings: &ReactiveSettings) -> Result<Self> {
        settings.validate()?;
        let unit = kinematics.normalized();
        let coarse = FixedSenseSettings {
            path_steps: settings.path_steps,
            path_points: settings.path_steps.min(64) + 1,
            ..FixedSenseSettings::default()
        };
        let (positive, negative) = rayon::join(
            || FixedSenseSolver::new(&unit, Sense::Positive, &coarse),
            || FixedSenseSolver::new(&unit, Sense::Negative, &coarse),
        );
        Ok(ReactiveSolver {
            unit,
            lss: kinematics.lss(),
            time_unit: kinematics.lss() / kinematics.vo(),
            positive: positive?,
            negative: negative?,
            settings: settings.clone(),
        })
    }

    /// The largest verified D in (`floor`, `ceiling`) from which a two-phase target beats
    /// every observer, for the start θ₀ (relative to the direction to E), the positive
    /// rotation Δ > 0 and a goal arc of `width` (0: the single angle θ₀ + Δ). `floor` is a
    /// distance already shown to be won (the open-loop bound), `ceiling` one the observer
    /// is guaranteed to hold (the fixed-sense upper end); both in the caller's units.
    /// `None` when no two-phase strategy beats `floor`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite θ₀, Δ outside (0, 2π) or a width
    /// outside [0, 2π).
    pub fn lower(
        &self,
        theta0: f64,
        delta: f64,
        width: f64,
        floor: f64,
        ceiling: f64,
    ) -> Result<Option<Reactive>> {
        crate::error::require_finite(Parameter::Theta0Deg, theta0)?;
        if !(delta > 0.0 && delta < std::f64::consts::TAU) {
            return Err(Error::invalid(
                Parameter::Rotation,
                "must lie strictly between 0 and 360 degrees",
                delta.to_degrees(),
            ));
        }
        if !(0.0..std::f64::consts::TAU).contains(&width) {
            return Err(Error::invalid(
                Parameter::ArcWidth,
                "must lie in [0, 360) degrees",
                width.to_degrees(),
            ));
        }
        let end = theta0 + delta;
        let goal = match SafeArc::new(end, end + width) {
            Ok(arc) if width > 0.0 => Goal::Arc(arc),
            _ => Goal::Angle(end),
        };
        let mut game = Game {
            solver: self,
            phi0: theta0,
            goal,
            curves: Vec::new(),
            reactions: 0,
        };
        game.curves = game.curves();
        let (mut lo, hi) = (floor / self.lss, ceiling / self.lss);
        let mut best: Option<Win> = None;
        for reactions in 0..=self.settings.reactions {
            if reactions > 0 && hi - lo <= self.settings.again_above * hi {
                break;
            }
            game.reactions = reactions;
            if let Some(w) = game.search(lo, hi, best.as_ref().map(|w| w.config)) {
                lo = w.distance;
                best = Some(w);
            }
        }
        Ok(best.map(|w| self.scaled(&w)))
    }

    /// A unit-scale win in the caller's units.
    fn scaled(&self, w: &Win) -> Reactive {
        let s = self.lss;
        Reactive {
            lower: w.distance * s,
            heading: w.stages[0].heading,
            duration: w.stages.iter().map(|t| t.duration).sum::<f64>() * self.time_unit,
            phase1: w.phase1.iter().map(|q| [q[0] * s, q[1] * s]).collect(),
            pieces: scaled_pieces(&w.pieces, s),
        }
    }
}

/// Pieces (and their reactions) with every vertex multiplied by `s`.
fn scaled_pieces(pieces: &[Piece], s: f64) -> Vec<Piece> {
    pieces
        .iter()
        .map(|p| Piece {
            rod: p.rod,
            path: p.path.iter().map(|q| [q[0] * s, q[1] * s]).collect(),
            then: scaled_pieces(&p.then, s),
        })
        .collect()
}

/// A curved phase-1 prefix ends at a multiple of 1/(`FINE`·`prefixes`) of the curve's
/// length: the prefixes tried first at every `FINE`-th, their neighbours in between.
const FINE: usize = 8;

/// The curved phase-1 candidates are resampled to `SHAPE` times `prefixes` legs (a prefix
/// ends on one of them or inside it).
const SHAPE: usize = 4;

/// Relative difference of the two senses' fixed-sense distances below which no curved
/// phase-1 run is tried.
const SYMMETRIC: f64 = 1e-3;

/// A verified win in unit scale.
#[derive(Debug, Clone)]
struct Win {
    distance: f64,
    stages: Vec<Stage>,
    phase1: Vec<[f64; 2]>,
    config: Phase1,
    pieces: Vec<Piece>,
}

/// One requirement: the rod starts at φ₀ (E on +y from the target's start at the origin)
/// and must reach `goal`.
struct Game<'a> {
    solver: &'a ReactiveSolver,
    phi0: f64,
    goal: Goal,
    /// The curved phase-1 candidates: at most one fixed-sense optimal path from the start,
    /// scaled to end at (0, 1), resampled to `SHAPE`·`prefixes` legs.
    curves: Vec<Vec<Vec2>>,
    /// Further reactions allowed inside phase 2.
    reactions: usize,
}

/// A phase-1 configuration: a straight run (heading relative to +y, fraction of D/Vt) or
/// the part of the curve `curve` up to `legs`/(`FINE`·`prefixes`) of its length.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase1 {
    Straight(f64, f64),
    Prefix { curve: usize, legs: usize },
}

impl Game<'_> {
    fn k(&self) -> &Kinematics {
        &self.solver.unit
    }

    fn settings(&self) -> &ReactiveSettings {
        &self.solver.settings
    }

    /// Bisection on D in (lo, hi), trying the last winning phase-1 configuration first
    /// (`first` before any win: the previous search's), until `bisection` steps or a
    /// relative `resolution`.
    /// When none wins at a D while the width (top − lo)/top is still above `again_above`
    /// (top: the first `hi`, the fixed-sense upper end) and the smaller rotation is at
    /// most `refine_within`, the prefixes within one leg of the last winning one are tried
    /// ([`Game::neighbours`]).
    fn search(&self, mut lo: f64, mut hi: f64, first: Option<Phase1>) -> Option<Win> {
        let configs = self.configs();
        let top = hi;
        let rotation = [Sense::Positive, Sense::Negative]
            .map(|sense| self.goal.delta_from(self.phi0, sense))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        let refine = rotation <= self.settings().refine_within;
        let mut best: Option<Win> = None;
        for _ in 0..self.settings().bisection {
            if hi - lo <= self.settings().resolution * hi {
                break;
            }
            let mid = 0.5 * (lo + hi);
            let last = best.as_ref().map(|w| w.config).or(first);
            let found = last
                .and_then(|c| self.at(mid, c))
                .or_else(|| {
                    configs
                        .par_iter()
                        .filter(|&&c| Some(c) != last)
                        .find_map_first(|&c| self.at(mid, c))
                })
                .or_else(|| {
                    let wide = refine && top - lo > self.settings().again_above * top;
                    let near = last
                        .filter(|_| wide)
                        .map_or_else(Vec::new, |c| self.neighbours(c));
                    near.par_iter().find_map_first(|&c| self.at(mid, c))
                });
            match found {
                Some(w) => {
                    lo = mid;
                    best = Some(w);
                }
                None => hi = mid,
            }
        }
        best
    }

    /// The fixed-sense optimal path of the sense that threatens more (the smaller
    /// fixed-sense distance) from φ₀, scaled to end at (0, 1) and resampled; none when
    /// `prefixes` < 2 or the two distances agree to `SYMMETRIC` (a path that follows
    /// one sense's optimum is then answered by the other: near Δ = 180° this found nothing
    /// and cost twice the time).
    fn curves(&self) -> Vec<Vec<Vec2>> {
        if self.settings().prefixes < 2 {
            return Vec::new();
        }
        let (e, m) = (Vec2::new(0.0, 1.0), self.settings().prefixes);
        let fs = |sense: Sense| {
            let solver = match sense {
                Sense::Positive => &self.solver.positive,
                Sense::Negative => &self.solver.negative,
            };
            let delta = self.goal.delta_from(self.phi0, sense);
            Some((solver.distance(self.phi0, delta).ok()?, solver, delta))
        };
        let (Some(pos), Some(neg)) = (fs(Sense::Positive), fs(Sense::Negative)) else {
            return Vec::new();
        };
        if (pos.0 - neg.0).abs() <= SYMMETRIC * pos.0.min(neg.0) {
            return Vec::new();
        }
        let (_, solver, delta) = if pos.0 <= neg.0 { pos } else { neg };
        solver
            .sketch(self.phi0, delta)
            .ok()
            .and_then(|path| placed(&path, Vec2::new(0.0, 0.0), e))
            .map(|path| vec![resample(&path, m * SHAPE)])
            .unwrap_or_default()
    }

    /// The straight runs' (heading about the chord, fraction of its length) pairs:
    /// `headings` spread over ±90°, `durations` fractions up to `longest`.
    fn straight_configs(&self, headings: usize, durations: usize) -> Vec<(f64, f64)> {
        let longest = self.settings().longest;
        let headings: Vec<f64> = (0..headings)
            .map(|i| match headings {
                1 => 0.0,
                n => -FRAC_PI_2 + std::f64::consts::PI * i as f64 / (n - 1) as f64,
            })
            .collect();
        (1..=durations)
            .flat_map(|j| {
                let frac = longest * j as f64 / durations as f64;
                headings.iter().map(move |&h| (h, frac))
            })
            .collect()
    }

    /// Phase-1 configurations: the straight runs, then the curved prefixes.
    fn configs(&self) -> Vec<Phase1> {
        let s = self.settings();
        let mut out: Vec<Phase1> = self
            .straight_configs(s.headings, s.durations)
            .into_iter()
            .map(|(h, frac)| Phase1::Straight(h, frac))
            .collect();
        for curve in 0..self.curves.len() {
            for legs in 1..s.prefixes {
                let legs = legs * FINE;
                out.push(Phase1::Prefix { curve, legs });
            }
        }
        out
    }

    /// The prefixes 1, 2, …, `FINE` − 1 steps either side of `config`'s that are not
    /// themselves in [`Game::configs`], nearest first (none for a straight run).
    fn neighbours(&self, config: Phase1) -> Vec<Phase1> {
        let Phase1::Prefix { curve, legs } = config else {
            return Vec::new();
        };
        let end = self.settings().prefixes * FINE;
        (1..FINE)
            .flat_map(|o| [legs.wrapping_sub(o), legs + o])
            .filter(|&l| l > 0 && l < end && l % FINE != 0)
            .map(|legs| Phase1::Prefix { curve, legs })
            .collect()
    }

    /// The phase-1 path of `config` from distance `d`, as vertices from the origin.
    fn phase1(&self, d: f64, config: Phase1) -> Vec<Vec2> {
        match config {
            Phase1::Straight(h, frac) => {
                vec![Vec2::new(0.0, 0.0), unit(FRAC_PI_2 + h) * (frac * d)]
            }
            Phase1::Prefix { curve, legs } => {
                let pts = &self.curves[curve];
                // The end, in legs of the resampled curve: a vertex, or inside a leg.
                let at = (legs * SHAPE) as f64 / FINE as f64;
                let (i, f) = (at.floor() as usize, at.fract());
                let mut run: Vec<Vec2> = pts[..=i].iter().map(|p| p * d).collect();
                if f > 0.0 && i + 1 < pts.len() {
                    run.push((pts[i] * (1.0 - f) + pts[i + 1] * f) * d);
                }
                run
            }
        }
    }

    /// The two-phase strategy with phase-1 configuration `config` from distance `d`, if
    /// every piece is won.
    fn at(&self, d: f64, config: Phase1) -> Option<Win> {
        let run = self.phase1(d, config);
        let e = Vec2::new(0.0, d);
        let depth = self.settings().depth;
        let budget = Budget(Cell::new(self.settings().budget));
        let reactions = self.reactions;
        let pieces = self.after(&run, e, [self.phi0, self.phi0], depth, reactions, &budget)?;
        Some(Win {
            distance: d,
            stages: stages(&run, self.k().vt()),
            phase1: vertices(&run),
            config,
            pieces,
        })
    }

    /// The pieces that win after the target runs `run` towards `e` with the rod anywhere
    /// in [a, b] at its start: the reachable interval after it, covered with `depth`
    /// halvings and `reactions` further reactions; `None` when an extreme rotation
    /// reaches the goal during the run, some piece is not won or the budget runs out.
    fn after(
        &self,
        run: &[Vec2],
        e: Vec2,
        [a, b]: [f64; 2],
        depth: usize,
        reactions: usize,
        budget: &Budget,
    ) -> Option<Vec<Piece>> {
        let stages = stages(run, self.k().vt());
        if stages.is_empty() {
            return None;
        }
        let (lo, hi) = self.interval(a, b, &stages)?;
        let x1 = run[run.len() - 1];
        if (e - x1).norm() <= 1e-12 * e.norm() {
            return None;
        }
        // Necessary: the observer that turned to an extreme and keeps turning that way
        // at the maximal rate is beaten by no target from beyond its fixed-sense distance.
        if !self.feasible(x1, e, lo, hi) {
            return None;
        }
        self.cover(x1, e, lo, hi, depth, reactions, budget)
    }

    /// False when a maximal-rate observer of one sense, from b (positive) or a
    /// (negative), holds the target at `x1` from reaching `e` whatever it does.
    fn feasible(&self, x1: Vec2, e: Vec2, a: f64, b: f64) -> bool {
        let chord = e - x1;
        let rot = chord.y.atan2(chord.x) - FRAC_PI_2;
        let pos = self
            .solver
            .positive
            .distance(b - rot, self.goal.delta_from(b, Sense::Positive));
        let neg = self
            .solver
            .negative
            .distance(a - rot, self.goal.delta_from(a, Sense::Negative));
        matches!((pos, neg), (Ok(p), Ok(n)) if p > chord.norm() && n > chord.norm())
    }

    /// Pieces covering [a, b], each won by one phase-2 path: [a, b] itself, or else its
    /// two halves, down to `depth` more halvings; a smallest piece that no path wins may
    /// react once more (if `reactions` > 0). Every piece tried spends one unit of
    /// `budget`; `None` once it is spent.
    #[allow(clippy::too_many_arguments)]
    fn cover(
        &self,
        x1: Vec2,
        e: Vec2,
        a: f64,
        b: f64,
        depth: usize,
        reactions: usize,
        budget: &Budget,
    ) -> Option<Vec<Piece>> {
        budget.spend()?;
        if let Some(path) = self.piece(x1, e, a, b) {
            let then = Vec::new();
            return Some(vec![Piece {
                rod: [a, b],
                path,
                then,
            }]);
        }
        if depth == 0 {
            return (reactions > 0)
                .then(|| self.react(x1, e, [a, b], reactions - 1, budget))
                .flatten()
                .map(|p| vec![p]);
        }
        let mid = 0.5 * (a + b);
        let mut left = self.cover(x1, e, a, mid, depth - 1, reactions, budget)?;
        left.extend(self.cover(x1, e, mid, b, depth - 1, reactions, budget)?);
        Some(left)
    }

    /// A reaction from `x1` with the rod in [a, b]: an intermediate run (straight, or a
    /// prefix of the threatening sense's fixed-sense path to `e`) after which every
    /// piece of the reachable interval is won.
    fn react(
        &self,
        x1: Vec2,
        e: Vec2,
        [a, b]: [f64; 2],
        reactions: usize,
        budget: &Budget,
    ) -> Option<Piece> {
        let depth = self.settings().inner_depth;
        self.runs(x1, e, a, b).into_iter().find_map(|run| {
            budget.left()?;
            let then = self.after(&run, e, [a, b], depth, reactions, budget)?;
            Some(Piece {
                rod: [a, b],
                path: vertices(&run),
                then,
            })
        })
    }

    /// Candidate intermediate runs from `x1` towards `e` with the rod in [a, b]: straight
    /// runs (`inner_runs`: headings about the chord, fractions of its length),
    /// then the prefixes of the fixed-sense optimal path of the sense that threatens more.
    fn runs(&self, x1: Vec2, e: Vec2, a: f64, b: f64) -> Vec<Vec<Vec2>> {
        let s = self.settings();
        let chord = e - x1;
        let (len, rot) = (chord.norm(), chord.y.atan2(chord.x) - FRAC_PI_2);
        let [headings, durations] = s.inner_runs;
        let mut out: Vec<Vec<Vec2>> = self
            .straight_configs(headings, durations)
            .into_iter()
            .map(|(h, frac)| vec![x1, x1 + unit(FRAC_PI_2 + rot + h) * (frac * len)])
            .collect();
        if s.inner_prefixes >= 2 {
            let up = self.goal.delta_from(b, Sense::Positive);
            let down = self.goal.delta_from(a, Sense::Negative);
            let pos = self.solver.positive.distance(b - rot, up).ok();
            let neg = self.solver.negative.distance(a - rot, down).ok();
            let fs = match (pos, neg) {
                (Some(p), Some(n)) if p <= n => self.solver.positive.sketch(b - rot, up).ok(),
                (Some(_), Some(_)) => self.solver.negative.sketch(a - rot, down).ok(),
                _ => None,
            };
            if let Some(curve) = fs.and_then(|fs| placed(&fs, x1, e)) {
                let curve = resample(&curve, s.inner_prefixes);
                out.extend((1..s.inner_prefixes).map(|legs| curve[..=legs].to_vec()));
            }
        }
        out
    }

    /// [φ⁻, φ⁺] after the stages from the rod anywhere in [a, b] (φ⁻ from a, φ⁺ from b,
    /// rounded outwards by the closed forms), or `None` when an extreme rotation reaches
    /// the goal during them.
    fn interval(&self, a: f64, b: f64, stages: &[Stage]) -> Option<(f64, f64)> {
        let k = self.k();
        let turned = |phi: f64, sense: Sense| {
            let delta = self.goal.delta_from(phi, sense);
            match advance(k, phi, delta, stages, sense) {
                Progress::Turning(t) if t < delta => Some(t),
                _ => None,
            }
        };
        let up = turned(b, Sense::Positive)?;
        let down = turned(a, Sense::Negative)?;
        Some((a - down, b + up))
    }

    /// A phase-2 polyline from `x1` to `e` that beats the clairvoyant observer from every
    /// rod angle in [a, b], as its vertices: the chord, the `stages`-leg blends of the
    /// chord with each sense's fixed-sense optimal path (the more threatening sense
    /// first), then those two paths resampled to `fine_stages` legs.
    fn piece(&self, x1: Vec2, e: Vec2, a: f64, b: f64) -> Option<Vec<[f64; 2]>> {
        let chord = e - x1;
        let d2 = chord.norm();
        let rot = chord.y.atan2(chord.x) - FRAC_PI_2;
        let up = self.goal.delta_from(b, Sense::Positive);
        let down = self.goal.delta_from(a, Sense::Negative);
        let pos = self.solver.positive.distance(b - rot, up).ok()?;
        let neg = self.solver.negative.distance(a - rot, down).ok()?;
        // No path beats a maximal-rate observer from beyond its fixed-sense distance.
        if pos <= d2 || neg <= d2 {
            return None;
        }
        let straight: Vec<Vec2> = vec![x1, e];
        if self.wins(&straight, a, b) {
            return Some(vertices(&straight));
        }
        // The sense whose fixed-sense distance is smaller threatens more: blend towards
        // its optimal path first.
        let senses = if pos <= neg {
            [
                (Sense::Positive, b - rot, up),
                (Sense::Negative, a - rot, down),
            ]
        } else {
            [
                (Sense::Negative, a - rot, down),
                (Sense::Positive, b - rot, up),
            ]
        };
        let mut curves = Vec::with_capacity(2);
        for (sense, theta, rotation) in senses {
            let solver = match sense {
                Sense::Positive => &self.solver.positive,
                Sense::Negative => &self.solver.negative,
            };
            curves.push(placed(&solver.sketch(theta, rotation).ok()?, x1, e)?);
        }
        let s = self.settings();
        let n = s.blends;
        // Every blend at `stages` legs, then (weight 1 only) the curves at `fine_stages`.
        for (m, first) in [(s.stages, 1), (s.fine_stages, n)] {
            if m == 0 {
                continue;
            }
            let line = resample(&straight, m);
            for curve in &curves {
                let curve = resample(curve, m);
                for i in first..=n {
                    let w = i as f64 / n as f64;
                    let blend: Vec<Vec2> = line
                        .iter()
                        .zip(&curve)
                        .map(|(p, q)| p * (1.0 - w) + q * w)
                        .collect();
                    if self.wins(&blend, a, b) {
                        return Some(vertices(&blend));
                    }
                }
            }
        }
        None
    }

    /// True when the polyline `pts`, run at full speed, beats the clairvoyant observer
    /// from every rod angle in [a, b]: the positive sense from b, the negative from a,
    /// each slower than (1 + margin) times the arrival.
    fn wins(&self, pts: &[Vec2], a: f64, b: f64) -> bool {
        let k = self.k();
        let stages = stages(pts, k.vt());
        let arrival: f64 = stages.iter().map(|s| s.duration).sum();
        let need = (1.0 + self.settings().margin) * arrival;
        let up = self.goal.delta_from(b, Sense::Positive);
        let down = self.goal.delta_from(a, Sense::Negative);
        time_in_sense(k, b, up, &stages, Sense::Positive) > need
            && time_in_sense(k, a, down, &stages, Sense::Negative) > need
    }
}

/// The pieces one phase-1 attempt may still try ([`ReactiveSettings::budget`]).
struct Budget(Cell<usize>);

impl Budget {
    /// Spends one piece: `None` when none is left.
    fn spend(&self) -> Option<()> {
        let left = self.0.get().checked_sub(1)?;
        self.0.set(left);
        Some(())
    }

    /// `None` when the budget is spent.
    fn left(&self) -> Option<()> {
        (self.0.get() > 0).then_some(())
    }
}

/// Full-speed stages along the polyline `pts` (zero-length legs dropped).
pub(super) fn stages(pts: &[Vec2], vt: f64) -> Vec<Stage> {
    pts.windows(2)
        .filter_map(|w| {
            let d = w[1] - w[0];
            (d.norm() > 0.0).then(|| Stage {
                heading: d.y.atan2(d.x),
                duration: d.norm() / vt,
            })
        })
        .collect()
}

/// A fixed-sense path (from the origin towards +y) rotated and scaled so that it runs
/// from `x1` to `e`.
fn placed(path: &[PathPoint], x1: Vec2, e: Vec2) -> Option<Vec<Vec2>> {
    let last = path.last()?.position;
    let end = Vec2::new(last[0], last[1]);
    if end.norm() == 0.0 {
        return None;
    }
    let chord = e - x1;
    let turn = chord.y.atan2(chord.x) - end.y.atan2(end.x);
    let scale = chord.norm() / end.norm();
    let (s, c) = turn.sin_cos();
    let mut out: Vec<Vec2> = path
        .iter()
        .map(|p| {
            let (x, y) = (p.position[0], p.position[1]);
            x1 + Vec2::new(c * x - s * y, s * x + c * y) * scale
        })
        .collect();
    if let Some(l) = out.last_mut() {
        *l = e;
    }
    Some(out)
}

/// `m` + 1 points equally spaced by arc length along the polyline `pts`.
fn resample(pts: &[Vec2], m: usize) -> Vec<Vec2> {
    let cum: Vec<f64> = std::iter::once(0.0)
        .chain(pts.windows(2).scan(0.0, |acc, w| {
            *acc += (w[1] - w[0]).norm();
            Some(*acc)
        }))
        .collect();
    let total = cum[cum.len() - 1];
    let mut j = 0;
    (0..=m)
        .map(|i| {
            if i == m {
                return pts[pts.len() - 1];
            }
            let s = total * i as f64 / m as f64;
            while j + 2 < cum.len() && cum[j + 1] < s {
                j += 1;
            }
            let span = cum[j + 1] - cum[j];
            let t = if span > 0.0 { (s - cum[j]) / span } else { 0.0 };
            pts[j] + (pts[j + 1] - pts[j]) * t
        })
        .collect()
}

/// Points as `[x, y]` arrays.
fn vertices(pts: &[Vec2]) -> Vec<[f64; 2]> {
    pts.iter().map(|p| [p.x, p.y]).collect()
}

#[cfg(test)]
mod tests;
