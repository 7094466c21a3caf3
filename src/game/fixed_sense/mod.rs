//! The seed's observer against an antagonistic target: the escape distance when the observer
//! turns the rod at its maximal rate in the positive sense and the target picks any path at
//! speed ≤ Vt.
//!
//! # The characterisation
//!
//! Against this observer the rod angle φ increases monotonically at the rate
//! ω₊(v, φ) = (√(Vo² − |v|² sin²θ) − |v| cos θ)/Lss, θ = φ + π/2 − heading(v), which depends
//! on the target's velocity v but not on its position. Reparametrised by φ, the target moves
//! v/ω₊(v, φ) per radian, so the displacements it can reach while the rod turns from φ₀ to
//! φ₁ form the Aumann integral
//!
//! ```text
//! K = ∫_{φ₀}^{φ₁} conv V(φ) dφ,   V(φ) = { v/ω₊(v, φ) : |v| ≤ Vt },
//! ```
//!
//! a compact convex set containing 0 (the target may chatter between velocities, and may
//! stand still), with support function h_K(u) = ∫ max_{|v|≤Vt} ⟨v, u⟩/ω₊(v, φ) dφ. The target
//! wins from distance D exactly when D·ĥ₀ ∈ K (ĥ₀ the unit vector from the target to the
//! escape point: it may arrive early and wait, because 0 ∈ V(φ)), so the escape distance is
//! the radial function of K:
//!
//! ```text
//! D* = min over unit u with ⟨u, ĥ₀⟩ > 0 of h_K(u)/⟨u, ĥ₀⟩.
//! ```
//!
//! ⟨v, u⟩/ω₊ grows with |v| when ⟨v, u⟩ > 0 (|v|/ω₊ = 1/(√(1/|v|² − sin²θ) − cos θ) grows in
//! |v|), so the inner maximum is at full speed, over the velocity angle β relative to u only.
//! By rotation invariance it depends on φ − ψ alone (ψ the angle of u):
//! G(χ) = max_β Vt cos β · S(χ + π/2 − β), S = 1/ω₊ at full speed, and
//! h_K(ψ) = A(φ₁ − ψ) − A(φ₀ − ψ) with A the antiderivative of the 2π-periodic G. vigil
//! tabulates G and G' (envelope theorem) on a uniform grid over one period, integrates the
//! cubic Hermite interpolant exactly, minimises over ψ (the ratio is quasi-convex: its
//! sublevel sets are the arcs of directions separating a point from K) and estimates its
//! own error by repeating the whole computation on every other node. The target's optimal
//! path follows the maximisers β*(φ − ψ*) at the optimal normal ψ*.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rayon::prelude::*;
use serde::Serialize;

use crate::bounds::Kinematics;
use crate::error::{Error, Parameter, Result};
use crate::plane::Sense;
use crate::plane::{unit, Vec2};

/// Settings of [`fixed_sense_with`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedSenseSettings {
    /// Nodes of the table of G over one turn (default 8192, must be even and ≥ 64). The
    /// error estimate compares against the table on every other node.
    pub table: usize,
    /// Samples of the velocity angle β ∈ [−90°, 90°] that bracket the local maxima of the
    /// inner maximisation before golden-section refinement (default 96).
    pub velocity_samples: usize,
    /// Integration steps of the optimal path (default 4096).
    pub path_steps: usize,
    /// Points of the returned path, start and end included (default 257).
    pub path_points: usize,
}

impl Default for FixedSenseSettings {
    fn default() -> Self {
        FixedSenseSettings {
            table: 8192,
            velocity_samples: 96,
            path_steps: 4096,
            path_points: 257,
        }
    }
}

