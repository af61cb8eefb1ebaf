"""Adaptive P1 finite elements on the L-shape, solved by scikit-fem, refined by lepp.

    -Δu = 0 in Ω = (-1, 1)² minus the quadrant (0, 1) × (-1, 0),
     u = g on ∂Ω,  with the exact solution u = r^(2/3) sin(2θ/3)

(θ in [0, 3π/2] from the positive x axis; u vanishes on the two edges at
the re-entrant corner, where ∇u is singular). Each step: solve with
scikit-fem, estimate the error per triangle by the residual estimator
(f = 0, so only the jumps of the normal derivative across interior edges,
η_T² = ½ Σ_{E ⊂ ∂T interior} h_E ‖[∂u_h/∂n]‖²_E), mark by Dörfler (the
smallest set of triangles holding θ = 1/2 of Σ η_T²), refine the marked
triangles by Lepp-Bisection. Uniform refinement converges like N^(-1/3)
here; the adaptive loop recovers the optimal N^(-1/2) in the energy norm.

    python examples/python/adaptive_skfem.py --max-dofs 100000
    python examples/python/adaptive_skfem.py --max-dofs 3000 --check   # CI

``--check`` fails unless the observed rate (least squares over the second
half of the steps) lies in [0.4, 0.6].
"""

import argparse
import sys
import time

import numpy as np
from skfem import Basis, ElementTriP1, Functional, InteriorFacetBasis, condense, solve
from skfem.helpers import grad
from skfem.models.poisson import laplace

import lepp


def theta(x, y):
    return np.mod(np.arctan2(y, x), 2 * np.pi)


def exact(x, y):
    return np.hypot(x, y) ** (2 / 3) * np.sin(2 * theta(x, y) / 3)


def exact_grad(x, y):
    r, t = np.hypot(x, y), theta(x, y)
    ur = 2 / 3 * r ** (-1 / 3) * np.sin(2 * t / 3)  # ∂u/∂r
    ut = 2 / 3 * r ** (-1 / 3) * np.cos(2 * t / 3)  # (1/r) ∂u/∂θ
    return ur * np.cos(t) - ut * np.sin(t), ur * np.sin(t) + ut * np.cos(t)


@Functional
def energy_error2(w):
    gx, gy = exact_grad(w.x[0], w.x[1])
    du = grad(w["uh"])
    return (du[0] - gx) ** 2 + (du[1] - gy) ** 2


@Functional
def jump2(w):
    d = grad(w["u1"]) - grad(w["u2"])
    return w.h * (d[0] * w.n[0] + d[1] * w.n[1]) ** 2


def l_shape():
    pts = [[0, 0], [1, 0], [1, 1], [-1, 1], [-1, -1], [0, -1]]
    segs = [[k, (k + 1) % 6] for k in range(6)]
    mesh = lepp.Mesh.from_pslg(pts, segs, segment_markers=[1] * 6)
    mesh.refine_quality(min_angle=30, max_area=0.1)
    return mesh


def solve_on(mesh):
    """P1 solution on ``mesh`` (lepp), with the energy error and the
    estimator per triangle (in lepp's triangle order)."""
    m = lepp.to_skfem(mesh)
    basis = Basis(m, ElementTriP1(), intorder=4)
    A = laplace.assemble(basis)
    D = basis.get_dofs()  # the boundary
    x = basis.zeros()
    x[D] = exact(*m.p[:, D])
    u = solve(*condense(A, np.zeros(basis.N), x=x, D=D))
    error = np.sqrt(energy_error2.assemble(basis, uh=basis.interpolate(u)))
    fb = [InteriorFacetBasis(m, ElementTriP1(), side=i) for i in (0, 1)]
    per_facet = np.zeros(m.facets.shape[1])
    per_facet[fb[0].find] = jump2.elemental(fb[0], u1=fb[0].interpolate(u), u2=fb[1].interpolate(u))
    eta2 = 0.5 * per_facet[m.t2f].sum(axis=0)
    return basis.N, error, eta2


def dorfler(eta2, fraction=0.5):
    order = np.argsort(eta2)[::-1]
    k = int(np.searchsorted(np.cumsum(eta2[order]), fraction * eta2.sum())) + 1
    return order[:k]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--max-dofs", type=float, default=1e5, help="stop after the first step above this many unknowns")
    ap.add_argument("--check", action="store_true", help="fail unless the observed rate is in [0.4, 0.6]")
    args = ap.parse_args(argv)
    mesh = l_shape()
    rows = []
    t_fem = t_lepp = 0.0
    print(f"{'step':>4} {'dofs':>8} {'triangles':>9} {'energy error':>13} {'estimator':>10} {'marked':>7}")
    for step in range(200):
        t0 = time.perf_counter()
        n, error, eta2 = solve_on(mesh)
        t1 = time.perf_counter()
        marked = dorfler(eta2)
        rows.append((n, error))
        print(f"{step:4d} {n:8d} {mesh.num_triangles:9d} {error:13.4e} {np.sqrt(eta2.sum()):10.4e} {len(marked):7d}")
        if n >= args.max_dofs:
            break
        t2 = time.perf_counter()
        mesh.mark(marked)
        mesh.refine()
        t_lepp += time.perf_counter() - t2
        t_fem += t1 - t0
    dofs, errs = np.array(rows).T
    half = len(rows) // 2
    rate = -np.polyfit(np.log(dofs[half:]), np.log(errs[half:]), 1)[0]
    print(f"observed rate: error ~ N^-{rate:.3f} over steps {half}-{len(rows) - 1} (optimal 0.5, uniform 1/3)")
    print(f"time: scikit-fem solve + estimate {t_fem:.2f} s, lepp mark + refine {t_lepp:.3f} s")
    mesh.verify()
    if args.check and not 0.4 <= rate <= 0.6:
        print(f"FAIL: rate {rate:.3f} outside [0.4, 0.6]", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
