// lepp.hpp: a small C++17 wrapper over the C API in lepp.h.
//
// * lepp::Mesh::from_pslg() and Mesh::refine_quality() give Lepp-Delaunay
//   quality meshes of planar straight-line graphs:
//
//     lepp::Mesh m = lepp::Mesh::from_pslg(xy, segments, markers, holes);
//     lepp::QualityParams p = lepp::quality_params(30.0);
//     lepp::QualityStats s = m.refine_quality(p);  // s.complete == 1
//
// * lepp::Mesh owns a LeppMesh handle: move-only, freed by its destructor.
// * Every failed call throws lepp::Error, which carries the LeppStatus and the
//   library's message (naming the offending index and value). A failed call
//   leaves the mesh as it was, so catching and carrying on is safe.
// * Getters return std::vector, or fill a buffer you own (pointer + capacity
//   counted in vertices or triangles, as in C; with C++20 also std::span).
// * Indices are in the mesh's index base (0 by default, 1 if you ask), exactly
//   as in the C API.
//
//     lepp::Mesh m({0, 0, 1, 0, 1, 1, 0, 1}, {0, 1, 2, 0, 2, 3});
//     m.mark_by([](const double *xy, lepp::index_t) { return xy[0] < 0.5; });
//     lepp::RefineStats s = m.refine();
//     std::vector<double> xy = m.vertices();
//
// * Since 0.4.0: Mesh::read(path), Mesh::with_markers() (edge markers in your
//   own corner order), set_edge_markers_by_vertices() and boundary_edges(),
//   interpolate() of vertex fields over a refine, from_pslg_with_flags()
//   with LEPP_PSLG_IGNORE_EXTERIOR_HOLES and exterior_holes(), and
//   refine_quality_by() with a criterion of your own:
//
//     lepp::QualityStats s = m.refine_quality_by(lepp::quality_params(25),
//         [](const double *xy, std::int32_t region) { return area(xy) > 0.01; });
//
//   Also since 0.4.0: Mesh::set_num_threads(n), Lepp-Bisection of one mesh
//   on up to n threads, with the same arrays for every n.
//
// Thread safety is that of the C API: distinct Mesh objects may be used from
// different threads at once; one Mesh may be read (const members) from
// several threads at once.

#ifndef LEPP_HPP
#define LEPP_HPP

#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if __cplusplus >= 202002L && defined(__has_include)
#if __has_include(<span>)
#include <span>
#define LEPP_HPP_HAVE_SPAN 1
#endif
#endif

#include "lepp.h"

namespace lepp {

using index_t = lepp_index_t;
using Status = LeppStatus;
using RefineStats = LeppRefineStats;
using CoarsenStats = LeppCoarsenStats;
using Quality = LeppQuality;
using QualityParams = LeppQualityParams;
using QualityStats = LeppQualityStats;
using Budget = LeppBudget;
using Progress = LeppProgress;
using TetRefineStats = LeppTetRefineStats;

/// A failed lepp call: the status and the library's message.
class Error : public std::runtime_error {
public:
    Error(Status status, const std::string &message) : std::runtime_error(message), status_(status) {}
    Status status() const noexcept { return status_; }
    /// The static description of the status, e.g. "index out of range".
    const char *status_str() const noexcept { return lepp_status_str(status_); }

private:
    Status status_;
};

/// True when the library that is linked is the one this header describes.
inline bool library_matches_header() noexcept { return lepp_version() == LEPP_VERSION; }

/// The defaults of lepp_quality_params_default(), with θ = `min_angle_deg`.
/// A budget without limits (all fields zero; see LeppBudget); set the fields you need.
inline Budget budget() noexcept {
    Budget b{};
    b.size = sizeof b;
    return b;
}

inline QualityParams quality_params(double min_angle_deg = 20.0) noexcept {
    QualityParams p;
    lepp_quality_params_default(&p);
    p.min_angle_deg = min_angle_deg;
    return p;
}

namespace detail {

/// The last message of `mesh` (or of this thread, for NULL).
inline std::string last_error(const LeppMesh *mesh) {
    std::size_t n = lepp_mesh_last_error(mesh, nullptr, 0);
    std::vector<char> buf(n + 1, '\0');
    lepp_mesh_last_error(mesh, buf.data(), buf.size());
    return std::string(buf.data(), n);
}

inline void check(Status status, const LeppMesh *mesh) {
    if (status != LEPP_OK) throw Error(status, last_error(mesh));
}

/// The last message of a tetrahedral `mesh` (or of this thread, for NULL).
inline std::string tet_last_error(const LeppTetMesh *mesh) {
    std::size_t n = lepp_tetmesh_last_error(mesh, nullptr, 0);
    std::vector<char> buf(n + 1, '\0');
    lepp_tetmesh_last_error(mesh, buf.data(), buf.size());
    return std::string(buf.data(), n);
}

inline void check_tet(Status status, const LeppTetMesh *mesh) {
    if (status != LEPP_OK) throw Error(status, tet_last_error(mesh));
}

}  // namespace detail

/// The boundary edges of a mesh (Mesh::boundary_edges()): `edges` 2 vertex
/// indices per edge (the mesh's base, the domain on the left), `markers` one
/// per edge.
struct BoundaryEdges {
    std::vector<index_t> edges;
    std::vector<std::int32_t> markers;
};

/// A triangle mesh owned by lepp. Move-only.
class Mesh {
public:
    /// From flat arrays: `xy` = x0, y0, x1, y1, ...; `triangles` = 3 vertex
    /// indices per triangle counted from `index_base` (0 or 1).
    Mesh(const double *xy, std::size_t num_vertices, const index_t *triangles, std::size_t num_triangles,
         int index_base = 0) {
        LeppMesh *m = nullptr;
        detail::check(lepp_mesh_from_triangles(xy, num_vertices, triangles, num_triangles, index_base, &m), nullptr);
        mesh_ = m;
    }

