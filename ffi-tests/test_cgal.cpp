// lepp's Lepp-Delaunay against CGAL 5.5 (Debian libcgal-dev), through the C
// API (lepp.hpp). For each PSLG (generated here: squares with holes, combs,
// stars with 35-60 degree tips, Ruppert's grading annulus, random points with
// a few segments, a lattice full of cocircular points; and the real .poly
// files of the directory in argv[1], when given):
//
//  (a) CGAL's Constrained_Delaunay_triangulation_2 (exact predicates, inexact
//      constructions) of the same PSLG, restricted to the same domain (the
//      exterior and the holes removed by flood fill across unconstrained
//      edges, as lepp does), must have exactly lepp's edge set, except for
//      edges whose two triangles form an exactly cocircular quadrilateral
//      (CGAL's exact side_of_oriented_circle), where either diagonal is right.
//  (b) After lepp_mesh_refine_quality at 20, 25 and 30 degrees, lepp's output
//      is loaded into CGAL: every input segment must be a chain of mesh edges
//      (the sub-segments), every other interior edge must be locally
//      Delaunay by CGAL's exact in-circle test, and CGAL's CDT of lepp's
//      vertices with the sub-segments as constraints must again be lepp's
//      triangulation (up to cocircular flips).
//
// Files whose outer boundary is not closed (box, guitar) are meshed over
// their convex hull: its edges, split at collinear points, are added as
// segments, which is what Triangle's -c (lepp's Pslg::convex_hull) does.
//
// Built with -std=c++17 -O2 -frounding-math, linked with -lgmp -lmpfr.
#undef NDEBUG
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "lepp.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

int checks_passed = 0;
int failures = 0;

void fail(const std::string &what) {
    std::fprintf(stderr, "FAILED: %s\n", what.c_str());
    failures++;
}

struct Pslg {
    std::string name;
    std::vector<double> xy;                // 2 per point
    std::vector<lepp::index_t> segments;   // 2 per segment, 0-based
    std::vector<std::int32_t> markers;     // 1 per segment
    std::vector<double> holes;             // 2 per hole
    std::vector<double> regions;           // 4 per region
    bool convex_hull = false;

    std::size_t num_points() const { return xy.size() / 2; }
    std::size_t num_segments() const { return segments.size() / 2; }
    Point point(std::size_t i) const { return Point(xy[2 * i], xy[2 * i + 1]); }
    void add_loop(const std::vector<std::pair<double, double>> &pts, std::int32_t marker) {
        const auto base = lepp::index_t(num_points());
        const auto n = lepp::index_t(pts.size());
        for (const auto &p : pts) {
            xy.push_back(p.first);
            xy.push_back(p.second);
        }
        for (lepp::index_t k = 0; k < n; k++) {
            segments.push_back(base + k);
            segments.push_back(base + (k + 1) % n);
            markers.push_back(marker);
        }
    }
};

using Edge = std::pair<int, int>;
Edge key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

/// A triangulation as lepp and CGAL both describe it: directed edge (a, b)
/// of a counter-clockwise triangle (a, b, c) -> c.
struct Tri {
    std::map<Edge, int> opposite;
    std::set<Edge> edges;
    std::size_t triangles = 0;
    void add(int a, int b, int c) {
        const int v[3] = {a, b, c};
        for (int i = 0; i < 3; i++) {
            opposite[{v[i], v[(i + 1) % 3]}] = v[(i + 2) % 3];
            edges.insert(key(v[i], v[(i + 1) % 3]));
        }
        triangles++;
    }
    /// Whether edge e is interior and its two triangles are exactly cocircular.
    bool cocircular_flip(const Edge &e, const std::vector<Point> &p) const {
        const auto ab = opposite.find({e.first, e.second}), ba = opposite.find({e.second, e.first});
        if (ab == opposite.end() || ba == opposite.end()) return false;
        return CGAL::side_of_oriented_circle(p[std::size_t(e.first)], p[std::size_t(e.second)],
                                             p[std::size_t(ab->second)], p[std::size_t(ba->second)]) ==
               CGAL::ON_ORIENTED_BOUNDARY;
    }
};

