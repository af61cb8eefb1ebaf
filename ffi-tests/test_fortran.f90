! The Fortran module lepp.f90, 1-based from end to end: create, read back,
! errors through stat=, mark (list, helpers, a bind(c) callback), refine with
! statistics, conformity checked in Fortran, triangle and vertex parents
! (children inside parents, exact interpolation of a linear field), markers,
! quality; Lepp-Delaunay: a PSLG with a hole, its faults through stat=,
! quality refinement with parameters, the budget stop, bisection afterwards;
! 0.4.0: markers in the caller's corner order, markers by vertex pairs and
! boundary edges, interpolate, write + read, exterior holes, and
! lepp_mesh_refine_quality_by with a bind(c) criterion; lepp_mesh_set_num_threads
! (the same arrays on 2 threads as on 1).
! Built with -std=f2008 -Wall -Wextra -Werror -fcheck=all.
module lepp_test_support
  use, intrinsic :: iso_c_binding, only: c_double, c_int, c_int32_t, c_int64_t, c_ptr, c_f_pointer, c_size_t
  use lepp
  implicit none
  private
  public :: check, grid, assert_conforming, count_left_half, linear, stop_on_third, square_side, &
            markers_off_sides, fine_near, tri_area, same_arrays, centroid_x_below

contains

  subroutine check(cond, what)
    logical, intent(in) :: cond
    character(*), intent(in) :: what
    if (.not. cond) then
      write (*, '(a)') 'FAILED: '//what
      error stop 1
    end if
  end subroutine check

  !> The unit square as an n x n grid (rising diagonals), 1-based.
  subroutine grid(n, xy, tri)
    integer, intent(in) :: n
    real(c_double), allocatable, intent(out) :: xy(:, :)
    integer(c_int32_t), allocatable, intent(out) :: tri(:, :)
    integer :: i, j, a, b, c, d, k
    allocate (xy(2, (n + 1)**2), tri(3, 2*n*n))
    do j = 0, n
      do i = 0, n
        xy(:, j*(n + 1) + i + 1) = [real(i, c_double)/n, real(j, c_double)/n]
      end do
    end do
    k = 0
    do j = 0, n - 1
      do i = 0, n - 1
        a = j*(n + 1) + i + 1
        b = a + 1
        d = a + n + 1
        c = d + 1
        tri(:, k + 1) = [a, b, c]
        tri(:, k + 2) = [a, c, d]
        k = k + 2
      end do
    end do
  end subroutine grid

  !> Orientation, neighbour symmetry (1-based), area 1 (or `want_area`).
  subroutine assert_conforming(mesh, want_area)
    type(lepp_mesh), intent(in) :: mesh
    real(c_double), intent(in), optional :: want_area
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), nbr(:, :)
    integer :: t, i, j, n, back, a, b
    real(c_double) :: o, area, want
    want = 1
    if (present(want_area)) want = want_area
    call lepp_mesh_get_vertices(mesh, xy)
    call lepp_mesh_get_triangles(mesh, tri)
    call lepp_mesh_get_neighbors(mesh, nbr)
    area = 0
    do t = 1, size(tri, 2)
      o = (xy(1, tri(2, t)) - xy(1, tri(1, t)))*(xy(2, tri(3, t)) - xy(2, tri(1, t))) &
          - (xy(2, tri(2, t)) - xy(2, tri(1, t)))*(xy(1, tri(3, t)) - xy(1, tri(1, t)))
      call check(o > 0, 'counter-clockwise')
      area = area + o/2
      do i = 1, 3
        n = nbr(i, t)
        if (n == -1) cycle
        call check(n >= 1 .and. n <= size(tri, 2), 'neighbour in range')
        a = tri(mod(i, 3) + 1, t)
        b = tri(mod(i + 1, 3) + 1, t)
        back = 0
        do j = 1, 3
          if (nbr(j, n) == t) back = j
        end do
        call check(back > 0, 'neighbour points back')
        call check(tri(mod(back, 3) + 1, n) == b .and. tri(mod(back + 1, 3) + 1, n) == a, 'same edge, opposite')
      end do
    end do
    call check(abs(area - want) < 1e-12_c_double*want, 'area')
    call lepp_mesh_verify(mesh)
  end subroutine assert_conforming

  !> Callback: marks triangles whose centroid is in the left half; counts calls.
  function count_left_half(xy, triangle, user) bind(c) result(r)
    real(c_double), intent(in) :: xy(6)
    integer(c_int32_t), value :: triangle
    type(c_ptr), value :: user
    integer(c_int) :: r
    integer(c_int), pointer :: calls
    call c_f_pointer(user, calls)
    calls = calls + 1
    call check(triangle == calls, 'callback in index order, 1-based')
    r = 0
    if ((xy(1) + xy(3) + xy(5))/3 < 0.5_c_double) r = 1
  end function count_left_half

  !> Callback: marks triangles whose centroid has x below the real behind `user`.
  function centroid_x_below(xy, triangle, user) bind(c) result(r)
    real(c_double), intent(in) :: xy(6)
    integer(c_int32_t), value :: triangle
    type(c_ptr), value :: user
    integer(c_int) :: r
    real(c_double), pointer :: x_max
    call c_f_pointer(user, x_max)
    call check(triangle >= 1, 'callback 1-based')
    r = merge(1_c_int, 0_c_int, (xy(1) + xy(3) + xy(5))/3 < x_max)
  end function centroid_x_below

  pure real(c_double) function linear(x, y)
    real(c_double), intent(in) :: x, y
    linear = 3*x - 2*y + 0.5_c_double
  end function linear

  !> Progress callback: counts its calls in the integer behind `user` and
  !> asks to stop on the third.
  integer(c_int) function stop_on_third(progress, user) bind(c)
    type(lepp_progress), intent(in) :: progress
    type(c_ptr), value :: user
    integer(c_int), pointer :: calls
    call c_f_pointer(user, calls)
    calls = calls + 1
    stop_on_third = merge(1_c_int, 0_c_int, calls >= 3 .and. progress%num_vertices > 0)
  end function stop_on_third

  !> Side of the unit square a segment lies on: 1 bottom, 2 right, 3 top, 4 left, 0 none.
  pure integer function square_side(p, q)
    real(c_double), intent(in) :: p(2), q(2)
    square_side = 0
    if (p(2) == 0 .and. q(2) == 0) then
      square_side = 1
    else if (p(1) == 1 .and. q(1) == 1) then
      square_side = 2
    else if (p(2) == 1 .and. q(2) == 1) then
      square_side = 3
    else if (p(1) == 0 .and. q(1) == 0) then
      square_side = 4
    end if
  end function square_side

  !> How many edge markers of the (1-based) mesh differ from their edge's side.
  integer function markers_off_sides(mesh)
    type(lepp_mesh), intent(in) :: mesh
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), em(:, :)
    integer :: t, k
    call lepp_mesh_get_vertices(mesh, xy)
    call lepp_mesh_get_triangles(mesh, tri)
    call lepp_mesh_get_edge_markers(mesh, em)
    markers_off_sides = 0
    do t = 1, size(tri, 2)
      do k = 1, 3
        if (em(k, t) /= square_side(xy(:, tri(mod(k, 3) + 1, t)), xy(:, tri(mod(k + 1, 3) + 1, t)))) &
          markers_off_sides = markers_off_sides + 1
      end do
    end do
  end function markers_off_sides

  pure real(c_double) function tri_area(xy)
    real(c_double), intent(in) :: xy(6)
    tri_area = ((xy(3) - xy(1))*(xy(6) - xy(2)) - (xy(4) - xy(2))*(xy(5) - xy(1)))/2
  end function tri_area

  !> Criterion: area above 0.002 with the centroid within 0.2 of the point
  !> behind `user` (real(c_double) :: centre(2)).
  function fine_near(xy, region, user) bind(c) result(r)
    real(c_double), intent(in) :: xy(6)
    integer(c_int32_t), value :: region
    type(c_ptr), value :: user
    integer(c_int) :: r
    real(c_double), pointer :: centre(:)
    real(c_double) :: cx, cy
    call c_f_pointer(user, centre, [2])
    cx = (xy(1) + xy(3) + xy(5))/3 - centre(1)
    cy = (xy(2) + xy(4) + xy(6))/3 - centre(2)
    r = 0
    if (region >= 0 .and. cx*cx + cy*cy < 0.04_c_double .and. tri_area(xy) > 0.002_c_double) r = 1
  end function fine_near

  !> Every array of two meshes is the same, coordinates bit for bit:
  !> vertices, triangles, neighbours, edge and triangle markers, triangle
  !> and vertex parents.
  logical function same_arrays(a, b)
    type(lepp_mesh), intent(in) :: a, b
    real(c_double), allocatable :: xa(:, :), xb(:, :)
    integer(c_int32_t), allocatable :: ia(:, :), ib(:, :), ja(:), jb(:)
    same_arrays = .false.
    call lepp_mesh_get_vertices(a, xa)
    call lepp_mesh_get_vertices(b, xb)
    if (size(xa, 2) /= size(xb, 2)) return
    if (any(transfer(xa, [0_c_int64_t]) /= transfer(xb, [0_c_int64_t]))) return
    call lepp_mesh_get_triangles(a, ia)
    call lepp_mesh_get_triangles(b, ib)
    if (size(ia, 2) /= size(ib, 2)) return
    if (any(ia /= ib)) return
    call lepp_mesh_get_neighbors(a, ia)
    call lepp_mesh_get_neighbors(b, ib)
    if (any(ia /= ib)) return
    call lepp_mesh_get_edge_markers(a, ia)
    call lepp_mesh_get_edge_markers(b, ib)
    if (any(ia /= ib)) return
    call lepp_mesh_get_vertex_parents(a, ia)
    call lepp_mesh_get_vertex_parents(b, ib)
    if (any(ia /= ib)) return
    call lepp_mesh_get_triangle_markers(a, ja)
    call lepp_mesh_get_triangle_markers(b, jb)
    if (any(ja /= jb)) return
    call lepp_mesh_get_triangle_parents(a, ja)
    call lepp_mesh_get_triangle_parents(b, jb)
    if (any(ja /= jb)) return
    same_arrays = .true.
  end function same_arrays

