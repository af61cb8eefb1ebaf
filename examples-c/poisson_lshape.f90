!> poisson_lshape.f90: the adaptive loop of poisson_lshape.c in Fortran 2008,
!> through the lepp module (include/lepp.f90), 1-based end to end.
!>
!>   -Laplace(u) = 0 on the L-shape (-1,1)^2 \ [0,1)x(-1,0], u = r^(2/3) sin(2 theta/3) on the boundary.
!>   SOLVE (P1, CSR, CG + symmetric Gauss-Seidel) -> ESTIMATE (jump estimator)
!>   -> MARK (Doerfler theta = 0.5) -> REFINE (Lepp-Bisection) -> TRANSFER (vertex parents)
!>
!> Usage: poisson_lshape [max_unknowns] [--uniform]   (see poisson_lshape.c)
!>
!>   gfortran -O2 -std=f2008 include/lepp.f90 examples-c/poisson_lshape.f90 target/release/liblepp.a \
!>            -lpthread -ldl -lm -o poisson_lshape_f && ./poisson_lshape_f 100000 --uniform
module lshape_fem
  use, intrinsic :: iso_fortran_env, only: dp => real64, i8 => int64, output_unit
  use lepp
  implicit none
  private
  public :: dp, lshape_mesh, run_loop, fitted_rate, effectivity_ok

  real(dp), parameter :: pi = 3.14159265358979323846_dp

  !> The lepp mesh as the FEM code sees it. dof(v) is the unknown of vertex
  !> v, 0 on the Dirichlet boundary (and for a vertex in no triangle).
  type :: fe_mesh
    integer :: nv = 0, nt = 0, n = 0
    real(dp), allocatable :: xy(:, :)
    integer(lepp_index_kind), allocatable :: tri(:, :), nbr(:, :), marker(:, :)
    integer, allocatable :: dof(:)
  end type fe_mesh

  !> Compressed sparse rows, columns sorted; diag(i) is where a_ii sits.
  type :: csr_matrix
    integer :: n = 0
    integer, allocatable :: rowptr(:), col(:), diag(:)
    real(dp), allocatable :: val(:)
  end type csr_matrix

