//! The kernel's L* under refinement with read-outs that do not snap to the ray's samples
//! (issue 16, item 1; docs/game.md "An extrapolated limit: not found"), at Vt/Vo = 0.5,
//! θ₀ = 0°, Δ = 90° (exact bracket [1.32590, 1.32606]):
//!
//! `cargo run --release --example lstar_refine -- NODES A B WINDOW [CFL [VT T0 T1]]`
//!
//! VT the speed ratio Vt/Vo (Vo = Lss = 1; default 0.5), T0 and T1 θ₀ and θ₁ in degrees
//! (default 0 and 90).
//!
//! NODES a comma-separated list of grid sizes; φ nodes A·(N − 1) (rounded up to a multiple
//! of 8, at least the game's 96 for Δ = 90°; A = 0: the game's 128) and headings B·(N − 1) (B = 0: 32), so that both refine with
//! the cell; the window's half width WINDOW × the fixed-sense reach (the game's is 1.3); the
//! time step CFL cells (default 4) capped at 0.49 turn, as `vigil game` does for Δ ≤ 120°.
//! Per grid: the kernel's own read-out (`Kernel::escape_distance`), the crossing of V = h/8
//! along the ray (found by bisection on the interpolated value, so it moves continuously
//! with the grid), and the root of the secant through the crossings of two fixed lengths
//! δ and 2δ (δ = 5 %, 10 %, 15 % of the half width: the same levels on every grid); then
//! Richardson's fit L = L₀ + C·hᵖ over each three consecutive grids.

use std::f64::consts::PI;
use std::time::Instant;

use vigil::bounds::Kinematics;
use vigil::game::{
    fixed_sense_with, kernel, EscapeRequirement, FixedSenseSettings, FreeSpace, GridWindow, Kernel,
    KernelProblem, KernelSettings,
};
use vigil::plane::Vec2;

