//! The seed policy's obstacle trigger ([`Trigger`]): L_obs's verified upper bound read on a
//! grid of heading and rod angle, cached, with a budget of brackets per run.

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::Serialize;

use super::{ObstacleSettings, Scene};
use crate::bounds::Kinematics;
use crate::decomposition::{EscapeDistance, EscapePoint};
use crate::error::Result;
use crate::geometry::Environment;

/// Settings of the obstacle trigger, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TriggerSettings {
    /// The most brackets ([`Scene::bracket`] at N = [`Trigger::HEADINGS`]) one trigger
    /// computes over its life, one run of `vigil simulate` (default 50,000: a bracket
    /// costs 2–50 ms in a room with holes, so at most 2–40 minutes of CPU, against hours
    /// for a held 60 s run without a budget; the shipped problems need at most about
    /// 10,000, the corridor's 60 s against the random target). Beyond it the trigger
    /// *fires early*: a cell not yet computed counts as threatening ([`Trigger::distance`]
    /// is +∞, the target within), the trigger's safe side, and
    /// [`TriggerWork::over_budget`] counts the answers so given. Firing early is not free:
    /// a policy that sees many points threaten at once finds no common rotation more
    /// often (with a budget of 2,000 the corridor's random run escaped at t = 30.2 s
    /// instead of being held for 60 s). 0 computes none: every point with an uncomputed
    /// cell threatens.
    pub max_brackets: usize,
}

impl Default for TriggerSettings {
    fn default() -> Self {
        TriggerSettings {
            max_brackets: 50_000,
        }
    }
}

impl TriggerSettings {
    /// Checks the settings: every budget, 0 included, is valid (0 fires at every cell not
    /// answered exactly without a bracket), so this never fails; it exists so that the
    /// settings are checked where all settings are.
    ///
    /// # Errors
    /// None today.
    pub fn validate(&self) -> Result<()> {
        Ok(())
    }
}

/// What a trigger has done so far: a deterministic measure of its work.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct TriggerWork {
    /// Brackets computed (each at N = [`Trigger::HEADINGS`]).
    pub brackets: usize,
    /// Answers given without a bracket because the budget was spent (fired early).
    pub over_budget: usize,
}

/// The seed policy's obstacle trigger: L_obs's verified upper bound at a target heading
/// and rod angle, read on a grid of [`Trigger::CELL_DEG`] in both angles (the largest of the
/// cell's four corners, each computed once at N = [`Trigger::HEADINGS`] and cached). The
/// free-space exact distance where the windows give no bracket. An estimate at the grid's
/// resolution, not a certified bound between its nodes.
///
/// A corner whose rod angle is already on the point's safe arc, with the rod free at the
/// point, is L_obs = 0 exactly ([`Scene::on_safe_arc`]) and costs no bracket: in the room
/// of docs/robustness.md's stop-22 failure those were 290 of 442 brackets and 92 % of the
/// time. The brackets left are bounded by [`TriggerSettings::max_brackets`].
#[derive(Debug)]
pub struct Trigger {
    scene: Scene,
    settings: TriggerSettings,
    cache: Mutex<HashMap<(usize, i64, i64), Option<f64>>>,
    brackets: AtomicUsize,
    over_budget: AtomicUsize,
}

impl Trigger {
    /// The grid's cell in heading and rod angle (degrees).
    pub const CELL_DEG: f64 = 2.0;
    /// N of each bracket.
    pub const HEADINGS: usize = 64;

    /// The trigger in `env` at `kin` with default settings.
    ///
    /// # Errors
    /// As [`Scene::new`].
    pub fn new(env: &Environment, kin: &Kinematics) -> Result<Trigger> {
        Self::with_settings(env, kin, TriggerSettings::default())
    }

    /// The trigger in `env` at `kin` with `settings`.
    ///
    /// # Errors
    /// As [`Scene::new`] and [`TriggerSettings::validate`].
    pub fn with_settings(
        env: &Environment,
        kin: &Kinematics,
        settings: TriggerSettings,
    ) -> Result<Trigger> {
        settings.validate()?;
        Ok(Trigger {
            scene: Scene::new(env, kin)?,
            settings,
            cache: Mutex::new(HashMap::new()),
            brackets: AtomicUsize::new(0),
            over_budget: AtomicUsize::new(0),
        })
    }

    /// The work done so far.
    pub fn work(&self) -> TriggerWork {
        TriggerWork {
            brackets: self.brackets.load(Ordering::Relaxed),
            over_budget: self.over_budget.load(Ordering::Relaxed),
        }
    }

    /// The trigger distance of escape point `e` for a target heading `heading` and rod
    /// angle `phi`, never below the free-space exact distance of `x`: the largest of the
    /// cell's four corners; +∞ (fire early) when a corner needs a bracket beyond the budget.
    pub fn distance(&self, e: &EscapePoint, heading: f64, phi: f64, x: &EscapeDistance) -> f64 {
        let cell = Self::CELL_DEG.to_radians();
        let (hb, pb) = ((heading / cell).floor(), (phi / cell).floor());
        let key = (e.position.x.to_bits() as usize) ^ (e.position.y.to_bits() as usize);
        let mut worst = x.exact.distance;
        for (dh, dp) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let (h, p) = ((hb + dh) as i64, (pb + dp) as i64);
            match self.corner(e, (key, h, p), cell) {
                Some(Some(v)) => worst = worst.max(v),
                Some(None) => {}
                None => {
                    self.over_budget.fetch_add(1, Ordering::Relaxed);
                    return f64::INFINITY;
                }
            }
        }
        worst
    }

    /// One corner's upper bound (`Some(None)`: no bracket there), or `None` when it needs a
    /// bracket and the budget is spent.
    fn corner(&self, e: &EscapePoint, at: (usize, i64, i64), cell: f64) -> Option<Option<f64>> {
        let (h, p) = (at.1 as f64 * cell, at.2 as f64 * cell);
        if let Some(v) = self.cache.lock().ok().and_then(|c| c.get(&at).copied()) {
            return Some(v);
        }
        if self.scene.on_safe_arc(e.position, p, &e.safe_arcs) {
            return Some(Some(0.0));
        }
        let spent = self.brackets.fetch_add(1, Ordering::Relaxed);
        if spent >= self.settings.max_brackets {
            self.brackets.fetch_sub(1, Ordering::Relaxed);
            return None;
        }
        let settings = ObstacleSettings {
            headings: Self::HEADINGS,
            refine_gap: f64::INFINITY,
            ..ObstacleSettings::default()
        };
        let v = self
            .scene
            .bracket(e.position, h, p, &e.safe_arcs, &settings)
            .ok()
            .and_then(|o| o.upper());
        if let Ok(mut c) = self.cache.lock() {
            c.insert(at, v);
        }
        Some(v)
    }
}
