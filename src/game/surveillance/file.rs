//! Kernel files: a computed [`Surveillance`] on disk, with the problem and the resolution it
//! was computed for, so that it is never used for another.
//!
//! # Format (version 4)
//!
//! ```text
//! vigil-kernel 4\n                 magic and version
//! {JSON header}\n                  problem name, fingerprint, settings, resolution
//! allowed                          one byte per lattice column (1: a target position)
//! clearance                        one little-endian f32 per node, node order
//! values                           likewise
//! time to loss                     likewise
//! ```
//!
//! The lattice and the payload are in the kernel's units (lengths in Lss from the lower-left
//! corner of the environment's box, times in Lss/Vo: module `units`); the header's settings
//! and resolution are in the problem's. Version 3 tested the rod's freedom at each column's
//! own position only (before the robust freedom of module `clearance`: its kernels keep
//! states next to small convex obstacles that a hugging target wins), version 2 had the
//! lattice in the problem's units and version 1 had no time to loss; each is refused
//! (compute the kernel again).
//!
//! Loading checks the version, compares the fingerprint (speeds, rod length, boundary and
//! obstacles) with the problem at hand and, when asked, the settings with the requested
//! ones, rebuilds the lattice from the problem and the settings and checks it against the
//! header and the payload's length. Numbers are compared to 10⁻¹² relative (the header's
//! JSON need not round-trip the last bit).

use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::lattice::Lattice;
use super::rules::Rule;
use super::units::Scale;
use super::{lattice_for, Surveillance, SurveillanceResolution, SurveillanceSettings};
use crate::bounds::Kinematics;
use crate::error::{Error, Parameter, Result};
use crate::geometry::Environment;

/// The version of the kernel file format this build writes and reads.
pub const KERNEL_FILE_VERSION: u32 = 4;

/// The first line of a kernel file, before the version.
const MAGIC: &str = "vigil-kernel";

/// What a kernel was computed for: the speeds, the rod length and the workspace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fingerprint {
    /// Target speed Vt.
    pub vt: f64,
    /// Observer speed Vo.
    pub vo: f64,
    /// Rod length Lss.
    pub lss: f64,
    /// The boundary's vertices (none: the open plane).
    pub boundary: Option<Vec<[f64; 2]>>,
    /// Each obstacle's vertices.
    pub obstacles: Vec<Vec<[f64; 2]>>,
}

impl Fingerprint {
    /// The fingerprint of `env` at `k`.
    pub fn of(env: &Environment, k: &Kinematics) -> Self {
        let ring = |p: &crate::geometry::Polygon| p.vertices().iter().map(|v| [v.x, v.y]).collect();
        Fingerprint {
            vt: k.vt(),
            vo: k.vo(),
            lss: k.lss(),
            boundary: env.boundary().map(ring),
            obstacles: env.obstacles().iter().map(ring).collect(),
        }
    }

    /// Why a kernel computed for `self` does not fit `other`, if it does not.
    fn mismatch(&self, other: &Fingerprint) -> Option<String> {
        let speeds = [
            (self.vt, other.vt),
            (self.vo, other.vo),
            (self.lss, other.lss),
        ];
        if speeds.iter().any(|&(a, b)| !same(a, b)) {
            return Some(format!(
                "was computed for vt = {}, vo = {}, lss = {}, not vt = {}, vo = {}, lss = {}",
                self.vt, self.vo, self.lss, other.vt, other.vo, other.lss
            ));
        }
        let rings = |f: &Fingerprint| -> Vec<Vec<[f64; 2]>> {
            f.boundary.iter().chain(&f.obstacles).cloned().collect()
        };
        let (a, b) = (rings(self), rings(other));
        let same_rings = self.boundary.is_some() == other.boundary.is_some()
            && a.len() == b.len()
            && a.iter().zip(&b).all(|(x, y)| {
                x.len() == y.len()
                    && x.iter()
                        .zip(y)
                        .all(|(p, q)| same(p[0], q[0]) && same(p[1], q[1]))
            });
        (!same_rings)
            .then(|| "was computed for another workspace (boundary or obstacles differ)".into())
    }
}

/// Equal to 10⁻¹² relative.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

