//! The kernel's L* extrapolated to a zero cell (issue 16, item 1; docs/game.md "An
//! extrapolated limit"), on grids locked to the answer's phase.
//!
//! The read-out saw-tooths with the grid because its error depends on where L* falls in
//! the cell (L*/h mod 1) and in the time step (L*/(Vt·Δt) mod 1), and, with fixed φ nodes,
//! on the rotation per step in φ cells. Shifting the grid against E does not change
//! L*/h (E and the crossing move together), so averaging over offsets does not remove it.
//! These grids lock every phase: h = D/(m + ½) with D the fixed-sense distance, Δt = h/Vt
//! (one cell per step, so L*/(Vt·Δt) = m + ½ too), φ nodes 16·(m + ½) (the goal and the
//! ray's angle on nodes, the rotation per step a fixed number of φ cells), the window the
//! fewest whole cells covering 1.3 × the fixed-sense reach (E on a node). The target keeps
//! 32 headings on every grid: more headings on finer grids would change the game along
//! with the grid (64 and 128 headings raise L* by 0.7 % and 0.25 % more at 19–25 nodes).
//! So the limit is L* of the game whose target has 32 headings, straight at E and standing
//! still; that target is weaker than the true one and still has the straight run, so its
//! L* lies in [straight, fixed sense] (not, as measured, in [antagonistic, fixed sense]:
//! it sits 0.24 % below the antagonistic bound). The same 32 headings at speed
//! Vt/cos(π/32) span the circumscribed 32-gon, a stronger target than the true one, whose
//! limit is an upper side: the two limits bracket the true L*, and that bracket must meet
//! the exact one.

use super::*;

/// The signed kernel's L* for `k`, θ₀ = 0°, Δ = 90° (`fixed` its fixed-sense answer), on
/// the phase-locked grid `m` with the window `window` × the fixed-sense reach: (h, L*).
/// Every kernel setting is set here, so a change of defaults does not change the test.
fn locked(k: &Kinematics, fixed: &FixedSense, m: usize, window: f64) -> (f64, f64) {
    let h = fixed.distance / (m as f64 + 0.5);
    let cells = (window * fixed.reach() / h).ceil();
    let angles = 16 * m + 8;
    let settings = KernelSettings {
        nodes: 2 * cells as usize + 1,
        angles,
        headings: 32,
        rates: 1,
        hold: false,
        cfl: 1.0,
        max_angle_cells: 0.49 * angles as f64,
        observer: Observer::Optimal,
        tolerance: 1e-5,
        max_sweeps: 100_000,
        signed: true,
        arrival_heading: None,
        watch: None,
    };
    let problem = KernelProblem {
        kinematics: *k,
        arena: &FreeSpace,
        requirement: Some(EscapeRequirement::at_angle(Vec2::zeros(), 0.5 * PI).unwrap()),
        window: GridWindow {
            center: [0.0, 0.0],
            half_width: cells * h,
        },
    };
    let kern = kernel(&problem, &settings).unwrap();
    let res = kern.resolution();
    assert!(res.converged && res.signed && (res.cell - h).abs() < 1e-12 * h);
    (h, kern.escape_distance(Vec2::new(0.0, 1.0), 0.0).unwrap())
}

