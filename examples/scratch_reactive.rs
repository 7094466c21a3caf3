use std::time::Instant;
use vigil::bounds::Kinematics;
use vigil::game::{BracketSettings, BracketTable, ReactiveSettings};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let (ratio, t0, d) = (a[0], a[1].to_radians(), a[2].to_radians());
    let k = Kinematics::from_ratio(ratio, 1.0, 1.0).unwrap();
    let rs = ReactiveSettings {
        depth: a[3] as usize,
        headings: a[4] as usize,
        durations: a[5] as usize,
        blends: a[6] as usize,
        ..Default::default()
    };
    let s = BracketSettings {
        reactive: rs,
        reactive_above: f64::INFINITY,
        ..Default::default()
    };
    let table = BracketTable::new(&k, &s).unwrap();
    if a.len() > 7 {
        let r = table.reactive(t0, d, a[7], a[7] * (1.0 + 1e-9));
        println!("{:?}", r.map(|x| x.map(|y| y.lower)));
        return;
    }
    let b = table.bracket(t0, t0 + d).unwrap();
    let st = Instant::now();
    let r = table.reactive(t0, d, b.lower, b.upper.distance).unwrap();
    println!("open {} upper {} ", b.lower, b.upper.distance);
    match r {
        Some(r) => {
            println!(
                "reactive {} heading {:.1} dur {:.3} ({:.2}s)",
                r.lower,
                r.heading.to_degrees(),
                r.duration,
                st.elapsed().as_secs_f64()
            );
            for p in &r.pieces {
                println!(
                    "  [{:.2},{:.2}] {} pts",
                    p.rod[0].to_degrees(),
                    p.rod[1].to_degrees(),
                    p.path.len()
                );
            }
        }
        None => println!("none {:.2}s", st.elapsed().as_secs_f64()),
    }
}
