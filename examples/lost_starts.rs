//! The plain kernel's (`hug` = 0) lost starts with V = 0, read again in plain kernels at
//! stronger lattice observers and finer lattices (docs/simulate.md, *The open room's held
//! lost starts*):
//! `cargo run --release --example lost_starts -- FILE [--lost N [--every]] [--start X,Y,DEG ...]
//! [VARIANT ...]`.
//!
//! The starts are the `--start`s given, else those of `benches/lost.sh`: of the default
//! plain kernel's `N` lost starts (`Surveillance::lost_starts`, default 20) the ones with
//! V = 0 to 3 decimals (all `N` with `--every`). A variant is
//! `NAME` or `NAME:KEY=VALUE,KEY=VALUE` with keys `rates`, `cfl`, `dt` (the kernel's time
//! step), `cell`, `angles`, `horizon` and `hug` (the rest the defaults, `hug` = 0), and
//! `out=PATH` to write the kernel file (for `--duel`). Per variant:
//! the resolution (cell, angles, Δt, sweeps), seconds, kept fraction, how many starts it
//! keeps (V > τ) and has V > 0, and per start its V, time to loss T and whether it is kept;
//! with the default lattice also the largest |ΔV| over the lattice's nodes against the
//! default kernel (0 exactly: the setting does not enter the sweep).
//!
//! With `--plan` instead, the lattice game's play from each start on the default plain
//! kernel, step by step (Δt): the target takes the action (16 headings at Vt, or standing,
//! not through a wall) that minimises the observer's best time to loss after the step, the
//! observer the landing (33 rod angles between its full rates' landings, the rod free
//! there) that maximises it; until the rod is blocked or 24 steps.
//!
//! With `--duel POLICY_KERNEL,ADVERSARY_KERNEL,L[,DURATION]` instead, both policies (the
//! kernel policy climbing the first kernel file) against the kernel adversary descending
//! the second, scoring its candidates at a look-ahead of L kernel steps (the CLI's: 0.25;
//! the seed policy with the CLI's default `--trigger obstacle`),
//! for DURATION (default 20) at dt = 1 ms, from each start: outcome and time.

use std::time::Instant;

use vigil::game::{surveillance, Arena, Rule, Surveillance, SurveillanceSettings};
use vigil::geometry::RodConfig;
use vigil::plane::Sense;
use vigil::plane::Vec2;
use vigil::problem::Problem;

/// The command line: the problem file, the variants, and the flags (module docs).
struct Options {
    /// The problem file.
    file: String,
    /// The variants, in order.
    variants: Vec<String>,
    /// `--lost N`.
    lost: usize,
    /// `--start X,Y,DEG`, in order.
    starts: Vec<RodConfig>,
    /// `--duel …`.
    duel: Option<String>,
    /// `--every`.
    every: bool,
    /// `--plan`.
    plan: bool,
}