impl FixedSenseSettings {
    fn validate(&self) -> Result<()> {
        if self.table < 64 || !self.table.is_multiple_of(2) || self.table > 1 << 24 {
            return Err(Error::invalid(
                Parameter::Table,
                "must be even and between 64 and 2^24",
                self.table,
            ));
        }
        if !(4..=1 << 16).contains(&self.velocity_samples) {
            return Err(Error::invalid(
                Parameter::VelocitySamples,
                "must be between 4 and 65536",
                self.velocity_samples,
            ));
        }
        if self.path_steps == 0 || self.path_points < 2 || self.path_points > self.path_steps + 1 {
            return Err(Error::invalid(
                Parameter::PathPoints,
                "must be at least 2 and at most path_steps + 1",
                self.path_points,
            ));
        }
        Ok(())
    }
}

/// One point of a target path with its time, the rod angle and the target's heading there.
/// Its output form has the angles in degrees (`phi_deg`, `heading_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    /// Time since the start of the rotation.
    pub t: f64,
    /// Absolute rod angle φ (radians).
    #[serde(
        rename = "phi_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub phi: f64,
    /// Target position (the target starts at the origin; the escape point is at (0, D)).
    pub position: [f64; 2],
    /// Target heading on the step that ends here (radians; the first point carries the
    /// first step's).
    #[serde(
        rename = "heading_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub heading: f64,
}

/// The escape distance against the seed's observer, with the target's optimal path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixedSense {
    /// The escape distance D* (radial function of K towards the escape point).
    pub distance: f64,
    /// Estimated absolute error of `distance` (difference to the computation on every other
    /// table node; the Hermite rule's error falls 16-fold per halving).
    pub error: f64,
    /// Time the rotation takes along the optimal path (the target arrives as it completes).
    pub time: f64,
    /// Angle ψ* of the outward normal of K at the escape point (radians; `normal_deg` in
    /// the output).
    #[serde(
        rename = "normal_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub normal: f64,
    /// The target's optimal path from the origin towards the escape point (0, D*).
    pub path: Vec<PathPoint>,
}

impl FixedSense {
    /// The farthest the optimal path gets from the escape point E = (0, D), at least the
    /// start distance D: max(D, maxᵢ |pᵢ − E|) over the path's points.
    pub fn reach(&self) -> f64 {
        let e = Vec2::new(0.0, self.distance);
        self.path
            .iter()
            .map(|p| (Vec2::new(p.position[0], p.position[1]) - e).norm())
            .fold(self.distance, f64::max)
    }
}

/// The escape distance of the seed's observer (positive sense, maximal rate) against an
/// antagonistic target, for the free-space requirement of `vigil bound`: the target starts
/// at the origin heading along +y towards the escape point (0, D) with relative angle θ₀,
/// so the rod starts at φ₀ = θ₀ and must turn through `delta` ≥ 0 radians. Default settings;
/// see [`fixed_sense_with`].
///
/// ```
/// use vigil::bounds::Kinematics;
/// use vigil::game::fixed_sense;
/// let k = Kinematics::new(0.75, 1.0, 1.0)?;
/// let (theta0, delta) = (90f64.to_radians(), 180f64.to_radians());
/// let straight = k.paper(theta0, theta0 + delta).distance;
/// let curved = fixed_sense(&k, theta0, delta)?;
/// // A target that curves its path beats this observer from 1.44 times farther away.
/// assert!((curved.distance / straight - 1.444).abs() < 1e-3);
/// # Ok::<(), vigil::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-finite θ₀ or a rotation outside [0, 2π].
pub fn fixed_sense(kinematics: &Kinematics, theta0: f64, delta: f64) -> Result<FixedSense> {
    fixed_sense_with(kinematics, theta0, delta, &FixedSenseSettings::default())
}

/// [`fixed_sense`] with explicit settings.
///
/// # Errors
/// As [`fixed_sense`], and [`Error::InvalidParameter`] for bad settings.
pub fn fixed_sense_with(
    kinematics: &Kinematics,
    theta0: f64,
    delta: f64,
    settings: &FixedSenseSettings,
) -> Result<FixedSense> {
    FixedSenseSolver::new(kinematics, Sense::Positive, settings)?.solve(theta0, delta)
}

