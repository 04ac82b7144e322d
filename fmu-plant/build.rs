//! Links the shared library so that it exports only the fmi2* functions (see the map).
fn main() {
    let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../fmi2-export/fmi2-exports.map");
    println!("cargo:rerun-if-changed={map}");
    println!("cargo:rustc-cdylib-link-arg=-Wl,--version-script={map}");
}
