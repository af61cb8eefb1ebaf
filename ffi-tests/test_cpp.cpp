// The C++17 wrapper lepp.hpp: RAII and moves, exceptions with status and
// message, vector getters, a lambda as mark callback (including one that
// throws), refinement with conformity and parent checks, quality, 1-based
// meshes, the panic boundary seen through the wrapper; Lepp-Delaunay:
// Mesh::from_pslg, refine_quality with every strategy, errors, the budget;
// 0.4.0: markers in the caller's corner order, markers by vertex pairs and
// boundary edges, interpolate, write + read, exterior holes, and
// refine_quality_by with a lambda criterion; set_num_threads (the same
// arrays on 2 threads as on 1).
// Built with -std=c++17 -Wall -Wextra -Wpedantic -Werror.
#undef NDEBUG
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lepp.hpp"

namespace {

int tests_passed = 0;

#define RUN(test)                       \
    do {                                \
        test();                         \
        tests_passed++;                 \
        std::printf("ok %s\n", #test);  \
        std::fflush(stdout);            \
    } while (0)

const std::vector<double> SQUARE_XY = {0, 0, 1, 0, 1, 1, 0, 1};
const std::vector<lepp::index_t> SQUARE_TRI = {0, 1, 2, 0, 2, 3};

// An n x n grid of the unit square, rising diagonals.
lepp::Mesh grid(int n, int base) {
    std::vector<double> xy;
    std::vector<lepp::index_t> tri;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) {
            xy.push_back(double(i) / n);
            xy.push_back(double(j) / n);
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            lepp::index_t a = j * (n + 1) + i + base, b = a + 1, d = a + n + 1, c = d + 1;
            tri.insert(tri.end(), {a, b, c, a, c, d});
        }
    return lepp::Mesh(xy, tri, base);
}

template <class F>
void expect_error(lepp::Status want, const std::string &part, F &&f) {
    try {
        f();
    } catch (const lepp::Error &e) {
        if (e.status() != want || std::string(e.what()).find(part) == std::string::npos) {
            std::fprintf(stderr, "got status %d (%s), message \"%s\"; wanted %d and \"%s\"\n", int(e.status()),
                         e.status_str(), e.what(), int(want), part.c_str());
            assert(false);
        }
        return;
    }
    assert(false && "no exception");
}

// Conformity in C++: orientation, symmetric neighbours, at most two
// triangles per edge, area 1 (unit square).
void assert_conforming(const lepp::Mesh &m) {
    const int base = m.index_base();
    const std::vector<double> xy = m.vertices();
    const std::vector<lepp::index_t> tri = m.triangles(), nbr = m.neighbors();
    std::map<std::pair<int, int>, int> uses;
    double area = 0;
    const auto nt = static_cast<lepp::index_t>(m.num_triangles());
    for (lepp::index_t t = 0; t < nt; t++) {
        const lepp::index_t *v = &tri[3 * t];
        auto x = [&](int k) { return xy[2 * (v[k] - base)]; };
        auto y = [&](int k) { return xy[2 * (v[k] - base) + 1]; };
        double o = (x(1) - x(0)) * (y(2) - y(0)) - (y(1) - y(0)) * (x(2) - x(0));
        assert(o > 0);
        area += o / 2;
        for (int i = 0; i < 3; i++) {
            int a = v[(i + 1) % 3], b = v[(i + 2) % 3];
            uses[{std::min(a, b), std::max(a, b)}]++;
            lepp::index_t n = nbr[3 * t + i];
            if (n == -1) continue;
            const lepp::index_t *w = &tri[3 * (n - base)];
            int back = -1;
            for (int j = 0; j < 3; j++)
                if (nbr[3 * (n - base) + j] == t + base) back = j;
            assert(back >= 0 && w[(back + 1) % 3] == b && w[(back + 2) % 3] == a);
        }
    }
    for (const auto &kv : uses) assert(kv.second <= 2);
    assert(std::fabs(area - 1.0) < 1e-12);
    m.verify();
}

void create_and_read_back() {
    assert(lepp::library_matches_header());
    lepp::Mesh m(SQUARE_XY, SQUARE_TRI);
    assert(m && m.num_vertices() == 4 && m.num_triangles() == 2 && m.index_base() == 0);
    assert(m.vertices() == SQUARE_XY);
    assert(m.triangles() == SQUARE_TRI);
    assert((m.neighbors() == std::vector<lepp::index_t>{-1, 1, -1, -1, -1, 0}));
    assert((m.triangle_parents() == std::vector<lepp::index_t>{0, 1}));
    assert((m.vertex_parents() == std::vector<lepp::index_t>{0, 0, 1, 1, 2, 2, 3, 3}));
    double buf[8];
    m.get_vertices(buf, 4);
    assert(std::memcmp(buf, SQUARE_XY.data(), sizeof buf) == 0);
    assert_conforming(m);
}

void moves_transfer_ownership() {
    lepp::Mesh a(SQUARE_XY, SQUARE_TRI);
    LeppMesh *handle = a.get();
    lepp::Mesh b(std::move(a));
    assert(!a && a.get() == nullptr && b.get() == handle);  // NOLINT(bugprone-use-after-move)
    lepp::Mesh c = grid(2, 0);
    c = std::move(b);  // c's old handle is freed here
    assert(c.get() == handle && c.num_triangles() == 2);
    // A moved-from mesh reports NULL_ARGUMENT instead of crashing.
    expect_error(LEPP_ERR_NULL_ARGUMENT, "mesh is NULL", [&] { a.mark_all(); });  // NOLINT
    LeppMesh *raw = c.release();
    lepp::Mesh d = lepp::Mesh::adopt(raw);
    assert(d.num_triangles() == 2);
}

void errors_throw_with_status_and_message() {
    expect_error(LEPP_ERR_INDEX_OUT_OF_RANGE, "triangle 1, corner 2: vertex index 9",
                 [] { lepp::Mesh m(SQUARE_XY, {0, 1, 2, 0, 2, 9}); });
    expect_error(LEPP_ERR_NON_FINITE, "vertex 1: coordinate x is NaN", [] {
        std::vector<double> xy = SQUARE_XY;
        xy[2] = std::nan("");
        lepp::Mesh m(xy, SQUARE_TRI);
    });
    expect_error(LEPP_ERR_BAD_INDEX_BASE, "index base 7", [] { lepp::Mesh m(SQUARE_XY, SQUARE_TRI, 7); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "not a multiple of 3", [] { lepp::Mesh m(SQUARE_XY, {0, 1}); });

    lepp::Mesh m(SQUARE_XY, SQUARE_TRI);
    const auto before = m.triangles();
    expect_error(LEPP_ERR_INDEX_OUT_OF_RANGE, "entry 1: triangle index 2", [&] { m.mark({0, 2}); });
    assert(m.num_marked() == 0 && m.triangles() == before);
    expect_error(LEPP_ERR_BUFFER_TOO_SMALL, "capacity 1", [&] {
        lepp::index_t small[3];
        m.get_triangles(small, 1);
    });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "expected 2 entries, got 3", [&] { m.set_triangle_markers({1, 2, 3}); });
    expect_error(LEPP_ERR_INCONSISTENT_MARKER, "marker 5 differs from marker 6",
                 [&] { m.set_edge_markers({0, 5, 0, 0, 0, 6}); });
    assert(m.edge_markers() == std::vector<std::int32_t>(6, 0));
    const lepp::Error e(LEPP_ERR_OVERLAP, "x");
    assert(std::string(e.status_str()) == lepp_status_str(LEPP_ERR_OVERLAP));
}

void lambda_callbacks() {
    lepp::Mesh m = grid(4, 1);
    std::vector<lepp::index_t> seen;
    m.mark_by([&](const double *xy, lepp::index_t t) {
        seen.push_back(t);
        return (xy[0] + xy[2] + xy[4]) / 3 < 0.5;  // left half, by centroid
    });
    assert(seen.size() == 32 && seen.front() == 1 && seen.back() == 32);
    for (std::size_t k = 0; k < seen.size(); k++) assert(seen[k] == lepp::index_t(k) + 1);
    assert(m.num_marked() == 16);

    // A throwing callback: its exception comes out, nothing is marked.
    m.clear_marks();
    try {
        m.mark_by([](const double *, lepp::index_t t) -> int {
            if (t == 5) throw std::out_of_range("stop at 5");
            return 1;
        });
        assert(false);
    } catch (const std::out_of_range &e) {
        assert(std::string(e.what()) == "stop at 5");
    }
    assert(m.num_marked() == 0);
    // A negative int aborts with LEPP_ERR_CALLBACK.
    expect_error(LEPP_ERR_CALLBACK, "returned -2 for triangle 3",
                 [&] { m.mark_by([](const double *, lepp::index_t t) { return t == 3 ? -2 : 1; }); });
    assert(m.num_marked() == 0);
}

void refine_with_stats_and_parents() {
    lepp::Mesh m = grid(4, 0);
    const std::size_t nv0 = m.num_vertices();
    std::vector<std::int32_t> regions(m.num_triangles());
    for (std::size_t t = 0; t < regions.size(); t++) regions[t] = std::int32_t(t % 4);
    m.set_triangle_markers(regions);
    m.mark({0, 7, 19});
    m.mark_near(0.9, 0.9, 0.05);
    const lepp::RefineStats s = m.refine();
    assert(s.size == sizeof s && s.complete == 1 && s.targets >= 3);
    assert(m.num_triangles() == 32 + s.bisections && m.num_vertices() == nv0 + s.new_vertices);
    assert(s.after.min_angle >= s.before.min_angle / 2);
    assert_conforming(m);

    const auto tp = m.triangle_parents();
    const auto tm = m.triangle_markers();
    for (std::size_t t = 0; t < tp.size(); t++) assert(tm[t] == regions[std::size_t(tp[t])]);
    const auto vp = m.vertex_parents();
    const auto xy = m.vertices();
    for (std::size_t v = 0; v < m.num_vertices(); v++) {
        const auto a = std::size_t(vp[2 * v]), b = std::size_t(vp[2 * v + 1]);
        if (v < nv0) {
            assert(a == v && b == v);
        } else {
            assert(a < v && b < v);
            assert(xy[2 * v] == (xy[2 * a] + xy[2 * b]) / 2 && xy[2 * v + 1] == (xy[2 * a + 1] + xy[2 * b + 1]) / 2);
        }
    }
    m.mark_all();
    m.refine_fast();
    assert(m.num_marked() == 0);
    assert_conforming(m);
}

void refine_and_coarsen_back() {
    lepp::Mesh m = grid(4, 1);
    const auto xy0 = m.vertices();
    const auto tri0 = m.triangles();
    const auto nbr0 = m.neighbors();
    std::vector<double> u(xy0.size() / 2);
    for (int round = 0; round < 3; round++) {
        m.mark_by([](const double *xy, lepp::index_t) { return xy[0] + xy[1] < 1.2; });
        m.refine_fast();
    }
    const std::size_t nv = m.num_vertices(), nt = m.num_triangles();
    const auto xy = m.vertices();
    std::vector<double> fine(nv);
    for (std::size_t v = 0; v < nv; v++) fine[v] = 2 * xy[2 * v] - xy[2 * v + 1];
    // Half of it first, with a lambda; then the rest.
    m.mark_coarsen_by([](const double *p, lepp::index_t) { return p[0] < 0.5; });
    assert(m.num_coarsen_marked() > 0);
    lepp::CoarsenStats s = m.coarsen();
    assert(s.size == sizeof s && s.complete == 1 && s.triangles_before == nt && s.triangles_after == m.num_triangles());
    assert(s.vertices_removed > 0 && s.levels >= 1);
    const auto origin = m.vertex_origins();
    const auto coarse = m.restrict_p1(fine);
    for (std::size_t v = 0; v < m.num_vertices(); v++) assert(coarse[v] == fine[std::size_t(origin[v] - 1)]);
    const auto target = m.triangle_targets();
    assert(target.size() == nt);
    for (auto g : target) assert(g >= 1 && std::size_t(g) <= m.num_triangles());
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "P1 field", [&] { m.restrict_p1(std::vector<double>(3)); });
    expect_error(LEPP_ERR_INDEX_OUT_OF_RANGE, "triangle index 0", [&] { m.mark_coarsen({0}); });
    expect_error(LEPP_ERR_CALLBACK, "", [&] { m.mark_coarsen_by([](const double *, lepp::index_t) { return -1; }); });
    assert(m.num_coarsen_marked() == 0);
    m.mark_coarsen_all();
    m.coarsen();
    assert(m.vertices() == xy0 && m.triangles() == tri0 && m.neighbors() == nbr0);
    assert_conforming(m);
}