    Mesh(const std::vector<double> &xy, const std::vector<index_t> &triangles, int index_base = 0)
        : Mesh(flat_size_checked(xy.size(), 2, "xy"), xy, triangles, index_base) {}

    /// The constrained Delaunay triangulation of a planar straight-line graph
    /// (see lepp_mesh_from_pslg): `xy` = x0, y0, ...; `segments` = 2 point
    /// indices per segment counted from `index_base`; `segment_markers` one
    /// per segment or empty (all 0); `holes` x, y pairs; `regions` 4 numbers
    /// each (x, y, region id, max area); `convex_hull`: mesh the points'
    /// convex hull (LEPP_PSLG_CONVEX_HULL, Triangle's -c). Throws
    /// lepp::Error on a bad PSLG.
    static Mesh from_pslg(const std::vector<double> &xy, const std::vector<index_t> &segments,
                          const std::vector<std::int32_t> &segment_markers = {},
                          const std::vector<double> &holes = {}, const std::vector<double> &regions = {},
                          int index_base = 0, bool convex_hull = false) {
        return from_pslg_with_flags(xy, segments, segment_markers, holes, regions, index_base,
                                    convex_hull ? LEPP_PSLG_CONVEX_HULL : 0u);
    }

    /// from_pslg() with `flags`, a bitwise OR of LEPP_PSLG_CONVEX_HULL and
    /// LEPP_PSLG_IGNORE_EXTERIOR_HOLES (hole points outside the domain are
    /// ignored, as Triangle does, and listed by exterior_holes()); see
    /// lepp_mesh_from_pslg_with_flags. An unknown bit throws lepp::Error.
    static Mesh from_pslg_with_flags(const std::vector<double> &xy, const std::vector<index_t> &segments,
                                     const std::vector<std::int32_t> &segment_markers,
                                     const std::vector<double> &holes, const std::vector<double> &regions,
                                     int index_base, std::uint32_t flags) {
        const std::size_t np = flat_size_checked(xy.size(), 2, "xy");
        const std::size_t ns = flat_size_checked(segments.size(), 2, "segments");
        if (!segment_markers.empty() && segment_markers.size() != ns)
            throw Error(LEPP_ERR_INVALID_ARGUMENT, "lepp::Mesh::from_pslg: " + std::to_string(ns) +
                                                       " segments but " + std::to_string(segment_markers.size()) +
                                                       " segment markers");
        LeppMesh *m = nullptr;
        detail::check(lepp_mesh_from_pslg_with_flags(
                          xy.data(), np, segments.data(), ns,
                          segment_markers.empty() ? nullptr : segment_markers.data(), holes.data(),
                          flat_size_checked(holes.size(), 2, "holes"), regions.data(),
                          flat_size_checked(regions.size(), 4, "regions"), index_base, flags, &m),
                      nullptr);
        return Mesh(m);
    }

    /// From flat arrays with the markers given at once (see
    /// lepp_mesh_from_triangles_with_markers): `edge_markers` 3 per triangle
    /// in the corner order *you* passed (value k of triangle t belongs to the
    /// edge opposite your corner k, also for a triangle given clockwise, which
    /// lepp stores with corners 1 and 2 swapped; see flipped_input()), or
    /// empty (none); `triangle_markers` 1 per triangle, or empty. Since 0.4.0.
    static Mesh with_markers(const std::vector<double> &xy, const std::vector<index_t> &triangles,
                             const std::vector<std::int32_t> &edge_markers,
                             const std::vector<std::int32_t> &triangle_markers = {}, int index_base = 0) {
        const std::size_t nv = flat_size_checked(xy.size(), 2, "xy");
        const std::size_t nt = flat_size_checked(triangles.size(), 3, "triangles");
        if (!edge_markers.empty() && edge_markers.size() != 3 * nt)
            throw Error(LEPP_ERR_INVALID_ARGUMENT, "lepp::Mesh::with_markers: " + std::to_string(nt) +
                                                       " triangles but " + std::to_string(edge_markers.size()) +
                                                       " edge markers (3 per triangle)");
        if (!triangle_markers.empty() && triangle_markers.size() != nt)
            throw Error(LEPP_ERR_INVALID_ARGUMENT, "lepp::Mesh::with_markers: " + std::to_string(nt) +
                                                       " triangles but " + std::to_string(triangle_markers.size()) +
                                                       " triangle markers");
        LeppMesh *m = nullptr;
        detail::check(lepp_mesh_from_triangles_with_markers(
                          xy.data(), nv, triangles.data(), nt, edge_markers.empty() ? nullptr : edge_markers.data(),
                          triangle_markers.empty() ? nullptr : triangle_markers.data(), index_base, &m),
                      nullptr);
        return Mesh(m);
    }

    /// Reads the mesh in the file `path`, the format by its extension
    /// (.vtk, .vtu, .msh, .node / .ele or the stem, .poly meshed), indices
    /// counted from `index_base`. Throws lepp::Error (LEPP_ERR_IO,
    /// LEPP_ERR_INVALID_ARGUMENT with file:line, ...; see lepp_mesh_read).
    /// Since 0.4.0.
    static Mesh read(const std::string &path, int index_base = 0) {
        LeppMesh *m = nullptr;
        detail::check(lepp_mesh_read(path.c_str(), index_base, &m), nullptr);
        return Mesh(m);
    }

    /// Takes ownership of a handle from the C API (not NULL).
    static Mesh adopt(LeppMesh *handle) {
        if (handle == nullptr) throw Error(LEPP_ERR_NULL_ARGUMENT, "lepp::Mesh::adopt: handle is NULL");
        return Mesh(handle);
    }

