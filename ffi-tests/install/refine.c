/* An outside program: lepp only from an installed prefix. */
#include "refine_loop.h"

int main(int argc, char **argv) { return lepp_refine_loop(argc > 1 ? argv[1] : "refine") ? 1 : 0; }
