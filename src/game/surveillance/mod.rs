//! The surveillance kernel of a whole room: from which rod configurations the observer keeps
//! the rod free forever, against any target, with a margin a policy can climb.
//!
//! # The game
//!
//! The state is the rod configuration s = (T, φ). The target picks its velocity v, |v| ≤ Vt
//! (`headings` directions at full speed, or standing; never into an obstacle); the observer
//! answers knowing v with a [`Rule`] (a fraction of its maximal rate in either sense, or
//! holding the rod), keeping its speed ≤ Vo. The target wins when the rod is not free, ever
//! — the viability game of [`crate::game::kernel`], over the problem's whole workspace at its
//! own Vt, Vo and Lss.
//!
//! # The value
//!
//! V(s) is the largest clearance the observer can keep from s forever: with c the distance
//! from s to the nearest blocked configuration (module `clearance`: the rod not free, in the
//! metric √(|ΔT|² + (Lss Δφ)²), capped at `cap`·Lss),
//!
//! ```text
//! V = min( c, min over v of max over rules of Ṽ(s′) )       s′ the state after Δt
//! ```
//!
//! computed as the limit of V₀ = c, Vₙ₊₁ = min(Vₙ, T Vₙ) (V only decreases; module `sweep`).
//! It is continuous, 0 on the blocked set and at every state the target can drive there,
//! and the observer's best answer to every v keeps it from decreasing over a step (up to
//! interpolation): a policy climbs it ([`crate::strategy::KernelPolicy`]). Along each step
//! the option's value is also held below the least clearance of the rod angles the rule
//! sweeps at the start position (a rod that would turn through a blocked angle between two
//! samples counts as blocked).
//!
//! The kernel is {V > τ}, τ = h/√2 (half a cell's diagonal): the clearance takes the
//! blocked set at the lattice's columns, which can overstate it by up to τ.
//!
//! # Horizon
//!
//! The iteration stops at its fixed point or after ⌈H/Δt⌉ sweeps (`horizon` H, default 10
//! time units), whichever comes first: V is then the largest clearance the observer keeps
//! over the horizon H. The bilinear reading of V at the target's landing lowers it a little
//! at its ridges at every step, and over an unbounded horizon these losses add up: in the
//! 6 × 5 room (cell 0.2, 48 angles) the best margin falls from 0.79 after 20 sweeps to
//! 0.50, 0.38, 0.30, 0.23 and 0.19 after 50, 100, 200, 400 and 800 sweeps, without end,
//! while the kept fraction stays at 0.91–0.90; at the default grid nothing is kept after
//! 3,670 sweeps (367 time units). Real losses come fast (a target reaches any wall of these
//! rooms in a few time units), so a horizon of 10 keeps the kernel's shape and stops the
//! drift. In the open plane the iteration reaches its fixed point first.
//!
//! # Decisions
//!
//! * **Grid.** Rectangular over the room's bounding box (module `lattice`): cell h (default
//!   Lss/8), `angles` φ nodes (default 96), time step Δt = h/Vt (the target moves one cell,
//!   `cfl` = 1) unless the rod would turn more than `max_angle_cells` φ cells.
//! * **Open plane.** Without a boundary, farther than Lss + cap from every obstacle the
//!   clearance is the cap at every angle: the lattice covers the obstacles' box grown by that
//!   and a step, and beyond it the value is the cap (a target walking off the grid has not
//!   won; it can only come back, which the grid resolves).
//! * **Robust freedom.** The rod at a column counts as free only when it is free at every
//!   wall point a target there reaches within `hug` cells (default one): the lattice target
//!   then sees the half-plane of a wall it stands next to and the quadrant at a convex vertex,
//!   as a real target hugging at a sub-cell gap does (module `clearance`). It only removes
//!   kept states.
//! * **Target moves** that would cross a wall are not allowed (standing always is); landings
//!   interpolate over the cell's corners that are target positions.
//! * **Units.** The kernel is computed in units of Lss ([`Environment::normalised`]: lengths
//!   in Lss from the lower-left corner of the vertices' box, times in Lss/Vo, speeds in Vo;
//!   module `units`) and read in the problem's: its lattice, its `f32` values and every
//!   tolerance see the same numbers whatever the file's units, so a room in metres and the
//!   same room in millimetres keep the same nodes. The shipped files (Lss = 1, a corner at
//!   the origin) map lengths by the identity, exactly.
//!
//! ```
//! use vigil::bounds::Kinematics;
//! use vigil::game::{surveillance, SurveillanceSettings};
//! use vigil::geometry::{Environment, RodConfig};
//! use vigil::plane::Vec2;
//! // A 6 × 5 room, Lss = 1, the target at half the observer's speed.
//! let room = [(0.0, 0.0), (6.0, 0.0), (6.0, 5.0), (0.0, 5.0)].map(|(x, y)| Vec2::new(x, y));
//! let env = Environment::new(1.0, Some(room.to_vec()), vec![])?;
//! let k = Kinematics::new(1.0, 2.0, 1.0)?;
//! let settings = SurveillanceSettings { cell: Some(0.25), angles: 48, ..SurveillanceSettings::default() };
//! let kernel = surveillance(&env, k, &settings, None)?;
//! // In the middle of the room with the rod along it, the observer keeps the target.
//! assert!(kernel.keeps(RodConfig::new(Vec2::new(3.0, 2.5), 0.0)));
//! // With the rod through the wall it has lost already.
//! assert!(!kernel.keeps(RodConfig::new(Vec2::new(5.5, 2.5), 0.0)));
//! # Ok::<(), vigil::Error>(())
//! ```