void quality_and_clone() {
    lepp::Mesh m(SQUARE_XY, SQUARE_TRI, 0);
    lepp::Mesh c = m.clone();
    c.mark_all();
    c.refine_fast();
    assert(m.num_triangles() == 2 && c.num_triangles() > 2);
    const lepp::Quality q = m.quality();
    assert(q.size == sizeof q && q.num_triangles == 2);
    assert(std::fabs(q.min_angle.min - 45) < 1e-12 && std::fabs(q.total_area - 1) < 1e-15);
    const lepp::Quality qc = c.quality();
    assert(std::fabs(qc.total_area - 1) < 1e-15 && qc.min_angle.min >= 22.5);
}

void one_based_mesh() {
    lepp::Mesh m = grid(2, 1);
    assert(m.index_base() == 1);
    m.mark({1, 8});
    m.refine_fast();
    for (lepp::index_t v : m.triangles()) assert(v >= 1 && std::size_t(v) <= m.num_vertices());
    for (lepp::index_t n : m.neighbors()) assert(n == -1 || (n >= 1 && std::size_t(n) <= m.num_triangles()));
    for (lepp::index_t p : m.triangle_parents()) assert(p >= 1 && p <= 8);
    expect_error(LEPP_ERR_INDEX_OUT_OF_RANGE, "entry 1: triangle index 0", [&] { m.mark({0}); });
    assert_conforming(m);
}

