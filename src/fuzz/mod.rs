//! Fuzz target bodies: each takes arbitrary bytes, must never panic, and asserts cheap
//! invariants of what it decoded (round trips, finite values). The libFuzzer campaign in
//! `fuzz/` (run by `scripts/fuzz.sh`) calls them, and `tests/fuzz_corpus.rs` replays the
//! committed corpora and crash reproducers through them on stable Rust.

mod dxl;
mod dynamics;
mod files;
mod scenario;

pub use dxl::protocol1;
pub use dynamics::dynamics_state;
pub use files::{heightmap_csv, heightmap_png, urdf};
pub use scenario::scenario_toml;

/// A target body: arbitrary bytes in, a panic on any failure.
pub type Target = fn(&[u8]);

/// Every target, by the name of its corpus directory (`fuzz/corpus/<name>/`) and libFuzzer
/// binary.
pub const TARGETS: &[(&str, Target)] = &[
    ("protocol1", protocol1),
    ("scenario_toml", scenario_toml),
    ("urdf", urdf),
    ("heightmap_csv", heightmap_csv),
    ("heightmap_png", heightmap_png),
    ("dynamics_state", dynamics_state),
];
