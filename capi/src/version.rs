//! The version: of the header (constants) and of the library (`lepp_version`).

use crate::boundary::ffi_boundary;

/// Major version of this header; see `lepp_version()` for the library's.
pub const LEPP_VERSION_MAJOR: u32 = 0;
/// Minor version of this header.
pub const LEPP_VERSION_MINOR: u32 = 4;
/// Patch version of this header.
pub const LEPP_VERSION_PATCH: u32 = 0;
/// `LEPP_VERSION_MAJOR * 10000 + LEPP_VERSION_MINOR * 100 + LEPP_VERSION_PATCH`,
/// the value `lepp_version()` returns when header and library match.
pub const LEPP_VERSION: u32 = LEPP_VERSION_MAJOR * 10000 + LEPP_VERSION_MINOR * 100 + LEPP_VERSION_PATCH;

/// The library's version, `MAJOR * 10000 + MINOR * 100 + PATCH`. Compare it
/// with `LEPP_VERSION` to detect a header that does not match the library.
#[no_mangle]
pub extern "C" fn lepp_version() -> u32 {
    ffi_boundary!(value 0, { LEPP_VERSION })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_matches_cargo() {
        let v = |s: &str| s.parse::<u32>().unwrap();
        assert_eq!(LEPP_VERSION_MAJOR, v(env!("CARGO_PKG_VERSION_MAJOR")));
        assert_eq!(LEPP_VERSION_MINOR, v(env!("CARGO_PKG_VERSION_MINOR")));
        assert_eq!(LEPP_VERSION_PATCH, v(env!("CARGO_PKG_VERSION_PATCH")));
    }
}
