//! The free-space kernel's L* with the signed value and without, side by side (issue 15
//! item 6; docs/game.md "A signed value"):
//!
//! `cargo run --release --example signed_game -- VT T0 T1 [SIGNED [NODES [BASIN]]]`
//!
//! Vo = Lss = 1, θ₀ and θ₁ in degrees; SIGNED `1`, `0` or `both` (default both); NODES the
//! grid (default 101); BASIN `GameSettings::basin_cells` (default 1).
use std::time::Instant;

use vigil::bounds::Kinematics;
use vigil::game::{evaluate, GameSettings, KernelSettings};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).map_or(Ok(d), |s| s.parse::<f64>());
    let (vt, t0, t1) = (num(0, 0.5)?, num(1, 0.0)?, num(2, 90.0)?);
    let which = a.get(3).map_or("both", String::as_str);
    let nodes = num(4, 101.0)? as usize;
    let basin = num(5, 1.0)?;
    let env = |name: &str| std::env::var(name).ok().and_then(|s| s.parse::<f64>().ok());
    let k = Kinematics::new(vt, 1.0, 1.0)?;
    let modes: &[bool] = match which {
        "1" => &[true],
        "0" => &[false],
        _ => &[false, true],
    };
    for &signed in modes {
        let settings = GameSettings {
            kernel: KernelSettings {
                nodes,
                cfl: env("CFL").unwrap_or(KernelSettings::default().cfl),
                rates: env("RATES").map_or(1, |r| r as usize),
                hold: env("HOLD").is_some_and(|h| h > 0.0),
                headings: env("HEADINGS")
                    .map_or(KernelSettings::default().headings, |h| h as usize),
                ..KernelSettings::default()
            },
            basin_cells: basin,
            window_factor: env("WINDOW").unwrap_or(if signed {
                GameSettings::default().window_factor
            } else {
                1.3
            }),
            signed,
            ..GameSettings::default()
        };
        let t = Instant::now();
        let r = evaluate(&k, t0.to_radians(), t1.to_radians(), &settings)?;
        let l = r.kernel.distance.unwrap_or(f64::NAN);
        let res = r.kernel.resolution.as_ref();
        let fs = r.fixed_sense.distance;
        println!(
            "vt {vt} t0 {t0} t1 {t1} signed {signed} nodes {nodes} phi {} L* {l:.5} fs {fs:.5} rel {:+.3}% straight {:.5} anta {:.5} cell {:.5} (L-str)/h {:+.2} sweeps {} updates {} {:.1}s",
            res.map_or(0, |r| r.angles),
            100.0 * (l / fs - 1.0),
            r.straight.distance,
            r.antagonistic.lower,
            res.map_or(0.0, |r| r.cell),
            (l - r.straight.distance) / res.map_or(1.0, |r| r.cell),
            res.map_or(0, |r| r.sweeps),
            res.map_or(0, |r| r.column_updates),
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
