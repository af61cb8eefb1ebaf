// An outside C++17 program: lepp.hpp and liblepp from an installed prefix.
#include <cstdio>
#include "lepp.hpp"

int main() {
    lepp::Mesh m({0, 0, 1, 0, 1, 1, 0, 1}, {0, 1, 2, 0, 2, 3});
    for (int round = 0; round < 4; ++round) {
        m.mark_all();
        m.refine();
    }
    bool ok = m.num_triangles() == 32 && m.num_vertices() == 25;
    std::printf("cmake-cpp: %d passed, %d failed\n", ok ? 1 : 0, ok ? 0 : 1);
    return ok ? 0 : 1;
}