mod clearance;
mod file;
mod lattice;
mod rules;
mod start;
mod sweep;
mod units;

use serde::{Deserialize, Serialize};

pub use self::file::{Fingerprint, KERNEL_FILE_VERSION};
pub use self::rules::Rule;
pub use self::start::START_TOLERANCE_CELLS;

use self::lattice::Lattice;
use self::rules::Tables;
use self::units::Scale;
use crate::bounds::Kinematics;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::geometry::{Environment, RodConfig};
use crate::progress::Progress;

/// Settings of the surveillance kernel, with documented defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveillanceSettings {
    /// Cell size in x and y (default `None`: Lss/8).
    pub cell: Option<f64>,
    /// Nodes in φ over one turn (default 96, at least 8).
    pub angles: usize,
    /// Target headings at full speed (default 16, at least 4), plus standing still.
    pub headings: usize,
    /// Observer rate fractions per sense, k/`rates` of the maximal rate (default 2, at most
    /// 16). They name the kernel's [`Rule`]s (in its file and `resolution.rules`) but do not
    /// change V: the sweep lets the observer land on every φ node between its two full
    /// rates' landings (module `rules`, *Tables*), which every fraction's landing lies in.
    pub rates: usize,
    /// Let the observer hold the rod (default true: needed to follow a wall). Like `rates`,
    /// it names a rule; the sweep always offers the start φ node, where holding lands.
    pub hold: bool,
    /// Target displacement per time step, in cells (default 1).
    pub cfl: f64,
    /// Largest rod rotation per time step, in φ cells (default 12).
    pub max_angle_cells: f64,
    /// A fixed time step instead of the one from `cfl` (default `None`; fix it to compare
    /// kernels at different speeds).
    pub time_step: Option<f64>,
    /// The clearance's cap, in units of Lss (default 1).
    pub cap: f64,
    /// A value change smaller than this times the cell is no change (default 1e-4).
    pub tolerance: f64,
    /// The game's horizon H (default 10, in time units): the iteration stops after ⌈H/Δt⌉
    /// sweeps when it has not reached its fixed point before (module docs, *Horizon*).
    pub horizon: f64,
    /// The radius, in cells, of the wall points each lattice column stands for when the
    /// rod's freedom is tested (default 1; 0: the column's own position only, the kernel
    /// of file version 3; at most 4; module `clearance`, *Robust freedom*).
    pub hug: f64,
}

impl Default for SurveillanceSettings {
    fn default() -> Self {
        SurveillanceSettings {
            cell: None,
            angles: 96,
            headings: 16,
            rates: 2,
            hold: true,
            cfl: 1.0,
            max_angle_cells: 12.0,
            time_step: None,
            cap: 1.0,
            tolerance: 1e-4,
            horizon: 10.0,
            hug: HUG_CELLS,
        }
    }
}

/// The default [`SurveillanceSettings::hug`], in cells.
pub const HUG_CELLS: f64 = 1.0;

/// Most lattice nodes a kernel may have (2·10⁸, 1.6 GB of values).
pub const MAX_NODES: usize = 200_000_000;

