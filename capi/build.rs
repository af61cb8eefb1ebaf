//! Gives the shared library a SONAME, which plain cargo does not, so that
//! `liblepp.so.0` can be installed and versioned like any C library. Only the
//! `cdylib` gets it; the rlib, the staticlib, tests and binaries are untouched.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let env = std::env::var("CARGO_CFG_TARGET_ENV").unwrap_or_default();
    // ELF targets with a GNU-compatible linker driver.
    if matches!(os.as_str(), "linux" | "android" | "freebsd" | "netbsd" | "openbsd" | "dragonfly") && env != "msvc" {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,liblepp.so.0");
    }
}