    ~Mesh() { lepp_mesh_free(mesh_); }
    Mesh(const Mesh &) = delete;
    Mesh &operator=(const Mesh &) = delete;
    Mesh(Mesh &&other) noexcept : mesh_(std::exchange(other.mesh_, nullptr)) {}
    Mesh &operator=(Mesh &&other) noexcept {
        if (this != &other) {
            lepp_mesh_free(mesh_);
            mesh_ = std::exchange(other.mesh_, nullptr);
        }
        return *this;
    }

    /// A deep copy (same base, marks and parents).
    Mesh clone() const {
        LeppMesh *m = nullptr;
        check(lepp_mesh_clone(mesh_, &m));
        return Mesh(m);
    }

    /// The handle, for calling the C API directly (NULL after a move).
    LeppMesh *get() noexcept { return mesh_; }
    const LeppMesh *get() const noexcept { return mesh_; }
    /// Gives up ownership: the caller must lepp_mesh_free() the handle.
    LeppMesh *release() noexcept { return std::exchange(mesh_, nullptr); }
    explicit operator bool() const noexcept { return mesh_ != nullptr; }

    std::size_t num_vertices() const noexcept { return lepp_mesh_num_vertices(mesh_); }
    std::size_t num_triangles() const noexcept { return lepp_mesh_num_triangles(mesh_); }
    std::size_t num_marked() const noexcept { return lepp_mesh_num_marked(mesh_); }
    int index_base() const noexcept { return lepp_mesh_index_base(mesh_); }

    // -- Getters: into your buffer (capacity in vertices/triangles), or a vector.

    void get_vertices(double *xy, std::size_t capacity) const { check(lepp_mesh_get_vertices(mesh_, xy, capacity)); }
    void get_triangles(index_t *tri, std::size_t capacity) const {
        check(lepp_mesh_get_triangles(mesh_, tri, capacity));
    }
    void get_neighbors(index_t *nbr, std::size_t capacity) const {
        check(lepp_mesh_get_neighbors(mesh_, nbr, capacity));
    }
    void get_edge_markers(std::int32_t *m, std::size_t capacity) const {
        check(lepp_mesh_get_edge_markers(mesh_, m, capacity));
    }
    void get_triangle_markers(std::int32_t *m, std::size_t capacity) const {
        check(lepp_mesh_get_triangle_markers(mesh_, m, capacity));
    }
    void get_triangle_parents(index_t *p, std::size_t capacity) const {
        check(lepp_mesh_get_triangle_parents(mesh_, p, capacity));
    }
    void get_vertex_parents(index_t *ab, std::size_t capacity) const {
        check(lepp_mesh_get_vertex_parents(mesh_, ab, capacity));
    }

    /// x0, y0, x1, y1, ...
    std::vector<double> vertices() const {
        return fill<double>(2 * num_vertices(), [&](double *p) { get_vertices(p, num_vertices()); });
    }
    /// 3 per triangle, counter-clockwise.
    std::vector<index_t> triangles() const {
        return fill<index_t>(3 * num_triangles(), [&](index_t *p) { get_triangles(p, num_triangles()); });
    }
    /// 3 per triangle, neighbour i opposite corner i, -1 on the boundary.
    std::vector<index_t> neighbors() const {
        return fill<index_t>(3 * num_triangles(), [&](index_t *p) { get_neighbors(p, num_triangles()); });
    }
    /// 3 per triangle, local edge order.
    std::vector<std::int32_t> edge_markers() const {
        return fill<std::int32_t>(3 * num_triangles(),
                                  [&](std::int32_t *p) { get_edge_markers(p, num_triangles()); });
    }
    std::vector<std::int32_t> triangle_markers() const {
        return fill<std::int32_t>(num_triangles(), [&](std::int32_t *p) { get_triangle_markers(p, num_triangles()); });
    }
    /// 1 per triangle, relative to the last refine.
    std::vector<index_t> triangle_parents() const {
        return fill<index_t>(num_triangles(), [&](index_t *p) { get_triangle_parents(p, num_triangles()); });
    }
    /// 2 per vertex, relative to the last refine.
    std::vector<index_t> vertex_parents() const {
        return fill<index_t>(2 * num_vertices(), [&](index_t *p) { get_vertex_parents(p, num_vertices()); });
    }

    /// How many input triangles were given clockwise (stored with corners 1
    /// and 2 swapped; 0 for meshes from a PSLG or a file). Since 0.4.0.
    std::size_t num_flipped_input() const noexcept { return lepp_mesh_num_flipped_input(mesh_); }
    void get_flipped_input(index_t *triangles, std::size_t capacity) const {
        check(lepp_mesh_get_flipped_input(mesh_, triangles, capacity));
    }
    /// The input triangles given clockwise, increasing, in the mesh's base:
    /// per-edge data in your corner order must swap edges 1 and 2 there.
    std::vector<index_t> flipped_input() const {
        return fill<index_t>(num_flipped_input(), [&](index_t *p) { get_flipped_input(p, num_flipped_input()); });
    }

    /// Number of boundary edges (edges of one triangle only). Since 0.4.0.
    std::size_t num_boundary_edges() const noexcept { return lepp_mesh_num_boundary_edges(mesh_); }
    /// `markers` may be NULL; capacity counts edges.
    void get_boundary_edges(index_t *edges, std::int32_t *markers, std::size_t capacity) const {
        check(lepp_mesh_get_boundary_edges(mesh_, edges, markers, capacity));
    }
    /// Each boundary edge once, the domain on its left, in triangle index
    /// order, with its marker.
    BoundaryEdges boundary_edges() const {
        const std::size_t n = num_boundary_edges();
        BoundaryEdges b{std::vector<index_t>(2 * n), std::vector<std::int32_t>(n)};
        get_boundary_edges(b.edges.data(), b.markers.data(), n);
        return b;
    }

