//! Keeps the checked-in generated files in step with the emitter.
//!
//! A crate cannot run its own emitter at build time (it cannot be its own
//! build-dependency), so the emitted functions that the tests and the benchmark
//! compile are checked-in files: `benches/generated/launch_singular_free.rs`,
//! `tests/generated/all_ops.rs` and `tests/generated/random.rs`. This test
//! regenerates them from the current emitter and fails if a file differs;
//! `COSTATE_BLESS=1 cargo test -p costate-codegen --test generate` rewrites
//! them. It is a separate test target from `emitted.rs` so that it builds even
//! when the checked-in files are stale or broken.

#[path = "support/sources.rs"]
mod sources;

#[test]
fn generated_files_are_current() {
    let root = env!("CARGO_MANIFEST_DIR");
    let bless = std::env::var_os("COSTATE_BLESS").is_some();
    for (path, src) in [
        (
            "benches/generated/launch_singular_free.rs",
            sources::launch_source(),
        ),
        ("tests/generated/all_ops.rs", sources::all_ops_source()),
        ("tests/generated/random.rs", sources::random_source()),
    ] {
        let file = format!("{root}/{path}");
        if bless {
            std::fs::write(&file, &src).unwrap();
        } else {
            let old = std::fs::read_to_string(&file).unwrap_or_default();
            assert!(
                old == src,
                "{path} is out of date with the emitter: rerun with COSTATE_BLESS=1"
            );
        }
    }
}
