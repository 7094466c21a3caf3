//! A lower bound on L*: the target commits to a path, the observer knows it in advance and
//! turns the rod in minimum time, either sense; if even that observer is too late, every
//! reacting observer is too (docs/design.md §7).
//!
//! The observer that knows the path is the [clairvoyant](super::clairvoyant) one: against
//! a path of straight stages its minimum time is exact, in closed form, whatever it does
//! (turning back, dwelling), so a win against it is certified for every observer, with no
//! discretisation.
//!
//! A candidate is a shape (stage headings and relative durations) and a scale T: the path
//! ends at P = Vt·T·Σ wᵢ u(αᵢ), which is the escape point, so D = |P|, the rod starts at
//! φ₀ = θ₀ + heading(P) − π/2 (θ₀ is relative to the direction to E) and must reach
//! φ₀ + Δ (or the arc beyond it). The target wins when the clairvoyant time exceeds its
//! arrival time T; the largest such T is found by bisection (only a T at which the win is
//! verified is kept). Candidates:
//!
//! * the straight run, whose distance is the exact straight-line one (no margin: the
//!   closed form is its own certificate);
//! * the chords of the fixed-sense optimal paths passed in (either sense), which beat the
//!   observer in their own sense from their exact distance and are kept where they also
//!   beat it in the other;
//! * a compromise searched coarse-to-fine by coordinate steps on the headings of a path of
//!   equal-duration stages, candidates in parallel, from the best of the above.
//!
//! Curved candidates are kept only with a relative time margin (the clairvoyant time at
//! least (1 + margin) times the arrival, default 1e-4), so that the engine's SOCP, a
//! relaxation of the same observer, confirms the win at a fine N (tested at N = 2048).

use std::f64::consts::{FRAC_PI_2, TAU};

use rayon::prelude::*;
use serde::Serialize;

use crate::bounds::{Goal, Kinematics};
use crate::error::{Error, Parameter, Result};
use crate::plane::SafeArc;
use crate::plane::{unit, Vec2};

use super::clairvoyant::{self, Stage};
use super::fixed_sense::PathPoint;

/// Settings of the antagonistic search, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct AntagonisticSettings {
    /// Equal-duration stages of the searched compromise path (default 8).
    pub stages: usize,
    /// Coarse-to-fine rounds; the heading step halves after a round without improvement
    /// (default 12).
    pub rounds: usize,
    /// First heading step in degrees (default 16).
    pub initial_step_deg: f64,
    /// Bisection steps on the path's duration (default 40).
    pub bisection: usize,
    /// A seed path's steps are joined into one stage while their headings stay within this
    /// many degrees of the stage's first (default 0.5).
    pub seed_tolerance_deg: f64,
    /// Relative time margin of a curved candidate's win (default 1e-4: the engine's SOCP at
    /// N = 2048, a relaxation of the same observer, falls up to 1e-5 below the exact time
    /// on these polylines, so a win by 1e-4 is confirmed there too).
    pub margin: f64,
    /// The search stops when a candidate comes within this relative distance of the
    /// smallest distance a seed gives (a fixed-sense distance, which no path beats in its
    /// sense; default 2e-4).
    pub stop: f64,
}

impl Default for AntagonisticSettings {
    fn default() -> Self {
        AntagonisticSettings {
            stages: 8,
            rounds: 12,
            initial_step_deg: 16.0,
            bisection: 40,
            seed_tolerance_deg: 0.5,
            margin: 1e-4,
            stop: 2e-4,
        }
    }
}

