! An outside Fortran program: the lepp module compiled from the installed
! lepp.f90 (pkg-config --variable=fortran_module lepp), liblepp from the
! installed prefix. 1-based: the unit square, every triangle bisected 6 times.
program refine
  use, intrinsic :: iso_c_binding, only: c_double
  use lepp
  implicit none
  type(lepp_mesh) :: mesh
  real(c_double) :: xy(2, 4)
  integer(lepp_index_kind) :: tri(3, 2)
  integer :: round, stat, failed
  integer, parameter :: vertices(6) = [5, 9, 13, 25, 41, 81]
  failed = 0
  xy = reshape([0d0, 0d0, 1d0, 0d0, 1d0, 1d0, 0d0, 1d0], [2, 4])
  tri = reshape([1, 2, 3, 1, 3, 4], [3, 2])
  call lepp_mesh_create(mesh, xy, tri, stat=stat)
  if (stat /= LEPP_OK) error stop 'lepp_mesh_create failed'
  do round = 1, 6
    call lepp_mesh_mark_all(mesh)
    call lepp_mesh_refine(mesh)
    if (lepp_mesh_num_triangles(mesh) /= 2 * 2**round) failed = failed + 1
    if (lepp_mesh_num_vertices(mesh) /= vertices(round)) failed = failed + 1
  end do
  call lepp_mesh_free(mesh)
  print '(a, i0, a, i0, a)', 'fortran: ', 12 - failed, ' passed, ', failed, ' failed'
  if (failed /= 0) error stop 1
end program refine