/// lepp's triangles as a Tri (0-based mesh).
Tri from_lepp(const lepp::Mesh &m) {
    Tri t;
    const auto tri = m.triangles();
    for (std::size_t k = 0; k < tri.size(); k += 3) t.add(tri[k], tri[k + 1], tri[k + 2]);
    return t;
}

/// CGAL's CDT of `points` with `constraints`, the domain marked in each face's
/// info (1 inside; 0 exterior or hole) exactly as lepp defines it.
struct CgalCdt {
    CDT cdt;
    std::vector<CDT::Vertex_handle> vh;

    CgalCdt(const std::vector<Point> &points, const std::vector<Edge> &constraints) {
        vh.reserve(points.size());
        for (std::size_t i = 0; i < points.size(); i++) {
            vh.push_back(cdt.insert(points[i]));
            vh.back()->info() = int(i);
        }
        for (const auto &c : constraints) cdt.insert_constraint(vh[std::size_t(c.first)], vh[std::size_t(c.second)]);
    }

    void flood(std::vector<CDT::Face_handle> stack, int tag) {
        for (auto f : stack) f->info() = tag;
        while (!stack.empty()) {
            auto f = stack.back();
            stack.pop_back();
            for (int i = 0; i < 3; i++) {
                auto n = f->neighbor(i);
                if (!f->is_constrained(i) && n->info() == 1) {
                    n->info() = tag;
                    stack.push_back(n);
                }
            }
        }
    }

    void mark_domain(const std::vector<double> &holes) {
        std::vector<CDT::Face_handle> outside;
        for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
            f->info() = 1;
            if (cdt.is_infinite(f)) outside.push_back(f);
        }
        flood(outside, 0);
        for (std::size_t h = 0; h + 1 < holes.size(); h += 2) {
            auto f = cdt.locate(Point(holes[h], holes[h + 1]));
            if (f != nullptr && !cdt.is_infinite(f) && f->info() == 1) flood({f}, 0);
        }
    }

    Tri domain() const {
        Tri t;
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
            if (f->info() == 1) t.add(f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info());
        return t;
    }

    /// Hull edges (split at collinear points), as vertex pairs.
    std::vector<Edge> hull_edges() const {
        std::vector<Edge> out;
        for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
            auto f = e->first;
            auto g = f->neighbor(e->second);
            if (cdt.is_infinite(f) || cdt.is_infinite(g))
                out.push_back(key(f->vertex(f->cw(e->second))->info(), f->vertex(f->ccw(e->second))->info()));
        }
        return out;
    }
};

struct Comparison {
    std::size_t lepp_edges = 0, cgal_edges = 0, lepp_only = 0, cgal_only = 0, bad = 0;
};

/// Edge sets must agree except for exactly cocircular flips (on both sides).
Comparison compare(const Tri &lepp, const Tri &cgal, const std::vector<Point> &p, const std::string &what) {
    Comparison c;
    c.lepp_edges = lepp.edges.size();
    c.cgal_edges = cgal.edges.size();
    for (const auto &e : lepp.edges)
        if (!cgal.edges.count(e)) {
            c.lepp_only++;
            if (!lepp.cocircular_flip(e, p)) {
                c.bad++;
                if (c.bad <= 5) fail(what + ": lepp edge (" + std::to_string(e.first) + ", " +
                                     std::to_string(e.second) + ") is not in CGAL's CDT and not a cocircular flip");
            }
        }
    for (const auto &e : cgal.edges)
        if (!lepp.edges.count(e)) {
            c.cgal_only++;
            if (!cgal.cocircular_flip(e, p)) {
                c.bad++;
                if (c.bad <= 5) fail(what + ": CGAL edge (" + std::to_string(e.first) + ", " +
                                     std::to_string(e.second) + ") is missing in lepp and not a cocircular flip");
            }
        }
    if (lepp.triangles != cgal.triangles) {
        c.bad++;
        fail(what + ": " + std::to_string(lepp.triangles) + " lepp triangles, " + std::to_string(cgal.triangles) +
             " CGAL triangles");
    }
    return c;
}

std::vector<Point> points_of(const std::vector<double> &xy) {
    std::vector<Point> p;
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2) p.emplace_back(xy[i], xy[i + 1]);
    return p;
}