    /// How many hole points LEPP_PSLG_IGNORE_EXTERIOR_HOLES ignored at
    /// creation. Since 0.4.0.
    std::size_t num_exterior_holes() const noexcept { return lepp_mesh_num_exterior_holes(mesh_); }
    void get_exterior_holes(index_t *holes, std::size_t capacity) const {
        check(lepp_mesh_get_exterior_holes(mesh_, holes, capacity));
    }
    /// The indices (mesh's base, increasing) of the hole points that were
    /// ignored as outside the domain.
    std::vector<index_t> exterior_holes() const {
        return fill<index_t>(num_exterior_holes(), [&](index_t *p) { get_exterior_holes(p, num_exterior_holes()); });
    }

    /// Carries a vertex field over the last refine (see
    /// lepp_mesh_interpolate): `values` holds `num_components` doubles per
    /// vertex of the mesh before it; the result as many per vertex now
    /// (old vertices keep theirs, a new one gets the mean of its two vertex
    /// parents: exact for piecewise-linear fields). Throws lepp::Error
    /// (LEPP_ERR_INVALID_ARGUMENT: `values` is not for the vertices before
    /// the last refine, or 0 components). Since 0.4.0.
    std::vector<double> interpolate(const std::vector<double> &values, std::size_t num_components = 1) const {
        const std::size_t num_previous =
            num_components == 0 ? 0 : flat_size_checked(values.size(), num_components, "values");
        const std::size_t nv = num_vertices();
        std::vector<double> out(num_components * nv);
        // A valid pointer even for empty vectors: an empty field is lepp's
        // count fault, not a NULL argument.
        const double none = 0;
        double sink = 0;
        check(lepp_mesh_interpolate(mesh_, values.empty() ? &none : values.data(), num_previous, num_components,
                                    out.empty() ? &sink : out.data(), nv));
        return out;
    }

#ifdef LEPP_HPP_HAVE_SPAN
    /// Span overloads: the span's size is in elements (2 per vertex, 3 per triangle).
    void get_vertices(std::span<double> xy) const { get_vertices(xy.data(), xy.size() / 2); }
    void get_triangles(std::span<index_t> tri) const { get_triangles(tri.data(), tri.size() / 3); }
    void get_neighbors(std::span<index_t> nbr) const { get_neighbors(nbr.data(), nbr.size() / 3); }
    void get_triangle_parents(std::span<index_t> p) const { get_triangle_parents(p.data(), p.size()); }
    void get_vertex_parents(std::span<index_t> ab) const { get_vertex_parents(ab.data(), ab.size() / 2); }
#endif

    // -- Markers

    /// 3 per triangle; size must be 3 * num_triangles().
    void set_edge_markers(const std::vector<std::int32_t> &m) {
        check(lepp_mesh_set_edge_markers(mesh_, m.data(), flat_size_checked(m.size(), 3, "edge markers")));
    }
    void set_triangle_markers(const std::vector<std::int32_t> &m) {
        check(lepp_mesh_set_triangle_markers(mesh_, m.data(), m.size()));
    }

    /// Sets the marker of each listed edge: `edges` 2 vertex indices per edge
    /// (the mesh's base, either order), `markers` one per edge, whatever the
    /// corner order of the triangles (see
    /// lepp_mesh_set_edge_markers_by_vertices). A pair that is no edge
    /// throws lepp::Error naming it, and nothing changes. Since 0.4.0.
    void set_edge_markers_by_vertices(const std::vector<index_t> &edges, const std::vector<std::int32_t> &markers) {
        const std::size_t n = flat_size_checked(edges.size(), 2, "edges");
        if (markers.size() != n)
            throw Error(LEPP_ERR_INVALID_ARGUMENT, "lepp::Mesh::set_edge_markers_by_vertices: " + std::to_string(n) +
                                                       " edges but " + std::to_string(markers.size()) + " markers");
        if (n == 0) return;
        check(lepp_mesh_set_edge_markers_by_vertices(mesh_, edges.data(), markers.data(), n));
    }

    // -- Marking and refinement

    void mark(const index_t *triangles, std::size_t n) { check(lepp_mesh_mark(mesh_, triangles, n)); }
    void mark(const std::vector<index_t> &triangles) { mark(triangles.data(), triangles.size()); }
    void mark(std::initializer_list<index_t> triangles) { mark(triangles.begin(), triangles.size()); }

    /// Calls `f(const double *xy, index_t triangle)` once per triangle in
    /// index order (`xy` = the 6 corner coordinates). A true or positive
    /// result marks the triangle. If `f` throws, nothing is marked and the
    /// exception propagates; a negative int result throws lepp::Error with
    /// LEPP_ERR_CALLBACK.
    template <class F>
    void mark_by(F &&f) {
        ask_each_triangle(f, lepp_mesh_mark_by);
    }

    void mark_all() { check(lepp_mesh_mark_all(mesh_)); }
    void mark_area_above(double max_area) { check(lepp_mesh_mark_area_above(mesh_, max_area)); }
    void mark_min_angle_below(double degrees) { check(lepp_mesh_mark_min_angle_below(mesh_, degrees)); }
    void mark_near(double x, double y, double radius) { check(lepp_mesh_mark_near(mesh_, x, y, radius)); }
    void clear_marks() { check(lepp_mesh_clear_marks(mesh_)); }

    /// Lets Lepp-Bisection (refine(), refine_fast()) on this mesh use up to
    /// `n` threads, 1 .. LEPP_MAX_THREADS (1, the default, runs on the
    /// calling thread only); the arrays are the same for every `n`
    /// (lepp_mesh_set_num_threads). Throws lepp::Error
    /// (LEPP_ERR_INVALID_ARGUMENT) for `n` out of range, and the setting
    /// stays. clone() copies it. Since 0.4.0.
    void set_num_threads(int n) { check(lepp_mesh_set_num_threads(mesh_, n)); }
    /// The count set by set_num_threads() (1 by default; 0 after a move).
    int num_threads() const noexcept { return lepp_mesh_num_threads(mesh_); }

