//! The output of `vigil synthesize` ([`Synthesis`]): the surveillance kernel of a problem
//! file, its resolution, its best start and the file's `[initial]` assessed.

use std::io::{self, Write};

use serde::Serialize;

use super::{human, no_csv, shown, write_json, write_key_values, Report};
use crate::game::{KernelStart, Surveillance, SurveillanceResolution};
use crate::problem::Problem;

/// The output of `vigil synthesize`.
#[derive(Clone, Copy)]
pub struct Synthesis<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The kernel.
    pub kernel: &'a Surveillance,
    /// Wall-clock time of the computation (the one field that differs between runs).
    pub seconds: f64,
    /// The kernel file written, if any.
    pub out: Option<&'a str>,
    /// Lost starts to list ([`Surveillance::lost_starts`]; JSON `lost_starts` when not
    /// empty).
    pub lost_starts: &'a [KernelStart],
}

/// The document of `vigil synthesize`.
#[derive(Serialize)]
struct SynthesisJson<'a> {
    problem: &'a str,
    file: &'a str,
    vt: f64,
    vo: f64,
    lss: f64,
    kept_fraction: f64,
    keepable_fraction: f64,
    resolution: &'a SurveillanceResolution,
    seconds: f64,
    start: Option<KernelStart>,
    #[serde(skip_serializing_if = "Option::is_none")]
    initial: Option<InitialJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    kernel_file: Option<&'a str>,
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    lost_starts: &'a [KernelStart],
}

/// The file's `[initial]` rod configuration, assessed.
#[derive(Serialize)]
struct InitialJson {
    #[serde(flatten)]
    state: KernelStart,
    kept: bool,
}

impl Synthesis<'_> {
    /// The file's `[initial]` with a rod angle, with its margin and whether it is kept.
    fn initial(&self) -> Option<InitialJson> {
        let init = self.problem.initial?;
        let config = crate::geometry::RodConfig::new(init.target, init.rod_angle?);
        Some(InitialJson {
            state: KernelStart {
                config,
                margin: self.kernel.value(config),
                time_to_loss: self.kernel.time_to_loss(config),
            },
            kept: self.kernel.keeps(config),
        })
    }
}

/// A state as text: `(x, y), φ = A°, margin M`.
fn state_text(s: &KernelStart) -> String {
    format!(
        "({}, {}), φ = {}°, margin {}, time to loss {}",
        human(s.config.target.x),
        human(s.config.target.y),
        human(s.config.phi.to_degrees()),
        human(s.margin),
        human(s.time_to_loss)
    )
}

impl Report for Synthesis<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let (p, k) = (self.problem, self.kernel);
        let r = k.resolution();
        writeln!(
            out,
            "{} ({}): Vt = {}, Vo = {}, Lss = {}: surveillance kernel",
            p.name,
            p.file,
            shown(p.kinematics.vt()),
            shown(p.kinematics.vo()),
            shown(p.kinematics.lss())
        )?;
        writeln!(
            out,
            "grid {} × {} × {} (cell {}, φ cell {}°, Δt {}), {} headings + standing, {} observer rules, {} sweeps{}",
            r.nx,
            r.ny,
            r.angles,
            human(r.cell),
            human(r.angle_cell_deg),
            human(r.time_step),
            r.headings,
            r.rules,
            r.sweeps,
            if r.converged { "" } else { " (NOT converged)" }
        )?;
        let mut rows = vec![
            ("kept fraction", human(k.kept_fraction())),
            ("keepable fraction", human(k.keepable_fraction())),
            ("threshold τ", human(r.threshold)),
            ("cap", human(r.cap)),
            (
                "start",
                k.start()
                    .map_or("none (nothing is kept)".into(), |s| state_text(&s)),
            ),
        ];
        if let Some(i) = self.initial() {
            let verdict = if i.kept { "kept" } else { "lost" };
            rows.push(("initial", format!("{}: {verdict}", state_text(&i.state))));
        }
        rows.push(("seconds", format!("{:.2}", self.seconds)));
        if let Some(f) = self.out {
            rows.push(("kernel file", f.to_string()));
        }
        for l in self.lost_starts {
            rows.push(("lost start", state_text(l)));
        }
        write_key_values(out, &rows)
    }

    fn csv(&self, _out: &mut dyn Write) -> io::Result<()> {
        Err(no_csv("synthesize"))
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let (p, k) = (self.problem, self.kernel);
        let doc = SynthesisJson {
            problem: &p.name,
            file: &p.file,
            vt: p.kinematics.vt(),
            vo: p.kinematics.vo(),
            lss: p.kinematics.lss(),
            kept_fraction: k.kept_fraction(),
            keepable_fraction: k.keepable_fraction(),
            resolution: k.resolution(),
            seconds: self.seconds,
            start: k.start(),
            initial: self.initial(),
            kernel_file: self.out,
            lost_starts: self.lost_starts,
        };
        write_json(out, &doc)
    }
}
