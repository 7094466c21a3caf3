use super::*;

fn kin(ratio: f64) -> Kinematics {
    Kinematics::new(ratio * 1.5, 1.5, 0.8).unwrap()
}

/// The distance alone (a coarse scan of the normals) agrees with the full computation
/// (the fine scan `vigil game` uses) in both senses, over a grid of starts and rotations.
#[test]
fn distance_alone_agrees_with_solve() {
    for ratio in [0.1, 0.5, 0.75, 0.9, 0.98] {
        let k = kin(ratio);
        for sense in [Sense::Positive, Sense::Negative] {
            let solver = FixedSenseSolver::new(&k, sense, &FixedSenseSettings::default())
                .expect("valid settings");
            for i in 0..24 {
                let t0 = -PI + TAU * i as f64 / 24.0;
                for j in 1..=24 {
                    let d = TAU * j as f64 / 24.0 - 1e-3;
                    let fast = solver.distance(t0, d).unwrap();
                    let (lo, len) = solver.span(t0, d).unwrap();
                    let full = solver.fine.radial(lo, len, FRAC_PI_2).0;
                    assert!(
                        (fast - full).abs() <= 1e-12 * full,
                        "{ratio} {sense} {t0} {d}: {fast} vs {full}"
                    );
                }
            }
        }
    }
}