contains

  ! -- The exact solution -----------------------------------------------------

  !> theta in [0, 2 pi): the L covers [0, 3 pi/2].
  real(dp) function polar_angle(x, y)
    real(dp), intent(in) :: x, y
    polar_angle = atan2(y, x)
    if (polar_angle < 0) polar_angle = polar_angle + 2*pi
  end function polar_angle

  real(dp) function u_exact(x, y)
    real(dp), intent(in) :: x, y
    real(dp) :: r
    r = hypot(x, y)
    u_exact = 0
    if (r > 0) u_exact = r**(2.0_dp/3)*sin(2.0_dp/3*polar_angle(x, y))
  end function u_exact

  !> grad u = (2/3) r^(-1/3) (-sin(theta/3), cos(theta/3)).
  function grad_exact(x, y) result(g)
    real(dp), intent(in) :: x, y
    real(dp) :: g(2), c, t
    c = 2.0_dp/3*hypot(x, y)**(-1.0_dp/3)
    t = polar_angle(x, y)
    g = [-c*sin(t/3), c*cos(t/3)]
  end function grad_exact

  ! -- The mesh ------------------------------------------------------------------

  !> The L with its re-entrant corner at the origin, each side its own marker
  !> 1..6, meshed by Lepp-Delaunay at 28 degrees with a maximum area.
  subroutine lshape_mesh(mesh)
    type(lepp_mesh), intent(out) :: mesh
    real(dp), parameter :: corners(2, 6) = reshape([0, 0, 1, 0, 1, 1, -1, 1, -1, -1, 0, -1]*1.0_dp, [2, 6])
    integer(lepp_index_kind), parameter :: sides(2, 6) = reshape([1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 1], [2, 6])
    type(lepp_quality_params) :: params
    type(lepp_quality_stats) :: stats
    call lepp_mesh_from_pslg(mesh, corners, sides, segment_markers=[1, 2, 3, 4, 5, 6])
    params = lepp_quality_params_default()
    params%min_angle_deg = 28
    params%max_area = 0.02_dp
    call lepp_mesh_refine_quality(mesh, params, stats)
    write (*, '(a, i0, a, f0.1, a, f0.1)') 'initial mesh: Lepp-Delaunay at 28 degrees, max area 0.02: ', &
      lepp_mesh_num_triangles(mesh), ' triangles, angles ', stats%min_angle_deg, '..', stats%max_angle_deg
  end subroutine lshape_mesh

  !> Reads the mesh out of lepp and numbers the unknowns: both ends of every
  !> edge with a marker are Dirichlet; every boundary edge must have one
  !> (ok = .false. if lepp lost a marker).
  subroutine read_mesh(mesh, m, ok)
    type(lepp_mesh), intent(in) :: mesh
    type(fe_mesh), intent(out) :: m
    logical, intent(out) :: ok
    integer :: t, i, v
    call lepp_mesh_get_vertices(mesh, m%xy)
    call lepp_mesh_get_triangles(mesh, m%tri)
    call lepp_mesh_get_neighbors(mesh, m%nbr)
    call lepp_mesh_get_edge_markers(mesh, m%marker)
    m%nv = size(m%xy, 2)
    m%nt = size(m%tri, 2)
    allocate (m%dof(m%nv))
    m%dof = 0
    ok = .true.
    do t = 1, m%nt
      m%dof(m%tri(:, t)) = 1
    end do
    do t = 1, m%nt
      do i = 1, 3
        if (m%nbr(i, t) < 0 .and. m%marker(i, t) == 0) ok = .false.
        if (m%marker(i, t) /= 0) m%dof(m%tri([mod(i, 3) + 1, mod(i + 1, 3) + 1], t)) = 0
      end do
    end do
    m%n = 0
    do v = 1, m%nv
      if (m%dof(v) == 0) cycle
      m%n = m%n + 1
      m%dof(v) = m%n
    end do
  end subroutine read_mesh

  !> Twice the area of triangle t; bx, by = twice the area times grad(lambda_i).
  real(dp) function hat_gradients(m, t, bx, by) result(area2)
    type(fe_mesh), intent(in) :: m
    integer, intent(in) :: t
    real(dp), intent(out) :: bx(3), by(3)
    real(dp) :: p(2, 3)
    integer :: i
    p = m%xy(:, m%tri(:, t))
    do i = 1, 3
      bx(i) = p(2, mod(i, 3) + 1) - p(2, mod(i + 1, 3) + 1)
      by(i) = p(1, mod(i + 1, 3) + 1) - p(1, mod(i, 3) + 1)
    end do
    area2 = bx(2)*by(3) - bx(3)*by(2)
  end function hat_gradients

  !> grad u_h on triangle t (constant for P1).
  function grad_uh(m, u, t) result(g)
    type(fe_mesh), intent(in) :: m
    real(dp), intent(in) :: u(:)
    integer, intent(in) :: t
    real(dp) :: g(2), bx(3), by(3), area2
    area2 = hat_gradients(m, t, bx, by)
    g = [dot_product(u(m%tri(:, t)), bx), dot_product(u(m%tri(:, t)), by)]/area2
  end function grad_uh

  ! -- SOLVE -----------------------------------------------------------------------

  !> The pattern (free vertices sharing a triangle), then the stiffness
  !> matrix; b gets the Dirichlet lifting, the only load since f = 0.
  subroutine assemble(m, u, a, b)
    type(fe_mesh), intent(in) :: m
    real(dp), intent(in) :: u(:)
    type(csr_matrix), intent(out) :: a
    real(dp), allocatable, intent(out) :: b(:)
    integer, allocatable :: fill(:), cols(:)
    integer :: t, k, l, i, j, w, first, last, q
    real(dp) :: bx(3), by(3), area2, kij
    a%n = m%n
    allocate (a%rowptr(m%n + 1), a%diag(m%n), b(m%n))
    a%rowptr = 0
    do t = 1, m%nt  ! count with duplicates
      do k = 1, 3
        i = m%dof(m%tri(k, t))
        if (i > 0) a%rowptr(i + 1) = a%rowptr(i + 1) + count(m%dof(m%tri(:, t)) > 0)
      end do
    end do
    a%rowptr(1) = 1
    do i = 1, m%n
      a%rowptr(i + 1) = a%rowptr(i + 1) + a%rowptr(i)
    end do
    allocate (cols(a%rowptr(m%n + 1) - 1))
    fill = a%rowptr(1:m%n)
    do t = 1, m%nt
      do k = 1, 3
        i = m%dof(m%tri(k, t))
        if (i == 0) cycle
        do l = 1, 3
          j = m%dof(m%tri(l, t))
          if (j == 0) cycle
          cols(fill(i)) = j
          fill(i) = fill(i) + 1
        end do
      end do
    end do
    ! Sort each short row by insertion, drop duplicates, compact in place.
    w = 1
    first = 1
    do i = 1, m%n
      last = a%rowptr(i + 1) - 1
      do k = first + 1, last
        j = cols(k)
        q = k
        do while (q > first)
          if (cols(q - 1) <= j) exit
          cols(q) = cols(q - 1)
          q = q - 1
        end do
        cols(q) = j
      end do
      a%rowptr(i) = w
      do k = first, last
        if (k > first) then
          if (cols(k) == cols(k - 1)) cycle
        end if
        if (cols(k) == i) a%diag(i) = w
        cols(w) = cols(k)
        w = w + 1
      end do
      first = last + 1
    end do
    a%rowptr(m%n + 1) = w
    a%col = cols(1:w - 1)
    allocate (a%val(w - 1))
    a%val = 0
    b = 0
    do t = 1, m%nt
      area2 = hat_gradients(m, t, bx, by)
      do k = 1, 3
        i = m%dof(m%tri(k, t))
        if (i == 0) cycle
        do l = 1, 3
          kij = (bx(k)*bx(l) + by(k)*by(l))/(2*area2)
          j = m%dof(m%tri(l, t))
          if (j == 0) then
            b(i) = b(i) - kij*u(m%tri(l, t))
          else
            q = a%rowptr(i)
            do while (a%col(q) /= j)
              q = q + 1
            end do
            a%val(q) = a%val(q) + kij
          end if
        end do
      end do
    end do
  end subroutine assemble

  subroutine csr_apply(a, x, y)
    type(csr_matrix), intent(in) :: a
    real(dp), intent(in) :: x(:)
    real(dp), intent(out) :: y(:)
    integer :: i, k
    do i = 1, a%n
      y(i) = 0
      do k = a%rowptr(i), a%rowptr(i + 1) - 1
        y(i) = y(i) + a%val(k)*x(a%col(k))
      end do
    end do
  end subroutine csr_apply

  !> z = M^-1 r with M = (D + L) D^-1 (D + U): symmetric Gauss-Seidel.
  subroutine sgs_apply(a, r, z)
    type(csr_matrix), intent(in) :: a
    real(dp), intent(in) :: r(:)
    real(dp), intent(out) :: z(:)
    integer :: i, k
    real(dp) :: s
    do i = 1, a%n
      s = r(i)
      do k = a%rowptr(i), a%diag(i) - 1
        s = s - a%val(k)*z(a%col(k))
      end do
      z(i) = s/a%val(a%diag(i))
    end do
    do i = a%n, 1, -1
      s = 0
      do k = a%diag(i) + 1, a%rowptr(i + 1) - 1
        s = s + a%val(k)*z(a%col(k))
      end do
      z(i) = z(i) - s/a%val(a%diag(i))
    end do
  end subroutine sgs_apply

  !> PCG from x. Stops when the Hestenes-Stiefel estimate of the algebraic
  !> energy error (alpha r.z summed over the last 10 steps) is below
  !> energy_tol, or at ||r|| <= 1e-10 ||b||. Returns the iterations, -1 if
  !> 20000 did not suffice.
  integer function pcg(a, b, x, energy_tol) result(iterations)
    type(csr_matrix), intent(in) :: a
    real(dp), intent(in) :: b(:), energy_tol
    real(dp), intent(inout) :: x(:)
    integer, parameter :: delay = 10, max_iter = 20000
    real(dp), allocatable :: r(:), z(:), p(:), q(:)
    real(dp) :: hs(0:delay - 1), rz, rz_new, alpha, stop_at
    integer :: it
    allocate (r(a%n), z(a%n), p(a%n), q(a%n))
    hs = 0
    call csr_apply(a, x, q)
    r = b - q
    stop_at = 1e-10_dp*norm2(b)
    iterations = 0
    if (norm2(r) <= stop_at) return
    call sgs_apply(a, r, z)
    p = z
    rz = dot_product(r, z)
    do it = 1, max_iter
      call csr_apply(a, p, q)
      alpha = rz/dot_product(p, q)
      x = x + alpha*p
      r = r - alpha*q
      hs(mod(it, delay)) = alpha*rz  ! = ||x_it - x_(it-1)||_A^2
      iterations = it
      if ((it >= delay .and. sum(hs) <= energy_tol**2) .or. norm2(r) <= stop_at) return
      call sgs_apply(a, r, z)
      rz_new = dot_product(r, z)
      p = z + (rz_new/rz)*p
      rz = rz_new
    end do
    iterations = -1
  end function pcg

  !> u on the unknowns, from the transferred values as initial guess;
  !> boundary values from the exact solution.
  integer function solve(m, u, energy_tol) result(iterations)
    type(fe_mesh), intent(in) :: m
    real(dp), intent(inout) :: u(:)
    real(dp), intent(in) :: energy_tol
    type(csr_matrix) :: a
    real(dp), allocatable :: b(:), x(:)
    integer :: v
    allocate (x(m%n))
    do v = 1, m%nv
      if (m%dof(v) == 0) then
        u(v) = u_exact(m%xy(1, v), m%xy(2, v))
      else
        x(m%dof(v)) = u(v)
      end if
    end do
    call assemble(m, u, a, b)
    iterations = pcg(a, b, x, energy_tol)
    do v = 1, m%nv
      if (m%dof(v) > 0) u(v) = x(m%dof(v))
    end do
  end function solve

  ! -- ESTIMATE: eta_T^2 = 1/2 sum over interior edges of h_E^2 [du_h/dn]^2 (P1, f = 0)

  subroutine estimate(m, u, eta2)
    type(fe_mesh), intent(in) :: m
    real(dp), intent(in) :: u(:)
    real(dp), allocatable, intent(out) :: eta2(:)
    real(dp), allocatable :: grad(:, :)
    real(dp) :: e(2), h, jump
    integer :: t, i, nb
    allocate (grad(2, m%nt), eta2(m%nt))
    do t = 1, m%nt
      grad(:, t) = grad_uh(m, u, t)
    end do
    eta2 = 0
    do t = 1, m%nt
      do i = 1, 3
        nb = m%nbr(i, t)
        if (nb < 0) cycle  ! Dirichlet edge: no jump term
        e = m%xy(:, m%tri(mod(i + 1, 3) + 1, t)) - m%xy(:, m%tri(mod(i, 3) + 1, t))
        h = norm2(e)
        jump = ((grad(1, t) - grad(1, nb))*e(2) - (grad(2, t) - grad(2, nb))*e(1))/h
        eta2(t) = eta2(t) + 0.5_dp*h*h*jump*jump
      end do
    end do
  end subroutine estimate

  ! -- The true error: 7-point rule, subdivided towards the singular corner ----------

  recursive function error2_on(p, g, depth) result(e2)
    real(dp), intent(in) :: p(2, 3), g(2)
    integer, intent(in) :: depth
    real(dp) :: e2, m01(2), m12(2), m20(2), l(3), ge(2)
    real(dp), parameter :: qa(3) = [1.0_dp/3, 0.059715871789770_dp, 0.797426985353087_dp]
    real(dp), parameter :: qb(3) = [1.0_dp/3, 0.470142064105115_dp, 0.101286507323456_dp]
    real(dp), parameter :: qw(3) = [0.225_dp, 0.132394152788506_dp, 0.125939180544827_dp]
    integer :: o, k
    if (depth > 0 .and. any(p(1, :) == 0 .and. p(2, :) == 0)) then
      m01 = (p(:, 1) + p(:, 2))/2
      m12 = (p(:, 2) + p(:, 3))/2
      m20 = (p(:, 3) + p(:, 1))/2
      e2 = error2_on(reshape([p(:, 1), m01, m20], [2, 3]), g, depth - 1) &
           + error2_on(reshape([m01, p(:, 2), m12], [2, 3]), g, depth - 1) &
           + error2_on(reshape([m20, m12, p(:, 3)], [2, 3]), g, depth - 1) &
           + error2_on(reshape([m01, m12, m20], [2, 3]), g, depth - 1)
      return
    end if
    e2 = 0
    do o = 1, 3
      do k = 1, merge(1, 3, o == 1)
        l = qb(o)
        l(k) = qa(o)
        ge = grad_exact(dot_product(l, p(1, :)), dot_product(l, p(2, :))) - g
        e2 = e2 + qw(o)*dot_product(ge, ge)
      end do
    end do
    e2 = e2*0.5_dp*abs((p(1, 2) - p(1, 1))*(p(2, 3) - p(2, 1)) - (p(1, 3) - p(1, 1))*(p(2, 2) - p(2, 1)))
  end function error2_on

  real(dp) function energy_error(m, u)
    type(fe_mesh), intent(in) :: m
    real(dp), intent(in) :: u(:)
    integer :: t
    energy_error = 0
    do t = 1, m%nt
      energy_error = energy_error + error2_on(m%xy(:, m%tri(:, t)), grad_uh(m, u, t), 12)
    end do
    energy_error = sqrt(energy_error)
  end function energy_error

  ! -- MARK: the smallest set holding theta of sum eta_T^2 (Doerfler) --------------

  subroutine doerfler_mark(mesh, eta2, theta)
    type(lepp_mesh), intent(inout) :: mesh
    real(dp), intent(in) :: eta2(:), theta
    integer, allocatable :: order(:)
    real(dp) :: goal, total
    integer :: n
    call sort_ascending(eta2, order)
    order = order(size(order):1:-1)  ! largest first
    goal = theta*sum(eta2)
    total = 0
    n = 0
    do while (n < size(order) .and. total < goal)
      n = n + 1
      total = total + eta2(order(n))
    end do
    call lepp_mesh_mark(mesh, int(order(1:n), lepp_index_kind))
  end subroutine doerfler_mark

  !> perm such that key(perm) ascends (heapsort: no recursion, no extra memory).
  subroutine sort_ascending(key, perm)
    real(dp), intent(in) :: key(:)
    integer, allocatable, intent(out) :: perm(:)
    integer :: i, last
    perm = [(i, i=1, size(key))]
    do i = size(key)/2, 1, -1
      call sift_down(i, size(key))
    end do
    do last = size(key), 2, -1
      perm([1, last]) = perm([last, 1])
      call sift_down(1, last - 1)
    end do
  contains
    subroutine sift_down(start, hi)
      integer, intent(in) :: start, hi
      integer :: root, child
      root = start
      do while (2*root <= hi)
        child = 2*root
        if (child < hi) then
          if (key(perm(child + 1)) > key(perm(child))) child = child + 1
        end if
        if (key(perm(root)) >= key(perm(child))) return
        perm([root, child]) = perm([child, root])
        root = child
      end do
    end subroutine sift_down
  end subroutine sort_ascending

  ! -- TRANSFER: new vertices are edge midpoints, parents of smaller index ----------

  subroutine transfer(mesh, u)
    type(lepp_mesh), intent(in) :: mesh
    real(dp), allocatable, intent(inout) :: u(:)
    integer(lepp_index_kind), allocatable :: ab(:, :)
    real(dp), allocatable :: old(:)
    integer :: v
    call lepp_mesh_get_vertex_parents(mesh, ab)
    call move_alloc(u, old)
    allocate (u(size(ab, 2)))
    u(1:size(old)) = old
    do v = size(old) + 1, size(ab, 2)
      u(v) = (u(ab(1, v)) + u(ab(2, v)))/2
    end do
  end subroutine transfer

  ! -- The loop -------------------------------------------------------------------

  real(dp) function now()
    integer(i8) :: count, rate
    call system_clock(count, rate)
    now = real(count, dp)/real(rate, dp)
  end function now

  !> SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER until the unknowns reach
  !> target (uniform: mark every triangle, and stop at target/2, since a round
  !> multiplies the unknowns by about 2.5). Fills unknowns, error and
  !> estimator per step; ok = .false. if the solver or the markers failed.
  subroutine run_loop(mesh, target, uniform, steps, unknowns, error, estimator, ok)
    type(lepp_mesh), intent(inout) :: mesh
    integer, intent(in) :: target
    logical, intent(in) :: uniform
    integer, intent(out) :: steps
    real(dp), intent(out) :: unknowns(:), error(:), estimator(:)
    logical, intent(out) :: ok
    type(fe_mesh) :: m
    type(lepp_quality) :: q
    real(dp), allocatable :: u(:), eta2(:)
    real(dp) :: clock(0:5), tol, eta
    integer :: iterations
    if (uniform) then
      write (*, '(/, a)') 'uniform refinement'
    else
      write (*, '(/, a)') 'adaptive refinement'
    end if
    write (*, '(a4, a10, 2a12, a7, a8, a6, " |", 5a8, "  [s]")') 'step', 'unknowns', 'energy err', 'estimator', &
      'eff.', 'min ang', 'CG', 'solve', 'estim.', 'mark', 'refine', 'transf.'
    allocate (u(lepp_mesh_num_vertices(mesh)))
    u = 0
    steps = 0
    do while (steps < size(unknowns))
      clock(0) = now()
      call read_mesh(mesh, m, ok)
      if (.not. ok) then
        write (*, '(a)') 'FAILED: a boundary edge has lost its marker'
        return
      end if
      tol = 0  ! nested iteration: far below the previous estimator
      if (steps > 0) tol = 1e-3_dp*estimator(steps)
      iterations = solve(m, u, tol)
      clock(1) = now()
      call estimate(m, u, eta2)
      eta = sqrt(sum(eta2))
      clock(2) = now()
      steps = steps + 1
      unknowns(steps) = m%n
      error(steps) = energy_error(m, u)
      estimator(steps) = eta
      call lepp_mesh_quality(mesh, q)
      write (*, '(i4, i10, 2es12.4, f7.3, f8.2, i6, " |", 2f8.3)', advance='no') steps - 1, m%n, error(steps), &
        eta, eta/error(steps), q%min_angle%min, iterations, clock(1) - clock(0), clock(2) - clock(1)
      if (iterations < 0) then
        write (*, '(/, a)') 'FAILED: conjugate gradients did not converge'
        ok = .false.
        return
      end if
      if (m%n >= merge(target/2, target, uniform)) exit
      clock(3) = now()
      if (uniform) then
        call lepp_mesh_mark_all(mesh)
      else
        call doerfler_mark(mesh, eta2, 0.5_dp)
      end if
      clock(4) = now()
      call lepp_mesh_refine(mesh)
      clock(5) = now()
      call transfer(mesh, u)
      write (*, '(3f8.3)') clock(4) - clock(3), clock(5) - clock(4), now() - clock(5)
      flush (output_unit)
    end do
    write (*, '(a)') ''
    call lepp_mesh_verify(mesh)
  end subroutine run_loop

  ! -- Rates and checks -------------------------------------------------------------

  !> Least-squares slope of log error against log N over the second half of
  !> the steps (at least 3).
  real(dp) function fitted_rate(steps, unknowns, error) result(slope)
    integer, intent(in) :: steps
    real(dp), intent(in) :: unknowns(:), error(:)
    real(dp), allocatable :: x(:), y(:)
    integer :: k
    k = min(steps, max(3, steps/2))
    x = log(unknowns(steps - k + 1:steps))
    y = log(error(steps - k + 1:steps))
    slope = (k*sum(x*y) - sum(x)*sum(y))/(k*sum(x*x) - sum(x)**2)
  end function fitted_rate

  logical function effectivity_ok(name, steps, error, estimator)
    character(*), intent(in) :: name
    integer, intent(in) :: steps
    real(dp), intent(in) :: error(:), estimator(:)
    real(dp) :: lo, hi
    lo = minval(estimator(1:steps)/error(1:steps))
    hi = maxval(estimator(1:steps)/error(1:steps))
    write (*, '(a, a, f5.3, a, f5.3, a, i0, a)') name, ' effectivity: ', lo, '..', hi, ' over ', steps, &
      ' steps (allowed 0.2..5.0)'
    effectivity_ok = lo >= 0.2_dp .and. hi <= 5.0_dp
  end function effectivity_ok

