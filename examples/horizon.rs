//! The surveillance kernel of one square box in the open plane against the game's horizon
//! H, as in docs/synthesis.md (*The horizon and the far ring*):
//! `cargo run --release --example horizon -- SIDE [H ...] [--cell H]` (default H: 10, 20,
//! 40; cell Lss/8). Vt = 1, Vo = 2, Lss = 1 (benches/small-box.toml's speeds), the box
//! [0, SIDE]². Per horizon: sweeps, whether the iteration converged, the kept and keepable
//! fractions, the keepable columns split by their distance d to the box (near: d < 2, far:
//! d ≥ 2, the "far ring"), the best margin and the seconds.

use std::time::Instant;

use vigil::game::{surveillance, SurveillanceSettings};
use vigil::problem::Problem;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut cell = None;
    if let Some(i) = args.iter().position(|a| a == "--cell") {
        cell = Some(args.get(i + 1).ok_or("--cell needs a value")?.parse()?);
        args.drain(i..i + 2);
    }
    let side: f64 = args.first().ok_or("give the box's side")?.parse()?;
    let mut horizons = args[1..]
        .iter()
        .map(|a| a.parse::<f64>())
        .collect::<Result<Vec<f64>, _>>()?;
    if horizons.is_empty() {
        horizons = vec![10.0, 20.0, 40.0];
    }
    let toml = format!(
        "name = \"box\"\nvt = 1.0\nvo = 2.0\nlss = 1.0\n[[obstacles]]\n\
         vertices = [[0.0, 0.0], [{side}, 0.0], [{side}, {side}], [0.0, {side}]]\n"
    );
    let problem = Problem::from_toml(&toml, "box.toml")?;
    println!("side {side}, cell {cell:?}");
    println!(
        "H  sweeps  converged  kept  keepable  near_cols  far_cols  far_min_d  start_V  seconds"
    );
    for h in horizons {
        let settings = SurveillanceSettings {
            cell,
            horizon: h,
            ..SurveillanceSettings::default()
        };
        let begin = Instant::now();
        let k = surveillance(&problem.environment, problem.kinematics, &settings, None)?;
        let seconds = begin.elapsed().as_secs_f64();
        let r = k.resolution();
        let (mut near, mut far, mut far_min) = (0, 0, f64::INFINITY);
        for (c, f) in k.kept_angles().iter().enumerate() {
            if !(f.is_finite() && *f > 0.0) {
                continue;
            }
            let x = r.origin[0] + (c % r.nx) as f64 * r.cell;
            let y = r.origin[1] + (c / r.nx) as f64 * r.cell;
            let (dx, dy) = ((-x).max(x - side).max(0.0), (-y).max(y - side).max(0.0));
            let d = dx.hypot(dy);
            if d < 2.0 {
                near += 1;
            } else {
                far += 1;
                far_min = far_min.min(d);
            }
        }
        let best = k.start().map_or(0.0, |s| s.margin);
        println!(
            "{h}  {}  {}  {:.4}  {:.4}  {near}  {far}  {far_min:.3}  {best:.4}  {seconds:.1}",
            r.sweeps,
            r.converged,
            k.kept_fraction(),
            k.keepable_fraction()
        );
    }
    Ok(())
}