std::vector<Edge> segment_list(const Pslg &g) {
    std::vector<Edge> s;
    for (std::size_t k = 0; k < g.num_segments(); k++) s.emplace_back(g.segments[2 * k], g.segments[2 * k + 1]);
    return s;
}

/// The chain of mesh edges from a to b along segment (a, b): at each vertex the
/// neighbour furthest along the segment that lies on it (up to the rounding of
/// midpoints) and not beyond b. Empty if the segment is not covered.
std::vector<int> chain(int a, int b, const std::vector<Point> &p, const std::vector<std::vector<int>> &adj) {
    const Point pa = p[std::size_t(a)], pb = p[std::size_t(b)];
    const double dx = pb.x() - pa.x(), dy = pb.y() - pa.y(), len2 = dx * dx + dy * dy;
    const double scale = std::max({std::fabs(pa.x()), std::fabs(pa.y()), std::fabs(pb.x()), std::fabs(pb.y()),
                                   std::sqrt(len2)});
    auto param = [&](const Point &q) { return ((q.x() - pa.x()) * dx + (q.y() - pa.y()) * dy) / len2; };
    auto off = [&](const Point &q) { return std::fabs((q.x() - pa.x()) * dy - (q.y() - pa.y()) * dx) / std::sqrt(len2); };
    std::vector<int> out = {a};
    int v = a;
    while (v != b) {
        int next = -1;
        double best = 2;
        const double t0 = param(p[std::size_t(v)]);
        for (int w : adj[std::size_t(v)]) {
            if (w == b) {
                next = b;
                break;
            }
            const double t = param(p[std::size_t(w)]);
            if (t > t0 && t < 1 && off(p[std::size_t(w)]) <= 1e-12 * scale && t < best) {
                best = t;
                next = w;
            }
        }
        if (next < 0 || out.size() > p.size()) return {};
        out.push_back(next);
        v = next;
    }
    return out;
}