/// The fixed-sense computation for one kinematics and one sense, tabulated once and reused
/// across requirements: the table of G is the expensive part (milliseconds), after which
/// each requirement costs one minimisation over ψ of the support function (tens of
/// microseconds) and, for [`FixedSenseSolver::solve`], the optimal path.
///
/// In the negative sense the rod turns from φ₀ = θ₀ down to θ₀ − Δ at the maximal rate
/// |ω₋|; everything else is as in [`fixed_sense`] (by the mirror x ↦ −x it is the positive
/// sense from π − θ₀ through the same Δ).
///
/// ```
/// use vigil::bounds::Kinematics;
/// use vigil::game::{FixedSenseSettings, FixedSenseSolver};
/// use vigil::plane::Sense;
/// let k = Kinematics::new(0.5, 1.0, 1.0)?;
/// let s = FixedSenseSettings::default();
/// let negative = FixedSenseSolver::new(&k, Sense::Negative, &s)?;
/// let positive = FixedSenseSolver::new(&k, Sense::Positive, &s)?;
/// let (theta0, delta) = (0.3, 2.0);
/// let mirrored = positive.distance(std::f64::consts::PI - theta0, delta)?;
/// assert!((negative.distance(theta0, delta)? - mirrored).abs() < 1e-9);
/// # Ok::<(), vigil::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct FixedSenseSolver {
    inner: Inner,
    fine: Table,
    sense: Sense,
    settings: FixedSenseSettings,
}

impl FixedSenseSolver {
    /// Tabulates G for `kinematics` in `sense`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad settings.
    pub fn new(
        kinematics: &Kinematics,
        sense: Sense,
        settings: &FixedSenseSettings,
    ) -> Result<Self> {
        settings.validate()?;
        let inner = Inner::new(kinematics, settings.velocity_samples, sense);
        let fine = Table::new(&inner, settings.table);
        Ok(FixedSenseSolver {
            inner,
            fine,
            sense,
            settings: settings.clone(),
        })
    }

    /// The sense of rotation.
    pub fn sense(&self) -> Sense {
        self.sense
    }

    /// The escape distance D* alone (no error estimate, no path).
    ///
    /// # Errors
    /// As [`fixed_sense`].
    pub fn distance(&self, theta0: f64, delta: f64) -> Result<f64> {
        let (lo, len) = self.span(theta0, delta)?;
        Ok(if delta == 0.0 {
            0.0
        } else {
            self.fine
                .radial_scanned(lo, len, FRAC_PI_2, DISTANCE_SCAN)
                .0
        })
    }

    /// The escape distance with its error estimate, the optimal normal and the target's
    /// optimal path.
    ///
    /// # Errors
    /// As [`fixed_sense`].
    pub fn solve(&self, theta0: f64, delta: f64) -> Result<FixedSense> {
        let (lo, len) = self.span(theta0, delta)?;
        let heading = FRAC_PI_2;
        let (phi0, phi1) = (theta0, theta0 + self.sense.sign() * delta);
        if delta == 0.0 {
            return Ok(FixedSense {
                distance: 0.0,
                error: 0.0,
                time: 0.0,
                normal: heading,
                path: vec![PathPoint {
                    t: 0.0,
                    phi: phi0,
                    position: [0.0, 0.0],
                    heading,
                }],
            });
        }
        let (distance, normal) = self.fine.radial(lo, len, heading);
        let (coarse, _) = self.fine.every_other().radial(lo, len, heading);
        let best = |chi: f64| self.inner.max(chi).2;
        let (path, time) = optimal_path(&self.inner, [phi0, phi1], normal, &self.settings, best);
        Ok(FixedSense {
            distance,
            error: (distance - coarse).abs(),
            time,
            normal,
            path,
        })
    }