/// Reads the command line into [`Options`].
fn options() -> Result<Options, Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut value = |flag: &str| -> Option<String> {
        let i = args.iter().position(|a| a == flag)?;
        let v = args.get(i + 1).cloned();
        args.drain(i..(i + 2).min(args.len()));
        v
    };
    let lost = value("--lost").map_or(Ok(20), |n| n.parse())?;
    let duel = value("--duel");
    let mut starts = Vec::new();
    while let Some(s) = value("--start") {
        let v: Vec<f64> = s.split(',').map(str::parse).collect::<Result<_, _>>()?;
        let [x, y, a] = v[..] else {
            return Err("--start needs X,Y,DEG".into());
        };
        starts.push(RodConfig::new(Vec2::new(x, y), a.to_radians()));
    }
    let mut switch = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .map(|i| args.remove(i))
            .is_some()
    };
    let (every, plan) = (switch("--every"), switch("--plan"));
    let file = args.first().ok_or("give a problem file")?.clone();
    Ok(Options {
        file,
        variants: args[1..].to_vec(),
        lost,
        starts,
        duel,
        every,
        plan,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = options()?;
    let problem = Problem::load(&o.file)?;
    let solve = |settings: &SurveillanceSettings| {
        surveillance(&problem.environment, problem.kinematics, settings, None)
    };
    let reference = solve(&parse("default")?)?;
    let starts: Vec<RodConfig> = if o.starts.is_empty() {
        reference
            .lost_starts(o.lost)
            .into_iter()
            .filter(|s| o.every || (s.margin * 1e3).round() == 0.0)
            .map(|s| s.config)
            .collect()
    } else {
        o.starts
    };
    println!("{}: {} starts", o.file, starts.len());
    for s in &starts {
        let (p, a) = (s.target, s.phi.to_degrees());
        println!("  ({}, {}) {a}°", p.x, p.y);
    }
    if let Some(d) = o.duel {
        return fight(&problem, &d, &starts);
    }
    if o.plan {
        for &s in &starts {
            play(&problem, &reference, s);
        }
        return Ok(());
    }
    println!("variant  cell  angles  dt  sweeps  seconds  kept  starts kept / V > 0 | V T kept per start | max|dV|");
    for v in &o.variants {
        let begin = Instant::now();
        let k = solve(&parse(v)?)?;
        let seconds = begin.elapsed().as_secs_f64();
        println!("{}", row(v, &k, seconds, &starts, &reference));
        let out = v.split([':', ',']).find_map(|kv| kv.strip_prefix("out="));
        if let Some(path) = out {
            k.save(std::path::Path::new(path), &problem.name)?;
        }
    }
    Ok(())
}

/// The output line of variant `v`'s kernel `k` (computed in `seconds`) at `starts`.
fn row(
    v: &str,
    k: &Surveillance,
    seconds: f64,
    starts: &[RodConfig],
    reference: &Surveillance,
) -> String {
    let r = k.resolution();
    let kept = starts.iter().filter(|&&c| k.keeps(c)).count();
    let positive = starts.iter().filter(|&&c| k.value(c) > 0.0).count();
    let mut line = format!(
        "{v}  {}  {}  {}  {}  {seconds:.1}  {:.4}  {kept} / {positive} of {} |",
        r.cell,
        r.angles,
        r.time_step,
        r.sweeps,
        k.kept_fraction(),
        starts.len()
    );
    for &c in starts {
        line += &format!(" {:.4} {:.3} {}", k.value(c), k.time_to_loss(c), k.keeps(c));
    }
    if same_lattice(reference, k) {
        line += &format!(" | {:.3e}", max_difference(reference, k));
    }
    line
}

/// Runs `--duel` (module docs) from `starts`.
fn fight(
    problem: &Problem,
    duel: &str,
    starts: &[RodConfig],
) -> Result<(), Box<dyn std::error::Error>> {
    use vigil::simulation::{
        simulate_against, Driver, Kernels, Outcome, SimulationSettings, TargetModel,
    };
    use vigil::strategy::{KernelPolicy, KernelPolicySettings};
    let parts: Vec<&str> = duel.split(',').collect();
    let (env, kin) = (&problem.environment, problem.kinematics);
    let load = |p: &str| Surveillance::load(std::path::Path::new(p), env, kin, None);
    let (mine, theirs) = (
        load(parts[0])?,
        load(parts.get(1).ok_or("--duel needs K,K,L")?)?,
    );
    let look_ahead: f64 = parts.get(2).ok_or("--duel needs K,K,L")?.parse()?;
    let duration = parts.get(3).map_or(Ok(20.0), |d| d.parse())?;
    let policy_kernel = KernelPolicy::new(env, &mine, KernelPolicySettings::default())?;
    let adversary_settings = KernelPolicySettings {
        look_ahead,
        ..KernelPolicySettings::default()
    };
    let adversary = KernelPolicy::new(env, &theirs, adversary_settings)?;
    let seed = problem.policy()?.with_obstacle_trigger()?;
    let settings = SimulationSettings {
        duration,
        ..SimulationSettings::default()
    };
    for &s in starts {
        let mut line = format!(
            "({}, {}) {:.2}°:",
            s.target.x,
            s.target.y,
            s.phi.to_degrees()
        );
        for (name, driver) in [("seed", Driver::Seed), ("kernel", Driver::Kernel)] {
            let kernels = Kernels {
                policy: Some(&policy_kernel),
                adversary: Some(&adversary),
            };
            let run = simulate_against(&seed, kernels, driver, &TargetModel::Kernel, s, &settings)?;
            match run.outcome {
                Outcome::Escaped { time, .. } => line += &format!(" {name} escaped at {time:.3}"),
                _ => line += &format!(" {name} maintained"),
            }
        }
        println!("{line}");
    }
    Ok(())
}

/// Prints the lattice game's play from `start` on `k` (see the module docs, `--plan`).
fn play(problem: &Problem, k: &Surveillance, start: RodConfig) {
    let (env, kin) = (&problem.environment, &problem.kinematics);
    let dt = k.time_step();
    let actions: Vec<Vec2> = (0..16)
        .map(|a| vigil::plane::unit(std::f64::consts::TAU * f64::from(a) / 16.0) * kin.vt())
        .chain(std::iter::once(Vec2::zeros()))
        .collect();
    let mut s = start;
    println!(
        "from ({}, {}) {:.2}°:",
        s.target.x,
        s.target.y,
        s.phi.to_degrees()
    );
    for step in 0..24 {
        let t = k.time_to_loss(s);
        print!(
            "  t {:.3}  ({:.3}, {:.3}) {:.2}°  T {t:.3}",
            f64::from(step) * dt,
            s.target.x,
            s.target.y,
            s.phi.to_degrees()
        );
        if !env.is_free(s.target, s.phi) {
            println!("  rod blocked");
            return;
        }
        let mut best: Option<(f64, Vec2, f64)> = None;
        for &v in &actions {
            let q = s.target + v * dt;
            if v.norm() > 0.0 && !env.target_can_move(s.target, q) {
                continue;
            }
            let answer = observer(problem, k, s, v, dt);
            if best.is_none_or(|b| answer.0 < b.0) {
                best = Some((answer.0, v, answer.1));
            }
        }
        let Some((after, v, phi)) = best else {
            println!("  no move");
            return;
        };
        let heading = if v.norm() > 0.0 {
            format!("{:.1}°", v.y.atan2(v.x).to_degrees())
        } else {
            "stand".into()
        };
        println!(
            "  -> {heading}, observer to {:.2}°, T after {after:.3}",
            phi.to_degrees()
        );
        s = RodConfig::new(s.target + v * dt, phi);
    }
}

/// The lattice observer's best answer to the target's `v` from `s` for a step `dt`: the
/// largest time to loss on `k` after the step over 33 rod angles between the full rates'
/// landings with the rod free there, and that angle (T = 0 at the rod's own angle when
/// none is free).
fn observer(problem: &Problem, k: &Surveillance, s: RodConfig, v: Vec2, dt: f64) -> (f64, f64) {
    let (env, kin) = (&problem.environment, &problem.kinematics);
    let q = s.target + v * dt;
    let (lo, hi) = [Sense::Negative, Sense::Positive]
        .map(|sense| {
            Rule::Turn {
                sense,
                fraction: 1.0,
            }
            .turn(kin, v, s.phi, dt)
            .0
        })
        .into();
    (0..=32)
        .map(|i| lo + (hi - lo) * f64::from(i) / 32.0)
        .filter(|&phi| env.is_free(q, phi))
        .map(|phi| (k.time_to_loss(RodConfig::new(q, phi)), phi))
        .fold((0.0, s.phi), |a, b| if b.0 > a.0 { b } else { a })
}

/// The plain kernel's settings of variant `v` (`NAME[:KEY=VALUE,...]`).
fn parse(v: &str) -> Result<SurveillanceSettings, Box<dyn std::error::Error>> {
    let mut s = SurveillanceSettings {
        hug: 0.0,
        ..SurveillanceSettings::default()
    };
    let Some((_, keys)) = v.split_once(':') else {
        return Ok(s);
    };
    for kv in keys.split(',') {
        let (key, value) = kv.split_once('=').ok_or("a setting is KEY=VALUE")?;
        match key {
            "rates" => s.rates = value.parse()?,
            "cfl" => s.cfl = value.parse()?,
            "dt" => s.time_step = Some(value.parse()?),
            "cell" => s.cell = Some(value.parse()?),
            "angles" => s.angles = value.parse()?,
            "horizon" => s.horizon = value.parse()?,
            "hug" => s.hug = value.parse()?,
            "out" => {}
            _ => return Err(format!("unknown setting `{key}`").into()),
        }
    }
    Ok(s)
}

/// Both kernels have the same lattice nodes.
fn same_lattice(a: &Surveillance, b: &Surveillance) -> bool {
    let (ra, rb) = (a.resolution(), b.resolution());
    (ra.nx, ra.ny, ra.angles, ra.cell, ra.origin) == (rb.nx, rb.ny, rb.angles, rb.cell, rb.origin)
}

/// The largest |V_a − V_b| over the lattice's nodes (φ slices at every node angle).
fn max_difference(a: &Surveillance, b: &Surveillance) -> f64 {
    let n = a.resolution().angles;
    (0..n)
        .map(|j| {
            let phi = a.slice_angle(std::f64::consts::TAU * j as f64 / n as f64);
            a.slice(phi)
                .iter()
                .zip(b.slice(phi))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}
