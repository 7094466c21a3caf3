//! The kernel's units: lengths in Lss from the lower-left corner of the environment's box
//! ([`Environment::normalised`]), times in Lss/Vo, speeds in Vo.
//!
//! [`surveillance`](super::surveillance) and [`Surveillance::load`](super::Surveillance::load)
//! map the problem into these units where it enters (environment, kinematics, the settings'
//! cell, time step and horizon) and every result back where it leaves (positions, margins,
//! clearances, times, the resolution). The lattice, its `f32` values and every tolerance
//! (relative to the cell or the step) then see the same numbers in any units: before, the
//! kernel ran in the file's units and the pillar room kept 0.8956331 of its states in metres
//! and 0.8956374 in millimetres.

use super::SurveillanceSettings;
use crate::bounds::Kinematics;
use crate::geometry::{Environment, RodConfig, Units};
use crate::plane::Vec2;

/// The kernel's units in the problem's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Scale {
    /// Lengths and positions: the environment's local units.
    units: Units,
    /// One kernel time unit in the problem's: Lss/Vo.
    time: f64,
}

impl Scale {
    /// The kernel's units for `env` at `k` (whose Lss is the environment's), with `env`, `k`
    /// and `settings` in them: the local environment, Vo = Lss = 1, and the cell, time step
    /// and horizon divided by Lss and Lss/Vo (the other settings are in cells, φ cells, Lss
    /// or relative already).
    pub fn of(
        env: &Environment,
        k: &Kinematics,
        settings: &SurveillanceSettings,
    ) -> (Scale, Environment, (Kinematics, SurveillanceSettings)) {
        let (local, units) = env.normalised();
        let scale = Scale {
            units,
            time: k.lss() / k.vo(),
        };
        let unit = SurveillanceSettings {
            cell: settings.cell.map(|h| h / units.length),
            time_step: settings.time_step.map(|t| scale.time_in(t)),
            horizon: scale.time_in(settings.horizon),
            ..settings.clone()
        };
        (scale, local, (k.normalized(), unit))
    }

    /// A time of the problem in kernel units.
    pub fn time_in(&self, t: f64) -> f64 {
        t / self.time
    }

    /// A time in kernel units in the problem's.
    pub fn time_out(&self, t: f64) -> f64 {
        t * self.time
    }

    /// A length in kernel units in the problem's.
    pub fn length_out(&self, l: f64) -> f64 {
        self.units.length_to_file(l)
    }

    /// A position in kernel units in the problem's.
    pub fn point_out(&self, p: Vec2) -> Vec2 {
        self.units.to_file(p)
    }

    /// A rod configuration of the problem in kernel units (angles need no map).
    pub fn config_in(&self, c: RodConfig) -> RodConfig {
        RodConfig::new(self.units.to_local(c.target), c.phi)
    }

    /// A rod configuration in kernel units in the problem's.
    pub fn config_out(&self, c: RodConfig) -> RodConfig {
        RodConfig::new(self.units.to_file(c.target), c.phi)
    }
}