    /// A cheap approximation of [`FixedSenseSolver::solve`]'s optimal path, for seeding
    /// searches whose candidates are verified on their own (`game::reactive`): the normal
    /// from the coarse scan of [`FixedSenseSolver::distance`], and at each of the
    /// `path_steps` steps the maximiser β* of the table node nearest to φ − ψ (within half
    /// a table cell, 2π/`table`/2, of the exact argument) instead of a fresh maximisation.
    /// The path's end is therefore not exactly the escape point: callers rescale it.
    ///
    /// # Errors
    /// As [`fixed_sense`].
    pub(crate) fn sketch(&self, theta0: f64, delta: f64) -> Result<Vec<PathPoint>> {
        let (lo, len) = self.span(theta0, delta)?;
        let phi1 = theta0 + self.sense.sign() * delta;
        let (_, normal) = self.fine.radial_scanned(lo, len, FRAC_PI_2, DISTANCE_SCAN);
        let best = |chi: f64| self.fine.nearest_beta(chi);
        Ok(optimal_path(&self.inner, [theta0, phi1], normal, &self.settings, best).0)
    }

    /// The support function h_K(ψ) of the displacements the target can reach while this
    /// sense's maximal-rate observer turns the rod from φ by `len` ≥ 0 (the same table as
    /// [`FixedSenseSolver::distance`]; used by the sense-switching observer).
    pub(crate) fn support(&self, phi: f64, len: f64, psi: f64) -> f64 {
        self.fine.support(start_of(self.sense, phi, len), len, psi)
    }

    /// The rod angles [lo, lo + len] the rotation sweeps, as (lo, len), after checking the input.
    fn span(&self, theta0: f64, delta: f64) -> Result<(f64, f64)> {
        crate::error::require_finite(Parameter::Theta0Deg, theta0)?;
        if !(0.0..=TAU).contains(&delta) {
            return Err(Error::invalid(
                Parameter::Rotation,
                "must lie between 0 and 360 degrees",
                delta.to_degrees(),
            ));
        }
        Ok((start_of(self.sense, theta0, delta), delta))
    }
}

/// The smaller end of the swept interval of headings when the rod turns by `delta` ≥ 0
/// from φ in `sense`: the interval is [start, start + delta], its length kept apart so that
/// tiny rotations are not rounded away against the angle's magnitude.
fn start_of(sense: Sense, phi: f64, delta: f64) -> f64 {
    match sense {
        Sense::Positive => phi,
        Sense::Negative => phi - delta,
    }
}

/// The inner maximisation over the velocity angle β relative to the normal.
#[derive(Debug, Clone)]
struct Inner {
    /// +1 for the positive sense, −1 for the negative one.
    sign: f64,
    vt: f64,
    vo2: f64,
    vt2: f64,
    /// Lss / (Vo² − Vt²).
    scale: f64,
    betas: Vec<f64>,
}

impl Inner {
    fn new(k: &Kinematics, samples: usize, sense: Sense) -> Self {
        let betas = (0..=samples)
            .map(|i| -FRAC_PI_2 + PI * i as f64 / samples as f64)
            .collect();
        Inner {
            sign: sense.sign(),
            vt: k.vt(),
            vo2: k.vo() * k.vo(),
            vt2: k.vt() * k.vt(),
            scale: k.lss() / ((k.vo() - k.vt()) * (k.vo() + k.vt())),
            betas,
        }
    }

    /// Slowness 1/|ω±| at full speed and relative angle θ, in the conjugate form
    /// Lss (√(Vo² − Vt² sin²θ) ± Vt cos θ)/(Vo² − Vt²), free of cancellation.
    #[inline]
    fn slowness(&self, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        self.scale * ((self.vo2 - self.vt2 * s * s).sqrt() + self.sign * self.vt * c)
    }

    /// dS/dθ.
    #[inline]
    fn slowness_derivative(&self, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        let root = (self.vo2 - self.vt2 * s * s).sqrt();
        self.scale * (-self.vt2 * s * c / root - self.sign * self.vt * s)
    }

    /// f(β) = Vt cos β · S(χ + π/2 − β): displacement per radian along the normal.
    #[inline]
    fn f(&self, chi: f64, beta: f64) -> f64 {
        self.vt * beta.cos() * self.slowness(chi + FRAC_PI_2 - beta)
    }