/// (a) the CDT, (b) the refined meshes, for one PSLG.
void check_pslg(Pslg g) {
    // Hull domain: add the hull edges as segments (marker 0), as Triangle's -c.
    if (g.convex_hull) {
        CgalCdt plain(points_of(g.xy), segment_list(g));
        std::set<Edge> have;
        for (const auto &s : segment_list(g)) have.insert(key(s.first, s.second));
        for (const auto &e : plain.hull_edges())
            if (!have.count(e)) {
                g.segments.push_back(e.first);
                g.segments.push_back(e.second);
                g.markers.push_back(0);
            }
    }
    lepp::Mesh cdt = [&] {
        try {
            return lepp::Mesh::from_pslg(g.xy, g.segments, g.markers, g.holes, g.regions);
        } catch (const lepp::Error &e) {
            fail(g.name + ": lepp_mesh_from_pslg: " + e.what());
            throw;
        }
    }();
    const std::vector<Point> pts = points_of(g.xy);
    // Segments on the domain (the others lie inside holes or the exterior and
    // have no mesh edges): those that are an edge of CGAL's domain CDT.
    std::vector<Edge> bounding;
    std::size_t outside = 0;
    {
        CgalCdt ref(pts, segment_list(g));
        ref.mark_domain(g.holes);
        const Tri dom = ref.domain();
        for (const auto &s : segment_list(g)) {
            if (dom.edges.count(key(s.first, s.second)))
                bounding.push_back(s);
            else
                outside++;
        }
        const Comparison c = compare(from_lepp(cdt), dom, pts, g.name + " CDT");
        std::printf("%-30s CDT      %6zu points %7zu edges: %s (%zu edges flipped at cocircular quadruples; "
                    "%zu of %zu segments outside the domain)\n",
                    g.name.c_str(), g.num_points(), c.lepp_edges,
                    c.bad == 0 && c.lepp_edges == c.cgal_edges ? "same as CGAL" : "DIFFERENT", c.lepp_only, outside,
                    g.num_segments());
        if (c.bad == 0 && c.lepp_edges == c.cgal_edges) checks_passed++;
    }
    for (double theta : {20.0, 25.0, 30.0}) {
        lepp::Mesh m = cdt.clone();
        const lepp::QualityStats s = m.refine_quality(lepp::quality_params(theta));
        const std::vector<Point> p = points_of(m.vertices());
        const Tri t = from_lepp(m);
        const std::string what = g.name + " at " + std::to_string(int(theta));
        std::vector<std::vector<int>> adj(p.size());
        for (const auto &e : t.edges) {
            adj[std::size_t(e.first)].push_back(e.second);
            adj[std::size_t(e.second)].push_back(e.first);
        }
        // Every input segment is a chain of mesh edges: these are the constrained edges.
        std::set<Edge> sub;
        std::vector<Edge> constraints;
        bool covered = true;
        for (const auto &seg : bounding) {
            const std::vector<int> ch = chain(seg.first, seg.second, p, adj);
            if (ch.empty()) {
                covered = false;
                fail(what + ": segment (" + std::to_string(seg.first) + ", " + std::to_string(seg.second) +
                     ") is not covered by mesh edges");
                continue;
            }
            for (std::size_t k = 0; k + 1 < ch.size(); k++) {
                sub.insert(key(ch[k], ch[k + 1]));
                constraints.emplace_back(ch[k], ch[k + 1]);
            }
        }
        // Every other edge is interior and locally Delaunay (exact in-circle).
        std::size_t checked = 0, not_delaunay = 0, loose_boundary = 0;
        for (const auto &e : t.edges) {
            if (sub.count(e)) continue;
            const auto ab = t.opposite.find({e.first, e.second}), ba = t.opposite.find({e.second, e.first});
            if (ab == t.opposite.end() || ba == t.opposite.end()) {
                loose_boundary++;
                continue;
            }
            checked++;
            if (CGAL::side_of_oriented_circle(p[std::size_t(e.first)], p[std::size_t(e.second)],
                                              p[std::size_t(ab->second)],
                                              p[std::size_t(ba->second)]) == CGAL::ON_POSITIVE_SIDE)
                not_delaunay++;
        }
        if (not_delaunay) fail(what + ": " + std::to_string(not_delaunay) + " edges not locally Delaunay");
        if (loose_boundary) fail(what + ": " + std::to_string(loose_boundary) + " boundary edges on no segment");
        // CGAL's CDT of lepp's vertices and sub-segments is lepp's mesh.
        CgalCdt ref(p, constraints);
        ref.mark_domain(g.holes);
        const Comparison c = compare(t, ref.domain(), p, what + " (CGAL CDT of lepp's output)");
        const bool ok = covered && not_delaunay == 0 && loose_boundary == 0 && c.bad == 0;
        std::printf("%-30s %2d deg   %6zu vertices %6zu edges: %zu sub-segments, %zu edges locally Delaunay, "
                    "CGAL CDT %s (%zu cocircular flips), min angle %.2f%s\n",
                    g.name.c_str(), int(theta), p.size(), t.edges.size(), sub.size(), checked,
                    c.bad == 0 ? "same" : "DIFFERENT", c.lepp_only, s.min_angle_deg,
                    s.complete ? "" : " (incomplete: small input angles)");
        if (ok) checks_passed++;
    }
    std::fflush(stdout);
}

// --- Generated PSLGs ----------------------------------------------------------

using Loop = std::vector<std::pair<double, double>>;

Loop rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Pslg square_with_holes(int k) {
    Pslg g;
    g.name = "square_with_holes_" + std::to_string(k) + "x" + std::to_string(k);
    g.add_loop(rect(0, 0, 1, 1), 1);
    const double h = 1.0 / k;
    for (int i = 0; i < k; i++)
        for (int j = 0; j < k; j++) {
            const double cx = (i + 0.5) * h, cy = (j + 0.5) * h, s = 0.2 * h;
            g.add_loop(rect(cx - s, cy - s, cx + s, cy + s), 2);
            g.holes.insert(g.holes.end(), {cx, cy});
        }
    return g;
}