impl AntagonisticSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for stages outside 1…1024, a seed tolerance outside
    /// (0°, 90°] or a margin outside [0, 1).
    pub fn validate(&self) -> Result<()> {
        if self.stages == 0 || self.stages > 1024 {
            return Err(Error::invalid(
                Parameter::Stages,
                "must be between 1 and 1024",
                self.stages,
            ));
        }
        if !(self.seed_tolerance_deg > 0.0 && self.seed_tolerance_deg <= 90.0) {
            return Err(Error::invalid(
                Parameter::SeedTolerance,
                "must lie in (0, 90] degrees",
                self.seed_tolerance_deg,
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

/// The lower bound and the worst path found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Antagonistic {
    /// D from which the worst path found beats even an observer that knows it.
    pub lower: f64,
    /// Whether the bound is certified against every observer (true: the clairvoyant
    /// observer's time is exact).
    pub global: bool,
    /// Vertices of the worst path, from the target's start to the escape point, rotated so
    /// that the escape point lies on +y as in [`fixed_sense`](super::fixed_sense).
    pub path: Vec<[f64; 2]>,
    /// Candidate shapes evaluated.
    pub candidates: usize,
}

/// Searches target paths for the largest distance from which the target beats the
/// path-knowing observer. `fixed_path` seeds the search.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings.
pub fn antagonistic(
    kinematics: &Kinematics,
    theta0: f64,
    delta: f64,
    fixed_path: &[PathPoint],
    settings: &AntagonisticSettings,
) -> Result<Antagonistic> {
    antagonistic_to_arc(kinematics, theta0, delta, 0.0, fixed_path, settings)
}

/// [`antagonistic`] for a safe arc: the rod must reach the arc of relative angles
/// [θ₀ + Δ, θ₀ + Δ + `width`] (`width` = 0: the single angle), either sense, so that the
/// bound stays below L* for the arc.
///
/// # Errors
/// As [`antagonistic`], and [`Error::InvalidParameter`] for a width outside [0, 2π].
pub fn antagonistic_to_arc(
    kinematics: &Kinematics,
    theta0: f64,
    delta: f64,
    width: f64,
    fixed_path: &[PathPoint],
    settings: &AntagonisticSettings,
) -> Result<Antagonistic> {
    let seed = Seed {
        path: fixed_path,
        distance: None,
    };
    antagonistic_seeded(kinematics, theta0, delta, width, &[seed], settings)
}

/// A path that seeds the search: from the target's start with the escape point on +y (as
/// [`FixedSense::path`](super::FixedSense)), with the distance it is expected to reach
/// when known (the fixed-sense distance of its sense: tried first).
#[derive(Debug, Clone, Copy)]
pub struct Seed<'a> {
    /// The path's points.
    pub path: &'a [PathPoint],
    /// The distance to try first.
    pub distance: Option<f64>,
}

impl<'a> Seed<'a> {
    /// The optimal path of a fixed-sense result, with its distance.
    pub fn fixed(f: &'a super::FixedSense) -> Self {
        Seed {
            path: &f.path,
            distance: Some(f.distance),
        }
    }
}

/// [`antagonistic_to_arc`] with several seeds (the fixed-sense optimal paths of both senses,
/// say).
///
/// # Errors
/// As [`antagonistic_to_arc`].
pub fn antagonistic_seeded(
    kinematics: &Kinematics,
    theta0: f64,
    delta: f64,
    width: f64,
    seeds: &[Seed],
    settings: &AntagonisticSettings,
) -> Result<Antagonistic> {
    if !(0.0..=TAU).contains(&width) {
        return Err(Error::invalid(
            Parameter::ArcWidth,
            "must lie between 0 and 360 degrees",
            width.to_degrees(),
        ));
    }
    settings.validate()?;
    if delta == 0.0 {
        return Ok(Antagonistic {
            lower: 0.0,
            global: true,
            path: vec![[0.0, 0.0]],
            candidates: 0,
        });
    }
    // Unit scale (lengths in Lss, times in Lss/Vo): the search's tolerances and its
    // bisection brackets are then the same in every unit, and the answer is scaled back.
    let unit = kinematics.normalized();
    let lss = kinematics.lss();
    let scaled: Vec<Seed> = seeds
        .iter()
        .map(|s| Seed {
            path: s.path,
            distance: s.distance.map(|d| d / lss),
        })
        .collect();
    let search = Search {
        k: &unit,
        theta0,
        delta,
        width,
        settings,
    };
    let mut found = search.run(&scaled);
    found.lower *= lss;
    for p in &mut found.path {
        *p = [p[0] * lss, p[1] * lss];
    }
    Ok(found)
}

/// One requirement and the search's settings.
struct Search<'a> {
    k: &'a Kinematics,
    theta0: f64,
    delta: f64,
    width: f64,
    settings: &'a AntagonisticSettings,
}

/// A candidate: its shape (stages with relative durations) and its verified distance.
#[derive(Debug, Clone)]
pub(super) struct Candidate {
    /// The committed path's stages.
    pub(super) shape: Vec<Stage>,
    /// The largest start distance from which it is shown to win.
    pub(super) distance: f64,
}

impl Search<'_> {
    /// Straight run, seeds, then the coordinate search from the best of them.
    fn run(&self, seeds: &[Seed]) -> Antagonistic {
        let straight = Candidate {
            shape: vec![Stage {
                heading: FRAC_PI_2,
                duration: 1.0,
            }],
            distance: self.k.exact(self.theta0, self.goal(self.theta0)).distance,
        };
        let tolerance = self.settings.seed_tolerance_deg.to_radians();
        let scored: Vec<Candidate> = seeds
            .par_iter()
            .filter_map(|seed| {
                let shape = stages_of(seed.path, tolerance)?;
                Some(match seed.distance {
                    Some(d) => self.at_expected(shape, d),
                    None => self.candidate(shape, 0.0),
                })
            })
            .collect();
        let mut candidates = 1 + scored.len();
        let best = scored
            .into_iter()
            .fold(straight, |a, b| if b.distance > a.distance { b } else { a });
        let ceiling = seeds
            .iter()
            .filter_map(|s| s.distance)
            .fold(f64::INFINITY, f64::min);
        let (best, searched) = if best.distance >= ceiling * (1.0 - self.settings.stop) {
            (best, 0)
        } else {
            self.refine(best)
        };
        candidates += searched;
        Antagonistic {
            lower: best.distance,
            global: true,
            path: self.vertices(&best),
            candidates,
        }
    }

    /// Coordinate search on the headings of `self.settings.stages` equal-duration stages,
    /// from `start` resampled ([`refine_headings`]).
    fn refine(&self, start: Candidate) -> (Candidate, usize) {
        refine_headings(self.settings, start, |shape, floor| {
            self.candidate(shape, floor)
        })
    }

    /// The goal from the start rod angle `phi` (relative angles: the goal is Δ beyond).
    fn goal(&self, phi: f64) -> Goal {
        let end = phi + self.delta;
        if self.width > 0.0 {
            // A width in (0, 2π] was checked, so the arc is valid.
            SafeArc::new(end, end + self.width)
                .map(Goal::Arc)
                .unwrap_or(Goal::Angle(end))
        } else {
            Goal::Angle(end)
        }
    }

    /// A seed expected to reach `expected` (its fixed-sense distance, which no path beats
    /// in that sense): screened at 1e-3 below it, then bisected in between; a seed that
    /// loses there (the other sense wins against it) is bisected in full.
    fn at_expected(&self, shape: Vec<Stage>, expected: f64) -> Candidate {
        let length = self.length(&shape);
        let low = expected * (1.0 - 1e-3) / length;
        if length > 0.0 && self.wins(&shape, low) {
            let distance = last_win(low, expected / length, 20, |s| self.wins(&shape, s)) * length;
            Candidate { shape, distance }
        } else {
            self.candidate(shape, 0.0)
        }
    }

    /// The distance the target covers on `shape` per unit of scale.
    fn length(&self, shape: &[Stage]) -> f64 {
        let end: Vec2 = shape.iter().map(|s| unit(s.heading) * s.duration).sum();
        self.k.vt() * end.norm()
    }

    /// The largest verified distance of `shape` by bisection on its duration. With
    /// `floor` > 0 the shape is screened first: if the target does not win from `floor`,
    /// the shape cannot improve on it and it scores `floor`; otherwise the bisection starts
    /// from there.
    fn candidate(&self, shape: Vec<Stage>, floor: f64) -> Candidate {
        let length = self.length(&shape);
        if length < 1e-12 {
            return Candidate {
                shape,
                distance: 0.0,
            };
        }
        // Beyond the guaranteed rotation time the observer has surely finished.
        let guaranteed = self.k.lss() * self.delta / (self.k.vo() - self.k.vt());
        let total: f64 = shape.iter().map(|s| s.duration).sum();
        let hi = guaranteed / total;
        let distance = screened(length, hi, floor, self.settings.bisection, |s| {
            self.wins(&shape, s)
        });
        Candidate { shape, distance }
    }

    /// True when the clairvoyant observer needs more than (1 + margin) times the target's
    /// arrival time against `shape` scaled by `scale`.
    fn wins(&self, shape: &[Stage], scale: f64) -> bool {
        let (stages, phi) = self.place(shape, scale);
        let arrival: f64 = stages.iter().map(|s| s.duration).sum();
        clairvoyant::min_time(self.k, phi, self.goal(phi), &stages)
            > (1.0 + self.settings.margin) * arrival
    }

    /// The stages of `shape` scaled by `scale` and the start rod angle that puts the
    /// escape point at relative angle θ₀ from the target.
    fn place(&self, shape: &[Stage], scale: f64) -> (Vec<Stage>, f64) {
        let end: Vec2 = shape.iter().map(|s| unit(s.heading) * s.duration).sum();
        let phi = self.theta0 + end.y.atan2(end.x) - FRAC_PI_2;
        let stages = shape
            .iter()
            .map(|s| Stage {
                heading: s.heading,
                duration: s.duration * scale,
            })
            .collect();
        (stages, phi)
    }

    /// Vertices of a candidate's path, rotated so that the escape point lies on +y.
    fn vertices(&self, c: &Candidate) -> Vec<[f64; 2]> {
        let end: Vec2 = c.shape.iter().map(|s| unit(s.heading) * s.duration).sum();
        let scale = c.distance / (self.k.vt() * end.norm()).max(f64::MIN_POSITIVE);
        let rot = FRAC_PI_2 - end.y.atan2(end.x);
        let mut p = Vec2::zeros();
        let mut pts = vec![[0.0, 0.0]];
        for s in &c.shape {
            p += unit(s.heading + rot) * (self.k.vt() * s.duration * scale);
            pts.push([p.x, p.y]);
        }
        pts
    }
}