    /// (G(χ), G'(χ), β*): the maximum over β, its derivative in χ (envelope theorem) and
    /// the maximiser (the smallest one on ties).
    fn max(&self, chi: f64) -> (f64, f64, f64) {
        let vals: Vec<f64> = self.betas.iter().map(|&b| self.f(chi, b)).collect();
        let mut best = (f64::NEG_INFINITY, 0.0);
        for i in 1..vals.len() - 1 {
            if vals[i] >= vals[i - 1] && vals[i] >= vals[i + 1] {
                let (b, v) = self.golden(chi, self.betas[i - 1], self.betas[i + 1]);
                if v > best.0 {
                    best = (v, b);
                }
            }
        }
        let (g, beta) = best;
        let theta = chi + FRAC_PI_2 - beta;
        (
            g,
            self.vt * beta.cos() * self.slowness_derivative(theta),
            beta,
        )
    }

    /// Golden-section search for the maximum of f(·) on [a, b], to rounding.
    fn golden(&self, chi: f64, a: f64, b: f64) -> (f64, f64) {
        golden_max(|x| self.f(chi, x), a, b, 1e-11)
    }
}

/// Golden-section search for the maximum of a unimodal `f` on [a, b], until the bracket is
/// at most `tol` wide; returns the bracket's midpoint and f there. (A minimum is the
/// maximum of −f: the comparisons, and so the iterates, are the same.)
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_8;
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tol {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - R * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + R * (b - a);
            fd = f(d);
        }
    }
    let m = 0.5 * (a + b);
    (m, f(m))
}

/// Normals scanned by [`FixedSenseSolver::solve`] (and `vigil game`) before the
/// golden-section refinement of the radial function.
const RADIAL_SCAN: usize = 1440;

/// Normals scanned by [`FixedSenseSolver::distance`], the table's `lstar_upper_distance`
/// column: enough to land in the quasi-convex ratio's basin (the result agrees with
/// [`RADIAL_SCAN`] to 1e-12, tested), 15 times fewer support evaluations.
const DISTANCE_SCAN: usize = 96;

/// G and G' on a uniform periodic grid over [0, 2π) with the cumulative Hermite integral.
#[derive(Debug, Clone)]
struct Table {
    h: f64,
    g: Vec<f64>,
    dg: Vec<f64>,
    /// cum[i] = ∫₀^{χᵢ} G, i = 0..=M.
    cum: Vec<f64>,
    /// The maximiser β* at each node (empty in [`Table::every_other`]'s copy).
    beta: Vec<f64>,
}

impl Table {
    fn new(inner: &Inner, m: usize) -> Self {
        let h = TAU / m as f64;
        let nodes: Vec<(f64, f64, f64)> = (0..m)
            .into_par_iter()
            .map(|i| inner.max(i as f64 * h))
            .collect();
        let g = nodes.iter().map(|n| n.0).collect();
        let dg = nodes.iter().map(|n| n.1).collect();
        Table {
            beta: nodes.iter().map(|n| n.2).collect(),
            ..Self::from_nodes(h, g, dg)
        }
    }

    /// β* at the node nearest to χ (no interpolation: β* may jump between two local
    /// maxima).
    fn nearest_beta(&self, chi: f64) -> f64 {
        let (i, j, t, _) = self.locate(chi);
        self.beta[if t < 0.5 { i } else { j }]
    }

    fn from_nodes(h: f64, g: Vec<f64>, dg: Vec<f64>) -> Self {
        let m = g.len();
        let mut cum = Vec::with_capacity(m + 1);
        cum.push(0.0);
        for i in 0..m {
            let j = (i + 1) % m;
            let seg = 0.5 * h * (g[i] + g[j]) + h * h * (dg[i] - dg[j]) / 12.0;
            cum.push(cum[i] + seg);
        }
        Table {
            h,
            g,
            dg,
            cum,
            beta: Vec::new(),
        }
    }

    fn every_other(&self) -> Table {
        let g = self.g.iter().step_by(2).copied().collect();
        let dg = self.dg.iter().step_by(2).copied().collect();
        Self::from_nodes(2.0 * self.h, g, dg)
    }

