//! # vigil — surveillance strategies for a robot observer
//!
//! A robot observer must keep a moving target in view at a fixed distance Lss among
//! polygonal obstacles. The segment from target to observer is the *rod*; when the target
//! nears an *escape point* the observer must turn the rod in time. vigil computes how close
//! the target may come before the observer must start turning (the escape distance), with
//! the seed paper's closed form, the exact straight-line minimum, and a bracket from
//! second-order cone programmes that extends to time windows and known target paths.
//!
//! Conventions (docs/design.md §1): angles are radians in the library; the rod angle φ is
//! absolute, O = T + Lss·u(φ); the relative angle θ = φ + π/2 − h is the angle between the
//! target's velocity (heading h) and the rod's positive tangent u⊥(φ).
//!
//! * [`bounds`] — closed forms: the paper's bound and the exact straight-line time.
//! * [`socp`] — the minimum-time rotation as SOCPs solved with Clarabel, certified bracket.
//! * [`game`] — L* as a game value: fixed-sense exact distance, antagonistic lower bound,
//!   discriminating kernel (`vigil game`).
//! * [`table`] — sweeps of the escape distance over angles and speeds (`vigil table`).
//! * [`path`] — target paths known in advance (straight runs, polylines).
//! * [`nonholonomic`] — the differential-drive observer: speed bounds α and β, admissible
//!   wheel–rod angles, the strategy u2 = u3, the corner rule and the corner adversary
//!   (`vigil diffdrive`).
//! * [`obstacle`] — escape distances among obstacles: time windows from the rod's free sets
//!   along a straight run, the bracket on L_obs (`vigil table FILE`).
//! * [`problem`] — problem files (`problems/*.toml`): workspace, speeds, rod length, known
//!   paths, declared escape points, initial configuration; validated with file, line, field.
//! * [`geometry`] — the workspace and the rod's free angles: exact free arcs with contact
//!   labels, rod freedom at a configuration and along a motion, reflex vertices, critical
//!   curves (the one module that uses parry).
//! * [`decomposition`] — regions and cells of the configuration space, recursive
//!   elimination of escapable cells and Proposition 1; escape points with safe arcs, the
//!   escape-distance loci and Proposition 3 (`vigil arcs`, `vigil decompose`).
//! * [`strategy`] — the seed's online observer: reactive, rotational and compliant motion,
//!   with the motion chosen and why.
//! * [`simulation`] — one simulator for the holonomic policy and the differential drive:
//!   the step loop, every target model (scripted, straight, greedy, random, antagonistic,
//!   corner), samples, runs and escape reasons, the invariants checked every step
//!   (`vigil simulate`, `vigil diffdrive simulate`).
//! * [`report`], [`plot`] — terminal tables, CSV, JSON and SVG figures.
//! * [`progress`] — progress of long computations, for a front end to show.

//!
//! ```
//! use vigil::bounds::{Goal, Kinematics};
//! let k = Kinematics::new(0.75, 1.0, 1.0)?;
//! let theta1 = 270f64.to_radians();
//! let paper = k.paper(0.0, theta1);
//! let exact = k.exact(0.0, Goal::Angle(theta1));
//! // Turning 270° the paper's way is slower than turning 90° the other way.
//! assert!(exact.distance < 0.5 * paper.distance);
//! # Ok::<(), vigil::Error>(())
//! ```
#![warn(missing_docs)]

pub mod bounds;
pub mod decomposition;
pub mod error;
pub mod game;
pub mod geometry;
pub mod nonholonomic;
pub mod obstacle;
pub mod path;
pub mod plane;
pub mod plot;
pub mod problem;
pub mod progress;
pub mod report;
pub mod simulation;
pub mod socp;
pub mod strategy;
pub mod table;

pub use error::{Error, Result};
