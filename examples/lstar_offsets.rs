//! The kernel's L* averaged over sub-cell offsets of the grid against the escape point
//! (issue 16, item 1; docs/game.md "An extrapolated limit"):
//!
//! `cargo run --release --example lstar_offsets -- NODES K SIGNED [VT T0 T1 [ANGLES HEADINGS WINDOW DIR CFL]]`
//!
//! NODES a comma-separated list of grid sizes; the window (half width WINDOW × the
//! fixed-sense reach, default 1.3) is shifted by k/K of a cell, k = 0..K−1, along DIR (`y`,
//! the approach ray; `x`, across it; `xy`, both; `lat`, the rank-1 lattice (k/K, 3k/K mod
//! 1)), so that E falls at K sub-cell positions; L* (the kernel's own read-out, signed when
//! SIGNED is 1) is printed per offset with the mean. ANGLES φ nodes (default 96) and
//! HEADINGS (default 32): a count, `xF` for F·(N − 1) (φ rounded up to a multiple of 8), or
//! `mF` for F·(m + P) (rounded to a multiple of 4, with PHASE); the time step CFL cells
//! (default 4) capped at 0.49 turn as `vigil game` does for Δ ≤ 120°. Vo = Lss = 1.
//!
//! With the environment variable `PHASE=P` the grids are locked to the answer's phase: NODES
//! are cell counts m, h = D/(m + P) (D the fixed-sense distance) and the window the fewest
//! whole cells covering WINDOW × reach (E on a node). The test
//! `game::limit_tests::locked_grids_extrapolate_into_the_restricted_games_bracket` is
//! `PHASE=0.5 … 6,8,10,12 1 1 0.5 0 90 m16 32 1.3 y 1`.
use std::time::Instant;

use vigil::bounds::Kinematics;
use vigil::game::{
    fixed_sense_with, kernel, EscapeRequirement, FixedSenseSettings, FreeSpace, GridWindow,
    KernelProblem, KernelSettings,
};
use vigil::plane::Vec2;

/// A count: `C` as it is, or `xF` for F·(N − 1) rounded up to a multiple of `multiple`.
fn per_cell(
    arg: &str,
    n: usize,
    cells: f64,
    multiple: usize,
) -> Result<usize, std::num::ParseFloatError> {
    if let Some(f) = arg.strip_prefix('m') {
        let want = f.parse::<f64>()? * cells / multiple as f64;
        return Ok((want.round() as usize).max(1) * multiple);
    }
    match arg.strip_prefix('x') {
        Some(f) => {
            let want = f.parse::<f64>()? * (n - 1) as f64 / multiple as f64;
            Ok((want.ceil() as usize).max(1) * multiple)
        }
        None => Ok(arg.parse::<f64>()? as usize),
    }
}

/// The lattice's generator for DIR `lat`.
const LATTICE: usize = 3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).map_or(default.to_string(), Clone::clone);
    let nodes = arg(0, "17,21,25,29")
        .split(',')
        .map(str::parse)
        .collect::<Result<Vec<usize>, _>>()?;
    let offsets: usize = arg(1, "4").parse()?;
    let signed = arg(2, "1") == "1";
    let vt: f64 = arg(3, "0.5").parse()?;
    let (t0, t1): (f64, f64) = (arg(4, "0").parse()?, arg(5, "90").parse()?);
    let (angles, headings) = (arg(6, "96"), arg(7, "32"));
    let window: f64 = arg(8, "1.3").parse()?;
    let dir = arg(9, "y");
    let cfl: f64 = arg(10, "4").parse()?;
    let k = Kinematics::new(vt, 1.0, 1.0)?;
    let (t0, delta) = (
        t0.to_radians(),
        vigil::plane::ccw_delta(t0.to_radians(), t1.to_radians()),
    );
    let fixed = fixed_sense_with(&k, t0, delta, &FixedSenseSettings::default())?;
    let reach = fixed.reach();
    let half = window * reach;
    println!("fixed sense {:.6}, half width {half:.5}", fixed.distance);
    let phase: Option<f64> = std::env::var("PHASE").ok().map(|p| p.parse()).transpose()?;
    for &m in &nodes {
        let start = Instant::now();
        // With PHASE = P, NODES are cell counts m: h = fixed sense / (m + P), the window
        // the fewest whole cells covering WINDOW × reach.
        let (n, h, half) = match phase {
            Some(p) => {
                let h = fixed.distance / (m as f64 + p);
                let cells = (half / h).ceil();
                (2 * cells as usize + 1, h, cells * h)
            }
            None => (m, 2.0 * half / (m - 1) as f64, half),
        };
        let cells = m as f64 + phase.unwrap_or(0.0);
        let angles = per_cell(&angles, n, cells, 4)?;
        let headings = per_cell(&headings, n, cells, 4)?;
        let settings = KernelSettings {
            nodes: n,
            angles,
            headings,
            cfl,
            max_angle_cells: 0.49 * angles as f64,
            signed,
            ..KernelSettings::default()
        };
        let mut reads = Vec::new();
        for j in 0..offsets {
            let f = j as f64 / offsets as f64 * h;
            let center = match dir.as_str() {
                "x" => [f, 0.0],
                "xy" => [f, f],
                // A rank-1 lattice over the cell: (k/K, frac(m·k/K)), m = `LATTICE`.
                "lat" => [f, (j * LATTICE % offsets) as f64 / offsets as f64 * h],
                _ => [0.0, f],
            };
            let problem = KernelProblem {
                kinematics: k,
                arena: &FreeSpace,
                requirement: Some(EscapeRequirement::at_angle(Vec2::zeros(), t0 + delta)?),
                window: GridWindow {
                    center,
                    half_width: half,
                },
            };
            let kern = kernel(&problem, &settings)?;
            reads.push(
                kern.escape_distance(Vec2::new(0.0, 1.0), t0)
                    .unwrap_or(f64::NAN),
            );
        }
        let mean = reads.iter().sum::<f64>() / reads.len() as f64;
        let shown: Vec<String> = reads.iter().map(|v| format!("{v:.5}")).collect();
        println!(
            "N {n:3} h {h:.5} φ {angles} headings {headings} mean {mean:.6} ({:+.3} % of fs) offsets {} ({:.1} s)",
            100.0 * (mean / fixed.distance - 1.0),
            shown.join(" "),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
