//! The L* bracket's relative width (upper − lower)/upper over Vt/Vo × θ₀ × Δ, as in
//! docs/game.md: `cargo run --release --example widths [--reactions N] [RATIO ...]`
//! (default: 0.25, 0.5, 0.75, 0.9). Δ is the positive-sense rotation θ₁ − θ₀;
//! Δ ∈ (0°, 180°] over every θ₀ covers every requirement (the mirror x ↦ −x maps (θ₀, Δ)
//! to (180° − θ₀, 360° − Δ)). The bracket is `vigil table`'s (`BracketSettings::default`:
//! the reactive bound may react a second time where one reaction leaves a width above
//! 1e-3); `--reactions N` sets `ReactiveSettings::reactions` (default 1), `--prefixes N`
//! `ReactiveSettings::prefixes` (default 32), `--fine-stages N`
//! `ReactiveSettings::fine_stages` (default 128; 0: the fifth round's candidates). `--cell θ₀:Δ`
//! (degrees, repeatable) prints only those cells: lower and upper end, width and time.

use std::time::Instant;

use vigil::bounds::Kinematics;
use vigil::game::{BracketSettings, BracketTable, ReactiveSettings};

const THETA0_DEG: [f64; 8] = [-135.0, -90.0, -45.0, 0.0, 45.0, 90.0, 135.0, 180.0];
const DELTA_DEG: [f64; 6] = [30.0, 60.0, 90.0, 120.0, 150.0, 180.0];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut reactions = ReactiveSettings::default().reactions;
    if let Some(i) = args.iter().position(|a| a == "--reactions") {
        reactions = args
            .get(i + 1)
            .ok_or("--reactions needs a value")?
            .parse()?;
        args.drain(i..i + 2);
    }
    let mut prefixes = ReactiveSettings::default().prefixes;
    if let Some(i) = args.iter().position(|a| a == "--prefixes") {
        prefixes = args.get(i + 1).ok_or("--prefixes needs a value")?.parse()?;
        args.drain(i..i + 2);
    }
    let mut fine_stages = ReactiveSettings::default().fine_stages;
    if let Some(i) = args.iter().position(|a| a == "--fine-stages") {
        fine_stages = args
            .get(i + 1)
            .ok_or("--fine-stages needs a value")?
            .parse()?;
        args.drain(i..i + 2);
    }
    let mut cells: Vec<(f64, f64)> = Vec::new();
    while let Some(i) = args.iter().position(|a| a == "--cell") {
        let cell = args.get(i + 1).ok_or("--cell needs θ₀:Δ")?;
        let (t0, d) = cell.split_once(':').ok_or("--cell needs θ₀:Δ")?;
        cells.push((t0.parse()?, d.parse()?));
        args.drain(i..i + 2);
    }
    let mut ratios = args
        .iter()
        .map(|a| a.parse::<f64>())
        .collect::<Result<Vec<f64>, _>>()?;
    if ratios.is_empty() {
        ratios = vec![0.25, 0.5, 0.75, 0.9];
    }
    for ratio in ratios {
        let start = Instant::now();
        let k = Kinematics::from_ratio(ratio, 1.0, 1.0)?;
        let settings = BracketSettings {
            reactive: ReactiveSettings {
                reactions,
                prefixes,
                fine_stages,
                ..ReactiveSettings::default()
            },
            ..BracketSettings::default()
        };
        let table = BracketTable::new(&k, &settings)?;
        if !cells.is_empty() {
            for &(t0, d) in &cells {
                let at = Instant::now();
                let b = table.bracket(t0.to_radians(), (t0 + d).to_radians())?;
                let width = (b.upper.distance - b.lower) / b.upper.distance;
                println!(
                    "Vt/Vo = {ratio}, θ₀ = {t0}°, Δ = {d}°: lower {:.6}, upper {:.6}, width {width:.3e}, {:.1} s",
                    b.lower,
                    b.upper.distance,
                    at.elapsed().as_secs_f64()
                );
            }
            continue;
        }
        let head: Vec<String> = DELTA_DEG.iter().map(|d| format!("Δ = {d}°")).collect();
        println!("\nVt/Vo = {ratio}\n\n| θ₀ | {} |", head.join(" | "));
        println!("|---|{}", "---|".repeat(DELTA_DEG.len()));
        let mut worst = (0.0f64, 0.0f64);
        for t0 in THETA0_DEG {
            let mut cells = Vec::new();
            for d in DELTA_DEG {
                let b = table.bracket(t0.to_radians(), (t0 + d).to_radians())?;
                let width = (b.upper.distance - b.lower) / b.upper.distance;
                let w = if d <= 120.0 {
                    &mut worst.0
                } else {
                    &mut worst.1
                };
                *w = w.max(width);
                cells.push(format!("{width:.1e}"));
            }
            println!("| {t0}° | {} |", cells.join(" | "));
        }
        println!(
            "\nlargest width: {:.2e} for Δ ≤ 120°, {:.2e} beyond; {:.1} s",
            worst.0,
            worst.1,
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