/// Equal-duration stages with these headings.
/// Coordinate search on the headings of `settings.stages` equal-duration stages, from
/// `start` resampled: each round tries ±step on every heading (scored in parallel by
/// `score(shape, floor)`, floor the best distance so far), keeps the best improvement, and
/// halves the step when none improves, for `settings.rounds` rounds. Returns the better of
/// `start` and the search's best, and the number of shapes tried. Shared by the free-space
/// search and the one among walls (`game::antagonistic_obs`).
pub(super) fn refine_headings(
    settings: &AntagonisticSettings,
    start: Candidate,
    score: impl Fn(Vec<Stage>, f64) -> Candidate + Sync,
) -> (Candidate, usize) {
    let m = settings.stages;
    let mut headings = resample(&start.shape, m);
    let mut best = start;
    let mut tried = 0;
    let mut step = settings.initial_step_deg.to_radians();
    for _ in 0..settings.rounds {
        let trials: Vec<Vec<f64>> = (0..m)
            .flat_map(|i| {
                [-1.0, 1.0].map(|s| {
                    let mut t = headings.clone();
                    t[i] += s * step;
                    t
                })
            })
            .collect();
        tried += trials.len();
        let floor = best.distance;
        let scored: Vec<(Candidate, Vec<f64>)> = trials
            .into_par_iter()
            .map(|t| (score(equal_stages(&t), floor), t))
            .collect();
        let mut improved = false;
        for (c, t) in scored {
            if c.distance > best.distance {
                best = c;
                headings = t;
                improved = true;
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    (best, tried)
}

pub(super) fn equal_stages(headings: &[f64]) -> Vec<Stage> {
    headings
        .iter()
        .map(|&heading| Stage {
            heading,
            duration: 1.0,
        })
        .collect()
}

/// The headings of `m` equal-duration stages that follow `shape`: the direction of the
/// displacement over each m-th of its duration.
pub(super) fn resample(shape: &[Stage], m: usize) -> Vec<f64> {
    let total: f64 = shape.iter().map(|s| s.duration).sum();
    let at = |t: f64| -> Vec2 {
        let (mut p, mut clock) = (Vec2::zeros(), 0.0);
        for s in shape {
            let d = s.duration.min((t - clock).max(0.0));
            p += unit(s.heading) * d;
            clock += s.duration;
        }
        p
    };
    (0..m)
        .map(|i| {
            let d = at(total * (i + 1) as f64 / m as f64) - at(total * i as f64 / m as f64);
            d.y.atan2(d.x)
        })
        .collect()
}

/// A path as full-speed stages: consecutive steps are joined while their headings stay
/// within `tolerance` of the stage's first, and each stage runs along the chord of its
/// steps for as long as full speed takes (the shape is rescaled anyway).
pub(super) fn stages_of(path: &[PathPoint], tolerance: f64) -> Option<Vec<Stage>> {
    let step = |w: &[PathPoint]| {
        Vec2::new(
            w[1].position[0] - w[0].position[0],
            w[1].position[1] - w[0].position[1],
        )
    };
    let mut stages = Vec::new();
    let mut run = Vec2::zeros();
    let mut first: Option<f64> = None;
    for w in path.windows(2) {
        let d = step(w);
        if d.norm() == 0.0 {
            continue;
        }
        let h = d.y.atan2(d.x);
        if let Some(f) = first {
            if crate::plane::wrap_pi(h - f).abs() > tolerance {
                stages.push(chord(run));
                run = Vec2::zeros();
                first = Some(h);
            }
        } else {
            first = Some(h);
        }
        run += d;
    }
    if run.norm() > 0.0 {
        stages.push(chord(run));
    }
    (!stages.is_empty()).then_some(stages)
}

/// A full-speed stage along `d` (unit speed: the shape is rescaled).
fn chord(d: Vec2) -> Stage {
    Stage {
        heading: d.y.atan2(d.x),
        duration: d.norm(),
    }
}

/// The largest scale in [`lo`, `hi`] at which `wins` holds, by `steps` bisections from
/// `lo` (a win, or 0): the last win found, so a verified one whenever `lo` is.
pub(super) fn last_win(mut lo: f64, mut hi: f64, steps: usize, wins: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if wins(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The verified distance of a shape that covers `length` per unit of scale, searched in
/// scales [0, `hi`]: with `floor` > 0 screened there first (a shape that does not win from
/// `floor` cannot improve on it and scores `floor`), then [`last_win`] from the screen.
pub(super) fn screened(
    length: f64,
    hi: f64,
    floor: f64,
    steps: usize,
    wins: impl Fn(f64) -> bool,
) -> f64 {
    let floor_scale = floor / length;
    let mut lo = 0.0;
    if floor > 0.0 && floor_scale < hi {
        if !wins(floor_scale) {
            return floor;
        }
        lo = floor_scale;
    }
    last_win(lo, hi, steps, wins) * length
}