/// The last upward crossing of `level` by V along the ray x = 0, y = −d (d ≤ `extent`),
/// bisected between the samples (step h/8) that bracket it.
fn crossing(kern: &Kernel, phi: f64, level: f64, extent: f64) -> Option<f64> {
    let at = |d: f64| kern.value(Vec2::new(0.0, -d), phi);
    let step = kern.resolution().cell / 8.0;
    let n = (extent / step).floor() as usize;
    let s: Vec<(f64, f64)> = (0..=n)
        .map(|i| i as f64 * step)
        .map(|d| (d, at(d)))
        .collect();
    let i = s.iter().rposition(|p| p.1 <= level)?;
    let (mut a, mut b) = (s[i].0, s.get(i + 1)?.0);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if at(m) <= level {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

/// The kink from the node values on the ray (nodes at d = j·h): the root of the line through
/// the first two nodes beyond the last node with V ≤ h/8 or, with `two_sided`, where that
/// line meets the one through the last two nodes up to it.
fn kink(kern: &Kernel, phi: f64, extent: f64, two_sided: bool) -> f64 {
    let h = kern.resolution().cell;
    let v: Vec<f64> = (0..)
        .map(|j| j as f64 * h)
        .take_while(|&d| d <= extent + 1e-9 * h)
        .map(|d| kern.value(Vec2::new(0.0, -d), phi))
        .collect();
    let Some(j) = v.iter().rposition(|&x| x <= h / 8.0) else {
        return f64::NAN;
    };
    if j + 2 >= v.len() || j == 0 {
        return f64::NAN;
    }
    let s = (v[j + 2] - v[j + 1]) / h;
    if !two_sided {
        return (j + 1) as f64 * h - v[j + 1] / s;
    }
    let r = (v[j] - v[j - 1]) / h;
    // v[j] + r (d − jh) = v[j+1] + s (d − (j+1)h)
    j as f64 * h + (v[j + 1] - s * h - v[j]) / (r - s)
}

/// Richardson's L₀ and p from three grids (h₁ > h₂ > h₃): p by bisection on the ratio of
/// successive differences, `None` when the sequence is not monotone with one order.
fn richardson(h: [f64; 3], l: [f64; 3]) -> Option<(f64, f64)> {
    let f = |p: f64| {
        (l[0] - l[1]) / (h[0].powf(p) - h[1].powf(p))
            - (l[1] - l[2]) / (h[1].powf(p) - h[2].powf(p))
    };
    let (mut a, mut b) = (0.05, 6.0);
    if f(a) * f(b) > 0.0 {
        return None;
    }
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if f(a) * f(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    let p = 0.5 * (a + b);
    let c = (l[1] - l[2]) / (h[1].powf(p) - h[2].powf(p));
    Some((p, l[2] - c * h[2].powf(p)))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).map_or(default.to_string(), Clone::clone);
    let nodes = arg(0, "13,17,21,25")
        .split(',')
        .map(str::parse)
        .collect::<Result<Vec<usize>, _>>()?;
    let (a, b): (f64, f64) = (arg(1, "4").parse()?, arg(2, "1").parse()?);
    let (window, cfl): (f64, f64) = (arg(3, "2").parse()?, arg(4, "4").parse()?);
    let vt: f64 = arg(5, "0.5").parse()?;
    let (t0, t1): (f64, f64) = (arg(6, "0").parse()?, arg(7, "90").parse()?);
    let k = Kinematics::new(vt, 1.0, 1.0)?;
    let (t0, delta) = (
        t0.to_radians(),
        vigil::plane::ccw_delta(t0.to_radians(), t1.to_radians()),
    );
    // As `vigil game`: at least 24 φ cells across the rotation.
    let min_angles = ((24.0 * 2.0 * PI / delta / 8.0).ceil() as usize * 8).max(96);
    let fixed = fixed_sense_with(&k, t0, delta, &FixedSenseSettings::default())?;
    let reach = fixed.reach();
    let half = window * reach;
    println!("fixed sense {:.6}, half width {half:.5}", fixed.distance);
    let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
    for &n in &nodes {
        let start = Instant::now();
        let scaled = |f: f64, base: usize| {
            if f > 0.0 {
                ((f * (n - 1) as f64 / 8.0).ceil() as usize * 8).max(8)
            } else {
                base
            }
        };
        let angles = scaled(a, 128).max(min_angles);
        let headings = if b > 0.0 {
            ((b * (n - 1) as f64).round() as usize).max(4)
        } else {
            32
        };
        let settings = KernelSettings {
            nodes: n,
            angles,
            headings,
            cfl,
            max_angle_cells: 0.49 * angles as f64,
            ..KernelSettings::default()
        };
        let problem = KernelProblem {
            kinematics: k,
            arena: &FreeSpace,
            requirement: Some(EscapeRequirement::at_angle(Vec2::zeros(), t0 + delta)?),
            window: GridWindow {
                center: [0.0, 0.0],
                half_width: half,
            },
        };
        let kern = kernel(&problem, &settings)?;
        let h = kern.resolution().cell;
        let mut reads = vec![
            kern.escape_distance(Vec2::new(0.0, 1.0), t0)
                .unwrap_or(f64::NAN),
            crossing(&kern, t0, h / 8.0, half).unwrap_or(f64::NAN),
        ];
        reads.push(kink(&kern, t0, half, false));
        reads.push(kink(&kern, t0, half, true));
        for frac in [0.05, 0.1, 0.15] {
            let lo = crossing(&kern, t0, frac * half, half);
            let hi = crossing(&kern, t0, 2.0 * frac * half, half);
            reads.push(lo.zip(hi).map_or(f64::NAN, |(lo, hi)| 2.0 * lo - hi));
        }
        let r = kern.resolution();
        let shown: Vec<String> = reads.iter().map(|v| format!("{v:.6}")).collect();
        println!(
            "N {n:3}  h {h:.5}  φ {angles:4}  headings {headings:3}  Δt {:.4}  sweeps {:3}  \
             kernel / V=h/8 / node / node 2 / secant 5 10 15 %: {}  ({:.1} s)",
            r.time_step,
            r.sweeps,
            shown.join(" "),
            start.elapsed().as_secs_f64()
        );
        rows.push((h, reads));
    }
    for (j, name) in [
        "kernel", "V=h/8", "node", "node 2", "sec 5%", "sec 10%", "sec 15%",
    ]
    .iter()
    .enumerate()
    {
        let fits: Vec<String> = rows
            .windows(3)
            .map(|w| {
                let hs = [w[0].0, w[1].0, w[2].0];
                match richardson(hs, [w[0].1[j], w[1].1[j], w[2].1[j]]) {
                    Some((p, l0)) => format!("p {p:.2} L₀ {l0:.5}"),
                    None => "no fit".to_string(),
                }
            })
            .collect();
        println!("{name:8} {}", fits.join(" | "));
    }
    Ok(())
}