    /// Refines the marked triangles and returns what happened, with the mesh
    /// statistics before and after (O(n) extra; see refine_fast()).
    RefineStats refine() {
        RefineStats s{};
        s.size = sizeof s;
        check(lepp_mesh_refine(mesh_, &s));
        return s;
    }
    /// Refines without measuring.
    void refine_fast() { check(lepp_mesh_refine(mesh_, nullptr)); }

    /// refine() within `b` (see lepp_mesh_refine_with_budget): a limit stops
    /// it with a valid mesh and `stop` set, without throwing.
    RefineStats refine(const Budget &b) {
        RefineStats s{};
        s.size = sizeof s;
        check(lepp_mesh_refine_with_budget(mesh_, &b, &s));
        return s;
    }

    /// refine() within `b`, calling `progress(const Progress &)` every
    /// `b.progress_interval` insertions: a false result stops it (`stop` =
    /// LEPP_STOP_CANCELLED). If `progress` throws, the call stops and the
    /// exception propagates (the mesh is valid, partly refined).
    template <class F>
    RefineStats refine(Budget b, F &&progress) {
        RefineStats s{};
        s.size = sizeof s;
        with_progress(b, progress, [&](const Budget &with) { return lepp_mesh_refine_with_budget(mesh_, &with, &s); });
        return s;
    }

    // -- Coarsening (see lepp_mesh_coarsen)

    void mark_coarsen(const index_t *triangles, std::size_t n) { check(lepp_mesh_mark_coarsen(mesh_, triangles, n)); }
    void mark_coarsen(const std::vector<index_t> &triangles) { mark_coarsen(triangles.data(), triangles.size()); }
    void mark_coarsen(std::initializer_list<index_t> triangles) { mark_coarsen(triangles.begin(), triangles.size()); }

    /// As mark_by(), marking for coarsening.
    template <class F>
    void mark_coarsen_by(F &&f) {
        ask_each_triangle(f, lepp_mesh_mark_coarsen_by);
    }

    void mark_coarsen_all() { check(lepp_mesh_mark_coarsen_all(mesh_)); }
    void clear_coarsen_marks() { check(lepp_mesh_clear_coarsen_marks(mesh_)); }
    std::size_t num_coarsen_marked() const noexcept { return lepp_mesh_num_coarsen_marked(mesh_); }

    /// Undoes the bisections the marks allow (see lepp_mesh_coarsen).
    CoarsenStats coarsen() {
        CoarsenStats s{};
        s.size = sizeof s;
        check(lepp_mesh_coarsen(mesh_, &s));
        return s;
    }

    /// coarsen() within `b`, calling `progress(const Progress &)` every
    /// `b.progress_interval` removals: a false result stops it.
    template <class F>
    CoarsenStats coarsen(Budget b, F &&progress) {
        CoarsenStats s{};
        s.size = sizeof s;
        with_progress(b, progress, [&](const Budget &with) { return lepp_mesh_coarsen_with_budget(mesh_, &with, &s); });
        return s;
    }

    /// 1 per vertex: its index in the mesh before the last coarsen().
    std::vector<index_t> vertex_origins() const {
        return fill<index_t>(num_vertices(), [&](index_t *p) { check(lepp_mesh_get_vertex_origins(mesh_, p, num_vertices())); });
    }
    /// 1 per triangle of the mesh before the last coarsen(): the triangle now containing it.
    std::vector<index_t> triangle_targets() const {
        std::size_t n = lepp_mesh_coarsen_previous_num_triangles(mesh_);
        return fill<index_t>(n, [&](index_t *p) { check(lepp_mesh_get_triangle_targets(mesh_, p, n)); });
    }
    /// A P1 field of the mesh before the last coarsen() on the mesh now.
    std::vector<double> restrict_p1(const std::vector<double> &fine) const {
        return fill<double>(num_vertices(), [&](double *p) {
            check(lepp_mesh_restrict_p1(mesh_, fine.data(), fine.size(), p, num_vertices()));
        });
    }

    /// Lepp-Delaunay quality refinement (see lepp_mesh_refine_quality). Bad
    /// parameters throw before the mesh is touched; stopping on the budget
    /// does not throw: check the result's `complete`.
    QualityStats refine_quality(const QualityParams &params = quality_params()) {
        QualityStats s{};
        s.size = sizeof s;
        check(lepp_mesh_refine_quality(mesh_, &params, &s));
        return s;
    }

    /// refine_quality() within `b` (see lepp_mesh_refine_quality_with_budget).
    QualityStats refine_quality(const QualityParams &params, const Budget &b) {
        QualityStats s{};
        s.size = sizeof s;
        check(lepp_mesh_refine_quality_with_budget(mesh_, &params, &b, &s));
        return s;
    }

    /// refine_quality() within `b` with a progress function, as refine(b, progress).
    template <class F>
    QualityStats refine_quality(const QualityParams &params, Budget b, F &&progress) {
        QualityStats s{};
        s.size = sizeof s;
        with_progress(b, progress, [&](const Budget &with) {
            return lepp_mesh_refine_quality_with_budget(mesh_, &params, &with, &s);
        });
        return s;
    }