end module lepp_test_support

program test_fortran
  use, intrinsic :: iso_c_binding, only: c_double, c_int, c_int32_t, c_size_t, c_loc, c_funloc, c_sizeof
  use lepp
  use lepp_test_support
  implicit none
  integer :: passed

  passed = 0
  call create_and_read_back()
  call errors_through_stat()
  call mark_and_refine()
  call parents()
  call callback_and_quality()
  call pslg_and_quality()
  call budgets()
  call write_files()
  call convex_hull_flag()
  call coarsen_back()
  call markers_in_the_callers_corner_order()
  call markers_by_vertex_pairs()
  call interpolate_carries_a_linear_field()
  call read_what_was_written()
  call hole_points_outside_the_domain()
  call refine_quality_by_a_criterion()
  call threads_on_one_mesh()
  call read_in_the_order_of_c()
  call tetrahedra_refined()
  write (*, '(a,i0,a)') 'fortran: ', passed, ' passed, 0 failed'

contains

  subroutine done(name)
    character(*), intent(in) :: name
    passed = passed + 1
    write (*, '(a)') 'ok '//name
  end subroutine done

  subroutine create_and_read_back()
    type(lepp_mesh) :: m
    real(c_double) :: xy(2, 4)
    integer(c_int32_t) :: tri(3, 2)
    real(c_double), allocatable :: got_xy(:, :)
    integer(c_int32_t), allocatable :: got_tri(:, :), nbr(:, :), tp(:), vp(:, :)
    integer :: v
    xy = reshape([0, 0, 1, 0, 1, 1, 0, 1], [2, 4])
    tri = reshape([1, 2, 3, 1, 3, 4], [3, 2])
    call check(lepp_version() > 0, 'version')
    call lepp_mesh_create(m, xy, tri)
    call check(lepp_mesh_is_valid(m), 'created')
    call check(lepp_mesh_index_base(m) == 1, 'base 1 by default')
    call check(lepp_mesh_num_vertices(m) == 4 .and. lepp_mesh_num_triangles(m) == 2, 'counts')
    call lepp_mesh_get_vertices(m, got_xy)
    call check(all(got_xy == xy), 'vertices round trip')
    call lepp_mesh_get_triangles(m, got_tri)
    call check(all(got_tri == tri), 'triangles round trip, 1-based')
    call lepp_mesh_get_neighbors(m, nbr)
    call check(all(nbr(:, 1) == [-1, 2, -1]) .and. all(nbr(:, 2) == [-1, -1, 1]), 'neighbours 1-based')
    call lepp_mesh_get_triangle_parents(m, tp)
    call check(all(tp == [1, 2]), 'own parents before refine')
    call lepp_mesh_get_vertex_parents(m, vp)
    do v = 1, 4
      call check(all(vp(:, v) == v), 'vertex is its own parent')
    end do
    call assert_conforming(m)
    call lepp_mesh_free(m)
    call check(.not. lepp_mesh_is_valid(m), 'freed')
    call lepp_mesh_free(m) ! freeing an unassociated mesh is fine
    call done('create_and_read_back')
  end subroutine create_and_read_back

  subroutine convex_hull_flag()
    type(lepp_mesh) :: m
    real(c_double) :: xy(2, 6)
    integer(c_int32_t) :: seg(2, 1)
    integer :: stat
    xy = reshape([0.0_c_double, 0.0_c_double, 1.0_c_double, 0.0_c_double, 1.0_c_double, 1.0_c_double, &
                  0.0_c_double, 1.0_c_double, 0.2_c_double, 0.5_c_double, 0.8_c_double, 0.5_c_double], [2, 6])
    seg = reshape([5, 6], [2, 1])
    call lepp_mesh_from_pslg(m, xy, seg, stat)
    call check(stat == LEPP_ERR_UNBOUNDED_DOMAIN, 'an open segment encloses nothing')
    call lepp_mesh_from_pslg(m, xy, seg, stat, convex_hull=.true.)
    call check(stat == LEPP_OK, 'convex hull meshed')
    call check(lepp_mesh_num_vertices(m) == 6 .and. lepp_mesh_num_triangles(m) > 0, 'hull mesh')
    call lepp_mesh_verify(m)
    call lepp_mesh_free(m)
    call done('convex_hull_flag')
  end subroutine convex_hull_flag

  subroutine write_files()
    type(lepp_mesh) :: m
    real(c_double) :: xy(2, 4)
    integer(c_int32_t) :: tri(3, 2)
    integer :: stat, unit
    character(len=26) :: head
    xy = reshape([0, 0, 1, 0, 1, 1, 0, 1], [2, 4])
    tri = reshape([1, 2, 3, 1, 3, 4], [3, 2])
    call lepp_mesh_create(m, xy, tri)
    call lepp_mesh_write(m, '/tmp/lepp-fortran-write.vtk   ', stat)
    call check(stat == LEPP_OK, 'write .vtk: '//lepp_mesh_last_error(m))
    open (newunit=unit, file='/tmp/lepp-fortran-write.vtk', status='old', action='read')
    read (unit, '(a)') head
    close (unit, status='delete')
    call check(head == '# vtk DataFile Version 3.0', 'legacy VTK header: '//head)
    call lepp_mesh_write(m, '/tmp/lepp-fortran-write.stl', stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'unknown extension')
    call check(index(lepp_mesh_last_error(m), 'unknown output format') > 0, 'message names the fault')
    call lepp_mesh_write(m, '/tmp/no-such-dir/m.vtk', stat)
    call check(stat == LEPP_ERR_IO, 'missing directory')
    call lepp_mesh_free(m)
    call done('write_files')
  end subroutine write_files

  subroutine errors_through_stat()
    type(lepp_mesh) :: m
    real(c_double) :: xy(2, 4)
    integer(c_int32_t) :: tri(3, 2)
    integer :: stat
    character(:), allocatable :: msg
    xy = reshape([0, 0, 1, 0, 1, 1, 0, 1], [2, 4])
    tri = reshape([1, 2, 3, 0, 3, 4], [3, 2])
    call lepp_mesh_create(m, xy, tri, stat)
    call check(stat == LEPP_ERR_INDEX_OUT_OF_RANGE, 'index 0 is out of range in base 1')
    call check(.not. lepp_mesh_is_valid(m), 'no mesh on failure')
    msg = lepp_last_error()
    call check(index(msg, 'triangle 2, corner 1: vertex index 0 out of range') > 0, 'message: '//msg)
    call check(lepp_status_str(stat) == 'index out of range', 'status text')

    tri(1, 2) = 1
    call lepp_mesh_create(m, xy, tri, stat)
    call check(stat == LEPP_OK, 'created')
    call lepp_mesh_mark(m, [1_c_int32_t, 3_c_int32_t], stat)
    call check(stat == LEPP_ERR_INDEX_OUT_OF_RANGE, 'mark 3 of 2')
    call check(lepp_mesh_num_marked(m) == 0, 'nothing marked')
    msg = lepp_mesh_last_error(m)
    call check(index(msg, 'entry 2: triangle index 3 out of range (mesh has 2 triangles)') > 0, 'message: '//msg)
    call lepp_mesh_set_triangle_markers(m, [1_c_int32_t], stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'wrong marker count')
    call lepp_mesh_set_edge_markers(m, reshape([0, 5, 0, 0, 0, 6], [3, 2]), stat)
    call check(stat == LEPP_ERR_INCONSISTENT_MARKER, 'inconsistent markers')
    msg = lepp_mesh_last_error(m)
    call check(index(msg, 'triangle 1, edge 2: marker 5 differs from marker 6') > 0, 'message: '//msg)
    call lepp_mesh_free(m)
    call done('errors_through_stat')
  end subroutine errors_through_stat

  !> Refine near a corner, coarsen the left half (a P1 field restricted), then
  !> everything: the arrays are the input's again.
  subroutine coarsen_back()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :), xy0(:, :), u(:), uc(:), got(:, :)
    integer(c_int32_t), allocatable :: tri0(:, :), origin(:), target(:), got_tri(:, :)
    type(lepp_coarsen_stats) :: cs
    integer(c_int), target :: calls
    integer :: round, v, stat
    integer(c_size_t) :: nt
    call grid(4, xy0, tri0)
    call lepp_mesh_create(m, xy0, tri0)
    do round = 1, 3
      call lepp_mesh_mark_near(m, 0.1_c_double, 0.1_c_double, 0.3_c_double)
      call lepp_mesh_refine(m)
    end do
    nt = lepp_mesh_num_triangles(m)
    call lepp_mesh_get_vertices(m, xy)
    allocate (u(size(xy, 2)))
    do v = 1, size(xy, 2)
      u(v) = linear(xy(1, v), xy(2, v))
    end do
    call lepp_mesh_mark_coarsen(m, [0_c_int32_t], stat)
    call check(stat == LEPP_ERR_INDEX_OUT_OF_RANGE, 'index 0 refused in base 1')
    calls = 0
    call lepp_mesh_mark_coarsen_by(m, count_left_half, c_loc(calls))
    call check(calls == int(nt), 'called once per triangle')
    call check(lepp_mesh_num_coarsen_marked(m) > 0, 'marked by callback')
    call lepp_mesh_coarsen(m, cs)
    call check(cs%size == c_sizeof(cs) .and. cs%complete == 1 .and. cs%triangles_before == nt, 'coarsen stats')
    call check(cs%triangles_after == lepp_mesh_num_triangles(m) .and. cs%vertices_removed > 0, 'removed')
    call lepp_mesh_get_vertex_origins(m, origin)
    call lepp_mesh_get_triangle_targets(m, target)
    call check(size(target) == nt .and. all(target >= 1) .and. all(target <= cs%triangles_after), 'targets')
    call lepp_mesh_restrict_p1(m, u(2:), uc, stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'wrong field length')
    call lepp_mesh_restrict_p1(m, u, uc)
    call check(all(uc == u(origin)), 'restriction is injection')
    call lepp_mesh_get_vertices(m, got)
    do v = 1, size(got, 2)
      call check(uc(v) == linear(got(1, v), got(2, v)), 'linear field exact')
    end do
    call lepp_mesh_mark_coarsen_all(m)
    call lepp_mesh_coarsen(m)
    call lepp_mesh_get_vertices(m, got)
    call lepp_mesh_get_triangles(m, got_tri)
    call check(all(got == xy0) .and. all(got_tri == tri0), 'back to the input')
    call lepp_mesh_clear_coarsen_marks(m)
    call assert_conforming(m)
    call lepp_mesh_free(m)
    call done('coarsen_back')
  end subroutine coarsen_back

  subroutine mark_and_refine()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), em(:, :), nbr(:, :), tm(:), tp(:)
    type(lepp_refine_stats) :: st
    integer :: round, t, i
    call grid(4, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    ! Boundary edges get marker 7, triangles region 100 + t.
    call lepp_mesh_get_neighbors(m, nbr)
    allocate (em(3, size(nbr, 2)))
    em = merge(7, 0, nbr == -1)
    call lepp_mesh_set_edge_markers(m, em)
    call lepp_mesh_set_triangle_markers(m, [(100_c_int32_t + t, t = 1, size(tri, 2))])
    call lepp_mesh_mark(m, [1_c_int32_t, 32_c_int32_t, 1_c_int32_t])
    call check(lepp_mesh_num_marked(m) == 2, 'duplicates count once')
    call lepp_mesh_refine(m, st)
    call check(st%size == c_sizeof_stats(), 'stats layout matches C')
    call check(st%targets == 2 .and. st%complete == 1, 'stats')
    call check(lepp_mesh_num_triangles(m) == 32 + st%bisections, 'new triangles')
    call check(lepp_mesh_num_vertices(m) == 25 + st%new_vertices, 'new vertices')
    call check(st%before%num_triangles == 32 .and. abs(st%before%min_angle - 45) < 1e-12_c_double, 'before')
    call assert_conforming(m)
    do round = 1, 4
      call lepp_mesh_mark_area_above(m, 1.0_c_double/100)
      call lepp_mesh_mark_near(m, 0.3_c_double, 0.6_c_double, 0.0_c_double)
      call lepp_mesh_refine(m)
      call assert_conforming(m)
    end do
    call lepp_mesh_mark_min_angle_below(m, 1.0_c_double)
    call check(lepp_mesh_num_marked(m) == 0, 'angles stay above 22.5')
    call lepp_mesh_mark_all(m)
    call lepp_mesh_clear_marks(m)
    call check(lepp_mesh_num_marked(m) == 0, 'cleared')
    ! Markers were carried along.
    call lepp_mesh_get_neighbors(m, nbr)
    call lepp_mesh_get_edge_markers(m, em)
    call check(all(merge(7, 0, nbr == -1) == em), 'boundary markers follow the split edges')
    call lepp_mesh_get_triangle_markers(m, tm)
    call lepp_mesh_get_triangle_parents(m, tp)
    do t = 1, size(tm)
      call check(tm(t) >= 101 .and. tm(t) <= 132, 'region ids inherited')
    end do
    i = size(tp)
    call check(i == size(tm), 'sizes')
    call lepp_mesh_free(m)
    call done('mark_and_refine')
  end subroutine mark_and_refine

  integer(c_size_t) function c_sizeof_stats()
    type(lepp_refine_stats), target :: s
    c_sizeof_stats = storage_size(s, c_size_t)/8
  end function c_sizeof_stats

  subroutine parents()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :), old_xy(:, :), u(:)
    integer(c_int32_t), allocatable :: tri(:, :), old_tri(:, :), tp(:), vp(:, :)
    integer :: round, t, v, k, p, old_nv
    real(c_double) :: c(2)
    call grid(4, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    allocate (u(size(xy, 2)))
    do v = 1, size(xy, 2)
      u(v) = linear(xy(1, v), xy(2, v))
    end do
    do round = 1, 5
      call lepp_mesh_get_vertices(m, old_xy)
      call lepp_mesh_get_triangles(m, old_tri)
      old_nv = size(old_xy, 2)
      call lepp_mesh_mark(m, [(int(t, c_int32_t), t = round, size(old_tri, 2), 3)])
      call lepp_mesh_refine(m)
      call lepp_mesh_get_vertices(m, xy)
      call lepp_mesh_get_triangles(m, tri)
      call lepp_mesh_get_triangle_parents(m, tp)
      call lepp_mesh_get_vertex_parents(m, vp)
      ! Children's centroids lie in their parents (1-based parents).
      do t = 1, size(tri, 2)
        p = tp(t)
        call check(p >= 1 .and. p <= size(old_tri, 2), 'parent in range')
        c = (xy(:, tri(1, t)) + xy(:, tri(2, t)) + xy(:, tri(3, t)))/3
        do k = 1, 3
          call check(side(old_xy(:, old_tri(k, p)), old_xy(:, old_tri(mod(k, 3) + 1, p)), c) > 0, &
                     'centroid inside parent')
        end do
      end do
      ! Old vertices are their own parents; new ones midpoints; a linear
      ! field carried by u(v) = (u(a) + u(b)) / 2 is exact on this dyadic mesh.
      u = [u, [(0.0_c_double, v = old_nv + 1, size(xy, 2))]]
      do v = 1, size(xy, 2)
        if (v <= old_nv) then
          call check(all(vp(:, v) == v), 'old vertex')
        else
          call check(all(vp(:, v) >= 1 .and. vp(:, v) < v), 'parents are older vertices')
          call check(all(xy(:, v) == (xy(:, vp(1, v)) + xy(:, vp(2, v)))/2), 'midpoint')
          u(v) = (u(vp(1, v)) + u(vp(2, v)))/2
        end if
        call check(u(v) == linear(xy(1, v), xy(2, v)), 'exact interpolation')
      end do
    end do
    call assert_conforming(m)
    call lepp_mesh_free(m)
    call done('parents')
  end subroutine parents

  pure real(c_double) function side(a, b, p)
    real(c_double), intent(in) :: a(2), b(2), p(2)
    side = (b(1) - a(1))*(p(2) - a(2)) - (b(2) - a(2))*(p(1) - a(1))
  end function side

  subroutine callback_and_quality()
    type(lepp_mesh) :: m, copy
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :)
    integer(c_int), target :: calls
    type(lepp_quality) :: q
    call grid(4, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    calls = 0
    call lepp_mesh_mark_by(m, count_left_half, c_loc(calls))
    call check(calls == 32, 'called once per triangle')
    call check(lepp_mesh_num_marked(m) == 16, 'left half marked')
    call lepp_mesh_clone(m, copy)
    call lepp_mesh_refine(copy)
    call check(lepp_mesh_num_triangles(m) == 32 .and. lepp_mesh_num_triangles(copy) > 32, 'clone independent')
    call lepp_mesh_quality(m, q)
    call check(q%size == storage_size(q, c_size_t)/8, 'quality layout matches C')
    call check(q%num_triangles == 32 .and. q%num_vertices == 25, 'quality counts')
    call check(abs(q%min_angle%min - 45) < 1e-12_c_double .and. abs(q%max_angle%max - 90) < 1e-12_c_double, 'angles')
    call check(abs(q%total_area - 1) < 1e-14_c_double .and. sum(q%regions) == 32, 'area and regions')
    call lepp_mesh_quality(copy, q)
    call check(q%min_angle%min >= 22.5_c_double - 1e-9_c_double, 'angle bound')
    call lepp_mesh_free(copy)
    call lepp_mesh_free(m)
    call done('callback_and_quality')
  end subroutine callback_and_quality

  !> The square [0,2]^2 (marker 1) with a square hole [0.5,1.5]^2 (marker 2),
  !> 1-based; region 4 with area bound 0.02.
  subroutine pslg_and_quality()
    type(lepp_mesh) :: m
    real(c_double) :: xy(2, 8), holes(2, 1), regions(4, 1)
    integer(c_int32_t) :: seg(2, 8), markers(8)
    integer(c_int32_t), allocatable :: tri(:, :), nbr(:, :), em(:, :), tm(:)
    real(c_double), allocatable :: got(:, :)
    type(lepp_quality_params) :: p
    type(lepp_quality_stats) :: st
    type(lepp_quality) :: q
    integer :: stat, t, i
    integer(c_size_t) :: nt
    character(:), allocatable :: msg
    xy = reshape([0.0_c_double, 0.0_c_double, 2.0_c_double, 0.0_c_double, 2.0_c_double, 2.0_c_double, &
                  0.0_c_double, 2.0_c_double, 0.5_c_double, 0.5_c_double, 1.5_c_double, 0.5_c_double, &
                  1.5_c_double, 1.5_c_double, 0.5_c_double, 1.5_c_double], [2, 8])
    seg = reshape([1, 2, 2, 3, 3, 4, 4, 1, 5, 6, 6, 7, 7, 8, 8, 5], [2, 8])
    markers = [1, 1, 1, 1, 2, 2, 2, 2]
    holes(:, 1) = [1.0_c_double, 1.0_c_double]
    regions(:, 1) = [0.25_c_double, 0.25_c_double, 4.0_c_double, 0.02_c_double]

    ! Faults, 1-based in the messages.
    call lepp_mesh_from_pslg(m, reshape([xy, xy(:, 3)], [2, 9]), seg, stat, markers, holes, regions)
    call check(stat == LEPP_ERR_DUPLICATE_POINT .and. .not. lepp_mesh_is_valid(m), 'duplicate point')
    msg = lepp_last_error()
    call check(index(msg, 'points 3 and 9 have the same coordinates') > 0, 'message: '//msg)
    call lepp_mesh_from_pslg(m, xy, reshape([seg, 1, 3, 2, 4], [2, 10]), stat)
    call check(stat == LEPP_ERR_SEGMENTS_CROSS, 'crossing')
    msg = lepp_last_error()
    call check(index(msg, 'segments 9 and 10 cross') > 0, 'message: '//msg)
    call lepp_mesh_from_pslg(m, xy, seg, stat, holes=reshape([5.0_c_double, 5.0_c_double], [2, 1]))
    call check(stat == LEPP_ERR_SEED_OUTSIDE_DOMAIN, 'hole outside')
    call lepp_mesh_from_pslg(m, xy, seg, stat, segment_markers=markers(1:3))
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'marker count')

    call lepp_mesh_from_pslg(m, xy, seg, stat, markers, holes, regions)
    call check(stat == LEPP_OK .and. lepp_mesh_num_triangles(m) == 8, 'CDT of the square with a hole')
    call assert_conforming(m, 3.0_c_double)

    ! Bad parameters fail before the mesh is touched.
    nt = lepp_mesh_num_triangles(m)
    p = lepp_quality_params_default()
    call check(p%min_angle_deg == 20 .and. p%strategy == LEPP_STRATEGY_IMPROVED .and. p%constrained_first == 1, &
               'defaults')
    p%strategy = 9
    call lepp_mesh_refine_quality(m, p, st, stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT .and. lepp_mesh_num_triangles(m) == nt, 'bad strategy')
    msg = lepp_mesh_last_error(m)
    call check(index(msg, 'params->strategy = 9') > 0, 'message: '//msg)

    ! The budget stop is not an error.
    p = lepp_quality_params_default()
    p%min_angle_deg = 30
    p%max_new_vertices = 3
    call lepp_mesh_refine_quality(m, p, st, stat)
    call check(stat == LEPP_OK .and. st%complete == 0 .and. st%budget_exhausted == 1, 'budget stop')
    call check(st%new_vertices == 3 .and. st%bad_left > 0, 'budget stats')
    call check(st%size == storage_size(st, c_size_t)/8, 'stats layout matches C')

    p%max_new_vertices = 0
    p%strategy = LEPP_STRATEGY_CENTROID
    call lepp_mesh_refine_quality(m, p, st)
    call check(st%complete == 1 .and. st%bad_left == 0 .and. st%centroids > 0, 'complete at 30 degrees')
    call lepp_mesh_quality(m, q)
    call check(q%min_angle%min >= 30 - 1e-9_c_double, 'min angle 30')
    call check(abs(q%min_angle%min - st%min_angle_deg) < 1e-9_c_double, 'stats agree with quality')
    call assert_conforming(m, 3.0_c_double)

    ! Markers: boundary edges carry their segment's marker; region 4 is bounded.
    call lepp_mesh_get_vertices(m, got)
    call lepp_mesh_get_triangles(m, tri)
    call lepp_mesh_get_neighbors(m, nbr)
    call lepp_mesh_get_edge_markers(m, em)
    call lepp_mesh_get_triangle_markers(m, tm)
    call check(all(tm == 4), 'region id')
    do t = 1, size(tri, 2)
      call check(abs(area_of(got(:, tri(1, t)), got(:, tri(2, t)), got(:, tri(3, t)))) <= 0.02_c_double, 'area bound')
      do i = 1, 3
        if (nbr(i, t) == -1) then
          call check(em(i, t) == outer_or_hole(got(:, tri(mod(i, 3) + 1, t))), 'boundary marker')
        else
          call check(em(i, t) == 0, 'interior marker')
        end if
      end do
    end do

    ! Lepp-Bisection afterwards, 1-based.
    call lepp_mesh_mark(m, [1_c_int32_t, int(lepp_mesh_num_triangles(m), c_int32_t)])
    call lepp_mesh_refine(m)
    call lepp_mesh_quality(m, q)
    call check(q%min_angle%min >= 15 - 1e-9_c_double, 'bisection keeps half the angle')
    call assert_conforming(m, 3.0_c_double)
    call lepp_mesh_free(m)
    call done('pslg_and_quality')
  end subroutine pslg_and_quality

  !> A triangle limit and a cancelling callback with user data, both through
  !> lepp_budget; then a budget-free call finishes the job.
  subroutine budgets()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :)
    type(lepp_budget) :: b
    type(lepp_refine_stats) :: st
    type(lepp_quality_stats) :: qs
    type(lepp_quality_params) :: p
    integer(c_int), target :: calls
    integer(c_size_t) :: nv0
    call grid(16, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    call lepp_mesh_mark_all(m)
    call check(b%max_triangles == 0 .and. b%max_seconds == 0, 'a new budget has no limits')
    b%max_triangles = lepp_mesh_num_triangles(m) + 40
    call lepp_mesh_refine_with_budget(m, b, st)
    call check(st%stop == LEPP_STOP_SIZE_LIMIT .and. st%complete == 0, 'size limit stop')
    call check(lepp_mesh_num_triangles(m) <= b%max_triangles .and. lepp_mesh_num_marked(m) > 0, 'within limit')
    call assert_conforming(m)
    b = lepp_budget()
    calls = 0
    b%progress = c_funloc(stop_on_third)
    b%user = c_loc(calls)
    b%progress_interval = 4
    nv0 = lepp_mesh_num_vertices(m)
    call lepp_mesh_refine_with_budget(m, b, st)
    call check(st%stop == LEPP_STOP_CANCELLED .and. calls == 3, 'cancelled on the third call')
    call check(lepp_mesh_num_vertices(m) == nv0 + 11, 'stopped before insertion 12')
    call lepp_mesh_refine(m, st)
    call check(st%complete == 1 .and. st%stop == LEPP_STOP_FINISHED .and. lepp_mesh_num_marked(m) == 0, 'finished')
    call assert_conforming(m)
    p = lepp_quality_params_default()
    p%min_angle_deg = 30
    p%max_area = 1e-4_c_double
    b = lepp_budget()
    b%max_vertices = lepp_mesh_num_vertices(m) + 10
    call lepp_mesh_refine_quality_with_budget(m, p, b, qs)
    call check(qs%size == storage_size(qs, c_size_t)/8, 'quality stats layout matches C')
    call check(qs%stop == LEPP_STOP_SIZE_LIMIT .and. qs%new_vertices <= 10, 'quality size limit')
    call lepp_mesh_free(m)
    call done('budgets')
  end subroutine budgets

  pure real(c_double) function area_of(a, b, c)
    real(c_double), intent(in) :: a(2), b(2), c(2)
    area_of = ((b(1) - a(1))*(c(2) - a(2)) - (b(2) - a(2))*(c(1) - a(1)))/2
  end function area_of

  !> 1 for a point on the outer square [0,2]^2, 2 for one on the hole.
  pure integer function outer_or_hole(p)
    real(c_double), intent(in) :: p(2)
    outer_or_hole = 2
    if (p(1) == 0 .or. p(1) == 2 .or. p(2) == 0 .or. p(2) == 2) outer_or_hole = 1
  end function outer_or_hole

  !> scikit-fem sorts each triangle's corners, so half arrive clockwise; the
  !> markers computed in that corner order must land on the right edges.
  subroutine markers_in_the_callers_corner_order()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), em(:, :), flipped(:), tm(:)
    integer(c_int32_t) :: c(3), x
    integer :: t, i, nflip, stat
    character(:), allocatable :: msg
    call grid(4, xy, tri)
    allocate (em(3, size(tri, 2)))
    nflip = 0
    do t = 1, size(tri, 2)
      c = tri(:, t)
      if (c(1) > c(2)) then
        x = c(1); c(1) = c(2); c(2) = x
      end if
      if (c(2) > c(3)) then
        x = c(2); c(2) = c(3); c(3) = x
      end if
      if (c(1) > c(2)) then
        x = c(1); c(1) = c(2); c(2) = x
      end if
      tri(:, t) = c
      if ((xy(1, c(2)) - xy(1, c(1)))*(xy(2, c(3)) - xy(2, c(1))) &
          - (xy(2, c(2)) - xy(2, c(1)))*(xy(1, c(3)) - xy(1, c(1))) < 0) nflip = nflip + 1
      do i = 1, 3
        em(i, t) = square_side(xy(:, c(mod(i, 3) + 1)), xy(:, c(mod(i + 1, 3) + 1)))
      end do
    end do
    call check(nflip > 0 .and. nflip < size(tri, 2), 'some triangles clockwise')
    call lepp_mesh_create(m, xy, tri, edge_markers=em, triangle_markers=[(9_c_int32_t, t = 1, size(tri, 2))])
    call check(markers_off_sides(m) == 0, 'markers on their edges')
    call check(lepp_mesh_num_flipped_input(m) == nflip, 'flipped count')
    call lepp_mesh_get_flipped_input(m, flipped)
    call check(size(flipped) == nflip .and. flipped(1) >= 1, 'flipped 1-based')
    call check(all(flipped(2:) > flipped(:nflip - 1)), 'flipped increasing')
    call lepp_mesh_get_triangle_markers(m, tm)
    call check(all(tm == 9), 'triangle markers at creation')
    call lepp_mesh_mark_all(m)
    call lepp_mesh_refine(m)
    call check(markers_off_sides(m) == 0, 'markers stay on their edges')
    call assert_conforming(m)
    call lepp_mesh_free(m)
    ! Bad input: the wrapper's shape check, and lepp's conflict message.
    call lepp_mesh_create(m, xy, tri, stat, edge_markers=em(:, 1:3))
    call check(stat == LEPP_ERR_INVALID_ARGUMENT .and. .not. lepp_mesh_is_valid(m), 'edge_markers shape')
    xy = reshape([0, 0, 1, 0, 1, 1, 0, 1], [2, 4])
    call lepp_mesh_create(m, xy(:, 1:4), reshape([1, 2, 3, 1, 3, 4], [3, 2]), stat, &
                          edge_markers=reshape([0, 5, 0, 0, 0, 6], [3, 2]))
    call check(stat == LEPP_ERR_INCONSISTENT_MARKER .and. .not. lepp_mesh_is_valid(m), 'conflicting markers')
    msg = lepp_last_error()
    call check(index(msg, 'marker 5 differs from marker 6') > 0, 'message: '//msg)
    call done('markers_in_the_callers_corner_order')
  end subroutine markers_in_the_callers_corner_order

  subroutine markers_by_vertex_pairs()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), be(:, :), bm(:), bm2(:), em(:, :), em2(:, :)
    integer :: k, round, stat
    character(:), allocatable :: msg
    call grid(2, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    ! Vertex (i, j) is j*3 + i + 1: bottom 1-2-3, right 3-6-9, top 7-8-9, left 1-4-7.
    call lepp_mesh_set_edge_markers_by_vertices(m, reshape([1, 2, 3, 2, 3, 6, 9, 6, 8, 9, 7, 8, 4, 7, 1, 4], [2, 8]), &
                                                [1, 1, 2, 2, 3, 3, 4, 4])
    call check(markers_off_sides(m) == 0, 'markers by vertex pairs')
    do round = 1, 2
      call lepp_mesh_mark_all(m)
      call lepp_mesh_refine(m)
    end do
    call check(markers_off_sides(m) == 0, 'after refining')
    call lepp_mesh_get_vertices(m, xy)
    call lepp_mesh_get_boundary_edges(m, be, bm)
    call check(lepp_mesh_num_boundary_edges(m) == 16 .and. size(be, 2) == 16 .and. size(bm) == 16, '16 boundary edges')
    do k = 1, 16
      call check(bm(k) /= 0 .and. bm(k) == square_side(xy(:, be(1, k)), xy(:, be(2, k))), 'boundary marker')
    end do
    ! Round trip: new ids set back by the boundary edges' own vertex pairs.
    call lepp_mesh_set_edge_markers_by_vertices(m, be, bm + 10)
    call lepp_mesh_get_boundary_edges(m, be, bm2)
    call check(all(bm2 == bm + 10), 'round trip')
    ! Bad pairs change nothing; lepp names them.
    call lepp_mesh_get_edge_markers(m, em)
    call lepp_mesh_set_edge_markers_by_vertices(m, reshape([1, 10, 1, 9], [2, 2]), [5, 5], stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'not an edge')
    msg = lepp_mesh_last_error(m)
    call check(index(msg, '(1, 9)') > 0, 'message: '//msg)
    call lepp_mesh_set_edge_markers_by_vertices(m, reshape([1, 1000], [2, 1]), [5], stat)
    call check(stat == LEPP_ERR_INDEX_OUT_OF_RANGE, 'vertex out of range')
    call lepp_mesh_set_edge_markers_by_vertices(m, reshape([1, 2], [2, 1]), [5, 6], stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'shape check')
    call lepp_mesh_get_edge_markers(m, em2)
    call check(all(em == em2), 'nothing changed')
    call lepp_mesh_free(m)
    call done('markers_by_vertex_pairs')
  end subroutine markers_by_vertex_pairs

  subroutine interpolate_carries_a_linear_field()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :), u0(:, :), u(:, :), s(:), s0(:), bad(:, :)
    integer(c_int32_t), allocatable :: tri(:, :)
    integer :: v, nv0, stat
    character(:), allocatable :: msg
    call grid(3, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    nv0 = size(xy, 2)
    allocate (u0(2, nv0))
    do v = 1, nv0
      u0(1, v) = linear(xy(1, v), xy(2, v))
      u0(2, v) = 5*u0(1, v)
    end do
    call lepp_mesh_mark(m, [1_c_int32_t, 6_c_int32_t, 12_c_int32_t])
    call lepp_mesh_refine(m)
    call lepp_mesh_get_vertices(m, xy)
    call check(size(xy, 2) > nv0, 'new vertices')
    call lepp_mesh_interpolate(m, u0, u)
    s0 = u0(1, :)
    call lepp_mesh_interpolate(m, s0, s)
    call check(size(u, 1) == 2 .and. size(u, 2) == size(xy, 2) .and. size(s) == size(xy, 2), 'shapes')
    do v = 1, size(xy, 2)
      call check(abs(u(1, v) - linear(xy(1, v), xy(2, v))) < 1e-12_c_double, 'exact')
      call check(abs(u(2, v) - 5*u(1, v)) < 1e-12_c_double .and. s(v) == u(1, v), 'components')
    end do
    allocate (bad(2, nv0 + 1))
    bad = 0
    call lepp_mesh_interpolate(m, bad, u, stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'wrong vertex count')
    msg = lepp_mesh_last_error(m)
    call check(index(msg, 'before the last refine') > 0, 'message: '//msg)
    call lepp_mesh_interpolate(m, u0(:, 1:0), u, stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'empty field')
    call lepp_mesh_free(m)
    call done('interpolate_carries_a_linear_field')
  end subroutine interpolate_carries_a_linear_field

  subroutine read_what_was_written()
    type(lepp_mesh) :: m, r
    real(c_double), allocatable :: xy(:, :), rxy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), rtri(:, :)
    character(len=4), parameter :: ext(4) = ['vtk ', 'vtu ', 'msh ', 'node']
    integer :: k, stat, unit
    character(:), allocatable :: msg
    call grid(3, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    call lepp_mesh_mark(m, [5_c_int32_t])
    call lepp_mesh_refine(m)
    call lepp_mesh_get_vertices(m, xy)
    call lepp_mesh_get_triangles(m, tri)
    do k = 1, 4
      call lepp_mesh_write(m, '/tmp/lepp-fortran-read.'//trim(ext(k)))
      call lepp_mesh_read(r, '/tmp/lepp-fortran-read.'//ext(k), stat)
      call check(stat == LEPP_OK, 'read .'//trim(ext(k))//': '//lepp_last_error())
      call check(lepp_mesh_index_base(r) == 1, 'read 1-based by default')
      call lepp_mesh_get_vertices(r, rxy)
      call lepp_mesh_get_triangles(r, rtri)
      call check(all(shape(rxy) == shape(xy)) .and. all(shape(rtri) == shape(tri)), 'counts '//ext(k))
      call check(all(rxy == xy) .and. all(rtri == tri), 'same mesh '//ext(k))
      call lepp_mesh_free(r)
      open (newunit=unit, file='/tmp/lepp-fortran-read.'//trim(ext(k)), status='old')
      close (unit, status='delete')
    end do
    open (newunit=unit, file='/tmp/lepp-fortran-read.ele', status='old')
    close (unit, status='delete')
    call lepp_mesh_read(r, '/tmp/lepp-fortran-missing.vtk', stat)
    call check(stat == LEPP_ERR_IO .and. .not. lepp_mesh_is_valid(r), 'missing file')
    msg = lepp_last_error()
    call check(index(msg, 'lepp-fortran-missing.vtk') > 0, 'message: '//msg)
    call lepp_mesh_read(r, '/tmp/lepp-fortran-read.stl', stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'unknown extension')
    msg = lepp_last_error()
    call check(index(msg, 'unknown input format') > 0, 'message: '//msg)
    call lepp_mesh_read(r, '/tmp/lepp-fortran-read.vtk', stat, index_base=2)
    call check(stat == LEPP_ERR_BAD_INDEX_BASE, 'bad base')
    call lepp_mesh_free(m)
    call done('read_what_was_written')
  end subroutine read_what_was_written

  subroutine hole_points_outside_the_domain()
    type(lepp_mesh) :: m
    real(c_double) :: xy(2, 4), holes(2, 2)
    integer(c_int32_t) :: seg(2, 4)
    integer(c_int32_t), allocatable :: got(:)
    integer :: stat
    xy = reshape([0, 0, 1, 0, 1, 1, 0, 1], [2, 4])
    seg = reshape([1, 2, 2, 3, 3, 4, 4, 1], [2, 4])
    holes = reshape([3.0_c_double, 0.5_c_double, 0.5_c_double, 2.0_c_double], [2, 2])
    call lepp_mesh_from_pslg(m, xy, seg, stat, holes=holes)
    call check(stat == LEPP_ERR_SEED_OUTSIDE_DOMAIN .and. .not. lepp_mesh_is_valid(m), 'refused without the flag')
    call lepp_mesh_from_pslg(m, xy, seg, stat, holes=holes, ignore_exterior_holes=.true.)
    call check(stat == LEPP_OK .and. lepp_mesh_num_triangles(m) == 2, 'ignored with the flag')
    call check(lepp_mesh_num_exterior_holes(m) == 2, 'two ignored')
    call lepp_mesh_get_exterior_holes(m, got)
    call check(all(got == [1, 2]), 'listed 1-based')
    call lepp_mesh_free(m)
    call lepp_mesh_from_pslg(m, xy, seg, stat, holes=holes(:, 2:1), ignore_exterior_holes=.true., convex_hull=.true.)
    call check(stat == LEPP_OK .and. lepp_mesh_num_exterior_holes(m) == 0, 'both flags, no holes')
    call lepp_mesh_free(m)
    call done('hole_points_outside_the_domain')
  end subroutine hole_points_outside_the_domain

  subroutine refine_quality_by_a_criterion()
    type(lepp_mesh) :: m
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :)
    real(c_double), target :: centre(2)
    type(lepp_quality_params) :: p
    type(lepp_quality_stats) :: st
    type(lepp_budget) :: b
    type(lepp_quality) :: q
    integer :: t, k, stat
    integer(c_size_t) :: nt
    real(c_double) :: c(6), max_area
    character(:), allocatable :: msg
    centre = [0.25_c_double, 0.25_c_double]
    call grid(4, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    p = lepp_quality_params_default()
    p%min_angle_deg = 25
    call lepp_mesh_refine_quality_by(m, fine_near, p, c_loc(centre), stats=st)
    call check(st%complete == 1 .and. st%bad_left == 0 .and. st%new_vertices > 0, 'complete')
    call assert_conforming(m)
    call lepp_mesh_get_vertices(m, xy)
    call lepp_mesh_get_triangles(m, tri)
    max_area = 0
    do t = 1, size(tri, 2)
      do k = 1, 3
        c(2*k - 1:2*k) = xy(:, tri(k, t))
      end do
      call check(fine_near(c, 0_c_int32_t, c_loc(centre)) == 0, 'criterion met everywhere')
      max_area = max(max_area, tri_area(c))
    end do
    call check(max_area > 0.01_c_double, 'only near the point')
    call lepp_mesh_quality(m, q)
    call check(q%min_angle%min >= 25 - 1e-9_c_double, 'angle bound kept')
    call lepp_mesh_free(m)

    ! Within a budget; bad parameters fail before the mesh is touched.
    call grid(4, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    b%max_vertices = lepp_mesh_num_vertices(m) + 5
    call lepp_mesh_refine_quality_by(m, fine_near, user=c_loc(centre), budget=b, stats=st)
    call check(st%stop == LEPP_STOP_SIZE_LIMIT .and. st%complete == 0 .and. st%new_vertices <= 5, 'budget stop')
    call lepp_mesh_verify(m)
    nt = lepp_mesh_num_triangles(m)
    p%min_angle_deg = 61
    call lepp_mesh_refine_quality_by(m, fine_near, p, c_loc(centre), stat=stat)
    call check(stat == LEPP_ERR_INVALID_ARGUMENT .and. lepp_mesh_num_triangles(m) == nt, 'bad angle')
    msg = lepp_mesh_last_error(m)
    call check(index(msg, 'min_angle_deg = 61') > 0, 'message: '//msg)
    call lepp_mesh_free(m)
    call done('refine_quality_by_a_criterion')
  end subroutine refine_quality_by_a_criterion

  !> lepp_mesh_set_num_threads / lepp_mesh_num_threads: 1 by default, bad
  !> counts refused through stat= with the setting kept, a clone keeps it;
  !> refine-all of a 31,250-triangle grid and a next call on three quarters
  !> of it give the same arrays on 2 threads as on 1. Both calls take the
  !> threaded path: it needs 16,384 marks or more, on at least half the
  !> mesh's triangles.
  subroutine threads_on_one_mesh()
    type(lepp_mesh) :: one, two, copy, none
    real(c_double), allocatable :: xy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :)
    real(c_double), target :: x_max
    integer :: stat, k, bad(3)
    character(len=12) :: num
    character(:), allocatable :: msg
    x_max = 0.75_c_double
    call grid(125, xy, tri)
    call lepp_mesh_create(one, xy, tri)
    call check(lepp_mesh_num_triangles(one) == 31250, '31,250 triangles')
    call check(lepp_mesh_num_threads(one) == 1, 'one thread by default')
    call lepp_mesh_clone(one, two)
    call lepp_mesh_set_num_threads(two, 2)
    call check(lepp_mesh_num_threads(two) == 2 .and. lepp_mesh_num_threads(one) == 1, 'set on its own mesh')
    bad = [0, -1, LEPP_MAX_THREADS + 1]
    do k = 1, size(bad)
      call lepp_mesh_set_num_threads(two, bad(k), stat)
      call check(stat == LEPP_ERR_INVALID_ARGUMENT, 'bad thread count refused')
      write (num, '(i0)') bad(k)
      msg = lepp_mesh_last_error(two)
      call check(index(msg, 'the thread count must be 1 to 256, not '//trim(num)) > 0, 'message: '//msg)
      call check(lepp_mesh_num_threads(two) == 2, 'setting kept')
    end do
    call lepp_mesh_set_num_threads(two, LEPP_MAX_THREADS, stat)
    call check(stat == LEPP_OK .and. lepp_mesh_num_threads(two) == LEPP_MAX_THREADS, 'LEPP_MAX_THREADS accepted')
    call lepp_mesh_set_num_threads(two, 2)
    call lepp_mesh_clone(two, copy)
    call check(lepp_mesh_num_threads(copy) == 2, 'the clone keeps the setting')
    call lepp_mesh_free(copy)
    call check(lepp_mesh_num_threads(none) == 0, 'no mesh: 0 threads')
    call lepp_mesh_set_num_threads(none, 2, stat)
    call check(stat == LEPP_ERR_NULL_ARGUMENT, 'no mesh refused')
    msg = lepp_last_error()
    call check(index(msg, 'lepp_mesh_set_num_threads: mesh is NULL') > 0, 'message: '//msg)

    call lepp_mesh_mark_all(one)
    call lepp_mesh_mark_all(two)
    call lepp_mesh_refine(one)
    call check(.not. same_arrays(one, two), 'same_arrays tells meshes apart')
    call lepp_mesh_refine(two)
    call check(lepp_mesh_num_triangles(two) == 62500, 'refined')
    call check(same_arrays(one, two), 'refine-all: the same arrays on 2 threads as on 1')
    call lepp_mesh_mark_by(one, centroid_x_below, c_loc(x_max))
    call lepp_mesh_mark_by(two, centroid_x_below, c_loc(x_max))
    call check(lepp_mesh_num_marked(two) >= 20000, 'at least 20,000 marks')
    call check(10*lepp_mesh_num_marked(two) >= 6*lepp_mesh_num_triangles(two), 'marks on 60 % of the mesh or more')
    call check(lepp_mesh_num_marked(one) == lepp_mesh_num_marked(two), 'the same marks')
    call lepp_mesh_refine(one)
    call lepp_mesh_refine(two)
    call check(same_arrays(one, two), 'three quarters marked: the same arrays on 2 threads as on 1')
    call assert_conforming(two)
    call check(lepp_mesh_num_threads(two) == 2, 'setting kept over refinement')
    call lepp_mesh_free(one)
    call lepp_mesh_free(two)
    call done('threads_on_one_mesh')
  end subroutine threads_on_one_mesh

  !> lepp_mesh_read(path, index_base, out, stat), C's order, beside the older
  !> lepp_mesh_read(mesh, path, stat, index_base): the same mesh either way.
  subroutine read_in_the_order_of_c()
    type(lepp_mesh) :: m, a, b, c
    real(c_double), allocatable :: xy(:, :), axy(:, :), bxy(:, :)
    integer(c_int32_t), allocatable :: tri(:, :), atri(:, :), btri(:, :), ctri(:, :)
    character(*), parameter :: path = '/tmp/lepp-fortran-order.vtk'
    integer :: stat, unit
    character(:), allocatable :: msg
    call grid(2, xy, tri)
    call lepp_mesh_create(m, xy, tri)
    call lepp_mesh_write(m, path)
    call lepp_mesh_read(path, 1, a, stat)
    call check(stat == LEPP_OK, 'read in C order: '//lepp_last_error())
    call lepp_mesh_read(b, path, stat)
    call check(stat == LEPP_OK, 'read in the older order: '//lepp_last_error())
    call lepp_mesh_get_vertices(a, axy)
    call lepp_mesh_get_triangles(a, atri)
    call lepp_mesh_get_vertices(b, bxy)
    call lepp_mesh_get_triangles(b, btri)
    call check(all(axy == xy) .and. all(atri == tri), 'C order reads the mesh written')
    call check(all(bxy == axy) .and. all(btri == atri), 'both orders read the same mesh')
    call check(lepp_mesh_index_base(a) == 1, 'C order: base 1 as asked')
    call lepp_mesh_read(path, 0, c)
    call check(lepp_mesh_index_base(c) == 0, 'C order: base 0 as asked, no stat')
    call lepp_mesh_get_triangles(c, ctri)
    call check(all(ctri == atri - 1), '0-based triangles')
    call lepp_mesh_free(c)
    call lepp_mesh_read(path=path, index_base=0, out=c, stat=stat)
    call check(stat == LEPP_OK .and. lepp_mesh_index_base(c) == 0, 'C order by keyword')
    call lepp_mesh_free(c)
    call lepp_mesh_read(mesh=c, path=path, index_base=0, stat=stat)
    call check(stat == LEPP_OK .and. lepp_mesh_index_base(c) == 0, 'older order by keyword')
    call lepp_mesh_free(c)
    call lepp_mesh_read('/tmp/lepp-fortran-order-missing.vtk', 1, c, stat)
    call check(stat == LEPP_ERR_IO .and. .not. lepp_mesh_is_valid(c), 'C order: missing file')
    msg = lepp_last_error()
    call check(index(msg, 'lepp-fortran-order-missing.vtk') > 0, 'message: '//msg)
    call lepp_mesh_read(path, 2, c, stat)
    call check(stat == LEPP_ERR_BAD_INDEX_BASE .and. .not. lepp_mesh_is_valid(c), 'C order: bad base')
    open (newunit=unit, file=path, status='old')
    close (unit, status='delete')
    call lepp_mesh_free(a)
    call lepp_mesh_free(b)
    call lepp_mesh_free(m)
    call done('read_in_the_order_of_c')
  end subroutine read_in_the_order_of_c


  ! 0.4.0: a Kuhn cube of 2^3 cells of 6 tetrahedra, 1-based, refined in
  ! rounds near a corner: faces of at most two tetrahedra (checked here),
  ! volume kept, a linear field carried exactly, regions inherited, errors
  ! through stat= with the culprit in the message.
  subroutine tetrahedra_refined()
    type(lepp_tetmesh) :: m
    type(lepp_tet_refine_stats) :: st
    real(c_double), allocatable :: xyz(:, :), u(:), w(:), p(:, :)
    integer(c_int32_t), allocatable :: tet(:, :), nbr(:, :), reg(:), ab(:, :)
    integer, parameter :: n = 2
    integer, parameter :: kuhn(4, 6) = reshape([0, 1, 3, 7, 0, 1, 5, 7, 0, 2, 3, 7, 0, 2, 6, 7, 0, 4, 5, 7, 0, 4, 6, 7], [4, 6])
    integer :: i, j, k, q, c, corner, t, round, stat, v
    real(c_double) :: vol, a(3), b(3), d(3)
    allocate (xyz(3, (n + 1)**3), tet(4, 6 * n**3))
    do i = 0, n
      do j = 0, n
        do k = 0, n
          xyz(:, (i * (n + 1) + j) * (n + 1) + k + 1) = [real(i, c_double), real(j, c_double), real(k, c_double)] / n
        end do
      end do
    end do
    t = 0
    do i = 0, n - 1
      do j = 0, n - 1
        do k = 0, n - 1
          do q = 1, 6
            t = t + 1
            do c = 1, 4
              corner = kuhn(c, q)
              tet(c, t) = ((i + corner / 4) * (n + 1) + j + mod(corner / 2, 2)) * (n + 1) + k + mod(corner, 2) + 1
            end do
          end do
        end do
      end do
    end do
    call lepp_tetmesh_create(m, xyz, tet)
    call check(lepp_tetmesh_num_tetrahedra(m) == 48_c_size_t, 'tet count')
    call lepp_tetmesh_set_regions(m, [(int(4 + mod(t, 2), c_int32_t), t = 1, 48)])
    u = 3 * xyz(1, :) - xyz(2, :) + 2 * xyz(3, :)
    do round = 1, 4
      call lepp_tetmesh_mark_near(m, 0.0_c_double, 0.0_c_double, 0.0_c_double, 0.0_c_double)
      call lepp_tetmesh_refine(m, st)
      call check(st%complete == 1 .and. st%bisections > 0_c_size_t, 'tet refine stats')
      call check(abs(st%min_dihedral_after - 45) < 1e-9_c_double, 'Kuhn tetrahedra keep 45 degrees')
      call lepp_tetmesh_verify(m)
      call lepp_tetmesh_interpolate(m, u, w)
      u = w
    end do
    call lepp_tetmesh_get_vertices(m, p)
    call lepp_tetmesh_get_tetrahedra(m, tet)
    call lepp_tetmesh_get_neighbors(m, nbr)
    call lepp_tetmesh_get_regions(m, reg)
    call lepp_tetmesh_get_vertex_parents(m, ab)
    do v = 1, size(p, 2)
      call check(abs(u(v) - (3 * p(1, v) - p(2, v) + 2 * p(3, v))) < 1e-12_c_double, 'P1 data exact')
      call check(ab(1, v) <= ab(2, v) .and. ab(2, v) <= v, 'vertex parents older')
    end do
    vol = 0
    do t = 1, size(tet, 2)
      a = p(:, tet(2, t)) - p(:, tet(1, t))
      b = p(:, tet(3, t)) - p(:, tet(1, t))
      d = p(:, tet(4, t)) - p(:, tet(1, t))
      vol = vol + (a(1) * (b(2) * d(3) - b(3) * d(2)) - a(2) * (b(1) * d(3) - b(3) * d(1)) &
                   + a(3) * (b(1) * d(2) - b(2) * d(1))) / 6
      call check(reg(t) == 4 .or. reg(t) == 5, 'regions inherited')
      do i = 1, 4
        if (nbr(i, t) == -1) cycle
        ! The neighbour holds the three corners of face i, not corner i.
        do c = 1, 4
          if (c == i) cycle
          call check(any(tet(:, nbr(i, t)) == tet(c, t)), 'neighbour shares the face')
        end do
        call check(.not. any(tet(:, nbr(i, t)) == tet(i, t)), 'neighbour across the face')
        call check(count(nbr(:, nbr(i, t)) == t) == 1, 'neighbours symmetric')
      end do
    end do
    call check(abs(vol - 1) < 1e-12_c_double, 'volume kept')
    call lepp_tetmesh_mark(m, [0_c_int32_t], stat)
    call check(stat == LEPP_ERR_INDEX_OUT_OF_RANGE, 'bad mark refused')
    call check(index(lepp_tetmesh_last_error(m), 'tetrahedron index 0 out of range') > 0, 'bad mark message')
    call check(lepp_tetmesh_num_marked(m) == 0_c_size_t, 'nothing marked')
    call lepp_tetmesh_free(m)
    call lepp_tetmesh_create(m, xyz, reshape([1_c_int32_t, 2_c_int32_t, 3_c_int32_t, 4_c_int32_t], [4, 1]), stat)
    call check(stat == LEPP_ERR_DEGENERATE_TRIANGLE .and. .not. lepp_tetmesh_is_valid(m), 'zero volume refused')
    call check(index(lepp_last_error(), 'tetrahedron 1 has zero volume') > 0, 'zero volume message')
    call done('tetrahedra_refined')
  end subroutine tetrahedra_refined

end program test_fortran
