//! Helpers shared by the integration tests: run the real binary from the crate's root (so
//! `problems/…` paths resolve) and read its JSON.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

/// The binary under test: `VIGIL_BIN` when set (to run these tests against another build,
/// e.g. an older commit's, to show that a regression test fails there), else the one cargo
/// built.
pub fn binary() -> PathBuf {
    std::env::var_os("VIGIL_BIN").map_or_else(|| env!("CARGO_BIN_EXE_vigil").into(), PathBuf::from)
}

/// Runs `vigil` with `args` in the crate's root.
pub fn vigil(args: &[&str]) -> Output {
    Command::new(binary())
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run vigil")
}

/// Runs `vigil` with `args`, which must succeed, and returns its stdout.
pub fn ok(args: &[&str]) -> Vec<u8> {
    let out = vigil(args);
    assert!(
        out.status.success(),
        "vigil {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// Runs `vigil` with `args`, which must succeed, and parses its stdout as JSON.
pub fn json(args: &[&str]) -> Value {
    serde_json::from_slice(&ok(args)).expect("valid JSON")
}

/// A run's stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 stdout")
}

/// A run's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("utf-8 stderr")
}

/// The JSON on a run's stdout; the run must have succeeded.
pub fn parsed(o: &Output) -> Value {
    assert!(o.status.success(), "vigil failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON on stdout")
}

/// The number at a dotted key path (`"socp.lower.time"`) of a JSON value.
pub fn num_at(v: &Value, path: &str) -> f64 {
    let mut cur = v;
    for key in path.split('.') {
        cur = cur.get(key).unwrap_or_else(|| panic!("missing key {path}"));
    }
    cur.as_f64()
        .unwrap_or_else(|| panic!("{path} is not a number: {cur}"))
}

/// A JSON number.
pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The coarse surveillance kernel of `problems/nonconvex-corner.toml` (`--cell 0.25
/// --angles 48`, every other flag at its default), computed once for the tests that read it:
/// `vigil synthesize … --format json --out FILE`'s JSON and the kernel file it wrote. Tests
/// must not change the file (copy it first).
pub fn nonconvex_coarse_kernel() -> &'static (PathBuf, Value) {
    static KERNEL: std::sync::OnceLock<(PathBuf, Value)> = std::sync::OnceLock::new();
    KERNEL.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("shared-kernels");
        std::fs::create_dir_all(&dir).expect("a directory for the shared kernel");
        let file = dir.join("nonconvex-corner-coarse.kernel");
        let out = file.to_str().expect("a UTF-8 path");
        let problem = "problems/nonconvex-corner.toml";
        let args = ["synthesize", problem, "--format", "json", "--out", out];
        let s = json(&[&args[..], &["--cell", "0.25", "--angles", "48"]].concat());
        (file, s)
    })
}