    /// The cell (i, j = i + 1 mod M) holding χ and the position t ∈ [0, 1] in it, with the
    /// number of whole turns below χ.
    fn locate(&self, chi: f64) -> (usize, usize, f64, f64) {
        let m = self.g.len();
        let turns = (chi / TAU).floor();
        let x = (chi - turns * TAU) / self.h;
        let i = (x.floor() as usize).min(m - 1);
        (i, (i + 1) % m, (x - i as f64).clamp(0.0, 1.0), turns)
    }

    /// G(χ), the cubic Hermite interpolant of the nodes (the derivative of
    /// [`Table::antiderivative`]).
    fn value(&self, chi: f64) -> f64 {
        let (i, j, t, _) = self.locate(chi);
        let (t2, t3) = (t * t, t * t * t);
        self.g[i] * (2.0 * t3 - 3.0 * t2 + 1.0)
            + self.h * self.dg[i] * (t3 - 2.0 * t2 + t)
            + self.g[j] * (3.0 * t2 - 2.0 * t3)
            + self.h * self.dg[j] * (t3 - t2)
    }

    /// ∫ₐ^{a+len} G for 0 ≤ len ≤ one cell, without differencing the antiderivative (whose
    /// values are O(1) and would cancel to a relative error of ε/len): two-point
    /// Gauss–Legendre on each cubic piece of the interpolant, exact for cubics, so it is the
    /// same integral as [`Table::antiderivative`]'s to rounding.
    fn short_integral(&self, a: f64, len: f64) -> f64 {
        let (_, _, t, _) = self.locate(a);
        // The length left in a's cell (measured from t, not by differencing angles).
        let room = (1.0 - t) * self.h;
        let gauss = |from: f64, len: f64| {
            let half = 0.5 * len;
            let d = half / 3f64.sqrt();
            half * (self.value(from + half - d) + self.value(from + half + d))
        };
        if len <= room {
            gauss(a, len)
        } else {
            gauss(a, room) + gauss(a + room, len - room)
        }
    }

    /// ∫₀^χ G for any real χ, from the Hermite interpolant.
    fn antiderivative(&self, chi: f64) -> f64 {
        let period = self.cum[self.g.len()];
        let (i, j, t, turns) = self.locate(chi);
        let (t2, t3, t4) = (t * t, t * t * t, t * t * t * t);
        let part = self.h
            * (self.g[i] * (t4 / 2.0 - t3 + t)
                + self.h * self.dg[i] * (t4 / 4.0 - 2.0 * t3 / 3.0 + t2 / 2.0)
                + self.g[j] * (-t4 / 2.0 + t3)
                + self.h * self.dg[j] * (t4 / 4.0 - t3 / 3.0));
        turns * period + self.cum[i] + part
    }

    /// Support function h_K(ψ) of the rotation sweeping the headings [lo, lo + len].
    fn support(&self, lo: f64, len: f64, psi: f64) -> f64 {
        let a = lo - psi;
        if len <= self.h {
            self.short_integral(a, len)
        } else {
            self.antiderivative(a + len) - self.antiderivative(a)
        }
    }

    /// (D*, ψ*): the radial function towards `heading` and the optimal normal, the normals
    /// scanned at [`RADIAL_SCAN`] angles before the golden-section refinement.
    fn radial(&self, lo: f64, len: f64, heading: f64) -> (f64, f64) {
        self.radial_scanned(lo, len, heading, RADIAL_SCAN)
    }

    /// [`Table::radial`] with `scan` samples of the normal over the half circle facing
    /// `heading`: the ratio h_K(u)/⟨u, ĥ⟩ is quasi-convex in ψ, so the scan only has to land
    /// in the minimum's basin; the golden section then refines to 1e-12 rad.
    fn radial_scanned(&self, lo: f64, len: f64, heading: f64, scan: usize) -> (f64, f64) {
        let ratio = |psi: f64| self.support(lo, len, psi) / (psi - heading).cos();
        let step = PI / scan as f64;
        let at = |i: usize| heading - FRAC_PI_2 + step * i as f64;
        let (mut best_i, mut best) = (1, f64::INFINITY);
        for i in 1..scan {
            let r = ratio(at(i));
            if r < best {
                best = r;
                best_i = i;
            }
        }
        // Quasi-convex: refine inside the neighbouring samples.
        let (psi, neg) = golden_max(|x| -ratio(x), at(best_i - 1), at(best_i + 1), 1e-12);
        let r = -neg;
        if r < best {
            (r, psi)
        } else {
            (best, at(best_i))
        }
    }
}

