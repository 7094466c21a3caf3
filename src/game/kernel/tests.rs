use super::*;
use crate::game::fixed_sense;

fn free_problem(k: Kinematics, theta0: f64, delta: f64, half: f64) -> KernelProblem<'static> {
    let goal = theta0 + delta;
    KernelProblem {
        kinematics: k,
        arena: &FreeSpace,
        requirement: EscapeRequirement {
            point: Vec2::zeros(),
            safe_arc: SafeArc::new(goal, goal).unwrap(),
        },
        window: GridWindow {
            center: [0.0, 0.0],
            half_width: half,
        },
    }
}

#[test]
fn calibration() {
    for (ratio, t0, d) in [
        (0.75f64, 90.0f64, 180.0f64),
        (0.5, 0.0, 90.0),
        (0.25, -15.0, 30.0),
    ] {
        let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
        let (t0, d) = (t0.to_radians(), d.to_radians());
        let fs = fixed_sense(&k, t0, d).unwrap();
        let straight = k.time(t0, d, Sense::Positive) * k.vt();
        for nodes in [41, 61, 81] {
            for observer in [Observer::MaximalRate(Sense::Positive), Observer::Optimal] {
                let settings = KernelSettings {
                    nodes,
                    observer,
                    ..KernelSettings::default()
                };
                let start = std::time::Instant::now();
                let kern = kernel(&free_problem(k, t0, d, 1.3 * fs.distance), &settings).unwrap();
                let l = kern.escape_distance(Vec2::new(0.0, 1.0), t0);
                let r = kern.resolution();
                if nodes == 0 {
                    let prof: Vec<String> = (0..=24)
                        .map(|i| {
                            let dd = fs.distance * 1.2 * i as f64 / 24.0;
                            format!("{:.3}:{:.4}", dd, kern.value(Vec2::new(0.0, -dd), t0))
                        })
                        .collect();
                    eprintln!("  {}", prof.join(" "));
                }
                eprintln!(
                    "ratio {ratio} Δ {:.0} n {nodes} {observer:?}: L* {:?} fixed {:.4} straight {:.4} sweeps {} updates {} ({:.2}) {:.2}s",
                    d.to_degrees(), l, fs.distance, straight, r.sweeps, r.column_updates,
                    r.column_updates as f64 / (r.sweeps * nodes * nodes) as f64,
                    start.elapsed().as_secs_f64()
                );
            }
        }
    }
}

#[test]
fn calibration2() {
    let k = Kinematics::new(0.75, 1.0, 1.0).unwrap();
    let (t0, d) = (90f64.to_radians(), 180f64.to_radians());
    let fs = fixed_sense(&k, t0, d).unwrap();
    for (nodes, angles, cfl, headings) in [
        (61, 128, 4.0, 64),
        (101, 128, 4.0, 64),
        (61, 128, 6.0, 64),
        (101, 128, 6.0, 64),
    ] {
        let settings = KernelSettings {
            nodes,
            angles,
            cfl,
            headings,
            observer: Observer::MaximalRate(Sense::Positive),
            max_angle_cells: 24.0,
            ..KernelSettings::default()
        };
        let start = std::time::Instant::now();
        let kern = kernel(&free_problem(k, t0, d, 1.3 * fs.distance), &settings).unwrap();
        let l = kern.escape_distance(Vec2::new(0.0, 1.0), t0);
        let r = kern.resolution();
        eprintln!("n {nodes} a {angles} cfl {cfl} hd {headings}: L* {:?} fixed {:.4} dt {:.3} sweeps {} {:.1}s", l, fs.distance, r.time_step, r.sweeps, start.elapsed().as_secs_f64());
    }
}