/// The header of a kernel file.
#[derive(Debug, Serialize, Deserialize)]
struct Header {
    version: u32,
    problem: String,
    fingerprint: Fingerprint,
    settings: SurveillanceSettings,
    rules: Vec<Rule>,
    resolution: SurveillanceResolution,
    lattice: LatticeBits,
}

/// The lattice exactly (its floating-point numbers as their bits).
#[derive(Debug, Serialize, Deserialize)]
struct LatticeBits {
    nx: usize,
    ny: usize,
    nphi: usize,
    origin: [u64; 2],
    h: u64,
    dt: u64,
    open: bool,
}

impl LatticeBits {
    /// The bits of `l`.
    fn of(l: &Lattice) -> Self {
        LatticeBits {
            nx: l.nx,
            ny: l.ny,
            nphi: l.nphi,
            origin: [l.origin.x.to_bits(), l.origin.y.to_bits()],
            h: l.h.to_bits(),
            dt: l.dt.to_bits(),
            open: l.open,
        }
    }

    /// The lattice, when it is `expected` to rounding.
    fn lattice(&self, expected: &Lattice) -> Option<Lattice> {
        let l = Lattice {
            nx: self.nx,
            ny: self.ny,
            nphi: self.nphi,
            origin: crate::plane::Vec2::new(
                f64::from_bits(self.origin[0]),
                f64::from_bits(self.origin[1]),
            ),
            h: f64::from_bits(self.h),
            hphi: expected.hphi,
            dt: f64::from_bits(self.dt),
            open: self.open,
        };
        let e = expected;
        let fits = (l.nx, l.ny, l.nphi, l.open) == (e.nx, e.ny, e.nphi, e.open)
            && same(l.origin.x, e.origin.x)
            && same(l.origin.y, e.origin.y)
            && same(l.h, e.h)
            && same(l.dt, e.dt);
        fits.then_some(l)
    }
}

/// The error of a kernel file at `path` that breaks `rule`.
fn refused(path: &Path, rule: impl Into<String>) -> Error {
    Error::invalid(Parameter::Kernel, rule, path.display())
}

impl Surveillance {
    /// Writes the kernel to `path` for the problem named `problem` (see the module docs).
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be written.
    pub fn save(&self, path: &Path, problem: &str) -> Result<()> {
        let header = Header {
            version: KERNEL_FILE_VERSION,
            problem: problem.to_string(),
            fingerprint: self.fingerprint.clone(),
            settings: self.settings.clone(),
            rules: self.rules.clone(),
            resolution: self.resolution.clone(),
            lattice: LatticeBits::of(&self.lattice),
        };
        let mut bytes = format!("{MAGIC} {KERNEL_FILE_VERSION}\n").into_bytes();
        serde_json::to_writer(&mut bytes, &header).map_err(|e| io_error(path, e.into()))?;
        bytes.push(b'\n');
        bytes.extend(self.allowed.iter().map(|&a| u8::from(a)));
        for f in [&self.clearance, &self.values, &self.loss] {
            for x in f.iter() {
                bytes.extend_from_slice(&x.to_le_bytes());
            }
        }
        let mut file = std::fs::File::create(path).map_err(|e| io_error(path, e))?;
        file.write_all(&bytes).map_err(|e| io_error(path, e))
    }

    /// Reads the kernel at `path` for `env` at `kinematics`; with `settings`, also checks
    /// that it was computed with them (cell, angles, `hug` and every other setting).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `kernel` when the file cannot be read, is not a
    /// kernel file of this version, or was computed for another problem (speeds, rod length,
    /// workspace) or other settings.
    pub fn load(
        path: &Path,
        env: &Environment,
        kinematics: Kinematics,
        settings: Option<&SurveillanceSettings>,
    ) -> Result<Surveillance> {
        let bytes = std::fs::read(path)
            .map_err(|e| refused(path, format!("must be a readable kernel file ({e})")))?;
        let (header, payload) = split(path, &bytes)?;
        let here = Fingerprint::of(env, &kinematics);
        if let Some(why) = header.fingerprint.mismatch(&here) {
            return Err(refused(
                path,
                format!("{why} (problem `{}`)", header.problem),
            ));
        }
        if let Some(wanted) = settings {
            if let Some(why) = settings_mismatch(&header.settings, wanted, kinematics.lss()) {
                return Err(refused(path, why));
            }
        }
        let (scale, local, unit) = Scale::of(env, &kinematics, &header.settings);
        let expected = lattice_for(&local, &unit.0, &unit.1)?;
        let Some(lattice) = header.lattice.lattice(&expected) else {
            return Err(refused(
                path,
                "does not match the lattice of its own settings",
            ));
        };
        let (allowed, [clearance, values, loss]) = payload_of(path, payload, &lattice)?;
        Ok(Surveillance {
            lattice,
            kinematics,
            settings: header.settings,
            rules: header.rules,
            allowed,
            clearance,
            values,
            loss,
            resolution: header.resolution,
            fingerprint: here,
            scale,
        })
    }
}

