//! `vigil decompose`'s SOCP bracket next to Vt/Vo = 1: the outcome `vigil table` gives
//! (`table::FreeSpaceBracket`), not exit 1.

use super::{finite, problem_file};

/// `problems/convex-corner.toml` with Vt/Vo one ulp below 1 (Vt = 1 − 2⁻⁵³, Vo = 1).
fn corner_one_ulp_below_one() -> String {
    let text = std::fs::read_to_string("problems/convex-corner.toml").unwrap();
    let text = text
        .replace("vt = 1.0", "vt = 0.9999999999999999")
        .replace("vo = 2.0", "vo = 1.0");
    assert!(text.contains("vt = 0.9999999999999999") && text.contains("vo = 1.0"));
    let path = problem_file("convex-corner-one-ulp.toml", &text);
    path.to_str().unwrap().to_string()
}

/// With the target at (4.3, 3) and the rod at 90°, Clarabel gives no usable answer for the
/// rotation onto corner 1's safe arc (it exited 1, "the conic solver failed"): both SOCP
/// ends are "none" / `null` with the reason `vigil table` gives, the exact distance is
/// still printed, and the other corners keep their numbers.
#[test]
fn decompose_next_to_a_speed_ratio_of_one_says_none_with_the_reason() {
    let file = corner_one_ulp_below_one();
    let args = [
        "decompose",
        file.as_str(),
        "--at",
        "4.3,3",
        "--rod-angle-deg",
        "90",
    ];
    let text = finite(&args);
    let failed = "none: unavailable: the conic solver gave no usable answer";
    assert_eq!(text.matches(failed).count(), 1, "{text}");
    let mut json = args.to_vec();
    json.extend(["--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&finite(&json)).unwrap();
    let points = doc["state"]["escape_points"].as_array().unwrap();
    let mut unavailable = 0;
    for p in points {
        let e = &p["escape_distance"];
        let exact = e["exact"].as_f64().unwrap();
        assert!(exact.is_finite() && exact >= 0.0, "{p}");
        for end in ["socp_lower", "socp_upper"] {
            let reason = e[format!("{end}_reason")].as_str();
            match e[end].as_f64() {
                // A number is a number, with no reason beside it.
                Some(d) => assert!(d.is_finite() && reason.is_none(), "{p}"),
                None => assert!(reason.is_some(), "{end} null without a reason: {p}"),
            }
            if reason.is_some_and(|r| r.starts_with("unavailable")) {
                unavailable += 1;
            }
        }
    }
    // Corner 1: both ends unavailable; the others have their bracket or an undetermined
    // upper end.
    let one = &points[1]["escape_distance"];
    assert!(
        one["socp_lower"].is_null() && one["socp_upper"].is_null(),
        "{one}"
    );
    assert_eq!(unavailable, 2, "{doc}");
    assert!(points[2]["escape_distance"]["socp_lower"].is_number());
}
