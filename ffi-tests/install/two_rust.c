/* Two Rust static libraries in one C program: the installed liblepp.a and
 * other-rust's libother_rust.a (its own std, maybe another toolchain's). */
#include <stdint.h>
#include "refine_loop.h"

uint64_t other_rust_sum(uint32_t n);
uint32_t other_rust_calls(void);

int main(void) {
    int failed = lepp_refine_loop("two-rust: lepp") ? 1 : 0;
    int ok = other_rust_sum(10) == 45 && other_rust_sum(13) == UINT64_MAX && other_rust_calls() == 2;
    /* lepp again after the other library's caught panic. */
    failed += lepp_refine_loop("two-rust: lepp after the other's panic") ? 1 : 0;
    failed += ok ? 0 : 1;
    printf("two-rust: %d passed, %d failed\n", 3 - failed, failed);
    return failed ? 1 : 0;
}