#if defined(LEPP_TEST_EXPORTS)
// Needs lepp_debug_panic: only a library built with the test-exports feature has it.
void panic_boundary_through_the_wrapper() {
    lepp::Mesh m(SQUARE_XY, SQUARE_TRI);
    std::fprintf(stderr, "(test_cpp: a deliberate panic message follows)\n");
    assert(lepp_debug_panic(m.get()) == LEPP_ERR_INTERNAL);
    expect_error(LEPP_ERR_INTERNAL, "poisoned", [&] { m.mark_all(); });
    // The destructor still frees the poisoned handle.
}
#endif

// The square [0,1]^2 with a diamond hole, markers 1 (outer) and 2 (hole).
lepp::Mesh square_with_diamond(int base) {
    const std::vector<double> xy = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.25, 0.75, 0.5, 0.5, 0.75, 0.25, 0.5};
    std::vector<lepp::index_t> seg = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
    for (auto &v : seg) v += base;
    return lepp::Mesh::from_pslg(xy, seg, {1, 1, 1, 1, 2, 2, 2, 2}, {0.5, 0.5}, {0.1, 0.1, 3, 0.01}, base);
}

void pslg_and_quality_refinement() {
    for (std::int32_t strategy : {LEPP_STRATEGY_IMPROVED, LEPP_STRATEGY_ORIGINAL, LEPP_STRATEGY_CENTROID}) {
        lepp::Mesh m = square_with_diamond(1);
        assert(m.index_base() == 1 && m.num_vertices() == 8 && m.num_triangles() == 8);
        lepp::QualityParams p = lepp::quality_params(30);
        p.strategy = strategy;
        const lepp::QualityStats s = m.refine_quality(p);
        assert(s.size == sizeof s && s.complete == 1 && s.bad_left == 0 && s.budget_exhausted == 0);
        assert(strategy != LEPP_STRATEGY_CENTROID || s.centroids > 0);
        const lepp::Quality q = m.quality();
        assert(q.min_angle.min >= 30 - 1e-9 && q.area.max <= 0.01);
        assert(std::fabs(q.total_area - 0.875) < 1e-12);
        for (std::int32_t r : m.triangle_markers()) assert(r == 3);
        const auto nbr = m.neighbors();
        const auto em = m.edge_markers();
        for (std::size_t k = 0; k < nbr.size(); k++) assert((nbr[k] == -1) == (em[k] != 0));
        m.verify();
        // Lepp-Bisection afterwards.
        m.mark_all();
        const lepp::RefineStats r = m.refine();
        assert(r.complete == 1 && r.after.min_angle >= q.min_angle.min / 2);
        m.verify();
    }
    // Defaults: 20 degrees.
    lepp::Mesh d = square_with_diamond(0);
    assert(d.refine_quality().complete == 1 && d.quality().min_angle.min >= 20 - 1e-9);
}

void pslg_errors_and_budget() {
    const std::vector<double> sq = {0, 0, 1, 0, 1, 1, 0, 1};
    expect_error(LEPP_ERR_SEGMENTS_CROSS, "segments 4 and 5 cross",
                 [&] { lepp::Mesh::from_pslg(sq, {0, 1, 1, 2, 2, 3, 3, 0, 0, 2, 1, 3}); });
    expect_error(LEPP_ERR_SEGMENT_THROUGH_POINT, "segment 1 passes through point 5", [&] {
        std::vector<double> xy = sq;
        xy.insert(xy.end(), {0.5, 0.0});
        lepp::Mesh::from_pslg(xy, {1, 2, 2, 3, 3, 4, 4, 1}, {}, {}, {}, 1);
    });
    expect_error(LEPP_ERR_UNBOUNDED_DOMAIN, "enclose no area", [&] { lepp::Mesh::from_pslg(sq, {0, 1, 1, 2}); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "2 segments but 1 segment markers",
                 [&] { lepp::Mesh::from_pslg(sq, {0, 1, 1, 2}, {7}); });
    // No segments: the convex hull.
    lepp::Mesh hull = lepp::Mesh::from_pslg(sq, {});
    assert(hull.num_triangles() == 2);

    lepp::Mesh m = square_with_diamond(0);
    const auto before = m.triangles();
    lepp::QualityParams p = lepp::quality_params(61);
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "min_angle_deg = 61", [&] { m.refine_quality(p); });
    assert(m.triangles() == before);
    p = lepp::quality_params(30);
    p.max_new_vertices = 4;
    const lepp::QualityStats s = m.refine_quality(p);
    assert(s.complete == 0 && s.budget_exhausted == 1 && s.new_vertices == 4 && s.bad_left > 0);
    assert(m.num_vertices() == 8 + 4);
    m.verify();
}

}  // namespace