/// The support function of the reachable displacements against the maximal-rate observer
/// in one sense, for any start angle and rotation: the kernel's lower bound beyond its grid.
pub(crate) struct SupportTable {
    sense: Sense,
    table: Table,
}

impl SupportTable {
    /// Tabulates G for `sense` on `nodes` nodes (even, ≥ 64).
    pub(crate) fn new(k: &Kinematics, sense: Sense, nodes: usize) -> Self {
        let inner = Inner::new(k, FixedSenseSettings::default().velocity_samples, sense);
        SupportTable {
            sense,
            table: Table::new(&inner, nodes),
        }
    }

    /// The sense of rotation.
    pub(crate) fn sense(&self) -> Sense {
        self.sense
    }

    /// The signed distance sd(y, K) = max over unit u of ⟨u, y⟩ − h_K(u) from `y` to the
    /// displacements K the target can reach while the maximal-rate observer turns from φ by
    /// `delta` ≥ 0 in the table's sense: the distance to K outside it, minus the distance to
    /// its boundary inside (K is convex and holds 0, standing still). The maximum over u is
    /// scanned at 64 normals and refined by golden section around the best (to 1e-7 rad).
    pub(crate) fn signed_distance(&self, y: Vec2, phi: f64, delta: f64) -> f64 {
        if delta <= 0.0 {
            return y.norm();
        }
        let lo = start_of(self.sense, phi, delta);
        let f = |psi: f64| unit(psi).dot(&y) - self.table.support(lo, delta, psi);
        const SCAN: usize = 64;
        let step = TAU / SCAN as f64;
        let (mut best_i, mut best) = (0, f64::NEG_INFINITY);
        for i in 0..SCAN {
            let v = f(step * i as f64);
            if v > best {
                best = v;
                best_i = i;
            }
        }
        let (a, b) = (step * (best_i as f64 - 1.0), step * (best_i as f64 + 1.0));
        best.max(golden_max(f, a, b, 1e-7).1)
    }
}

/// Integrates the target's optimal path (maximisers at the normal ψ) by the midpoint rule
/// in φ; returns the decimated path and the total time.
fn optimal_path(
    inner: &Inner,
    [phi0, phi1]: [f64; 2],
    psi: f64,
    settings: &FixedSenseSettings,
    best: impl Fn(f64) -> f64,
) -> (Vec<PathPoint>, f64) {
    let steps = settings.path_steps;
    let dphi = (phi1 - phi0) / steps as f64;
    let stride = steps as f64 / (settings.path_points - 1) as f64;
    let mut next_mark = 1usize;
    let (mut p, mut t) = (Vec2::zeros(), 0.0);
    let mut out = Vec::with_capacity(settings.path_points);
    let first_heading = psi + best(phi0 + 0.5 * dphi - psi);
    out.push(PathPoint {
        t: 0.0,
        phi: phi0,
        position: [0.0, 0.0],
        heading: first_heading,
    });
    for s in 0..steps {
        let phi = phi0 + (s as f64 + 0.5) * dphi;
        let heading = psi + best(phi - psi);
        let slow = inner.slowness(phi + FRAC_PI_2 - heading);
        p += unit(heading) * (inner.vt * slow * dphi.abs());
        t += slow * dphi.abs();
        let mark = (next_mark as f64 * stride).round() as usize;
        if s + 1 == mark || s + 1 == steps {
            out.push(PathPoint {
                t,
                phi: phi0 + (s + 1) as f64 * dphi,
                position: [p.x, p.y],
                heading,
            });
            next_mark += 1;
        }
    }
    (out, t)
}

#[cfg(test)]
mod tests;