impl SurveillanceSettings {
    /// The cell size for rod length `lss`.
    pub fn cell_for(&self, lss: f64) -> f64 {
        self.cell.unwrap_or(0.125 * lss)
    }

    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `cell`, `angles` (also when not more than twice
    /// `max_angle_cells`), `headings`, `rates`, `cfl`, `max-angle-cells`, `time-step`, `cap`
    /// `tolerance` or `horizon` when out of range.
    pub fn validate(&self) -> Result<()> {
        if let Some(h) = self.cell {
            positive(Parameter::Cell, h)?;
        }
        if let Some(dt) = self.time_step {
            positive(Parameter::TimeStep, dt)?;
        }
        require_finite(Parameter::Hug, self.hug)?;
        if !(0.0..=4.0).contains(&self.hug) {
            return Err(Error::invalid(
                Parameter::Hug,
                "must be between 0 and 4",
                self.hug,
            ));
        }
        for (p, v) in [
            (Parameter::Cfl, self.cfl),
            (Parameter::MaxAngleCells, self.max_angle_cells),
            (Parameter::Cap, self.cap),
            (Parameter::Tolerance, self.tolerance),
            (Parameter::Horizon, self.horizon),
        ] {
            positive(p, v)?;
        }
        let ranges = [
            (Parameter::Angles, self.angles, 8, 4096),
            (Parameter::Headings, self.headings, 4, 4096),
            (Parameter::Rates, self.rates, 1, 16),
        ];
        for (p, v, lo, hi) in ranges {
            if !(lo..=hi).contains(&v) {
                return Err(Error::invalid(
                    p,
                    format!("must be between {lo} and {hi}"),
                    v,
                ));
            }
        }
        if self.max_angle_cells >= 0.5 * self.angles as f64 {
            return Err(Error::invalid(
                Parameter::Angles,
                format!(
                    "must be more than twice the largest rotation per step, {} φ cells",
                    self.max_angle_cells
                ),
                self.angles,
            ));
        }
        Ok(())
    }
}

/// `v` must be a positive finite number.
fn positive(p: Parameter, v: f64) -> Result<()> {
    require_finite(p, v)?;
    if v <= 0.0 {
        return Err(Error::invalid(p, "must be positive", v));
    }
    Ok(())
}

/// The resolution a kernel was computed at, and its iteration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveillanceResolution {
    /// Columns along x.
    pub nx: usize,
    /// Columns along y.
    pub ny: usize,
    /// Nodes in φ.
    pub angles: usize,
    /// Cell size in x and y.
    pub cell: f64,
    /// Cell size in φ (degrees).
    pub angle_cell_deg: f64,
    /// Time step Δt.
    pub time_step: f64,
    /// The lattice's first column (lower-left target position).
    pub origin: [f64; 2],
    /// Target headings at full speed (standing still comes on top).
    pub headings: usize,
    /// The observer's rules per step.
    pub rules: usize,
    /// The clearance's cap (length).
    pub cap: f64,
    /// The kernel's threshold τ on V (length).
    pub threshold: f64,
    /// Sweeps to the fixed point.
    pub sweeps: usize,
    /// Column updates summed over the sweeps.
    pub column_updates: u64,
    /// True when the iteration reached its fixed point within the horizon.
    pub converged: bool,
}

/// The surveillance kernel of a room: the value V on the lattice and what it was computed
/// for.
#[derive(Clone)]
pub struct Surveillance {
    lattice: Lattice,
    kinematics: Kinematics,
    settings: SurveillanceSettings,
    rules: Vec<Rule>,
    allowed: Vec<bool>,
    clearance: Vec<f32>,
    values: Vec<f32>,
    loss: Vec<f32>,
    resolution: SurveillanceResolution,
    fingerprint: Fingerprint,
    /// The kernel's units (the lattice, values and times to loss are in them) in the
    /// problem's; `kinematics`, `settings`, `resolution` and `fingerprint` are the problem's.
    scale: Scale,
}

impl std::fmt::Debug for Surveillance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Surveillance")
            .field("resolution", &self.resolution)
            .finish_non_exhaustive()
    }
}

/// A rod configuration with its kernel margin and time to loss (the deployable start, a
/// lost start, or a start to assess). Its output form is `x`, `y`, `rod_angle_deg`,
/// `margin`, `time_to_loss`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelStart {
    /// The rod configuration.
    pub config: RodConfig,
    /// Its value V (length).
    pub margin: f64,
    /// Its time to loss ([`Surveillance::time_to_loss`]).
    pub time_to_loss: f64,
}

