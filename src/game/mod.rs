//! L* as the value of a differential game (DESIGN.md §7).
//!
//! * [`fixed_sense`] — the seed's observer (maximal rate, positive sense) against any target
//!   path: an exact characterisation as the radial function of a convex set.

mod fixed_sense;
mod kernel;

pub use fixed_sense::{fixed_sense, fixed_sense_with, FixedSense, FixedSenseSettings, PathPoint};
pub use kernel::{
    kernel, Arena, EscapeRequirement, FreeSpace, GridWindow, Kernel, KernelProblem, KernelSettings,
    Observer, Resolution,
};
