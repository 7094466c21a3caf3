//! A committed target path among the walls and the lower chain along it: a necessary
//! condition for any observer, clairvoyant or not, to bring the rod onto a safe arc in time.
//!
//! Unit scale throughout (lengths / Lss, times / (Lss/Vo), so Vo = Lss = 1 and the target's
//! speed is k = Vt/Vo < 1). Times are *time left* σ until the target arrives at E; after
//! it arrives (σ < 0) the target stands at E.
//!
//! # The windows
//! On stage j the target runs straight at full speed along heading hⱼ and reaches the
//! stage's end Pⱼ at time left σⱼ; at time left σⱼ + ρ/k it is at Pⱼ − ρ·u(hⱼ),
//! 0 ≤ ρ ≤ ℓⱼ. The rod at heading φ is free there exactly on
//! `Environment::rod_free_along_run(Pⱼ, hⱼ, φ)` (a superset up to boundary points), so the
//! free set H(φ) of the rod at φ along the whole path is the union of those sets clipped to
//! [0, ℓⱼ] and shifted by σⱼ, plus (−∞, 0] when the rod at φ is free at E. The chain asks
//! only for the latest point of H(φ) at or before a time, widened by 10⁻¹² relative (the
//! superset side: a necessary window may only be too large).
//!
//! # The chain
//! Take the nodes φ₀ = φ, …, φ_N = the goal's near end in one sense. A motion that first
//! reaches the goal passes every node heading; let σᵢ be its first passage at φᵢ (time left),
//! so σ₀ = T (the arrival time: the rod starts at φ), σᵢ ≥ σᵢ₊₁ and σᵢ ∈ H(φᵢ). Between
//! two first passages the observer moves from T(σᵢ) + u(φᵢ) to T(σᵢ₊₁) + u(φᵢ₊₁) at
//! speed ≤ 1 while the target moves by D = ∫v, with v in the convex hull K of the stage
//! velocities k·u(hⱼ) active then (and 0 once it stands at E): with x = σᵢ − σᵢ₊₁ and
//! c = u(φᵢ₊₁) − u(φᵢ), some w ∈ K has |c + x·w| ≤ x. Dividing by x: the point c/x lies
//! within 1 of −K, so x ≥ |c|/t* where t* is where the ray t·ĉ leaves (−K) ⊕ B(1) — a
//! union of capsules around the segments between the points of −K (every point of the hull
//! lies within its inradius < k < 1 of an edge), computed exactly in [`min_duration`].
//!
//! Forwards, fᵢ₊₁ = the latest point of H(φᵢ₊₁) not after fᵢ − xᵢ, where xᵢ uses the
//! stages active at time left ≤ fᵢ (for σᵢ₊₁ ≥ 0), or those and the standing target (for
//! σᵢ₊₁ < 0). By induction every motion has σᵢ ≤ fᵢ, so when some fᵢ does not exist or
//! f_N is before the deadline, no observer reaches the goal in that sense by then: the
//! chain is a relaxation of the walled observer (it may wait between nodes at headings that
//! are blocked), never tighter than the truth.

use crate::geometry::Environment;
use crate::plane::{unit, Sense, Vec2};

use super::super::clairvoyant::Stage;

/// Pieces of a window closer than this (relative) are joined.
const JOIN: f64 = 1e-12;

/// One stage of the path: its end, heading, length and the time left at its end.
struct Leg {
    end: Vec2,
    heading: f64,
    length: f64,
    sigma_end: f64,
}

/// A target path of straight full-speed stages ending at `end`, in unit scale.
pub(super) struct Path<'a> {
    env: &'a Environment,
    k: f64,
    legs: Vec<Leg>,
    end: Vec2,
    arrival: f64,
}