impl Serialize for KernelStart {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("KernelStart", 5)?;
        st.serialize_field("x", &self.config.target.x)?;
        st.serialize_field("y", &self.config.target.y)?;
        st.serialize_field("rod_angle_deg", &self.config.phi.to_degrees())?;
        st.serialize_field("margin", &self.margin)?;
        st.serialize_field("time_to_loss", &self.time_to_loss)?;
        st.end()
    }
}

/// Computes the surveillance kernel of `env` at `kinematics` (whose Lss is the
/// environment's); `progress` hears of every sweep.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings, a rod length other than the environment's
/// (`lss`), or a lattice of more than [`MAX_NODES`] nodes (`cell`).
pub fn surveillance(
    env: &Environment,
    kinematics: Kinematics,
    settings: &SurveillanceSettings,
    progress: Option<&dyn Progress>,
) -> Result<Surveillance> {
    settings.validate()?;
    env.require_lss(kinematics.lss())?;
    let fingerprint = Fingerprint::of(env, &kinematics);
    let (scale, local, unit) = Scale::of(env, &kinematics, settings);
    let (env, k, settings_in) = (&local, &unit.0, &unit.1);
    let lattice = lattice_for(env, k, settings_in)?;
    let rules = Rule::all(settings.rates, settings.hold);
    let tables = Tables::new(&lattice, k, settings.headings);
    let hug = settings_in.hug * lattice.h;
    let field = clearance::field(env, &lattice, k.lss(), cap_of(settings_in, k), hug);
    let moves = sweep::allowed_moves(env, &lattice, &tables, &field.allowed);
    let s = sweep::Sweep {
        lattice: &lattice,
        tables: &tables,
        allowed: &field.allowed,
        moves: &moves,
        clearance: &field.clearance,
        beyond: beyond(&lattice, settings_in, k),
        offset: 0.0,
    };
    let tol = (settings.tolerance * lattice.h) as f32;
    let sweeps = (settings_in.horizon / lattice.dt).ceil().max(1.0) as usize;
    let run = sweep::iterate(&s, tol, sweeps, progress);
    let loss = time_to_loss(&s, settings_in, sweeps);
    let resolution = resolution(&lattice, settings, &scale, rules.len(), &run);
    Ok(Surveillance {
        lattice,
        kinematics,
        settings: settings.clone(),
        rules,
        allowed: field.allowed,
        clearance: field.clearance,
        values: run.values,
        loss,
        resolution,
        fingerprint,
        scale,
    })
}

/// The time to loss on the lattice of `s` (module `sweep`, *Time to loss*), over at most
/// `sweeps` + 1 sweeps, capped at T_max = (sweeps + 1) Δt.
fn time_to_loss(s: &sweep::Sweep, settings: &SurveillanceSettings, sweeps: usize) -> Vec<f32> {
    let dt = s.lattice.dt as f32;
    let never = never_lost(sweeps, s.lattice.dt);
    let mask: Vec<f32> = s
        .clearance
        .iter()
        .map(|&c| if c > 0.0 { never } else { 0.0 })
        .collect();
    let t = sweep::Sweep {
        clearance: &mask,
        beyond: if s.lattice.open { never } else { 0.0 },
        offset: dt,
        ..*s
    };
    let tol = (settings.tolerance * s.lattice.dt) as f32;
    sweep::iterate(&t, tol, sweeps + 1, None).values
}

/// T_max, the time to loss of a node never lost: (`sweeps` + 1) Δt.
fn never_lost(sweeps: usize, dt: f64) -> f32 {
    (sweeps + 1) as f32 * dt as f32
}

/// The lattice of `settings` over `env`.
///
/// # Errors
/// [`Error::InvalidParameter`] (`cell`) for more than [`MAX_NODES`] nodes.
fn lattice_for(
    env: &Environment,
    k: &Kinematics,
    settings: &SurveillanceSettings,
) -> Result<Lattice> {
    let h = settings.cell_for(k.lss());
    let dt = settings.time_step.unwrap_or_else(|| {
        Lattice::time_step(
            k,
            h,
            settings.angles,
            settings.cfl,
            settings.max_angle_cells,
        )
    });
    let lattice = Lattice::new(env, k, h, settings.angles, cap_of(settings, k), dt);
    if lattice.nodes() > MAX_NODES {
        return Err(Error::invalid(
            Parameter::Cell,
            format!("gives more than {MAX_NODES} lattice nodes"),
            h,
        ));
    }
    Ok(lattice)
}