end module lshape_fem

program poisson_lshape
  use lshape_fem
  use lepp, only: lepp_mesh, lepp_mesh_clone, lepp_mesh_free
  implicit none
  integer, parameter :: max_steps = 200
  type(lepp_mesh) :: initial, mesh
  real(dp) :: n_a(max_steps), err_a(max_steps), eta_a(max_steps), rate_a
  real(dp) :: n_u(max_steps), err_u(max_steps), eta_u(max_steps), rate_u
  integer :: target, steps_a, steps_u, i, io
  logical :: with_uniform, ok, ok_u
  character(64) :: arg

  target = 1000000
  with_uniform = .false.
  do i = 1, command_argument_count()
    call get_command_argument(i, arg)
    if (arg == '--uniform') then
      with_uniform = .true.
    else
      read (arg, *, iostat=io) target
      if (io /= 0 .or. target < 10) then
        write (*, '(a)') 'usage: poisson_lshape [max_unknowns] [--uniform]'
        error stop 2
      end if
    end if
  end do
  write (*, '(a, i0, a)') '-Laplace(u) = 0 on the L-shape, u = r^(2/3) sin(2 theta/3); P1, target ', target, &
    ' unknowns'
  call lshape_mesh(initial)
  call lepp_mesh_clone(initial, mesh)
  call run_loop(mesh, target, .false., steps_a, n_a, err_a, eta_a, ok)
  call lepp_mesh_free(mesh)
  if (ok .and. with_uniform) then
    call lepp_mesh_clone(initial, mesh)
    call run_loop(mesh, target, .true., steps_u, n_u, err_u, eta_u, ok)
    call lepp_mesh_free(mesh)
  end if
  call lepp_mesh_free(initial)
  if (.not. ok) error stop 1

  rate_a = fitted_rate(steps_a, n_a, err_a)
  if (with_uniform) then
    rate_u = fitted_rate(steps_u, n_u, err_u)
    write (*, '(a, f6.3, a, f6.3, a)') 'fitted rates (least squares of log error vs log N over the last steps): &
      &adaptive ', rate_a, ' (optimal -0.5), uniform ', rate_u, ' (expected -1/3)'
  else
    write (*, '(a, f6.3, a)') 'fitted rates (least squares of log error vs log N over the last steps): &
      &adaptive ', rate_a, ' (optimal -0.5)'
  end if
  ok = effectivity_ok('adaptive', steps_a, err_a, eta_a)
  if (with_uniform) then
    ok_u = effectivity_ok('uniform', steps_u, err_u, eta_u)
    ok = ok .and. ok_u
    if (rate_u < -0.42_dp .or. rate_u > -0.25_dp) then
      write (*, '(a, f6.3, a)') 'FAILED: uniform rate ', rate_u, ' is not in [-0.42, -0.25]'
      ok = .false.
    end if
  end if
  if (rate_a > -0.45_dp) then
    write (*, '(a, f6.3, a)') 'FAILED: adaptive rate ', rate_a, ' is not <= -0.45'
    ok = .false.
  end if
  if (.not. ok) then
    write (*, '(a)') 'poisson_lshape.f90: FAILED'
    error stop 1
  end if
  write (*, '(a)') 'poisson_lshape.f90: all checks passed'
end program poisson_lshape