Pslg comb(int teeth, double length) {
    Pslg g;
    g.name = "comb_" + std::to_string(teeth);
    Loop pts = {{0, 0}, {teeth - 0.5, 0}};
    for (int k = teeth - 1; k >= 0; k--) {
        const double x = k;
        pts.insert(pts.end(), {{x + 0.5, 0.3}, {x + 0.5, 0.3 + length}, {x, 0.3 + length}});
        if (k > 0) pts.push_back({x, 0.3});
    }
    g.add_loop(pts, 1);
    return g;
}

Pslg star(int arms, double tip_deg) {
    Pslg g;
    g.name = "star_" + std::to_string(arms) + "_tips_" + std::to_string(int(tip_deg)) + "deg";
    const double pi = std::acos(-1.0), half = pi / arms, t = std::tan(tip_deg * pi / 360);
    const double r = t / (std::sin(half) + t * std::cos(half));
    Loop pts;
    for (int k = 0; k < arms; k++) {
        const double a = 2 * half * k;
        pts.push_back({std::cos(a), std::sin(a)});
        pts.push_back({r * std::cos(a + half), r * std::sin(a + half)});
    }
    g.add_loop(pts, 1);
    return g;
}

Pslg annulus(double d) {
    Pslg g;
    g.name = "grading_annulus_d" + std::to_string(int(d));
    g.add_loop(rect(-d / 2, -d / 2, d / 2, d / 2), 1);
    g.add_loop(rect(-0.5, -0.5, 0.5, 0.5), 2);
    g.holes.insert(g.holes.end(), {0, 0});
    return g;
}

std::uint64_t rng_state = 0x9E3779B97F4A7C15ull;
double uniform() {
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return double((rng_state * 0x2545F4914F6CDD1Dull) >> 11) / double(1ull << 53);
}

/// Random points in the unit square (its boundary a loop of segments) and a
/// few random interior segments that touch nothing else (exact tests).
Pslg random_points(int n, int want_segments) {
    Pslg g;
    g.name = "random_" + std::to_string(n) + "_points";
    g.add_loop(rect(0, 0, 1, 1), 1);
    for (int i = 0; i < n; i++) {
        g.xy.push_back(0.01 + 0.98 * uniform());
        g.xy.push_back(0.01 + 0.98 * uniform());
    }
    std::vector<K::Segment_2> accepted;
    for (int tries = 0; tries < 1000 && int(accepted.size()) < want_segments; tries++) {
        const auto a = 4 + std::size_t(uniform() * n), b = 4 + std::size_t(uniform() * n);
        if (a == b) continue;
        const K::Segment_2 s(g.point(a), g.point(b));
        if (s.squared_length() > 0.1) continue;
        bool clear = true;
        for (const auto &o : accepted) clear = clear && !CGAL::do_intersect(s, o);
        for (std::size_t q = 0; clear && q < g.num_points(); q++)
            if (q != a && q != b && s.has_on(g.point(q))) clear = false;
        if (!clear) continue;
        accepted.push_back(s);
        g.segments.push_back(lepp::index_t(a));
        g.segments.push_back(lepp::index_t(b));
        g.markers.push_back(5);
    }
    return g;
}

/// The integer lattice [0, 8]^2 with its boundary and a square hole [3, 5]^2
/// split into unit segments: hundreds of exactly cocircular quadruples, and an
/// unused vertex (4, 4) inside the hole.
Pslg lattice() {
    Pslg g;
    g.name = "lattice_8x8_with_hole";
    auto id = [](int i, int j) { return lepp::index_t(j * 9 + i); };
    for (int j = 0; j <= 8; j++)
        for (int i = 0; i <= 8; i++) g.xy.insert(g.xy.end(), {double(i), double(j)});
    auto seg = [&](lepp::index_t a, lepp::index_t b, std::int32_t m) {
        g.segments.insert(g.segments.end(), {a, b});
        g.markers.push_back(m);
    };
    for (int k = 0; k < 8; k++) {
        seg(id(k, 0), id(k + 1, 0), 1);
        seg(id(8, k), id(8, k + 1), 1);
        seg(id(k + 1, 8), id(k, 8), 1);
        seg(id(0, k + 1), id(0, k), 1);
    }
    for (int k = 3; k < 5; k++) {
        seg(id(k, 3), id(k + 1, 3), 2);
        seg(id(5, k), id(5, k + 1), 2);
        seg(id(k + 1, 5), id(k, 5), 2);
        seg(id(3, k + 1), id(3, k), 2);
    }
    g.holes.insert(g.holes.end(), {4.3, 4.6});
    return g;
}