    /// refine_quality() where a triangle is also refined when
    /// `refine_if(const double *xy, std::int32_t region)` is true (or
    /// non-zero) for it, as if above its area bound (see
    /// lepp_mesh_refine_quality_by): `xy` its corners x0, y0, x1, y1, x2, y2
    /// counter-clockwise, `region` its triangle marker. The answer should
    /// depend only on the arguments. If `refine_if` throws, the refinement
    /// stops at the next progress call (the mesh is valid, partly refined)
    /// and the exception propagates. Since 0.3.0 in C, 0.4.0 here.
    template <class F>
    QualityStats refine_quality_by(const QualityParams &params, F &&refine_if) {
        return refine_quality_by(params, budget(), std::forward<F>(refine_if));
    }

    /// refine_quality_by() within `b` (its progress callback, if any, is
    /// still called).
    template <class F>
    QualityStats refine_quality_by(const QualityParams &params, const Budget &b, F &&refine_if) {
        using Fn = std::remove_reference_t<F>;
        struct Context {
            Fn *f;
            std::exception_ptr error;
            LeppProgressFn progress;
            void *user;
        } ctx{&refine_if, nullptr, b.progress, b.user};
        LeppCriterionFn criterion = [](const double *xy, std::int32_t region, void *user) -> int {
            auto *c = static_cast<Context *>(user);
            if (c->error) return 0;
            try {
                return static_cast<bool>((*c->f)(xy, region)) ? 1 : 0;
            } catch (...) {
                c->error = std::current_exception();
                return 0;
            }
        };
        Budget with = b;
        with.size = sizeof with;
        with.progress = [](const LeppProgress *p, void *user) -> int {
            auto *c = static_cast<Context *>(user);
            if (c->error) return 1;
            return c->progress != nullptr ? c->progress(p, c->user) : 0;
        };
        with.user = &ctx;
        QualityStats s{};
        s.size = sizeof s;
        Status st = lepp_mesh_refine_quality_by(mesh_, &params, criterion, &ctx, &with, &s);
        if (ctx.error) std::rethrow_exception(ctx.error);
        check(st);
        return s;
    }

    Quality quality() const {
        Quality q{};
        q.size = sizeof q;
        check(lepp_mesh_quality(mesh_, &q));
        return q;
    }

    /// Throws lepp::Error (LEPP_ERR_INTERNAL) if an invariant is broken.
    void verify() const { check(lepp_mesh_verify(mesh_)); }

    /// Writes the mesh to `path`, the format by its extension (.vtk, .vtu,
    /// .msh, .node with its .ele, .svg). Throws lepp::Error (LEPP_ERR_IO,
    /// LEPP_ERR_INVALID_ARGUMENT for an unknown extension).
    void write(const std::string &path) const { check(lepp_mesh_write(mesh_, path.c_str())); }

    /// The message of the last failed call on this mesh.
    std::string last_error() const { return detail::last_error(mesh_); }

    // -- Partitioned meshes (see lepp_mesh_set_partition). Since 0.4.0.

    /// Makes this mesh part `rank` of a partitioned mesh: one global id per
    /// vertex, and the shared edges (2 vertex indices each, the mesh's base)
    /// with their neighbour ranks. Throws lepp::Error (LEPP_ERR_PARTITION,
    /// LEPP_ERR_INDEX_OUT_OF_RANGE, ...) and then changes nothing.
    void set_partition(int rank, const std::vector<std::uint64_t> &global_ids, const std::vector<index_t> &shared_edges,
                       const std::vector<std::int32_t> &shared_ranks) {
        const std::size_t n = flat_size_checked(shared_edges.size(), 2, "shared_edges");
        if (n != shared_ranks.size())
            throw Error(LEPP_ERR_INVALID_ARGUMENT, "lepp::Mesh::set_partition: " + std::to_string(n) +
                                                       " shared edges but " + std::to_string(shared_ranks.size()) +
                                                       " ranks");
        check(lepp_mesh_set_partition(mesh_, rank, global_ids.data(), global_ids.size(), shared_edges.data(),
                                      shared_ranks.data(), n));
    }
    void clear_partition() { check(lepp_mesh_clear_partition(mesh_)); }
    /// The part's rank, -1 when the mesh is not partitioned.
    int partition_rank() const {
        std::int32_t r = -1;
        check(lepp_mesh_partition_rank(mesh_, &r));
        return r;
    }
    std::vector<std::uint64_t> global_ids() const {
        return fill<std::uint64_t>(num_vertices(), [&](std::uint64_t *p) {
            check(lepp_mesh_get_global_ids(mesh_, p, num_vertices()));
        });
    }
    /// The interface as it is now: `edges` 2 vertex indices per edge (the
    /// one with the smaller global id first), `ranks` the neighbour of each,
    /// sorted by rank and global ids (the same order on both sides).
    struct SharedEdges {
        std::vector<index_t> edges;
        std::vector<std::int32_t> ranks;
    };
    SharedEdges shared_edges() const {
        std::size_t n = 0;
        check(lepp_mesh_num_shared_edges(mesh_, &n));
        SharedEdges e{std::vector<index_t>(2 * n), std::vector<std::int32_t>(n)};
        check(lepp_mesh_get_shared_edges(mesh_, e.edges.data(), e.ranks.data(), n));
        return e;
    }
    std::vector<std::int32_t> neighbor_ranks() const {
        std::size_t n = 0;
        check(lepp_mesh_num_neighbor_ranks(mesh_, &n));
        return fill<std::int32_t>(n, [&](std::int32_t *p) { check(lepp_mesh_get_neighbor_ranks(mesh_, p, n)); });
    }
    /// Part `rank` of this mesh for `part_of` (one rank per triangle), as a
    /// partitioned mesh (lepp_mesh_extract_part).
    Mesh extract_part(const std::vector<std::int32_t> &part_of, int rank) const {
        LeppMesh *m = nullptr;
        check(lepp_mesh_extract_part(mesh_, part_of.data(), part_of.size(), rank, &m));
        return Mesh(m);
    }

private:
    explicit Mesh(LeppMesh *m) noexcept : mesh_(m) {}
    Mesh(std::size_t nv, const std::vector<double> &xy, const std::vector<index_t> &t, int base)
        : Mesh(xy.data(), nv, t.data(), flat_size_checked(t.size(), 3, "triangles"), base) {}