#[test]
fn at_least_the_straight_run_and_at_most_the_guaranteed_bound() {
    for ratio in [0.1, 0.5, 0.9] {
        let k = kin(ratio);
        for t0 in [-150.0, -30.0, 45.0, 170.0] {
            for d in [10.0, 120.0, 270.0] {
                let (t0, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
                let fs = fixed_sense(&k, t0, d).unwrap();
                let straight = k.time(t0, d, Sense::Positive) * k.vt();
                let guaranteed = k.vt() * k.lss() * d / (k.vo() - k.vt());
                assert!(fs.distance >= straight * (1.0 - 1e-9), "{ratio} {t0} {d}");
                assert!(fs.distance <= guaranteed * (1.0 + 1e-9), "{ratio} {t0} {d}");
                assert!(fs.error <= 1e-6 * fs.distance, "error {}", fs.error);
            }
        }
    }
}

/// Tiny rotations (down to 1e-13 rad, where rebuilding the end angle θ₀ + Δ and
/// differencing the O(1) antiderivative put the distance 5e-3 below the straight run's):
/// the distance agrees with the first-order straight-line distance Vt·Δ/φ̇_max(θ₀)
/// (the max-rate closed form, [`Kinematics::max_rate`]; the fixed-sense and straight
/// distances differ by O(Δ) relative) and stays below the guaranteed Vt·Lss·Δ/(Vo − Vt).
#[test]
fn tiny_rotations_keep_the_ordering() {
    for ratio in [0.25, 0.5, 0.9] {
        let k = kin(ratio);
        for sense in [Sense::Positive, Sense::Negative] {
            let solver = FixedSenseSolver::new(&k, sense, &FixedSenseSettings::default())
                .expect("valid settings");
            for t0 in [-2.0, 0.0, 0.7, 3.0] {
                for d in [1e-13, 1e-11, 1e-9, 1e-7] {
                    let fs = solver.distance(t0, d).unwrap();
                    let first_order = k.vt() * d / k.max_rate(t0, sense);
                    let guaranteed = k.vt() * k.lss() * d / (k.vo() - k.vt());
                    let tol = 1e-10 + 20.0 * d; // the table interpolates G to about 1e-11
                    assert!(
                        (fs / first_order - 1.0).abs() <= tol,
                        "{ratio} {sense} {t0} {d}: {fs} vs {first_order}"
                    );
                    assert!(fs <= guaranteed * (1.0 + 1e-12), "{ratio} {sense} {t0} {d}");
                }
            }
        }
    }
}

/// The short-span integral is the interpolant's integral: it agrees with differencing
/// the antiderivative where that is accurate (spans of a tenth of a cell to one cell).
#[test]
fn short_integral_agrees_with_the_antiderivative() {
    let solver = FixedSenseSolver::new(&kin(0.75), Sense::Positive, &FixedSenseSettings::default())
        .expect("valid settings");
    let table = &solver.fine;
    for i in 0..50 {
        let a = -7.0 + 0.29 * i as f64;
        for frac in [0.1, 0.37, 0.8, 1.0] {
            let len = frac * table.h;
            let short = table.short_integral(a, len);
            let long = table.antiderivative(a + len) - table.antiderivative(a);
            assert!(
                (short - long).abs() <= 1e-9 * long.abs(),
                "{a} {frac}: {short} vs {long}"
            );
        }
    }
}

/// The optimal path, integrated independently (fine RK-free midpoint in φ with the
/// rate from `Kinematics::max_rate`), reaches the escape point as the rotation ends.
#[test]
fn optimal_path_reaches_the_escape_point_when_the_rotation_completes() {
    for (ratio, t0, d) in [(0.75, 90.0, 180.0), (0.5, 0.0, 90.0), (0.9, -60.0, 240.0)] {
        let k = kin(ratio);
        let (t0, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
        let settings = FixedSenseSettings {
            path_points: 4097,
            ..FixedSenseSettings::default()
        };
        let fs = fixed_sense_with(&k, t0, d, &settings).unwrap();
        // Re-integrate the returned polyline in time: heading of each piece, rod turning
        // at the maximal rate for that heading.
        let (mut p, mut phi, mut t) = (Vec2::zeros(), t0, 0.0);
        for w in fs.path.windows(2) {
            let heading = w[1].heading;
            let dt = w[1].t - w[0].t;
            let sub = 4;
            for _ in 0..sub {
                let h = dt / sub as f64;
                let rate = |phi: f64| k.max_rate(phi + FRAC_PI_2 - heading, Sense::Positive);
                let k1 = rate(phi);
                let k2 = rate(phi + 0.5 * h * k1);
                let k3 = rate(phi + 0.5 * h * k2);
                let k4 = rate(phi + h * k3);
                phi += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
                p += unit(heading) * (k.vt() * h);
                t += h;
            }
        }
        let e = Vec2::new(0.0, fs.distance);
        assert!((p - e).norm() < 2e-3 * fs.distance, "end {p:?} vs {e:?}");
        assert!((phi - (t0 + d)).abs() < 2e-3 * d, "φ {phi} vs {}", t0 + d);
        assert!((t - fs.time).abs() < 1e-9 * fs.time);
    }
}

/// Brute force: the reachable displacements of a target that holds one of many headings
/// (or stands still) per small rotation step are the Minkowski sum of the convex hulls
/// of the per-step displacement sets; its radial function towards the escape point must
/// approach D* from below.
#[test]
fn minkowski_sum_of_step_hulls_agrees() {
    for (ratio, t0, d) in [(0.75, 90.0, 180.0), (0.5, -45.0, 90.0), (0.25, 30.0, 300.0)] {
        let k = kin(ratio);
        let (t0, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
        let fs = fixed_sense(&k, t0, d).unwrap();
        let poly = minkowski_polygon(&k, t0, d);
        // Ray from 0 along +y: the farthest crossing of the boundary.
        let mut reach: f64 = 0.0;
        for w in poly.windows(2) {
            let (a, b) = (w[0], w[1]);
            if (a.x <= 0.0) != (b.x <= 0.0) {
                let y = a.y + (b.y - a.y) * (-a.x) / (b.x - a.x);
                reach = reach.max(y);
            }
        }
        let rel = (reach - fs.distance) / fs.distance;
        assert!(
            rel.abs() < 2e-3,
            "{ratio}: brute {reach} vs {}",
            fs.distance
        );
    }
}

/// The reachable set K of the maximal-rate observer turning positively from `t0` by `d`,
/// as a polygon (counter-clockwise, closed): the Minkowski sum of the convex hulls of
/// 600 steps' displacements (720 headings at full speed, and standing still), summed
/// exactly by sorting their edges by angle.
fn minkowski_polygon(k: &Kinematics, t0: f64, d: f64) -> Vec<Vec2> {
    let (steps, headings) = (600, 720);
    let dphi = d / steps as f64;
    // Edge vectors of every step's hull, sorted by angle, make the sum's boundary.
    let mut edges: Vec<Vec2> = Vec::new();
    let mut start = Vec2::zeros();
    for s in 0..steps {
        let phi = t0 + (s as f64 + 0.5) * dphi;
        let mut pts: Vec<Vec2> = (0..headings)
            .map(|a| {
                let h = TAU * a as f64 / headings as f64;
                let rate = k.max_rate(phi + FRAC_PI_2 - h, Sense::Positive);
                unit(h) * (k.vt() * dphi / rate)
            })
            .collect();
        pts.push(Vec2::zeros());
        let hull = convex_hull(&pts);
        let low = hull
            .iter()
            .copied()
            .min_by(|a, b| a.y.total_cmp(&b.y).then(a.x.total_cmp(&b.x)))
            .unwrap();
        start += low;
        let n = hull.len();
        for i in 0..n {
            edges.push(hull[(i + 1) % n] - hull[i]);
        }
    }
    let angle = |v: &Vec2| wrap(v.y.atan2(v.x));
    edges.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    let mut poly = vec![start];
    for e in &edges {
        let last = *poly.last().unwrap();
        poly.push(last + e);
    }
    poly
}

/// The signed distance from `y` to the convex polygon `poly` (closed, counter-clockwise):
/// the distance to its boundary, negative inside.
fn polygon_signed_distance(poly: &[Vec2], y: Vec2) -> f64 {
    let mut inside = true;
    let mut best = f64::INFINITY;
    for w in poly.windows(2) {
        let (a, b) = (w[0], w[1]);
        let e = b - a;
        if e.norm() == 0.0 {
            continue;
        }
        inside &= e.x * (y.y - a.y) - e.y * (y.x - a.x) >= 0.0;
        let t = ((y - a).dot(&e) / e.dot(&e)).clamp(0.0, 1.0);
        best = best.min((a + e * t - y).norm());
    }
    if inside {
        -best
    } else {
        best
    }
}

/// The kernel's signed lower bound (`SupportTable::signed_distance`) against the exact
/// polygon of the reachable set (the Minkowski sum above): at the origin (deep inside,
/// sd(0, K) < 0, the terminal payoff's scale), halfway out along the approach, and
/// beyond the escape point; within 2e-3 of the escape distance. With the positive part
/// taken (`.max(0.0)`, the unsigned bound) the inside points fail. Also the closed-form
/// bound the kernel's soundness argument uses, sd(0, K) ≤ −Δ·Vt·Lss/(Vo + Vt).
#[test]
fn signed_distance_matches_the_minkowski_polygon_inside_and_out() {
    for (ratio, t0, d) in [(0.5, -45.0, 90.0), (0.9, 60.0, 120.0)] {
        let k = kin(ratio);
        let (t0, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
        let fs = fixed_sense(&k, t0, d).unwrap();
        let poly = minkowski_polygon(&k, t0, d);
        let table = SupportTable::new(&k, Sense::Positive, 2048);
        let l = fs.distance;
        let points = [
            Vec2::zeros(),
            Vec2::new(0.0, 0.5 * l),
            Vec2::new(0.3 * l, 0.2 * l),
            Vec2::new(0.0, 1.3 * l),
            Vec2::new(-1.5 * l, 0.0),
        ];
        for y in points {
            let sd = table.signed_distance(y, t0, d);
            let brute = polygon_signed_distance(&poly, y);
            assert!(
                (sd - brute).abs() < 2e-3 * l,
                "{ratio}, {y:?}: table {sd} vs polygon {brute}"
            );
        }
        let sd0 = table.signed_distance(Vec2::zeros(), t0, d);
        let bound = -d * k.vt() * k.lss() / (k.vo() + k.vt());
        assert!(sd0 <= bound, "{ratio}: sd(0, K) = {sd0} > {bound}");
    }
}

/// Edge angle in [0, 2π): walking the edges in this order from the sum of the hulls'
/// lowest (then leftmost) points traces the Minkowski sum counter-clockwise.
fn wrap(a: f64) -> f64 {
    if a < 0.0 {
        a + TAU
    } else {
        a
    }
}

/// Andrew's monotone chain, counter-clockwise.
fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp(&(b - o));
    let mut lower: Vec<Vec2> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<Vec2> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Full speed is optimal in the inner maximisation: sampling speeds too never beats it.
#[test]
fn full_speed_is_optimal() {
    let k = kin(0.8);
    let inner = Inner::new(&k, 96, Sense::Positive);
    for i in 0..50 {
        let chi = i as f64 * 0.13;
        let (g, _, _) = inner.max(chi);
        for s in 1..=20 {
            let speed = k.vt() * s as f64 / 20.0;
            for a in 0..360 {
                let beta = (a as f64).to_radians();
                let theta = chi + FRAC_PI_2 - beta;
                let (sn, c) = theta.sin_cos();
                let rate = ((k.vo().powi(2) - (speed * sn).powi(2)).sqrt() - speed * c) / k.lss();
                assert!(speed * beta.cos() / rate <= g * (1.0 + 1e-9));
            }
        }
    }
}
