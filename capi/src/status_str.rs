//! The text of a status code (`lepp_status_str`), from the table in
//! status.rs.

use crate::boundary::ffi_boundary;
use crate::status::LeppStatus;
use std::ffi::{c_char, c_int};

/// A static, NUL-terminated description of a status (never NULL; unknown
/// values, e.g. from a newer library, give "unknown status"). The parameter is
/// an `int` so that any value is safe to pass; a `LeppStatus` converts to it.
#[no_mangle]
pub extern "C" fn lepp_status_str(status: c_int) -> *const c_char {
    ffi_boundary!(value c"internal error".as_ptr(), {
        LeppStatus::text_of(status).unwrap_or(c"unknown status").as_ptr()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    #[test]
    fn known_codes_have_their_text_and_others_say_unknown() {
        let text = |s| unsafe { CStr::from_ptr(lepp_status_str(s)) }.to_str().unwrap();
        assert_eq!(text(7), LeppStatus::ALL[7].1.to_str().unwrap());
        assert_eq!(text(LeppStatus::ALL.len() as c_int), "unknown status");
        assert_eq!(text(-1), "unknown status");
        assert_eq!(text(c_int::MAX), "unknown status");
    }
}