/// The kernel's threshold τ = h/√2 on V, in kernel units.
fn unit_threshold(lattice: &Lattice) -> f64 {
    lattice.h * std::f64::consts::FRAC_1_SQRT_2
}

/// The clearance's cap (length).
fn cap_of(settings: &SurveillanceSettings, k: &Kinematics) -> f64 {
    settings.cap * k.lss()
}

/// The value beyond the lattice: the cap in the open plane, 0 beyond a room's box.
fn beyond(lattice: &Lattice, settings: &SurveillanceSettings, k: &Kinematics) -> f32 {
    if lattice.open {
        cap_of(settings, k) as f32
    } else {
        0.0
    }
}

/// The resolution of `lattice` (in kernel units) after `run`, in the problem's units.
fn resolution(
    lattice: &Lattice,
    settings: &SurveillanceSettings,
    scale: &Scale,
    rules: usize,
    run: &sweep::Iteration,
) -> SurveillanceResolution {
    let origin = scale.point_out(lattice.origin);
    SurveillanceResolution {
        nx: lattice.nx,
        ny: lattice.ny,
        angles: lattice.nphi,
        cell: scale.length_out(lattice.h),
        angle_cell_deg: lattice.hphi.to_degrees(),
        time_step: scale.time_out(lattice.dt),
        origin: [origin.x, origin.y],
        headings: settings.headings,
        rules,
        cap: scale.length_out(settings.cap),
        threshold: scale.length_out(unit_threshold(lattice)),
        sweeps: run.sweeps,
        column_updates: run.column_updates,
        converged: run.converged,
    }
}

impl Surveillance {
    /// The resolution the kernel was computed at.
    pub fn resolution(&self) -> &SurveillanceResolution {
        &self.resolution
    }

    /// The settings the kernel was computed with.
    pub fn settings(&self) -> &SurveillanceSettings {
        &self.settings
    }

    /// The speeds and rod length.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The problem the kernel was computed for.
    pub fn fingerprint(&self) -> &Fingerprint {
        &self.fingerprint
    }

    /// The observer's rules.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// The kernel's time step Δt.
    pub fn time_step(&self) -> f64 {
        self.scale.time_out(self.lattice.dt)
    }

    /// The threshold τ in kernel units, as the values are compared with it.
    fn tau(&self) -> f32 {
        unit_threshold(&self.lattice) as f32
    }

    /// The threshold τ: a state is kept when V > τ.
    pub fn threshold(&self) -> f64 {
        self.resolution.threshold
    }

    /// The value V at `config` (trilinear between nodes over the corners that are target
    /// positions; 0 in a cell without one; beyond the lattice the cap in the open plane,
    /// 0 otherwise).
    pub fn value(&self, config: RodConfig) -> f64 {
        let v = self.read(&self.values, self.scale.config_in(config));
        self.scale.length_out(v)
    }

    /// The clearance c at `config`, read as [`Surveillance::value`].
    pub fn clearance(&self, config: RodConfig) -> f64 {
        let c = self.read(&self.clearance, self.scale.config_in(config));
        self.scale.length_out(c)
    }

    /// The time to loss at `config`: the time in which the target forces the rod to be
    /// blocked against the observer's best answers (the minimum-time game of module
    /// `sweep`, *Time to loss*), read as [`Surveillance::value`]; capped at
    /// [`Surveillance::never_lost`], which the open plane beyond the lattice also reads
    /// (0 beyond a room's box). It ranks the lost states, where V is 0 or flat. An estimate
    /// at the lattice's resolution (cell, Δt).
    pub fn time_to_loss(&self, config: RodConfig) -> f64 {
        let never = self.unit_never_lost() as f64;
        let t = self.read_or(&self.loss, self.scale.config_in(config), never);
        self.scale.time_out(t)
    }

    /// The time to loss of a node the target does not win within the horizon:
    /// T_max = (⌈H/Δt⌉ + 1) Δt.
    pub fn never_lost(&self) -> f64 {
        self.scale.time_out(self.unit_never_lost() as f64)
    }

