//! Benchmarks of the escape-distance engine (`cargo bench --bench engine`; add
//! `--features faer-backend` to time Clarabel's faer back end beside QDLDL in the same run).
//!
//! * closed-form evaluations per second on one core (paper bound and exact minimum);
//! * SOCP bracket (lower + upper programme) solve time for N = 64 … 16384, with the fitted
//!   growth exponent of time against N;
//! * a 10,000-row table at N = 256 on all cores;
//! * the default table (96 rows) with the L* columns on all cores, and the
//!   `lstar_upper_distance` column alone in rows per second (one `BracketTable` per speed
//!   ratio, reused across rows).
//!
//! * one obstacle row at N = 256 (windows from geometry, both chains, the dense re-check)
//!   beside the free-space SOCP row, on one core (target < 10 ms).
//!
//! Set `VIGIL_BENCH_QUICK=1` for a short smoke run.

mod common;
use common::{quick, time_per_call};

use std::hint::black_box;
use std::time::{Duration, Instant};

use vigil::bounds::{Goal, Kinematics};
use vigil::game::{BracketSettings, BracketTable};
use vigil::socp::{self, LinearSolver, SenseChoice, SocpSettings};
use vigil::table::{self, RowInput};

fn closed_forms() {
    let k = Kinematics::new(0.75, 1.0, 1.0).expect("valid kinematics");
    let angles: Vec<(f64, f64)> = (0..1024)
        .map(|i| {
            let a = (i as f64 * 0.37).sin() * 6.0;
            let b = (i as f64 * 0.91).cos() * 6.0;
            (a, b)
        })
        .collect();
    let budget = Duration::from_millis(if quick() { 50 } else { 500 });
    let paper = time_per_call(budget, || {
        for &(a, b) in &angles {
            black_box(k.paper(black_box(a), black_box(b)));
        }
    }) / angles.len() as f64;
    let exact = time_per_call(budget, || {
        for &(a, b) in &angles {
            black_box(k.exact(black_box(a), Goal::Angle(black_box(b))));
        }
    }) / angles.len() as f64;
    println!("closed form, one core:");
    println!(
        "  paper bound  {:>8.2} M evaluations/s ({:.0} ns each)",
        1e-6 / paper,
        paper * 1e9
    );
    println!(
        "  exact (both senses) {:>8.2} M evaluations/s ({:.0} ns each)",
        1e-6 / exact,
        exact * 1e9
    );
}

fn socp_scaling() {
    let ns: &[usize] = if quick() {
        &[64, 256, 1024]
    } else {
        &[64, 256, 1024, 4096, 16384]
    };
    let k = Kinematics::new(0.75, 1.0, 1.0).expect("valid kinematics");
    let (t0, t1) = (0.0, 200f64.to_radians());
    let mut solvers = vec![LinearSolver::Qdldl];
    if cfg!(feature = "faer-backend") {
        solvers.push(LinearSolver::Faer);
    }
    println!("SOCP bracket (lower + upper programme), Vt/Vo = 0.75, 200° positive rotation:");
    let mut header = format!("  {:>6}", "N");
    for s in &solvers {
        header += &format!("  {:>14}", format!("{s:?} (ms)"));
    }
    if solvers.len() > 1 {
        header += "  faer/qdldl";
    }
    println!("{header}");
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); solvers.len()];
    for &n in ns {
        let mut line = format!("  {n:>6}");
        for (si, &solver) in solvers.iter().enumerate() {
            let settings = SocpSettings {
                headings: n,
                linear_solver: solver,
                ..SocpSettings::default()
            };
            let budget = Duration::from_millis(if quick() { 30 } else { 400 });
            let t = time_per_call(budget, || {
                black_box(
                    socp::free_space(&k, t0, Goal::Angle(t1), SenseChoice::Positive, &settings)
                        .expect("free-space bracket"),
                );
            });
            times[si].push(t);
            line += &format!("  {:>14.3}", t * 1e3);
        }
        if solvers.len() > 1 {
            line += &format!(
                "  {:>10.2}",
                times[1].last().unwrap_or(&0.0) / times[0].last().unwrap_or(&1.0)
            );
        }
        println!("{line}");
    }
    for (s, t) in solvers.iter().zip(&times) {
        println!(
            "  fitted growth {s:?}: time ∝ N^{:.3}",
            -table::fit_order(ns, t)
        );
    }
}

fn big_table() {
    let rows_wanted = if quick() { 400 } else { 10_000 };
    let per_ratio = rows_wanted / 4;
    let inputs: Vec<RowInput> = [0.25, 0.5, 0.75, 0.9]
        .iter()
        .flat_map(|&r| {
            (0..per_ratio).map(move |i| RowInput {
                vt: r,
                vo: 1.0,
                lss: 1.0,
                theta0_deg: 0.0,
                theta1_deg: 0.5 + 359.0 * i as f64 / per_ratio as f64,
            })
        })
        .collect();
    let settings = SocpSettings {
        headings: 256,
        ..SocpSettings::default()
    };
    let start = Instant::now();
    let rows = table::compute(&inputs, &settings, None).expect("table");
    let secs = start.elapsed().as_secs_f64();
    black_box(rows);
    println!(
        "table: {} rows at N = 256 on {} threads in {:.2} s ({:.2} ms per row per thread)",
        inputs.len(),
        rayon::current_num_threads(),
        secs,
        secs * 1e3 * rayon::current_num_threads() as f64 / inputs.len() as f64
    );
}

