//! A second Rust static library for the link tests of ffi-tests/install:
//! it uses std's allocator, formatting, thread-locals and a caught panic
//! (rust_eh_personality, DW.ref.rust_eh_personality), the symbols a second
//! copy of std clashes on.

use std::cell::Cell;
use std::panic;

thread_local! {
    static CALLS: Cell<u32> = const { Cell::new(0) };
}

/// 0 + 1 + ... + (n - 1), computed in a Vec; n == 13 panics inside and the
/// panic is caught: returns u64::MAX.
#[no_mangle]
pub extern "C" fn other_rust_sum(n: u32) -> u64 {
    CALLS.with(|c| c.set(c.get() + 1));
    panic::set_hook(Box::new(|_| {}));
    let r = panic::catch_unwind(|| {
        let v: Vec<u64> = (0..u64::from(n)).collect();
        if n == 13 {
            panic!("{}", format!("unlucky {n}"));
        }
        v.iter().sum::<u64>()
    });
    let _ = panic::take_hook();
    r.unwrap_or(u64::MAX)
}

/// How many times other_rust_sum ran on this thread.
#[no_mangle]
pub extern "C" fn other_rust_calls() -> u32 {
    CALLS.with(Cell::get)
}