/// Least squares L = L∞ + c·hᵖ at a given order p: (L∞, c) by linear regression on hᵖ.
fn fit_at(h: &[f64], l: &[f64], p: f64) -> (f64, f64) {
    let n = h.len() as f64;
    let x: Vec<f64> = h.iter().map(|h| h.powf(p)).collect();
    let (mx, my) = (x.iter().sum::<f64>() / n, l.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = x.iter().zip(l).map(|(x, l)| (x - mx) * (l - my)).sum();
    let c = sxy / sxx;
    (my - c * mx, c)
}

/// Least squares L = L∞ + c·hᵖ with the order too: p on a grid of 0.01 in [0.5, 3] (the
/// orders accepted), [`fit_at`] for each; the (L∞, p) of the smallest residual.
fn fit(h: &[f64], l: &[f64]) -> (f64, f64) {
    let residual = |p: f64| {
        let (l0, c) = fit_at(h, l, p);
        h.iter()
            .zip(l)
            .map(|(h, l)| (l0 + c * h.powf(p) - l).powi(2))
            .sum::<f64>()
    };
    let p = (50..=300)
        .map(|i| f64::from(i) / 100.0)
        .min_by(|a, b| residual(*a).total_cmp(&residual(*b)))
        .unwrap();
    (fit_at(h, l, p).0, p)
}

/// The limit's error: how far it moves when the order is the scheme's asymptotic one, 1
/// (Δt ∝ h: the time step's error and the interpolation's h²/Δt are both first order), plus
/// the largest change when one grid is left out at the fitted order.
fn limit_error(h: &[f64], l: &[f64], limit: f64, p: f64) -> f64 {
    let order = (fit_at(h, l, 1.0).0 - limit).abs();
    let loo = (0..h.len())
        .map(|i| {
            let (mut hh, mut ll) = (h.to_vec(), l.to_vec());
            hh.remove(i);
            ll.remove(i);
            (fit_at(&hh, &ll, p).0 - limit).abs()
        })
        .fold(0.0, f64::max);
    order + loo
}

/// The limit of one sequence: L* on the locked grids m = 6, 8, 10, 12 for `k` (locked to
/// `fixed`, the true game's fixed-sense answer), asserted monotone (falling) with its
/// least-squares order inside (0.5, 3): (L*s, limit, order, error).
fn locked_limit(k: &Kinematics, fixed: &FixedSense) -> (Vec<f64>, f64, f64, f64) {
    let (h, l): (Vec<f64>, Vec<f64>) = [6, 8, 10, 12]
        .iter()
        .map(|&m| locked(k, fixed, m, 1.3))
        .unzip();
    for w in l.windows(2) {
        assert!(w[1] < w[0], "not monotone: {l:?}");
    }
    let (limit, p) = fit(&h, &l);
    let err = limit_error(&h, &l, limit, p);
    eprintln!(
        "Vt {}: L* {l:?}: p {p:.2}, limit {limit:.6} ± {err:.2e}",
        k.vt()
    );
    assert!(p > 0.5 && p < 3.0, "order {p}: {l:?}");
    (l, limit, p, err)
}

/// The kernel's L* at Vt/Vo = 0.5, θ₀ = 0°, Δ = 90° extrapolated to a zero cell twice,
/// for two targets restricted to 32 headings (plus standing still and straight at E) that
/// bracket the true one: at speed Vt the headings span the inscribed regular 32-gon of the
/// velocity disk |v| ≤ Vt (a weaker target: its L* is at most the true L*); at speed
/// Vt/cos(π/32) they span the circumscribed 32-gon, which contains the disk (a stronger
/// target: its L* is at least the true L*). Vertices suffice: given the target's velocity v,
/// the observer's feasible rod rates form the interval −v·t̂/Lss ± √(Vo² − (v·n̂)²)/Lss (n̂
/// along the rod, t̂ across it), so the Hamiltonian's inner minimum is linear in v plus
/// −|p_φ|·√(Vo² − (v·n̂)²)/Lss, convex in v, and its maximum over the polygon lies at a
/// vertex. Vt enters the kernel elsewhere only through the straight-run floor, the outer
/// fixed-sense cap and the signed band's scale, each valid for any target no faster than
/// Vt/cos(π/32) that can run straight at E; the grids stay locked to the true game's
/// fixed-sense distance (the faster target's L*, 0.7 % later, drifts from 0.54 to 0.58 of a
/// cell over m = 6 … 12; its sequence is still monotone).
///
/// Each sequence is monotone with its order in (0.5, 3) ([`locked_limit`]); the true L*
/// lies in [inscribed − error, circumscribed + error], so that interval must meet the
/// exact bracket [antagonistic, fixed sense] = [1.32590, 1.32606]: inscribed − error ≤
/// fixed sense, circumscribed + error ≥ antagonistic (and inscribed + error ≥ straight).
/// Measured: inscribed 1.326167, 1.324677, 1.323844, 1.323587 (p 2.25, 1.32276 ± 2.3e-3),
/// circumscribed 1.338425, 1.336858, 1.336091, 1.335770 (p 2.33, 1.33501 ± 2.3e-3): the
/// exact bracket lies inside [1.32048, 1.33735]. The window 1.6 × reach instead of 1.3
/// changes L* on the coarsest grid by less than the error. Mutations: see docs/game.md "An
/// extrapolated limit". CPU 23 s (load 9–11).
#[test]
fn locked_grids_extrapolate_into_the_restricted_games_bracket() {
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let (t0, delta) = (0.0, 0.5 * PI);
    let fixed = fixed_sense_with(&k, t0, delta, &FixedSenseSettings::default()).unwrap();
    let straight = k.exact(t0, Goal::Angle(t0 + delta)).distance;
    let anta = antagonistic(&k, t0, delta, &fixed.path, &AntagonisticSettings::default())
        .unwrap()
        .lower;
    let (l, low, _, low_err) = locked_limit(&k, &fixed);
    let outer = Kinematics::new(0.5 / (PI / 32.0).cos(), 1.0, 1.0).unwrap();
    let (_, high, _, high_err) = locked_limit(&outer, &fixed);
    eprintln!(
        "straight {straight:.6} antagonistic {anta:.6} fixed {:.6}",
        fixed.distance
    );
    assert!(
        low >= straight - low_err && low <= fixed.distance + low_err,
        "inscribed limit {low} ± {low_err} outside [{straight}, {}]",
        fixed.distance
    );
    assert!(
        high >= anta - high_err,
        "circumscribed limit {high} ± {high_err} below antagonistic {anta}"
    );
    assert!(
        low - low_err <= high + high_err,
        "{low} ± {low_err} above {high} ± {high_err}"
    );
    let wide = locked(&k, &fixed, 6, 1.6).1;
    assert!((wide - l[0]).abs() < low_err, "window: {wide} vs {}", l[0]);
}