// Budgets: a size limit, a lambda that cancels, a lambda that throws.
void budgets_and_progress() {
    lepp::Mesh m = grid(16, 0);
    const std::size_t nt0 = m.num_triangles();
    m.mark_all();
    lepp::Budget b = lepp::budget();
    b.max_triangles = nt0 + 50;
    lepp::RefineStats s = m.refine(b);
    assert(s.stop == LEPP_STOP_SIZE_LIMIT && s.complete == 0 && m.num_triangles() <= nt0 + 50);
    m.verify();

    int calls = 0;
    b = lepp::budget();
    b.progress_interval = 5;
    s = m.refine(b, [&](const lepp::Progress &p) {
        assert(p.num_triangles > nt0);
        return ++calls < 2;
    });
    assert(s.stop == LEPP_STOP_CANCELLED && calls == 2 && s.new_vertices == 9);
    m.verify();

    bool thrown = false;
    try {
        m.refine(b, [](const lepp::Progress &) -> bool { throw std::runtime_error("stop here"); });
    } catch (const std::runtime_error &e) {
        thrown = std::string(e.what()) == "stop here";
    }
    assert(thrown);
    m.verify();
    s = m.refine(lepp::budget());
    assert(s.stop == LEPP_STOP_FINISHED && s.complete == 1 && m.num_marked() == 0);

    lepp::QualityParams p = lepp::quality_params(30);
    p.max_area = 1e-4;
    b = lepp::budget();
    b.max_vertices = m.num_vertices() + 10;
    lepp::QualityStats q = m.refine_quality(p, b);
    assert(q.stop == LEPP_STOP_SIZE_LIMIT && q.new_vertices <= 10);
    q = m.refine_quality(p, lepp::budget(), [](const lepp::Progress &) { return true; });
    assert(q.stop == LEPP_STOP_FINISHED && q.complete == 1);
}

void convex_hull_flag() {
    const std::vector<double> xy = {0, 0, 1, 0, 1, 1, 0, 1, 0.2, 0.5, 0.8, 0.5};
    expect_error(LEPP_ERR_UNBOUNDED_DOMAIN, "", [&] { lepp::Mesh::from_pslg(xy, {4, 5}, {7}); });
    lepp::Mesh m = lepp::Mesh::from_pslg(xy, {4, 5}, {7}, {}, {}, 0, true);
    assert(m.num_vertices() == 6 && m.num_triangles() > 0);
    m.verify();
}

void write_files() {
    lepp::Mesh m = grid(2, 0);
    const std::string path = "/tmp/lepp-cpp-write-" + std::to_string(std::rand()) + ".vtu";
    m.write(path);
    std::FILE *f = std::fopen(path.c_str(), "r");
    assert(f != nullptr);
    char head[6] = {0};
    assert(std::fread(head, 1, 5, f) == 5 && std::string(head) == "<?xml");
    std::fclose(f);
    std::remove(path.c_str());
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "unknown output format", [&] { m.write("/tmp/mesh.stl"); });
    expect_error(LEPP_ERR_IO, "no-such-dir/m.vtk", [&] { m.write("/tmp/no-such-dir/m.vtk"); });
}


// Side of the unit square a segment lies on: 1 bottom, 2 right, 3 top,
// 4 left, 0 none (exact: grid coordinates are dyadic).
int square_side(const double *p, const double *q) {
    if (p[1] == 0 && q[1] == 0) return 1;
    if (p[0] == 1 && q[0] == 1) return 2;
    if (p[1] == 1 && q[1] == 1) return 3;
    if (p[0] == 0 && q[0] == 0) return 4;
    return 0;
}

// How many edge markers of `m` differ from the side their edge lies on.
std::size_t markers_off_sides(const lepp::Mesh &m) {
    const int base = m.index_base();
    const auto xy = m.vertices();
    const auto tri = m.triangles();
    const auto em = m.edge_markers();
    std::size_t off = 0;
    for (std::size_t t = 0; t < m.num_triangles(); t++)
        for (int k = 0; k < 3; k++) {
            const double *p = &xy[2 * std::size_t(tri[3 * t + (k + 1) % 3] - base)];
            const double *q = &xy[2 * std::size_t(tri[3 * t + (k + 2) % 3] - base)];
            off += em[3 * t + std::size_t(k)] != square_side(p, q);
        }
    return off;
}

// scikit-fem sorts each triangle's corners, so half arrive clockwise; the
// markers computed in that corner order must land on the right edges.
void markers_in_the_callers_corner_order() {
    const int n = 4, base = 1;
    std::vector<double> xy;
    std::vector<lepp::index_t> tri;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i <= n; i++) xy.insert(xy.end(), {double(i) / n, double(j) / n});
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            lepp::index_t a = j * (n + 1) + i + base, b = a + 1, d = a + n + 1, c = d + 1;
            tri.insert(tri.end(), {a, c, b, a, d, c});  // sorted corners: a < b < c, a < c < d
        }
    const std::size_t nt = tri.size() / 3;
    std::vector<std::int32_t> em(3 * nt);
    std::vector<lepp::index_t> want_flipped;
    for (std::size_t t = 0; t < nt; t++) {
        lepp::index_t *c = &tri[3 * t];
        if (c[0] > c[1]) std::swap(c[0], c[1]);
        if (c[1] > c[2]) std::swap(c[1], c[2]);
        if (c[0] > c[1]) std::swap(c[0], c[1]);
        const double *p[3];
        for (int i = 0; i < 3; i++) p[i] = &xy[2 * std::size_t(c[i] - base)];
        if ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]) < 0)
            want_flipped.push_back(lepp::index_t(t) + base);
        for (int i = 0; i < 3; i++) em[3 * t + std::size_t(i)] = square_side(p[(i + 1) % 3], p[(i + 2) % 3]);
    }
    assert(!want_flipped.empty() && want_flipped.size() < nt);
    std::vector<std::int32_t> regions(nt, 9);
    lepp::Mesh m = lepp::Mesh::with_markers(xy, tri, em, regions, base);
    assert(m.index_base() == 1 && m.num_triangles() == nt);
    assert(markers_off_sides(m) == 0);
    assert(m.num_flipped_input() == want_flipped.size() && m.flipped_input() == want_flipped);
    assert(m.triangle_markers() == regions);
    m.mark_all();
    m.refine_fast();
    assert(markers_off_sides(m) == 0);
    m.verify();
    // The trap this avoids: the same markers through set_edge_markers land
    // wrong on the flipped triangles (or are refused as inconsistent).
    lepp::Mesh plain(xy, tri, base);
    assert(plain.num_flipped_input() == want_flipped.size());
    try {
        plain.set_edge_markers(em);
        assert(markers_off_sides(plain) > 0);
    } catch (const lepp::Error &e) {
        assert(e.status() == LEPP_ERR_INCONSISTENT_MARKER);
    }
    // Empty markers: none. From a PSLG: nothing flipped.
    lepp::Mesh none = lepp::Mesh::with_markers(xy, tri, {}, {}, base);
    assert(none.edge_markers() == std::vector<std::int32_t>(3 * nt, 0));
    assert(lepp::Mesh::from_pslg(SQUARE_XY, {}).flipped_input().empty());
    // Bad input: counts (the wrapper), a conflict (lepp, in the caller's order).
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "32 triangles but 5 edge markers",
                 [&] { lepp::Mesh::with_markers(xy, tri, {1, 2, 3, 4, 5}, {}, base); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "32 triangles but 1 triangle markers",
                 [&] { lepp::Mesh::with_markers(xy, tri, em, {1}, base); });
    expect_error(LEPP_ERR_INCONSISTENT_MARKER, "marker 5 differs from marker 6",
                 [] { lepp::Mesh::with_markers(SQUARE_XY, SQUARE_TRI, {0, 5, 0, 0, 0, 6}); });
}