/// The main job's default sweep: θ₀ = 0°, θ₁ = 15°…360°, four ratios.
fn default_inputs() -> Vec<RowInput> {
    [0.25, 0.5, 0.75, 0.9]
        .iter()
        .flat_map(|&r| {
            (1..=24).map(move |i| RowInput {
                vt: r,
                vo: 1.0,
                lss: 1.0,
                theta0_deg: 0.0,
                theta1_deg: 15.0 * i as f64,
            })
        })
        .collect()
}

fn lstar_table() {
    let inputs = default_inputs();
    let start = Instant::now();
    let rows = table::compute_lstar(
        &inputs,
        &SocpSettings::default(),
        &BracketSettings::default(),
        None,
    )
    .expect("table with the L* columns");
    let secs = start.elapsed().as_secs_f64();
    black_box(rows);
    println!(
        "default table with the L* columns: {} rows at N = 256 on {} threads in {:.2} s (target < 30 s)",
        inputs.len(),
        rayon::current_num_threads(),
        secs
    );

    // The tables are a fixed cost per speed ratio (two 8192-node tabulations, built on
    // all cores), the rows a cost per row on one core: timed apart, so that the quick
    // run's 2,000 rows do not read as a slow column.
    let rows_wanted = if quick() { 2_000 } else { 100_000 };
    let per_ratio = rows_wanted / 4;
    let (mut tables, mut rows_secs, mut rows_cpu, mut done) = (0.0, 0.0, Some(0.0), 0);
    for ratio in [0.25, 0.5, 0.75, 0.9] {
        let k = Kinematics::new(ratio, 1.0, 1.0).expect("valid kinematics");
        let start = Instant::now();
        let t = BracketTable::new(&k, &BracketSettings::default()).expect("bracket table");
        tables += start.elapsed().as_secs_f64();
        let (start, cpu) = (Instant::now(), thread_cpu_seconds());
        for i in 0..per_ratio {
            let theta1 = (0.5 + 359.0 * i as f64 / per_ratio as f64).to_radians();
            black_box(t.upper(0.0, black_box(theta1)).expect("upper"));
            done += 1;
        }
        rows_secs += start.elapsed().as_secs_f64();
        let used = cpu.zip(thread_cpu_seconds()).map(|(a, b)| b - a);
        rows_cpu = rows_cpu.zip(used).map(|(a, b)| a + b);
    }
    // The rows run on this thread only: its CPU time is the rows' cost whatever the load.
    let cpu = rows_cpu
        .map(|c| format!(", {:.0} rows/s of CPU time ({c:.2} s)", done as f64 / c))
        .unwrap_or_default();
    println!(
        "lstar_upper column alone: {done} rows in {rows_secs:.2} s on one core = {:.0} rows/s (target ≥ 10,000), after the 4 ratios' tables ({tables:.2} s on all cores; {:.0} rows/s with them)",
        done as f64 / rows_secs,
        done as f64 / (rows_secs + tables)
    );
    if !cpu.is_empty() {
        println!("  (on a loaded machine the wall-clock rate is the load's{cpu})");
    }
}

/// CPU time of the calling thread in seconds (Linux: `/proc/thread-self/schedstat`, its
/// first field in nanoseconds), `None` elsewhere.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// One row of `vigil table problems/pillar.toml` (escape point 1, heading 345°, rod 30°, a
/// row the walls change) against the same rotation's free-space SOCP bracket.
fn obstacle_row() {
    use vigil::decomposition::{decompose, escape_points, fastest_rotation};
    use vigil::obstacle::{ObstacleSettings, Scene};
    use vigil::problem::Problem;
    let p = Problem::load(concat!(env!("CARGO_MANIFEST_DIR"), "/problems/pillar.toml"))
        .expect("pillar.toml");
    let env = &p.environment;
    let d = decompose(env).expect("decomposition");
    let points = escape_points(env, &d, &p.escape_points);
    let e = &points[1];
    let (h, phi) = (345f64.to_radians(), 30f64.to_radians());
    let scene = Scene::new(env, &p.kinematics).expect("scene");
    let settings = ObstacleSettings::default();
    let budget = Duration::from_millis(if quick() { 50 } else { 1000 });
    let obs = time_per_call(budget, || {
        black_box(
            scene
                .bracket(e.position, h, phi, &e.safe_arcs, &settings)
                .expect("obstacle bracket"),
        );
    });
    let (goal, _) = fastest_rotation(&p.kinematics, phi, h, &e.safe_arcs).expect("safe arc");
    let shift = std::f64::consts::FRAC_PI_2 - h;
    let arc = vigil::plane::SafeArc::new(goal.start() + shift, goal.end() + shift).expect("arc");
    let socp_settings = SocpSettings::default();
    let free = time_per_call(budget, || {
        black_box(
            socp::free_space(
                &p.kinematics,
                phi + shift,
                Goal::Arc(arc),
                SenseChoice::Fastest,
                &socp_settings,
            )
            .expect("free-space bracket"),
        );
    });
    println!(
        "one obstacle row at N = 256 (pillar, point 1, h = 345°, φ = 30°): {:.3} ms; the free-space SOCP row: {:.3} ms (target < 10 ms)",
        obs * 1e3,
        free * 1e3
    );
}

fn main() {
    // `cargo bench` passes `--bench`; ignore arguments.
    closed_forms();
    obstacle_row();
    socp_scaling();
    big_table();
    lstar_table();
}