    static std::size_t flat_size_checked(std::size_t elements, std::size_t per, const char *what) {
        if (elements % per != 0)
            throw Error(LEPP_ERR_INVALID_ARGUMENT, std::string("lepp::Mesh: ") + what + " has " +
                                                       std::to_string(elements) + " entries, not a multiple of " +
                                                       std::to_string(per));
        return elements / per;
    }

    template <class T, class Get>
    static std::vector<T> fill(std::size_t n, Get get) {
        std::vector<T> v(n);
        get(v.data());
        return v;
    }

    void check(Status s) const { detail::check(s, mesh_); }

    /// Runs `mark_fn(mesh_, trampoline, &context)` (lepp_mesh_mark_by or
    /// lepp_mesh_mark_coarsen_by) with `f` behind the trampoline: an
    /// exception from `f` stops the call (nothing is marked) and is rethrown.
    template <class F>
    void ask_each_triangle(F &f, Status (*mark_fn)(LeppMesh *, LeppMarkFn, void *)) {
        using Fn = std::remove_reference_t<F>;
        struct Context {
            Fn *f;
            std::exception_ptr error;
        } ctx{&f, nullptr};
        LeppMarkFn trampoline = [](const double *xy, lepp_index_t t, void *user) -> int {
            auto *c = static_cast<Context *>(user);
            try {
                return static_cast<int>((*c->f)(xy, t));
            } catch (...) {
                c->error = std::current_exception();
                return -1;
            }
        };
        Status s = mark_fn(mesh_, trampoline, &ctx);
        if (ctx.error) std::rethrow_exception(ctx.error);
        check(s);
    }

    /// Runs `call` with `b`'s callback set to a trampoline into `progress`;
    /// an exception from `progress` cancels the call and is rethrown.
    template <class F, class Call>
    void with_progress(Budget b, F &progress, Call call) {
        using Fn = std::remove_reference_t<F>;
        struct Context {
            Fn *f;
            std::exception_ptr error;
        } ctx{&progress, nullptr};
        b.progress = [](const LeppProgress *p, void *user) -> int {
            auto *c = static_cast<Context *>(user);
            try {
                return (*c->f)(*p) ? 0 : 1;
            } catch (...) {
                c->error = std::current_exception();
                return 1;
            }
        };
        b.user = &ctx;
        Status s = call(b);
        if (ctx.error) std::rethrow_exception(ctx.error);
        check(s);
    }

    LeppMesh *mesh_ = nullptr;
};

/// A tetrahedral mesh owned by lepp (lepp_tetmesh_*). Move-only. Since 0.4.0.
class TetMesh {
public:
    /// From flat arrays: `xyz` = x0, y0, z0, x1, ...; `tetrahedra` = 4
    /// vertex indices per tetrahedron counted from `index_base` (0 or 1).
    TetMesh(const std::vector<double> &xyz, const std::vector<index_t> &tetrahedra, int index_base = 0) {
        LeppTetMesh *m = nullptr;
        detail::check_tet(lepp_tetmesh_from_tetrahedra(xyz.data(), size_checked(xyz.size(), 3, "xyz"),
                                                       tetrahedra.data(), size_checked(tetrahedra.size(), 4, "tetrahedra"),
                                                       index_base, &m),
                          nullptr);
        mesh_ = m;
    }

    ~TetMesh() { lepp_tetmesh_free(mesh_); }
    TetMesh(const TetMesh &) = delete;
    TetMesh &operator=(const TetMesh &) = delete;
    TetMesh(TetMesh &&other) noexcept : mesh_(std::exchange(other.mesh_, nullptr)) {}
    TetMesh &operator=(TetMesh &&other) noexcept {
        if (this != &other) {
            lepp_tetmesh_free(mesh_);
            mesh_ = std::exchange(other.mesh_, nullptr);
        }
        return *this;
    }

    /// A deep copy (same base, marks, markers and parents).
    TetMesh clone() const {
        LeppTetMesh *m = nullptr;
        check(lepp_tetmesh_clone(mesh_, &m));
        return TetMesh(m);
    }

    /// The handle, for calling the C API directly (NULL after a move).
    LeppTetMesh *get() noexcept { return mesh_; }
    const LeppTetMesh *get() const noexcept { return mesh_; }

    std::size_t num_vertices() const noexcept { return lepp_tetmesh_num_vertices(mesh_); }
    std::size_t num_tetrahedra() const noexcept { return lepp_tetmesh_num_tetrahedra(mesh_); }
    std::size_t num_marked() const noexcept { return lepp_tetmesh_num_marked(mesh_); }
    int index_base() const noexcept { return lepp_tetmesh_index_base(mesh_); }