// --- A tiny Triangle .poly reader ------------------------------------------------

/// Reads `path` (Triangle's .poly: vertices with their numbering, segments,
/// holes, optional regions). Returns false if the file cannot be read.
bool read_poly(const std::string &path, Pslg &g) {
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        line = line.substr(0, line.find('#'));
        std::istringstream ls(line);
        std::vector<double> row;
        double x;
        while (ls >> x) row.push_back(x);
        if (!row.empty()) rows.push_back(row);
    }
    std::size_t r = 0;
    auto next = [&]() -> const std::vector<double> & {
        static const std::vector<double> empty;
        return r < rows.size() ? rows[r++] : empty;
    };
    const auto &head = next();
    if (head.empty()) return false;
    const auto n = std::size_t(head[0]);
    if (n == 0) return false;  // vertices in a .node file: not needed for the shared data
    long first = 0;
    for (std::size_t k = 0; k < n; k++) {
        const auto &v = next();
        if (v.size() < 3) return false;
        if (k == 0) first = long(v[0]);
        g.xy.push_back(v[1]);
        g.xy.push_back(v[2]);
    }
    const auto &sh = next();
    if (sh.empty()) return false;
    const auto ns = std::size_t(sh[0]);
    const bool has_marker = sh.size() > 1 && sh[1] == 1;
    for (std::size_t k = 0; k < ns; k++) {
        const auto &s = next();
        if (s.size() < 3) return false;
        g.segments.push_back(lepp::index_t(long(s[1]) - first));
        g.segments.push_back(lepp::index_t(long(s[2]) - first));
        g.markers.push_back(has_marker && s.size() > 3 ? std::int32_t(s[3]) : 0);
    }
    const auto &hh = next();
    const std::size_t nh = hh.empty() ? 0 : std::size_t(hh[0]);
    for (std::size_t k = 0; k < nh; k++) {
        const auto &h = next();
        if (h.size() < 3) return false;
        g.holes.insert(g.holes.end(), {h[1], h[2]});
    }
    const auto &rh = next();
    const std::size_t nr = rh.empty() ? 0 : std::size_t(rh[0]);
    for (std::size_t k = 0; k < nr; k++) {
        const auto &q = next();
        if (q.size() < 4) return false;
        g.regions.insert(g.regions.end(), {q[1], q[2], q[3], q.size() > 4 ? q[4] : -1.0});
    }
    return true;
}

}  // namespace

int main(int argc, char **argv) {
    std::vector<Pslg> inputs = {square_with_holes(1), square_with_holes(3), comb(5, 2.0), star(5, 35), star(6, 45),
                                star(8, 60),          annulus(10),          annulus(100), random_points(300, 12),
                                lattice()};
    std::size_t real = 0;
    if (argc > 1) {
        std::vector<std::string> names;
        if (DIR *d = opendir(argv[1])) {
            while (dirent *e = readdir(d)) {
                const std::string f = e->d_name;
                if (f.size() > 5 && f.compare(f.size() - 5, 5, ".poly") == 0) names.push_back(f);
            }
            closedir(d);
        }
        std::sort(names.begin(), names.end());
        for (const auto &f : names) {
            Pslg g;
            g.name = f.substr(0, f.size() - 5);
            if (!read_poly(std::string(argv[1]) + "/" + f, g)) {
                fail("cannot read " + f);
                continue;
            }
            // Outer boundary not closed by segments: mesh the convex hull.
            g.convex_hull = g.name == "box" || g.name == "guitar";
            inputs.push_back(g);
            real++;
        }
    }
    std::printf("%zu PSLGs (%zu real .poly files)\n", inputs.size(), real);
    for (const auto &g : inputs) {
        try {
            check_pslg(g);
        } catch (const std::exception &e) {
            fail(g.name + ": " + e.what());
        }
    }
    std::printf("cgal: %d passed, %d failed\n", checks_passed, failures);
    return failures == 0 ? 0 : 1;
}