void markers_by_vertex_pairs() {
    lepp::Mesh m = grid(2, 1);
    // Vertex (i, j) is j*3 + i + 1: bottom 1-2-3, right 3-6-9, top 7-8-9, left 1-4-7.
    const std::vector<lepp::index_t> edges = {1, 2, 3, 2, 3, 6, 9, 6, 8, 9, 7, 8, 4, 7, 1, 4};
    const std::vector<std::int32_t> ids = {1, 1, 2, 2, 3, 3, 4, 4};
    m.set_edge_markers_by_vertices(edges, ids);
    assert(markers_off_sides(m) == 0);
    for (int round = 0; round < 2; round++) {
        m.mark_all();
        m.refine_fast();
    }
    assert(markers_off_sides(m) == 0);
    const lepp::BoundaryEdges b = m.boundary_edges();
    assert(m.num_boundary_edges() == 16 && b.edges.size() == 32 && b.markers.size() == 16);
    const auto xy = m.vertices();
    for (std::size_t k = 0; k < 16; k++) {
        const double *p = &xy[2 * std::size_t(b.edges[2 * k] - 1)], *q = &xy[2 * std::size_t(b.edges[2 * k + 1] - 1)];
        assert(b.markers[k] != 0 && b.markers[k] == square_side(p, q));
        // The domain on the left: the centre (0.5, 0.5) is left of p -> q.
        assert((q[0] - p[0]) * (0.5 - p[1]) - (q[1] - p[1]) * (0.5 - p[0]) > 0);
    }
    // Round trip: the boundary edges with new ids, set back by vertex pairs.
    std::vector<std::int32_t> ids2(16);
    for (std::size_t k = 0; k < 16; k++) ids2[k] = 10 + b.markers[k];
    m.set_edge_markers_by_vertices(b.edges, ids2);
    assert(m.boundary_edges().markers == ids2);
    expect_error(LEPP_ERR_BUFFER_TOO_SMALL, "", [&] {
        std::vector<lepp::index_t> e(30);
        m.get_boundary_edges(e.data(), nullptr, 15);
    });
    // Bad pairs change nothing.
    const auto before = m.edge_markers();
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "(1, 9)", [&] { m.set_edge_markers_by_vertices({1, 10, 1, 9}, {5, 5}); });
    expect_error(LEPP_ERR_INDEX_OUT_OF_RANGE, "vertex index", [&] { m.set_edge_markers_by_vertices({1, 1000}, {5}); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "2 edges but 1 markers",
                 [&] { m.set_edge_markers_by_vertices({1, 2, 2, 3}, {5}); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "not a multiple of 2", [&] { m.set_edge_markers_by_vertices({1}, {}); });
    assert(m.edge_markers() == before);
}

double linear(double x, double y) { return 3 * x - 2 * y + 0.5; }

void interpolate_carries_a_linear_field() {
    lepp::Mesh m = grid(3, 0);
    const auto xy0 = m.vertices();
    const std::size_t nv0 = m.num_vertices();
    std::vector<double> u0(2 * nv0), s0(nv0);
    for (std::size_t v = 0; v < nv0; v++) {
        u0[2 * v] = linear(xy0[2 * v], xy0[2 * v + 1]);
        u0[2 * v + 1] = 5 * u0[2 * v];
        s0[v] = u0[2 * v];
    }
    m.mark({0, 5, 11});
    m.refine_fast();
    const std::size_t nv = m.num_vertices();
    assert(nv > nv0);
    const auto xy = m.vertices();
    const auto u = m.interpolate(u0, 2);
    const auto s = m.interpolate(s0);
    assert(u.size() == 2 * nv && s.size() == nv);
    for (std::size_t v = 0; v < nv; v++) {
        assert(std::fabs(u[2 * v] - linear(xy[2 * v], xy[2 * v + 1])) < 1e-12);
        assert(std::fabs(u[2 * v + 1] - 5 * u[2 * v]) < 1e-12);
        assert(s[v] == u[2 * v]);
    }
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "before the last refine", [&] { m.interpolate(u0, 1); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "num_components = 0", [&] { m.interpolate(u0, 0); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "not a multiple of 3", [&] { m.interpolate(u0, 3); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "before the last refine", [&] { m.interpolate({}); });
}

void read_what_was_written() {
    lepp::Mesh m = grid(3, 0);
    m.mark({4});
    m.refine_fast();
    char dir[] = "/tmp/lepp-cpp-read-XXXXXX";
    assert(mkdtemp(dir) != nullptr);
    const std::string d = dir;
    for (const char *ext : {"vtk", "vtu", "msh", "node"}) {
        const std::string path = d + "/mesh." + ext;
        m.write(path);
        const lepp::Mesh r = lepp::Mesh::read(path, 1);
        assert(r.index_base() == 1 && r.num_vertices() == m.num_vertices() && r.num_triangles() == m.num_triangles());
        assert(r.vertices() == m.vertices());
        auto tri = m.triangles();
        for (auto &v : tri) v += 1;
        assert(r.triangles() == tri);
        r.verify();
        std::remove(path.c_str());
    }
    std::remove((d + "/mesh.ele").c_str());
    // Faults, each with its status and lepp's message.
    expect_error(LEPP_ERR_IO, "missing.vtk", [&] { lepp::Mesh::read(d + "/missing.vtk"); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "unknown input format", [&] { lepp::Mesh::read(d + "/mesh.stl"); });
    const std::string bad = d + "/bad.node";
    std::FILE *f = std::fopen(bad.c_str(), "w");
    assert(f != nullptr);
    std::fputs("3 2 0 0\n1 0 0\n2 1 zero\n", f);
    std::fclose(f);
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "bad.node:3:", [&] { lepp::Mesh::read(bad); });
    std::remove(bad.c_str());
    expect_error(LEPP_ERR_BAD_INDEX_BASE, "", [&] { lepp::Mesh::read(bad, 2); });
    assert(rmdir(dir) == 0);
}

void hole_points_outside_the_domain() {
    const std::vector<lepp::index_t> seg = {1, 2, 2, 3, 3, 4, 4, 1};
    const std::vector<double> holes = {3, 0.5, 0.5, 2};
    expect_error(LEPP_ERR_SEED_OUTSIDE_DOMAIN, "",
                 [&] { lepp::Mesh::from_pslg(SQUARE_XY, seg, {}, holes, {}, 1); });
    lepp::Mesh m =
        lepp::Mesh::from_pslg_with_flags(SQUARE_XY, seg, {}, holes, {}, 1, LEPP_PSLG_IGNORE_EXTERIOR_HOLES);
    assert(m.num_triangles() == 2 && m.num_exterior_holes() == 2);
    assert((m.exterior_holes() == std::vector<lepp::index_t>{1, 2}));
    expect_error(LEPP_ERR_BUFFER_TOO_SMALL, "", [&] {
        lepp::index_t one[1];
        m.get_exterior_holes(one, 1);
    });
    // Without the flag nothing is listed; an unknown bit is refused.
    assert(lepp::Mesh::from_pslg(SQUARE_XY, seg, {}, {}, {}, 1).exterior_holes().empty());
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "unknown bits 0x4",
                 [&] { lepp::Mesh::from_pslg_with_flags(SQUARE_XY, seg, {}, holes, {}, 1, 4); });
}

double area_of(const double *xy) {
    return ((xy[2] - xy[0]) * (xy[5] - xy[1]) - (xy[3] - xy[1]) * (xy[4] - xy[0])) / 2;
}

// "Area above 0.002 within 0.2 of (0.25, 0.25)" as a size function.
bool fine_near_corner(const double *xy, std::int32_t) {
    const double cx = (xy[0] + xy[2] + xy[4]) / 3 - 0.25, cy = (xy[1] + xy[3] + xy[5]) / 3 - 0.25;
    return cx * cx + cy * cy < 0.04 && area_of(xy) > 0.002;
}

void refine_quality_by_a_criterion() {
    lepp::Mesh m = grid(4, 0);
    std::vector<std::int32_t> regions(m.num_triangles(), 3);
    m.set_triangle_markers(regions);
    std::size_t calls = 0;
    bool regions_seen = true;
    const lepp::QualityStats s = m.refine_quality_by(lepp::quality_params(25), [&](const double *xy, std::int32_t r) {
        calls++;
        regions_seen = regions_seen && r == 3;
        return fine_near_corner(xy, r);
    });
    assert(s.size == sizeof s && s.complete == 1 && s.bad_left == 0 && calls > 0 && regions_seen);
    assert_conforming(m);
    // The bound is reached near the point, and only there.
    const auto xy = m.vertices();
    const auto tri = m.triangles();
    double max_area = 0;
    for (std::size_t t = 0; t < m.num_triangles(); t++) {
        double c[6];
        for (int k = 0; k < 3; k++) {
            c[2 * k] = xy[2 * std::size_t(tri[3 * t + std::size_t(k)])];
            c[2 * k + 1] = xy[2 * std::size_t(tri[3 * t + std::size_t(k)]) + 1];
        }
        assert(!fine_near_corner(c, 3));
        max_area = std::max(max_area, area_of(c));
    }
    assert(max_area > 0.01);
    assert(m.quality().min_angle.min >= 25 - 1e-9);

    // Within a budget; the budget's own progress callback is still called.
    lepp::Mesh b = grid(4, 0);
    lepp::Budget budget = lepp::budget();
    budget.max_vertices = b.num_vertices() + 5;
    int progress_calls = 0;
    budget.progress = [](const LeppProgress *, void *user) -> int {
        ++*static_cast<int *>(user);
        return 0;
    };
    budget.user = &progress_calls;
    budget.progress_interval = 1;
    lepp::QualityStats q = b.refine_quality_by(lepp::quality_params(25), budget, fine_near_corner);
    assert(q.stop == LEPP_STOP_SIZE_LIMIT && q.complete == 0 && q.new_vertices <= 5 && progress_calls > 0);
    b.verify();

    // Bad parameters: nothing touched.
    const auto before = b.triangles();
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "min_angle_deg = 61",
                 [&] { b.refine_quality_by(lepp::quality_params(61), fine_near_corner); });
    assert(b.triangles() == before);
    // A throwing criterion: its exception comes out, the mesh stays valid.
    bool thrown = false;
    try {
        b.refine_quality_by(lepp::quality_params(20), [](const double *, std::int32_t) -> bool {
            throw std::runtime_error("criterion failed");
        });
    } catch (const std::runtime_error &e) {
        thrown = std::string(e.what()) == "criterion failed";
    }
    assert(thrown);
    b.verify();
}

// Parts of a grid in strips, refined on 2 threads: the union is the serial
// refinement (same triangle count, same vertices), the interface is listed
// on both sides, and bad partitions throw with their message.
void partitioned_refinement_on_threads() {
    lepp::Mesh whole = grid(10, 1);
    const std::size_t nt = whole.num_triangles();
    std::vector<double> xy = whole.vertices();
    std::vector<lepp::index_t> tri = whole.triangles();
    std::vector<std::int32_t> part_of(nt);
    for (std::size_t t = 0; t < nt; t++) {
        double x = 0;
        for (int k = 0; k < 3; k++) x += xy[2 * std::size_t(tri[3 * t + k] - 1)] / 3;
        part_of[t] = std::min(2, int(x * 2.5));  // strips of 4 cells: diagonals shared
    }
    std::vector<lepp::Mesh> parts;
    for (int r = 0; r < 3; r++) parts.push_back(whole.extract_part(part_of, r));
    assert(parts[1].partition_rank() == 1 && whole.partition_rank() == -1);
    assert(!parts[1].neighbor_ranks().empty());
    whole.mark_all();
    whole.refine();
    for (lepp::Mesh &p : parts) p.mark_all();
    LeppPartStats st = lepp::refine_parts(parts, 2);
    assert(st.bisections > 0 && st.rounds >= 1);
    lepp::Mesh joined = lepp::merge_parts(parts);
    joined.verify();
    assert(joined.num_triangles() == whole.num_triangles() && joined.num_vertices() == whole.num_vertices());
    // Each shared edge of part 0 with part 1, by global ids, is one of part 1's.
    auto ids0 = parts[0].global_ids(), ids1 = parts[1].global_ids();
    auto e0 = parts[0].shared_edges(), e1 = parts[1].shared_edges();
    std::vector<std::pair<std::uint64_t, std::uint64_t>> a, b;
    for (std::size_t k = 0; k < e0.ranks.size(); k++)
        if (e0.ranks[k] == 1) a.emplace_back(ids0[e0.edges[2 * k] - 1], ids0[e0.edges[2 * k + 1] - 1]);
    for (std::size_t k = 0; k < e1.ranks.size(); k++)
        if (e1.ranks[k] == 0) b.emplace_back(ids1[e1.edges[2 * k] - 1], ids1[e1.edges[2 * k + 1] - 1]);
    assert(!a.empty() && a == b);
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "part 0 of a partitioned mesh", [&] { parts[0].refine(); });
    expect_error(LEPP_ERR_PARTITION, "same global id", [&] {
        lepp::Mesh m = grid(1, 0);
        m.set_partition(0, {1, 2, 2, 3}, {}, {});
    });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "2 shared edges but 1 ranks", [&] {
        lepp::Mesh m = grid(1, 0);
        m.set_partition(0, {1, 2, 3, 4}, {0, 1, 1, 3}, {1});
    });
}