    /// [`Surveillance::never_lost`] in kernel units.
    fn unit_never_lost(&self) -> f32 {
        let horizon = self.scale.time_in(self.settings.horizon);
        let sweeps = (horizon / self.lattice.dt).ceil().max(1.0) as usize;
        never_lost(sweeps, self.lattice.dt)
    }

    /// The kernel with its time to loss dropped (T_max everywhere): against it the kernel
    /// adversary ranks by the margin alone, as it did before the time to loss (for the
    /// comparisons that show what the time to loss adds).
    pub fn without_time_to_loss(&self) -> Surveillance {
        let never = self.unit_never_lost();
        Surveillance {
            loss: vec![never; self.loss.len()],
            ..self.clone()
        }
    }

    /// True when the observer keeps the target from `config`: V > τ.
    pub fn keeps(&self, config: RodConfig) -> bool {
        self.read(&self.values, self.scale.config_in(config)) > f64::from(self.tau())
    }

    /// Trilinear reading of node values `f` at `config` (both in kernel units; beyond the
    /// lattice the cap in the open plane, 0 otherwise).
    fn read(&self, f: &[f32], config: RodConfig) -> f64 {
        self.read_or(f, config, self.settings.cap)
    }

    /// Trilinear reading of node values `f` at `config`; beyond the lattice `open` in the
    /// open plane, 0 otherwise.
    fn read_or(&self, f: &[f32], config: RodConfig, open: f64) -> f64 {
        let l = &self.lattice;
        let Some(cell) = l.cell(config.target) else {
            return if l.open { open } else { 0.0 };
        };
        let n = l.nphi;
        let u = l.coord(config.phi);
        let lo = (u.floor() as usize).min(n - 1);
        let hi = (lo + 1) % n;
        let fw = u - lo as f64;
        let (mut sum, mut weight) = (0.0, 0.0);
        for (&c, &wk) in cell.columns.iter().zip(&cell.weights) {
            if !self.allowed[c] || wk == 0.0 {
                continue;
            }
            let (a, b) = (f[c * n + lo] as f64, f[c * n + hi] as f64);
            sum += wk * (a + fw * (b - a));
            weight += wk;
        }
        if weight > 0.0 {
            sum / weight
        } else {
            0.0
        }
    }

    /// Nodes whose rod is free (c > 0) at a target position, and of those the kept ones.
    fn counts(&self) -> (usize, usize, usize, usize) {
        let n = self.lattice.nphi;
        let tau = self.tau();
        let (mut free, mut kept, mut positions, mut keepable) = (0, 0, 0, 0);
        for c in (0..self.lattice.columns()).filter(|&c| self.allowed[c]) {
            let cs = &self.clearance[c * n..(c + 1) * n];
            let vs = &self.values[c * n..(c + 1) * n];
            let f = cs.iter().filter(|&&x| x > 0.0).count();
            let k = vs.iter().filter(|&&x| x > tau).count();
            free += f;
            kept += k;
            positions += usize::from(f > 0);
            keepable += usize::from(k > 0);
        }
        (free, kept, positions, keepable)
    }

    /// The fraction of the lattice's free states (target position, rod free) that are kept.
    pub fn kept_fraction(&self) -> f64 {
        let (free, kept, _, _) = self.counts();
        ratio(kept, free)
    }

    /// The fraction of the lattice's target positions with a free rod angle that have at
    /// least one kept rod angle.
    pub fn keepable_fraction(&self) -> f64 {
        let (_, _, positions, keepable) = self.counts();
        ratio(keepable, positions)
    }

    /// `n` lost states to test the kernel against: the lattice nodes where the rod is free
    /// (c > 0) at a target position but V ≤ τ, every ⌈m/n⌉-th of the m such nodes in
    /// lattice order (deterministic, spread over the room and the angles), each with its V.
    /// Fewer when there are fewer lost nodes.
    pub fn lost_starts(&self, n: usize) -> Vec<KernelStart> {
        self.lost_starts_where(n, |_| true)
    }

    /// [`Surveillance::lost_starts`] among the lost nodes that `other` keeps
    /// ([`Surveillance::keeps`] at the node's rod configuration): with `other` the plain
    /// kernel (`hug` = 0) of the same problem, the states lost only by the robust freedom.
    pub fn lost_starts_kept_by(&self, n: usize, other: &Surveillance) -> Vec<KernelStart> {
        self.lost_starts_where(n, |i| other.keeps(self.start_at(i).config))
    }

