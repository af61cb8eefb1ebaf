/* A plugin: a shared object with liblepp.a linked in whole. It must export
 * its own function and lepp_*, nothing of Rust's std. */
#include "refine_loop.h"

int plugin_run(void) { return lepp_refine_loop("plugin"); }