// Every array a refine writes, for comparing two meshes bit for bit.
struct AllArrays {
    std::vector<double> xy;
    std::vector<lepp::index_t> tri, nbr, tparent, vparent;
    std::vector<std::int32_t> emark, tmark;
    bool operator==(const AllArrays &o) const {
        // Coordinates compared as bytes: bit-identical, not just ==.
        return xy.size() == o.xy.size() && std::memcmp(xy.data(), o.xy.data(), xy.size() * sizeof(double)) == 0 &&
               tri == o.tri && nbr == o.nbr && tparent == o.tparent && vparent == o.vparent && emark == o.emark &&
               tmark == o.tmark;
    }
};

AllArrays all_arrays(const lepp::Mesh &m) {
    return {m.vertices(),       m.triangles(),    m.neighbors(),       m.triangle_parents(),
            m.vertex_parents(), m.edge_markers(), m.triangle_markers()};
}

// Mesh::set_num_threads / num_threads: 1 by default, a rejected count throws
// and leaves the setting, clone() copies it; refine-all of a 31,250-triangle
// grid and then three quarters of the 62,500 give the same arrays on 2
// threads as on 1. Both calls take the threaded path: it needs 16,384 marks
// or more, on at least half the mesh's triangles.
void threads_on_one_mesh() {
    lepp::Mesh one = grid(125, 1);
    assert(one.num_triangles() == 31250);
    assert(one.num_threads() == 1);
    lepp::Mesh two = one.clone();
    two.set_num_threads(2);
    assert(two.num_threads() == 2 && one.num_threads() == 1);
    for (int bad : {0, -1, LEPP_MAX_THREADS + 1}) {
        expect_error(LEPP_ERR_INVALID_ARGUMENT, "the thread count must be 1 to 256, not " + std::to_string(bad),
                     [&] { two.set_num_threads(bad); });
        assert(two.num_threads() == 2);
    }
    two.set_num_threads(LEPP_MAX_THREADS);
    assert(two.num_threads() == LEPP_MAX_THREADS);
    two.set_num_threads(2);
    assert(two.clone().num_threads() == 2);
    {
        lepp::Mesh moved = one.clone();
        lepp::Mesh taken = std::move(moved);
        assert(taken.num_threads() == 1 && moved.num_threads() == 0);  // NOLINT(bugprone-use-after-move)
        expect_error(LEPP_ERR_NULL_ARGUMENT, "lepp_mesh_set_num_threads: mesh is NULL",
                     [&] { moved.set_num_threads(2); });
    }

    one.mark_all();
    two.mark_all();
    lepp::RefineStats s1 = one.refine();
    assert(!(all_arrays(one) == all_arrays(two)));  // the comparison tells meshes apart
    lepp::RefineStats s2 = two.refine();
    assert(s1.targets == 31250 && s2.targets == 31250);
    assert(s1.bisections == s2.bisections && s1.new_vertices == s2.new_vertices);
    assert(all_arrays(one) == all_arrays(two));
    assert_conforming(two);

    auto three_quarters = [](const double *xy, lepp::index_t) { return xy[0] + xy[2] + xy[4] < 2.25; };
    one.mark_by(three_quarters);
    two.mark_by(three_quarters);
    assert(two.num_marked() >= 20000 && 10 * two.num_marked() >= 6 * two.num_triangles());
    assert(one.num_marked() == two.num_marked());
    one.refine_fast();
    two.refine_fast();
    assert(all_arrays(one) == all_arrays(two));
    assert_conforming(two);
    assert(two.num_threads() == 2);
}