impl Surveillance {
    /// Checks that the kernel read from `path` was computed with `settings` (cell, angles,
    /// `hug` and every other setting), as [`Surveillance::load`] does when given them.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `kernel` when it was computed with other settings.
    pub fn check_settings(&self, path: &Path, settings: &SurveillanceSettings) -> Result<()> {
        match settings_mismatch(&self.settings, settings, self.kinematics.lss()) {
            Some(why) => Err(refused(path, why)),
            None => Ok(()),
        }
    }
}

/// The error of failing to write `path`.
fn io_error(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The header and the payload of the file at `path`.
fn split<'b>(path: &Path, bytes: &'b [u8]) -> Result<(Header, &'b [u8])> {
    let not_kernel = || {
        refused(
            path,
            format!("must be a vigil kernel file of version {KERNEL_FILE_VERSION}"),
        )
    };
    let mut lines = bytes.splitn(3, |&b| b == b'\n');
    let first = lines.next().ok_or_else(not_kernel)?;
    let first = std::str::from_utf8(first).map_err(|_| not_kernel())?;
    let version = first.strip_prefix(MAGIC).map(str::trim);
    match version {
        Some(v) if v == KERNEL_FILE_VERSION.to_string() => {}
        Some(v) => {
            return Err(refused(
                path,
                format!("has format version {v}; this vigil reads version {KERNEL_FILE_VERSION}"),
            ))
        }
        None => return Err(not_kernel()),
    }
    let json = lines.next().ok_or_else(not_kernel)?;
    let header: Header = serde_json::from_slice(json).map_err(|_| not_kernel())?;
    Ok((header, lines.next().unwrap_or(&[])))
}

/// The allowed columns, the clearance, the values and the times to loss from `payload`,
/// sized for `lattice`.
fn payload_of(
    path: &Path,
    payload: &[u8],
    lattice: &Lattice,
) -> Result<(Vec<bool>, [Vec<f32>; 3])> {
    let (columns, nodes) = (lattice.columns(), lattice.nodes());
    if payload.len() != columns + 12 * nodes {
        return Err(refused(
            path,
            "is truncated or corrupt (payload of the wrong length)",
        ));
    }
    let allowed = payload[..columns].iter().map(|&b| b != 0).collect();
    let floats = |from: usize| -> Vec<f32> {
        payload[from..from + 4 * nodes]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    };
    Ok((allowed, [0, 1, 2].map(|i| floats(columns + 4 * i * nodes))))
}

/// Why a kernel computed with `have` does not answer a request for `want`, if it does not.
fn settings_mismatch(
    have: &SurveillanceSettings,
    want: &SurveillanceSettings,
    lss: f64,
) -> Option<String> {
    let (a, b) = (have.cell_for(lss), want.cell_for(lss));
    if !same(a, b) || have.angles != want.angles {
        return Some(format!(
            "was computed at cell {a} with {} angles, not cell {b} with {} angles",
            have.angles, want.angles
        ));
    }
    if !same(have.hug, want.hug) {
        return Some(format!(
            "was computed with hug {} cells, not {} (the robust freedom's radius)",
            have.hug, want.hug
        ));
    }
    let opt = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => same(x, y),
        (x, y) => x.is_none() && y.is_none(),
    };
    let numbers = [
        (have.cfl, want.cfl),
        (have.max_angle_cells, want.max_angle_cells),
        (have.cap, want.cap),
        (have.tolerance, want.tolerance),
        (have.horizon, want.horizon),
    ];
    let same_rest = (have.headings, have.rates, have.hold)
        == (want.headings, want.rates, want.hold)
        && numbers.iter().all(|&(x, y)| same(x, y))
        && opt(have.time_step, want.time_step);
    (!same_rest).then(|| "was computed with other kernel settings".to_string())
}