impl<'a> Path<'a> {
    /// The path whose absolute `stages` (time durations at speed `k`) end at `end`.
    pub(super) fn new(env: &'a Environment, k: f64, end: Vec2, stages: &[Stage]) -> Path<'a> {
        let mut legs = Vec::with_capacity(stages.len());
        let (mut at, mut sigma) = (end, 0.0);
        for s in stages.iter().rev() {
            let length = k * s.duration;
            legs.push(Leg {
                end: at,
                heading: s.heading,
                length,
                sigma_end: sigma,
            });
            at -= unit(s.heading) * length;
            sigma += s.duration;
        }
        legs.reverse();
        Path {
            env,
            k,
            legs,
            end,
            arrival: sigma,
        }
    }

    /// Where the target starts.
    pub(super) fn start(&self) -> Vec2 {
        self.legs
            .first()
            .map_or(self.end, |l| l.end - unit(l.heading) * l.length)
    }

    /// The target's vertices from its start to E.
    pub(super) fn vertices(&self) -> Vec<Vec2> {
        let mut v = vec![self.start()];
        v.extend(self.legs.iter().map(|l| l.end));
        v
    }

    /// The path is a legal play: the rod at `phi` is free at the start and every stage
    /// stays in free space.
    pub(super) fn is_legal(&self, phi: f64) -> bool {
        let v = self.vertices();
        self.env.is_free(v[0], phi) && v.windows(2).all(|w| self.env.segment_is_free(w[0], w[1]))
    }

    /// The time left at the start.
    pub(super) fn arrival(&self) -> f64 {
        self.arrival
    }

    /// The latest time left ≤ `g` in H(`phi`) (module docs), or `None`. Only the stages
    /// that run at or before time left `g` are consulted, latest first; `g` is widened by
    /// the join tolerance (the observer's side).
    fn latest_free(&self, phi: f64, g: f64) -> Option<f64> {
        let g = g + JOIN * (1.0 + g.abs());
        for l in self
            .legs
            .iter()
            .filter(|l| l.sigma_end <= g && l.length > 0.0)
        {
            let best = self
                .env
                .rod_free_along_run(l.end, l.heading, phi)
                .into_iter()
                .filter(|&(lo, _)| lo <= l.length)
                .map(|(lo, hi)| {
                    (
                        l.sigma_end + lo / self.k,
                        l.sigma_end + hi.min(l.length) / self.k,
                    )
                })
                .filter(|iv| iv.0 <= g)
                .map(|iv| iv.1.min(g))
                .fold(f64::NEG_INFINITY, f64::max);
            if best > f64::NEG_INFINITY {
                return Some(best);
            }
        }
        (self.env.is_free(self.end, phi)).then_some(g.min(0.0))
    }

    /// The velocities of the stages active at time left ≤ `f` (the one running at `f` and
    /// those after it).
    fn velocities(&self, f: f64) -> Vec<Vec2> {
        let mut v: Vec<Vec2> = self
            .legs
            .iter()
            .filter(|l| l.sigma_end < f && l.length > 0.0)
            .map(|l| unit(l.heading) * self.k)
            .collect();
        v.dedup_by(|a, b| (*a - *b).norm() <= 1e-15);
        v
    }

    /// The latest time left at which the next node can be first passed after one passed at
    /// time left `f`, for a step of chord `c` (module docs).
    fn next_bound(&self, f: f64, c: Vec2) -> f64 {
        let mut v = self.velocities(f);
        let moving = if v.is_empty() {
            f64::NEG_INFINITY
        } else {
            f - min_duration(&v, c)
        };
        if moving >= 0.0 {
            return moving;
        }
        v.push(Vec2::zeros());
        (f - min_duration(&v, c)).min(0.0)
    }

    /// Whether the chain admits a motion from the rod at `phi` at the start (time left
    /// [`Path::arrival`]) through `delta` ≥ 0 in `sense` with N = `steps`, reaching the goal
    /// at time left ≥ `deadline` (≤ 0). `false` is certified: no observer does it.
    pub(super) fn reaches(
        &self,
        phi: f64,
        delta: f64,
        sense: Sense,
        steps: usize,
        deadline: f64,
    ) -> bool {
        let n = if delta == 0.0 { 0 } else { steps };
        let node = |i: usize| phi + sense.sign() * delta * i as f64 / n.max(1) as f64;
        let mut f = self.arrival;
        for i in 0..n {
            let c = unit(node(i + 1)) - unit(node(i));
            let g = self.next_bound(f, c);
            match self.latest_free(node(i + 1), g) {
                Some(t) if t >= deadline => f = t,
                _ => return false,
            }
        }
        true
    }
}

/// The least duration x of a step of chord `c` for an observer of speed ≤ 1 while the target
/// moves with a velocity in the convex hull of `v` (all of norm < 1): |c|/t*, t* the exit
/// of the ray t·ĉ from (−hull) ⊕ B(1), rounded down.
pub(super) fn min_duration(v: &[Vec2], c: Vec2) -> f64 {
    let len = c.norm();
    if len == 0.0 {
        return 0.0;
    }
    let d = c / len;
    let p: Vec<Vec2> = v.iter().map(|w| -w).collect();
    let mut t: f64 = 0.0;
    for (i, a) in p.iter().enumerate() {
        t = t.max(disk_exit(*a, d));
        for b in &p[i + 1..] {
            t = t.max(band_exit(*a, *b, d));
        }
    }
    len / t * (1.0 - 1e-12)
}

/// Where the ray t·d (|d| = 1) leaves the unit disk about `p` (|p| < 1).
fn disk_exit(p: Vec2, d: Vec2) -> f64 {
    let b = d.dot(&p);
    b + (b * b + 1.0 - p.norm_squared()).max(0.0).sqrt()
}

/// Where the ray t·d leaves the band of half width 1 about the segment `p`–`q` through its
/// long sides (0 when it leaves through the caps, which [`disk_exit`] covers).
fn band_exit(p: Vec2, q: Vec2, d: Vec2) -> f64 {
    let e = q - p;
    let l = e.norm();
    if l == 0.0 {
        return 0.0;
    }
    let e = e / l;
    let n = Vec2::new(-e.y, e.x);
    let dn = d.dot(&n);
    if dn == 0.0 {
        return 0.0;
    }
    [1.0, -1.0]
        .into_iter()
        .map(|s| (p.dot(&n) + s) / dn)
        .filter(|&t| t > 0.0 && (0.0..=l).contains(&(d * t - p).dot(&e)))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One velocity: the closed form of the straight run's step, |c + a·x| = x.
    #[test]
    fn one_velocity_is_the_straight_step() {
        let a = unit(0.7) * 0.6;
        for ang in [0.0, 1.0, 2.5, 4.0] {
            let c = unit(ang) * 0.03;
            let x = min_duration(&[a], c);
            assert!(((c + a * x).norm() - x).abs() < 1e-10 * x, "{ang}");
        }
    }

    /// The wall of `obstacle::tests` (x ∈ [0.5, 0.7], |y| ≤ 50), Vt = 0.5, Vo = Lss = 1.
    fn wall() -> Environment {
        let r = [(0.5, -50.0), (0.7, -50.0), (0.7, 50.0), (0.5, 50.0)];
        let r = r.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        Environment::new(1.0, None, vec![r]).unwrap()
    }

    /// A straight run split into three collinear stages is the same run: the chain's verdict
    /// agrees at every start time (the stages' times are offset correctly), the wall blocks
    /// the short sense throughout, and the long sense is reached from far enough only.
    #[test]
    fn split_run_is_the_same_run() {
        let env = wall();
        let (h, phi) = (std::f64::consts::FRAC_PI_2, 70f64.to_radians());
        let goal = crate::plane::SafeArc::new(280f64.to_radians(), 290f64.to_radians()).unwrap();
        let mut seen = [false; 2];
        for i in 1..160 {
            let t = 0.05 * i as f64;
            let one = Path::new(
                &env,
                0.5,
                Vec2::zeros(),
                &[Stage {
                    heading: h,
                    duration: t,
                }],
            );
            let third = Stage {
                heading: h,
                duration: t / 3.0,
            };
            let three = Path::new(&env, 0.5, Vec2::zeros(), &[third; 3]);
            for sense in [Sense::Positive, Sense::Negative] {
                let d = goal.delta_from(phi, sense);
                let (a, b) = (
                    one.reaches(phi, d, sense, 64, 0.0),
                    three.reaches(phi, d, sense, 64, 0.0),
                );
                assert_eq!(a, b, "T = {t}, {sense}");
                if sense == Sense::Negative {
                    assert!(!a, "the short sense is blocked (T = {t})");
                } else {
                    seen[usize::from(a)] = true;
                }
            }
        }
        assert_eq!(seen, [true, true]);
    }

    /// Every verified schedule of the obstacle bracket is a motion, so the chain must admit
    /// it: over a grid of headings and rod angles beside the wall, the straight run from the
    /// bracket's upper end reaches the schedule's goal in the schedule's sense.
    #[test]
    fn verified_schedules_pass_the_chain() {
        use crate::obstacle::{ObstacleOutcome, ObstacleSettings, Scene};
        let env = wall();
        let kin = crate::bounds::Kinematics::new(0.5, 1.0, 1.0).unwrap();
        let scene = Scene::new(&env, &kin).unwrap();
        let mut safe = Vec::new();
        crate::geometry::intersect_arcs(
            &crate::geometry::FreeArc::FULL,
            280f64.to_radians(),
            10f64.to_radians(),
            &mut safe,
        );
        let mut checked = 0;
        for hk in 0..8 {
            let h = 0.3 + hk as f64 * std::f64::consts::TAU / 8.0;
            for pk in 0..8 {
                let phi = 0.2 + pk as f64 * std::f64::consts::TAU / 8.0;
                let o = scene
                    .bracket(Vec2::zeros(), h, phi, &safe, &ObstacleSettings::default())
                    .unwrap();
                let ObstacleOutcome::Bracket(b) = o else {
                    continue;
                };
                let t = b.upper / 0.5;
                let path = Path::new(
                    &env,
                    0.5,
                    Vec2::zeros(),
                    &[Stage {
                        heading: h,
                        duration: t,
                    }],
                );
                let d = b.goal.as_safe_arc().delta_from(phi, b.sense);
                for n in [16, 64, 256] {
                    assert!(
                        path.reaches(phi, d, b.sense, n, 0.0),
                        "h {h} φ {phi} N {n}: {b:?}"
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 20, "{checked}");
    }

    /// Several velocities: x is the least duration over the hull, against brute force over
    /// convex combinations and durations.
    #[test]
    fn hull_duration_matches_brute_force() {
        let v = [unit(0.0) * 0.7, unit(2.0) * 0.7, unit(4.0) * 0.7];
        for ang in [0.3, 1.9, 3.3, 5.0] {
            let c = unit(ang) * 0.5;
            let x = min_duration(&v, c);
            let mut best = f64::INFINITY;
            for i in 0..=60 {
                for j in 0..=(60 - i) {
                    let (s, t) = (i as f64 / 60.0, j as f64 / 60.0);
                    let w = v[0] * s + v[1] * t + v[2] * (1.0 - s - t);
                    // Least y with |c + y w| ≤ y, by bisection on that inequality itself
                    // (|c + y w| − y is convex in y, positive at 0 and → −∞): independent of
                    // `min_duration`'s exit-of-the-ray construction.
                    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
                    while (c + w * hi).norm() > hi {
                        hi *= 2.0;
                    }
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if (c + w * mid).norm() > mid {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    best = best.min(hi);
                }
            }
            assert!(x <= best * (1.0 + 1e-9), "{ang}: {x} > {best}");
            assert!(x >= best * (1.0 - 2e-3), "{ang}: {x} ≪ {best}");
        }
    }
}