    /// [`Surveillance::lost_starts`] among the lost nodes `i` with `also(i)`.
    fn lost_starts_where(&self, n: usize, also: impl Fn(usize) -> bool) -> Vec<KernelStart> {
        let nphi = self.lattice.nphi;
        let tau = self.tau();
        let lost: Vec<usize> = (0..self.lattice.columns())
            .filter(|&c| self.allowed[c])
            .flat_map(|c| c * nphi..(c + 1) * nphi)
            .filter(|&i| self.clearance[i] > 0.0 && self.values[i] <= tau && also(i))
            .collect();
        if n == 0 || lost.is_empty() {
            return Vec::new();
        }
        let stride = lost.len().div_ceil(n);
        lost.iter()
            .step_by(stride)
            .map(|&i| self.start_at(i))
            .collect()
    }

    /// Lattice node `i` as a start in the problem's units: its rod configuration, margin
    /// and time to loss.
    fn start_at(&self, i: usize) -> KernelStart {
        let n = self.lattice.nphi;
        let config = RodConfig::new(self.lattice.point(i / n), self.lattice.angle(i % n));
        KernelStart {
            config: self.scale.config_out(config),
            margin: self.scale.length_out(self.values[i] as f64),
            time_to_loss: self.scale.time_out(self.loss[i] as f64),
        }
    }

    /// Per lattice column, row-major in y then x (`out[iy·nx + ix]` at origin + (ix, iy)·cell),
    /// the fraction of its φ nodes that are kept; NaN where the column is not a target
    /// position or no rod fits.
    pub fn kept_angles(&self) -> Vec<f64> {
        let n = self.lattice.nphi;
        let tau = self.tau();
        (0..self.lattice.columns())
            .map(|c| {
                let free = self.clearance[c * n..(c + 1) * n].iter().any(|&x| x > 0.0);
                if !(self.allowed[c] && free) {
                    return f64::NAN;
                }
                let kept = self.values[c * n..(c + 1) * n]
                    .iter()
                    .filter(|&&x| x > tau)
                    .count();
                kept as f64 / n as f64
            })
            .collect()
    }

    /// Node values V at the φ node nearest `phi`, laid out as [`Surveillance::kept_angles`];
    /// NaN where the column is not a target position.
    pub fn slice(&self, phi: f64) -> Vec<f64> {
        let n = self.lattice.nphi;
        let j = (self.lattice.coord(phi).round() as usize) % n;
        (0..self.lattice.columns())
            .map(|c| {
                if self.allowed[c] {
                    self.scale.length_out(self.values[c * n + j] as f64)
                } else {
                    f64::NAN
                }
            })
            .collect()
    }

    /// Node clearances c at the φ node nearest `phi`, laid out as [`Surveillance::slice`]
    /// (0 where the rod is not free; NaN where the column is not a target position).
    pub fn slice_clearance(&self, phi: f64) -> Vec<f64> {
        let n = self.lattice.nphi;
        let j = (self.lattice.coord(phi).round() as usize) % n;
        (0..self.lattice.columns())
            .map(|c| {
                if self.allowed[c] {
                    self.scale.length_out(self.clearance[c * n + j] as f64)
                } else {
                    f64::NAN
                }
            })
            .collect()
    }

    /// Node times to loss T at the φ node nearest `phi`, laid out as [`Surveillance::slice`]
    /// (0 where the rod is not free; NaN where the column is not a target position).
    pub fn slice_time_to_loss(&self, phi: f64) -> Vec<f64> {
        let n = self.lattice.nphi;
        let j = (self.lattice.coord(phi).round() as usize) % n;
        (0..self.lattice.columns())
            .map(|c| {
                if self.allowed[c] {
                    self.scale.time_out(self.loss[c * n + j] as f64)
                } else {
                    f64::NAN
                }
            })
            .collect()
    }

    /// The rod angle of the φ node nearest `phi` (what [`Surveillance::slice`] shows).
    pub fn slice_angle(&self, phi: f64) -> f64 {
        let n = self.lattice.nphi;
        self.lattice
            .angle((self.lattice.coord(phi).round() as usize) % n)
    }
}

/// `a / b`, 0 when `b` is 0.
fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

#[cfg(test)]
mod tests;