    std::vector<double> vertices() const {
        std::vector<double> v(3 * num_vertices());
        check(lepp_tetmesh_get_vertices(mesh_, v.data(), num_vertices()));
        return v;
    }
    std::vector<index_t> tetrahedra() const { return per_tet<index_t>(4, lepp_tetmesh_get_tetrahedra); }
    std::vector<index_t> neighbors() const { return per_tet<index_t>(4, lepp_tetmesh_get_neighbors); }
    std::vector<index_t> tetrahedron_parents() const {
        return per_tet<index_t>(1, lepp_tetmesh_get_tetrahedron_parents);
    }
    std::vector<index_t> vertex_parents() const {
        std::vector<index_t> v(2 * num_vertices());
        check(lepp_tetmesh_get_vertex_parents(mesh_, v.data(), num_vertices()));
        return v;
    }
    std::vector<std::int32_t> regions() const { return per_tet<std::int32_t>(1, lepp_tetmesh_get_regions); }
    std::vector<std::int32_t> face_markers() const { return per_tet<std::int32_t>(4, lepp_tetmesh_get_face_markers); }
    void set_regions(const std::vector<std::int32_t> &r) { check(lepp_tetmesh_set_regions(mesh_, r.data(), r.size())); }
    /// Four per tetrahedron, by the corner each face is opposite.
    void set_face_markers(const std::vector<std::int32_t> &m) {
        check(lepp_tetmesh_set_face_markers(mesh_, m.data(), size_checked(m.size(), 4, "face markers")));
    }
    /// Input tetrahedra that were negatively oriented (stored with corners 2
    /// and 3 swapped).
    std::vector<index_t> reoriented_input() const {
        std::vector<index_t> v(lepp_tetmesh_num_reoriented_input(mesh_));
        check(lepp_tetmesh_get_reoriented_input(mesh_, v.data(), v.size()));
        return v;
    }

    void mark(const std::vector<index_t> &tetrahedra) {
        check(lepp_tetmesh_mark(mesh_, tetrahedra.data(), tetrahedra.size()));
    }
    void mark_all() { check(lepp_tetmesh_mark_all(mesh_)); }
    void mark_near(double x, double y, double z, double radius) {
        check(lepp_tetmesh_mark_near(mesh_, x, y, z, radius));
    }
    void mark_volume_above(double max_volume) { check(lepp_tetmesh_mark_volume_above(mesh_, max_volume)); }
    void clear_marks() { check(lepp_tetmesh_clear_marks(mesh_)); }
    /// Marks the tetrahedra for which `f(const double *xyz, index_t t)` is
    /// true; an exception from `f` marks nothing and is rethrown.
    template <class F>
    void mark_by(F &&f) {
        using Fn = std::remove_reference_t<F>;
        struct Context {
            Fn *f;
            std::exception_ptr error;
        } ctx{&f, nullptr};
        LeppTetMarkFn trampoline = [](const double *xyz, lepp_index_t t, void *user) -> int {
            auto *c = static_cast<Context *>(user);
            try {
                return (*c->f)(xyz, t) ? 1 : 0;
            } catch (...) {
                c->error = std::current_exception();
                return -1;
            }
        };
        Status s = lepp_tetmesh_mark_by(mesh_, trampoline, &ctx);
        if (ctx.error) std::rethrow_exception(ctx.error);
        check(s);
    }

    /// Lepp-Bisection of the marked tetrahedra (lepp_tetmesh_refine), with
    /// statistics.
    TetRefineStats refine() {
        TetRefineStats st{};
        st.size = sizeof st;
        check(lepp_tetmesh_refine(mesh_, &st));
        return st;
    }
    TetRefineStats refine(const Budget &b) {
        TetRefineStats st{};
        st.size = sizeof st;
        check(lepp_tetmesh_refine_with_budget(mesh_, &b, &st));
        return st;
    }

    /// P1 data (`components` per vertex of the mesh before the last refine)
    /// carried to every vertex now.
    std::vector<double> interpolate(const std::vector<double> &values, std::size_t components = 1) const {
        std::size_t before = size_checked(values.size(), components, "values");
        std::vector<double> out(components * num_vertices());
        check(lepp_tetmesh_interpolate(mesh_, values.data(), before, components, out.data(), num_vertices()));
        return out;
    }

    void verify() const { check(lepp_tetmesh_verify(mesh_)); }

private:
    explicit TetMesh(LeppTetMesh *m) noexcept : mesh_(m) {}

    static std::size_t size_checked(std::size_t elements, std::size_t per, const char *what) {
        if (per == 0 || elements % per != 0)
            throw Error(LEPP_ERR_INVALID_ARGUMENT, std::string("lepp::TetMesh: ") + what + " has " +
                                                       std::to_string(elements) + " entries, not a multiple of " +
                                                       std::to_string(per));
        return elements / per;
    }

    template <class T, class Getter>
    std::vector<T> per_tet(std::size_t per, Getter getter) const {
        std::vector<T> v(per * num_tetrahedra());
        check(getter(mesh_, v.data(), num_tetrahedra()));
        return v;
    }

    void check(Status s) const { detail::check_tet(s, mesh_); }

    LeppTetMesh *mesh_ = nullptr;
};

/// Refines the marks of the parts (parts[r] being rank r) in rounds until
/// none has work left, on up to `threads` threads: the union is the serial
/// refinement, and every part's arrays are the same for any thread count
/// (lepp_parts_refine_threaded). Throws lepp::Error. Since 0.4.0.
inline LeppPartStats refine_parts(std::vector<Mesh> &parts, std::size_t threads = 1) {
    std::vector<LeppMesh *> handles;
    handles.reserve(parts.size());
    for (Mesh &m : parts) handles.push_back(m.get());
    LeppPartStats stats{};
    stats.size = sizeof stats;
    detail::check(lepp_parts_refine_threaded(handles.data(), handles.size(), threads, &stats), nullptr);
    return stats;
}

/// The union of partitioned meshes, vertices joined by global id
/// (lepp_mesh_merge_parts). Throws lepp::Error (LEPP_ERR_PARTITION). Since 0.4.0.
inline Mesh merge_parts(const std::vector<Mesh> &parts) {
    std::vector<const LeppMesh *> handles;
    handles.reserve(parts.size());
    for (const Mesh &m : parts) handles.push_back(m.get());
    LeppMesh *m = nullptr;
    detail::check(lepp_mesh_merge_parts(handles.data(), handles.size(), &m), nullptr);
    return Mesh::adopt(m);
}

}  // namespace lepp

#endif  // LEPP_HPP
