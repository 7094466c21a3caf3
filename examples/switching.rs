//! The sense-switching observer's upper bound beside the fixed-sense one and the lower end
//! (docs/game.md, "An observer that may switch sense"):
//! `cargo run --release --example switching -- RATIO θ₀:Δ ... [--normals M] [--steps N]
//! [--sweeps S] [--lower]` (degrees; `--lower` also runs the table's lower bound).

use std::time::Instant;

use vigil::bounds::Kinematics;
use vigil::game::{BracketSettings, BracketTable, SwitchingSettings};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut s = SwitchingSettings::default();
    let mut take = |name: &str| -> Option<String> {
        let i = args.iter().position(|a| a == name)?;
        let v = args.get(i + 1).cloned();
        args.drain(i..(i + 2).min(args.len()));
        v
    };
    if let Some(v) = take("--normals") {
        s.normals = v.parse()?;
    }
    if let Some(v) = take("--steps") {
        s.steps = v.parse()?;
    }
    if let Some(v) = take("--sweeps") {
        s.sweeps = v.parse()?;
    }
    let lower = args.iter().any(|a| a == "--lower");
    args.retain(|a| a != "--lower");
    let ratio: f64 = args.first().ok_or("RATIO θ₀:Δ ...")?.parse()?;
    let k = Kinematics::from_ratio(ratio, 1.0, 1.0)?;
    let table = BracketTable::new(&k, &BracketSettings::default())?;
    for cell in &args[1..] {
        let (t0, d) = cell.split_once(':').ok_or("θ₀:Δ")?;
        let (t0, d): (f64, f64) = (t0.parse()?, d.parse()?);
        let (a, b) = (t0.to_radians(), (t0 + d).to_radians());
        let at = Instant::now();
        let upper = table.upper(a, b)?.distance;
        let sw = table.switching(a, d.to_radians(), &s)?;
        let took = at.elapsed().as_secs_f64();
        let low = if lower {
            format!(", lower {:.6}", table.bracket(a, b)?.lower)
        } else {
            String::new()
        };
        println!(
            "Vt/Vo = {ratio}, θ₀ = {t0}°, Δ = {d}°: fixed sense {upper:.6}, committed {:.6}, switching {:.6} ({:+.2e}, {} sweeps, {took:.2} s){low}",
            sw.committed,
            sw.distance,
            (sw.distance - upper) / upper,
            sw.sweeps
        );
    }
    Ok(())
}