// The tetrahedral mesh through the wrapper: a Kuhn cube of 2^3 cells,
// refined in rounds near a corner (faces shared by at most two tetrahedra,
// volume kept, P1 data exact), markers, a lambda as mark callback (and one
// that throws), errors with their status, moves.
void tetmesh_through_the_wrapper() {
    const int n = 2;
    std::vector<double> xyz;
    std::vector<lepp::index_t> tets;
    for (int i = 0; i <= n; i++)
        for (int j = 0; j <= n; j++)
            for (int k = 0; k <= n; k++) xyz.insert(xyz.end(), {double(i) / n, double(j) / n, double(k) / n});
    const int kuhn[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                for (const auto &t : kuhn)
                    for (int c : t)
                        tets.push_back(((i + (c >> 2)) * (n + 1) + j + ((c >> 1) & 1)) * (n + 1) + k + (c & 1) + 1);
    lepp::TetMesh m(xyz, tets, 1);
    assert(m.num_tetrahedra() == 48 && m.index_base() == 1 && m.reoriented_input().size() < 48);
    std::vector<double> u;
    for (std::size_t v = 0; v < m.num_vertices(); v++) u.push_back(xyz[3 * v] - 2 * xyz[3 * v + 1] + xyz[3 * v + 2]);
    for (int round = 0; round < 4; round++) {
        std::size_t before = m.num_tetrahedra();
        m.mark_near(0, 0, 0, 0);
        lepp::TetRefineStats st = m.refine();
        assert(st.complete == 1 && st.bisections == m.num_tetrahedra() - before && st.bisections > 0);
        assert(std::fabs(st.min_dihedral_after - 45.0) < 1e-9);
        m.verify();
        u = m.interpolate(u);
    }
    const std::vector<double> p = m.vertices();
    for (std::size_t v = 0; v < m.num_vertices(); v++)
        assert(std::fabs(u[v] - (p[3 * v] - 2 * p[3 * v + 1] + p[3 * v + 2])) < 1e-12);
    const std::vector<lepp::index_t> t = m.tetrahedra(), nb = m.neighbors();
    std::map<std::vector<lepp::index_t>, int> faces;
    double volume = 0;
    for (std::size_t e = 0; e < m.num_tetrahedra(); e++) {
        const double *q[4];
        for (int c = 0; c < 4; c++) q[c] = &p[3 * std::size_t(t[4 * e + c] - 1)];
        double a[3], b[3], d[3];
        for (int c = 0; c < 3; c++) {
            a[c] = q[1][c] - q[0][c];
            b[c] = q[2][c] - q[0][c];
            d[c] = q[3][c] - q[0][c];
        }
        double v6 = a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                    a[2] * (b[0] * d[1] - b[1] * d[0]);
        assert(v6 > 0);
        volume += v6 / 6;
        for (int i = 0; i < 4; i++) {
            std::vector<lepp::index_t> f;
            for (int c = 0; c < 4; c++)
                if (c != i) f.push_back(t[4 * e + c]);
            std::sort(f.begin(), f.end());
            assert(++faces[f] <= 2);
        }
    }
    for (std::size_t e = 0; e < m.num_tetrahedra(); e++)
        for (int i = 0; i < 4; i++) {
            std::vector<lepp::index_t> f;
            for (int c = 0; c < 4; c++)
                if (c != i) f.push_back(t[4 * e + c]);
            std::sort(f.begin(), f.end());
            assert((faces[f] == 2) == (nb[4 * e + i] != -1));
        }
    assert(std::fabs(volume - 1) < 1e-12);
    std::vector<std::int32_t> fm(4 * m.num_tetrahedra());
    for (std::size_t i = 0; i < fm.size(); i++) fm[i] = nb[i] == -1 ? 3 : 0;
    m.set_face_markers(fm);
    m.set_regions(std::vector<std::int32_t>(m.num_tetrahedra(), 9));
    m.mark_by([](const double *q, lepp::index_t) { return q[0] + q[3] + q[6] + q[9] < 0.5; });
    assert(m.num_marked() > 0);
    lepp::TetMesh c = m.clone();
    m.refine();
    for (std::int32_t r : m.regions()) assert(r == 9);
    expect_error(LEPP_ERR_INDEX_OUT_OF_RANGE, "tetrahedron index 0 out of range", [&] { m.mark({0}); });
    expect_error(LEPP_ERR_INVALID_ARGUMENT, "not a multiple of 4", [&] { lepp::TetMesh bad(xyz, {1, 2, 3}, 1); });
    expect_error(LEPP_ERR_DEGENERATE_TRIANGLE, "zero volume", [&] { lepp::TetMesh flat(xyz, {1, 2, 3, 4}, 1); });
    bool thrown = false;
    try {
        c.mark_by([](const double *, lepp::index_t) -> bool { throw std::runtime_error("stop"); });
    } catch (const std::runtime_error &e) {
        thrown = std::string(e.what()) == "stop";
    }
    assert(thrown && c.num_marked() > 0);
    lepp::TetMesh moved = std::move(c);
    assert(moved.num_marked() > 0);
}

int main() {
    RUN(create_and_read_back);
    RUN(moves_transfer_ownership);
    RUN(errors_throw_with_status_and_message);
    RUN(lambda_callbacks);
    RUN(refine_with_stats_and_parents);
    RUN(refine_and_coarsen_back);
    RUN(quality_and_clone);
    RUN(one_based_mesh);
#if defined(LEPP_TEST_EXPORTS)
    RUN(panic_boundary_through_the_wrapper);
#endif
    RUN(pslg_and_quality_refinement);
    RUN(pslg_errors_and_budget);
    RUN(budgets_and_progress);
    RUN(write_files);
    RUN(convex_hull_flag);
    RUN(markers_in_the_callers_corner_order);
    RUN(markers_by_vertex_pairs);
    RUN(interpolate_carries_a_linear_field);
    RUN(read_what_was_written);
    RUN(hole_points_outside_the_domain);
    RUN(refine_quality_by_a_criterion);
    RUN(partitioned_refinement_on_threads);
    RUN(threads_on_one_mesh);
    RUN(tetmesh_through_the_wrapper);
    std::printf("c++: %d passed, 0 failed\n", tests_passed);
    return 0;
}
