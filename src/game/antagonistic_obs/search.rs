//! The search over candidate paths among walls: the free-space search's steps
//! ([`super::super::antagonistic`]) with the walled win test.

use std::f64::consts::FRAC_PI_2;

use rayon::prelude::*;

use super::walls::Path;
use super::Search;
use crate::bounds::Goal;
use crate::game::antagonistic::Candidate;
use crate::game::antagonistic::{last_win, refine_headings, screened, stages_of};
use crate::game::clairvoyant::{self, Stage};
use crate::game::Seed;
use crate::plane::{unit, SafeArc, Sense, Vec2};

impl Search<'_> {
    /// Straight run, seeds, then the coordinate search from the best of them; the best
    /// candidate and the number of shapes tried.
    pub(super) fn run(&self, seeds: &[Seed], straight: f64) -> (Candidate, usize) {
        let straight = Candidate {
            shape: vec![Stage {
                heading: FRAC_PI_2,
                duration: 1.0,
            }],
            distance: straight,
        };
        let tolerance = self.settings.search.seed_tolerance_deg.to_radians();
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
        let stop = self.settings.search.stop;
        let (best, searched) = if best.distance >= ceiling * (1.0 - stop) {
            (best, 0)
        } else {
            self.refine(best)
        };
        candidates += searched;
        (best, candidates)
    }

    /// Coordinate search on the headings of equal-duration stages from `start` resampled
    /// (the free-space search's [`refine_headings`]).
    fn refine(&self, start: Candidate) -> (Candidate, usize) {
        refine_headings(&self.settings.search, start, |shape, floor| {
            self.candidate(shape, floor)
        })
    }

    /// A seed expected to reach `expected`: screened at 1e-3 below it, then bisected in
    /// between; a seed that loses there is bisected in full.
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
        self.k.vt() * displacement(shape).norm()
    }

    /// The largest verified distance of `shape` by bisection on its duration, screened at
    /// `floor` first (as the free-space search). The scale is capped where the free-space
    /// observer has surely finished and where the start leaves the reach.
    fn candidate(&self, shape: Vec<Stage>, floor: f64) -> Candidate {
        let length = self.length(&shape);
        if length < 1e-12 {
            return Candidate {
                shape,
                distance: 0.0,
            };
        }
        let guaranteed = self.k.lss() * self.delta / (self.k.vo() - self.k.vt());
        let total: f64 = shape.iter().map(|s| s.duration).sum();
        let hi = (guaranteed / total).min(self.reach / length);
        let distance = screened(length, hi, floor, self.settings.search.bisection, |s| {
            self.wins(&shape, s)
        });
        Candidate { shape, distance }
    }

    /// The walled win test (module docs): a legal play, and the free-space clairvoyant time
    /// above (1 + margin)·T or no motion in the lower chain by time left −margin·T.
    fn wins(&self, shape: &[Stage], scale: f64) -> bool {
        let (stages, phi) = self.place(shape, scale);
        let arrival: f64 = stages.iter().map(|s| s.duration).sum();
        let path = self.walk(shape, scale);
        if self.length(shape) * scale > self.reach || !path.is_legal(self.phi) {
            return false;
        }
        let margin = self.settings.search.margin;
        let clairvoyant = self
            .goals
            .iter()
            .map(|&(d, w)| clairvoyant::min_time(self.k, phi, goal(phi, d, w), &stages))
            .fold(f64::INFINITY, f64::min);
        if clairvoyant > (1.0 + margin) * arrival {
            return true;
        }
        let deadline = -margin * path.arrival();
        let n = self.settings.headings;
        !self.safe.iter().any(|arc| {
            [Sense::Positive, Sense::Negative].into_iter().any(|sense| {
                let d = arc.as_safe_arc().delta_from(self.phi, sense);
                path.reaches(self.phi, d, sense, n, deadline)
            })
        })
    }

    /// The stages of `shape` scaled by `scale` and the start rod angle in the shape's own
    /// frame (the escape point at relative angle θ₀), exactly as the free-space search.
    fn place(&self, shape: &[Stage], scale: f64) -> (Vec<Stage>, f64) {
        let end = displacement(shape);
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

    /// The candidate as an absolute path ending at E, its displacement along the approach
    /// heading.
    fn walk(&self, shape: &[Stage], scale: f64) -> Path<'_> {
        let end = displacement(shape);
        let rot = self.heading - end.y.atan2(end.x);
        let stages: Vec<Stage> = shape
            .iter()
            .map(|s| Stage {
                heading: s.heading + rot,
                duration: s.duration * scale,
            })
            .collect();
        Path::new(self.env, self.k.vt(), self.end, &stages)
    }

    /// The vertices of a candidate's path (unit scale), from its start to E.
    pub(super) fn path(&self, c: &Candidate) -> Vec<Vec2> {
        let length = self.length(&c.shape);
        if length < 1e-12 || c.distance <= 0.0 {
            return vec![self.end];
        }
        self.walk(&c.shape, c.distance / length).vertices()
    }
}

/// The goal from the start rod angle `phi` in the shape's frame: the arc `delta` beyond it,
/// of width `width` (as the free-space search's).
fn goal(phi: f64, delta: f64, width: f64) -> Goal {
    let end = phi + delta;
    if width > 0.0 {
        SafeArc::new(end, end + width)
            .map(Goal::Arc)
            .unwrap_or(Goal::Angle(end))
    } else {
        Goal::Angle(end)
    }
}

/// The sum of a shape's stage displacements (unit speed).
fn displacement(shape: &[Stage]) -> Vec2 {
    shape.iter().map(|s| unit(s.heading) * s.duration).sum()
}
