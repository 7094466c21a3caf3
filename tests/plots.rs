//! `vigil plot …`: every figure parses as XML and holds the series it should; `plot all` is
//! deterministic and reproduces the committed `plots/` exactly.

use std::path::{Path, PathBuf};
use std::process::Command;

fn vigil(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vigil"))
        .args(args)
        .output()
        .expect("the vigil binary runs")
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary directory");
    dir
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn count(svg: &str, tag: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants().filter(|n| n.has_tag_name(tag)).count()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn plot_all_is_deterministic_and_matches_the_committed_figures() {
    let a = tmp("plot-all-a");
    let b = tmp("plot-all-b");
    for dir in [&a, &b] {
        let o = vigil(&["plot", "all", "--out", dir.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(o.stdout.is_empty(), "plot all prints nothing on stdout");
    }
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("plots");
    let mut names: Vec<String> = std::fs::read_dir(&a)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    for name in &names {
        let (x, y) = (read(&a.join(name)), read(&b.join(name)));
        assert_eq!(x, y, "{name} differs between two runs");
        assert_eq!(
            x,
            read(&committed.join(name)),
            "plots/{name} is stale: run `vigil plot all`"
        );
    }
}

#[test]
fn bounds_figure_has_a_line_per_ratio_and_sensible_axes() {
    let dir = tmp("plot-bounds");
    let out = dir.join("b.svg");
    let o = vigil(&[
        "plot",
        "bounds",
        "--ratio",
        "0.2,0.5,0.8",
        "--theta1-deg",
        "0:360:30",
        "--headings",
        "32",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = read(&out);
    let t = texts(&svg);
    for r in ["0.2", "0.5", "0.8"] {
        assert_eq!(
            t.iter().filter(|s| *s == &format!("Vt/Vo = {r}")).count(),
            1,
            "{r}: {t:?}"
        );
    }
    for key in [
        "solid: exact straight-line minimum",
        "dashed: paper bound (positive sense)",
        "band: SOCP bracket (lower to upper)",
    ] {
        assert!(t.iter().any(|s| s == key), "{key}");
    }
    // x ticks cover 0…360°, y starts at 0.
    let nums: Vec<f64> = t.iter().filter_map(|s| s.parse::<f64>().ok()).collect();
    assert!(
        nums.contains(&0.0) && nums.iter().any(|&v| v >= 300.0),
        "{nums:?}"
    );
    // A band (polygon) per ratio.
    assert_eq!(count(&svg, "polygon"), 3);
}

#[test]
fn heat_map_has_every_cell_and_a_colour_bar() {
    let dir = tmp("plot-heat");
    let out = dir.join("h.svg");
    let o = vigil(&[
        "plot",
        "table",
        "--quantity",
        "distance",
        "--theta0-deg",
        "-90:90:30",
        "--theta1-deg",
        "0:180:45",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = read(&out);
    // 7 × 5 cells, the colour bar's bands, and the background.
    assert!(
        count(&svg, "rect") >= 7 * 5 + 64,
        "{} rects",
        count(&svg, "rect")
    );
    let t = texts(&svg);
    assert!(
        t.iter().any(|s| s.contains("exact escape distance")),
        "{t:?}"
    );
    assert!(t.iter().any(|s| s.contains("θ₀")) && t.iter().any(|s| s.contains("θ₁")));
}

#[test]
fn convergence_figure_reports_second_order() {
    let dir = tmp("plot-conv");
    let out = dir.join("c.svg");
    let o = vigil(&[
        "plot",
        "convergence",
        "--headings-list",
        "32,64,128,256",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = texts(&read(&out));
    let orders: Vec<f64> = t
        .iter()
        .filter_map(|s| s.split("fitted order ").nth(1))
        .map(|v| v.trim().parse().expect("an order"))
        .collect();
    assert_eq!(orders.len(), 2, "{t:?}");
    for p in orders {
        assert!((1.8..=2.2).contains(&p), "order {p}");
    }
}

#[test]
fn bad_plot_arguments() {
    for (args, flag) in [
        (vec!["plot", "table", "--ratio", "1.5"], "--ratio"),
        (
            vec!["plot", "convergence", "--headings-list", "10,0.5"],
            "--headings-list",
        ),
        (
            vec![
                "plot",
                "convergence",
                "--theta0-deg",
                "10",
                "--theta1-deg",
                "370",
            ],
            "--theta1-deg",
        ),
    ] {
        let o = vigil(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}
