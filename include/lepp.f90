!> lepp.f90: Fortran 2008 bindings for lepp (Rivara's Lepp-Bisection
!> refinement of 2-D triangle meshes and Lepp-Delaunay quality meshes of
!> planar straight-line graphs), over iso_c_binding and the C API in lepp.h. Compile this file with your program and link liblepp:
!>
!>     gfortran -c lepp.f90 && gfortran prog.f90 lepp.o liblepp.a -lpthread -ldl -lm
!>
!> * Indices are 1-based by default (index_base = 0 on lepp_mesh_create gives
!>   0-based); -1 means "none" (a boundary edge's neighbour) in either base.
!> * Arrays are shaped as a Fortran code keeps them: coordinates xy(2, nv),
!>   triangles, neighbours and edge markers (3, nt), vertex parents (2, nv),
!>   triangle markers and parents (nt); PSLG segments (2, ns), holes (2, nh),
!>   regions (4, nr). Getters allocate their output.
!> * Every procedure that can fail takes an optional integer `stat`: it gets
!>   LEPP_OK (0) or the error status, and lepp_mesh_last_error(mesh) (or
!>   lepp_last_error() for creation) tells what was wrong. Without `stat` a
!>   failure prints the message and stops the program (ERROR STOP), as an
!>   ALLOCATE without STAT= would. A failed call changes nothing.
!> * A lepp_mesh holds a C handle: release it with lepp_mesh_free. Copying the
!>   derived type copies the reference, not the mesh (use lepp_mesh_clone).
!> * Distinct meshes may be used from different threads at the same time.
!> * Since 0.4.0: lepp_mesh_read, edge and triangle markers at creation in
!>   your own corner order (lepp_mesh_create's edge_markers=), the flipped
!>   input triangles, lepp_mesh_set_edge_markers_by_vertices and
!>   lepp_mesh_get_boundary_edges, lepp_mesh_interpolate, exterior holes
!>   (lepp_mesh_from_pslg's ignore_exterior_holes=), and
!>   lepp_mesh_refine_quality_by with a bind(c) criterion (lepp_criterion_fn),
!>   and lepp_mesh_set_num_threads / lepp_mesh_num_threads (Lepp-Bisection of
!>   one mesh on up to n threads, with the same arrays for every n).
!> * Since 0.4.0: tetrahedral meshes, type(lepp_tetmesh) and the
!>   lepp_tetmesh_* procedures (create from xyz(3, nv) and tetrahedra(4, nt),
!>   getters, markers, marks, Lepp-Bisection of tetrahedra, parents, P1
!>   interpolation, verify).
!> * Unreleased: lepp_mesh_read(path, index_base, mesh, stat) in lepp.h's
!>   order (the older lepp_mesh_read(mesh, path, stat, index_base) still
!>   works: one generic name).
module lepp
  use, intrinsic :: iso_c_binding, only: c_int, c_int32_t, c_int64_t, c_size_t, c_double, c_char, c_null_char, c_ptr, c_funptr, &
                                         c_null_ptr, c_null_funptr, c_associated, c_loc, c_funloc, c_f_pointer, &
                                         c_sizeof
  use, intrinsic :: iso_fortran_env, only: error_unit
  implicit none
  private

  ! Status codes, identical to LeppStatus in lepp.h (a test checks).
  enum, bind(c)
    enumerator :: LEPP_OK = 0
    enumerator :: LEPP_ERR_NULL_ARGUMENT = 1
    enumerator :: LEPP_ERR_INVALID_ARGUMENT = 2
    enumerator :: LEPP_ERR_BAD_INDEX_BASE = 3
    enumerator :: LEPP_ERR_BUFFER_TOO_SMALL = 4
    enumerator :: LEPP_ERR_INDEX_OUT_OF_RANGE = 5
    enumerator :: LEPP_ERR_NON_FINITE = 6
    enumerator :: LEPP_ERR_COORDINATE_RANGE = 7
    enumerator :: LEPP_ERR_REPEATED_VERTEX = 8
    enumerator :: LEPP_ERR_DEGENERATE_TRIANGLE = 9
    enumerator :: LEPP_ERR_NON_MANIFOLD = 10
    enumerator :: LEPP_ERR_OVERLAP = 11
    enumerator :: LEPP_ERR_DUPLICATE = 12
    enumerator :: LEPP_ERR_INCONSISTENT_MARKER = 13
    enumerator :: LEPP_ERR_TOO_LARGE = 14
    enumerator :: LEPP_ERR_CALLBACK = 15
    enumerator :: LEPP_ERR_INTERNAL = 16
    enumerator :: LEPP_ERR_DUPLICATE_POINT = 17
    enumerator :: LEPP_ERR_ZERO_LENGTH_SEGMENT = 18
    enumerator :: LEPP_ERR_SEGMENTS_CROSS = 19
    enumerator :: LEPP_ERR_SEGMENTS_OVERLAP = 20
    enumerator :: LEPP_ERR_SEGMENT_THROUGH_POINT = 21
    enumerator :: LEPP_ERR_UNBOUNDED_DOMAIN = 22
    enumerator :: LEPP_ERR_EMPTY_DOMAIN = 23
    enumerator :: LEPP_ERR_SEED_OUTSIDE_DOMAIN = 24
    enumerator :: LEPP_ERR_SEED_ON_BOUNDARY = 25
    enumerator :: LEPP_ERR_IO = 26
    enumerator :: LEPP_ERR_PARTITION = 27
  end enum

  public :: LEPP_OK, LEPP_ERR_NULL_ARGUMENT, LEPP_ERR_INVALID_ARGUMENT, LEPP_ERR_BAD_INDEX_BASE, &
            LEPP_ERR_BUFFER_TOO_SMALL, LEPP_ERR_INDEX_OUT_OF_RANGE, LEPP_ERR_NON_FINITE, &
            LEPP_ERR_COORDINATE_RANGE, LEPP_ERR_REPEATED_VERTEX, LEPP_ERR_DEGENERATE_TRIANGLE, &
            LEPP_ERR_NON_MANIFOLD, LEPP_ERR_OVERLAP, LEPP_ERR_DUPLICATE, LEPP_ERR_INCONSISTENT_MARKER, &
            LEPP_ERR_TOO_LARGE, LEPP_ERR_CALLBACK, LEPP_ERR_INTERNAL, &
            LEPP_ERR_DUPLICATE_POINT, LEPP_ERR_ZERO_LENGTH_SEGMENT, LEPP_ERR_SEGMENTS_CROSS, &
            LEPP_ERR_SEGMENTS_OVERLAP, LEPP_ERR_SEGMENT_THROUGH_POINT, LEPP_ERR_UNBOUNDED_DOMAIN, &
            LEPP_ERR_EMPTY_DOMAIN, LEPP_ERR_SEED_OUTSIDE_DOMAIN, LEPP_ERR_SEED_ON_BOUNDARY, &
            LEPP_ERR_IO, LEPP_ERR_PARTITION

  !> Point selection of lepp_mesh_refine_quality (lepp_quality_params%strategy).
  integer(c_int32_t), parameter, public :: LEPP_STRATEGY_IMPROVED = 0, LEPP_STRATEGY_ORIGINAL = 1, &
                                           LEPP_STRATEGY_CENTROID = 2

  !> Why a refinement ended (stats%stop).
  integer(c_int32_t), parameter, public :: LEPP_STOP_FINISHED = 0, LEPP_STOP_SIZE_LIMIT = 1, &
                                           LEPP_STOP_TIME_LIMIT = 2, LEPP_STOP_CANCELLED = 3, &
                                           LEPP_STOP_INDEX_LIMIT = 4, LEPP_STOP_PRECISION = 5

  !> Flags of lepp_mesh_from_pslg_with_flags (the logical arguments
  !> convex_hull= and ignore_exterior_holes= of lepp_mesh_from_pslg).
  integer(c_int32_t), parameter, public :: LEPP_PSLG_CONVEX_HULL = 1, LEPP_PSLG_IGNORE_EXTERIOR_HOLES = 2

  !> Most threads lepp_mesh_set_num_threads accepts (LEPP_MAX_THREADS in lepp.h).
  integer, parameter, public :: LEPP_MAX_THREADS = 256

  !> Kind of lepp indices (int32_t).
  integer, parameter, public :: lepp_index_kind = c_int32_t

  !> A mesh handle. Create with lepp_mesh_create, release with lepp_mesh_free.
  type, public :: lepp_mesh
    private
    type(c_ptr) :: ptr = c_null_ptr
  end type lepp_mesh

  !> Minimum, maximum and mean of one measure (LeppSummary).
  type, bind(c), public :: lepp_summary
    real(c_double) :: min, max, mean
  end type lepp_summary

  !> Mesh statistics before/after a refinement (LeppMeshStatistics).
  type, bind(c), public :: lepp_mesh_statistics
    integer(c_size_t) :: num_triangles
    real(c_double) :: min_angle, max_angle, mean_min_angle
    real(c_double) :: terminal_ratio, quasi_equilateral_ratio
  end type lepp_mesh_statistics

  !> What one refinement did (LeppRefineStats); `size` is set by the wrapper.
  type, bind(c), public :: lepp_refine_stats
    integer(c_size_t) :: size
    integer(c_size_t) :: targets, processed, bisections, new_vertices
    real(c_double) :: avg_lepp_star
    integer(c_size_t) :: max_lepp_length
    integer(c_int32_t) :: complete
    type(lepp_mesh_statistics) :: before, after
    integer(c_int32_t) :: stop
  end type lepp_refine_stats

  !> What one coarsening did (LeppCoarsenStats); `size` is set by the wrapper.
  type, bind(c), public :: lepp_coarsen_stats
    integer(c_size_t) :: size
    integer(c_size_t) :: marked, vertices_removed, triangles_before, triangles_after, levels
    integer(c_int32_t) :: complete, stop
  end type lepp_coarsen_stats

  !> Quality of a mesh, VTK vtkMeshQuality definitions (LeppQuality).
  type, bind(c), public :: lepp_quality
    integer(c_size_t) :: size
    integer(c_size_t) :: num_triangles, num_vertices
    type(lepp_summary) :: min_angle, max_angle, aspect_ratio, radius_ratio, edge_ratio, shape, &
                          scaled_jacobian, area
    real(c_double) :: total_area, terminal_ratio, quasi_equilateral_ratio
    integer(c_size_t) :: num_quasi_equilateral
    integer(c_size_t) :: regions(7)
  end type lepp_quality

  !> Parameters of lepp_mesh_refine_quality (LeppQualityParams). Start from
  !> lepp_quality_params_default() and change what you need; see lepp.h for
  !> each field. max_new_vertices is a uint64_t in C (0 = default budget).
  type, bind(c), public :: lepp_quality_params
    integer(c_size_t) :: size
    real(c_double) :: min_angle_deg, max_area
    integer(c_int32_t) :: strategy, constrained_first
    integer(c_int64_t) :: max_new_vertices
    real(c_double) :: min_edge_fraction
  end type lepp_quality_params

  !> What one lepp_mesh_refine_quality did (LeppQualityStats); `size` is set by the wrapper.
  type, bind(c), public :: lepp_quality_stats
    integer(c_size_t) :: size
    integer(c_size_t) :: targets, processed, terminal_midpoints, constrained_midpoints, midsize_midpoints, &
                         centroids, new_vertices, flips, newly_constrained_edges
    real(c_double) :: min_input_angle_deg
    integer(c_size_t) :: small_input_angles
    real(c_double) :: min_angle_deg, max_angle_deg
    integer(c_size_t) :: bad_left, bad_at_input_corners, set_aside_at_floor, set_aside_other
    integer(c_int32_t) :: budget_exhausted, complete, stop
  end type lepp_quality_stats

  !> Limits of one refinement (LeppBudget); a new variable has none. 0 = no
  !> limit; progress is c_funloc of a lepp_progress_fn or c_null_funptr; user
  !> is passed to it unchanged. `size` is set by the wrappers.
  type, bind(c), public :: lepp_budget
    integer(c_size_t) :: size = 0
    integer(c_size_t) :: max_vertices = 0, max_triangles = 0
    real(c_double) :: max_seconds = 0
    type(c_funptr) :: progress = c_null_funptr
    type(c_ptr) :: user = c_null_ptr
    integer(c_size_t) :: progress_interval = 0
  end type lepp_budget

  !> What the progress callback is told (LeppProgress).
  type, bind(c), public :: lepp_progress
    integer(c_size_t) :: size
    integer(c_size_t) :: targets, processed, num_vertices, num_triangles
    real(c_double) :: seconds
  end type lepp_progress

  !> The mark callback: return > 0 to mark triangle `triangle` (in the mesh's
  !> index base), 0 to leave it, < 0 to abort (nothing is marked).
  !> xy = (x1, y1, x2, y2, x3, y3), counter-clockwise.
  abstract interface
    function lepp_mark_fn(xy, triangle, user) bind(c) result(r)
      import :: c_double, c_int32_t, c_ptr, c_int
      real(c_double), intent(in) :: xy(6)
      integer(c_int32_t), value :: triangle
      type(c_ptr), value :: user
      integer(c_int) :: r
    end function lepp_mark_fn
  end interface
  public :: lepp_mark_fn

  !> The progress callback of a budget: return 0 to go on, non-zero to stop
  !> (stats%stop = LEPP_STOP_CANCELLED). It must not call lepp on the same mesh.
  abstract interface
    function lepp_progress_fn(progress, user) bind(c) result(r)
      import :: lepp_progress, c_ptr, c_int
      type(lepp_progress), intent(in) :: progress
      type(c_ptr), value :: user
      integer(c_int) :: r
    end function lepp_progress_fn
  end interface
  public :: lepp_progress_fn

  !> A refinement criterion of your own (lepp_mesh_refine_quality_by): return
  !> non-zero to have the triangle refined. xy = (x1, y1, x2, y2, x3, y3),
  !> counter-clockwise; region its triangle marker; user as passed. The
  !> answer should depend only on the arguments; it must not call lepp on
  !> the mesh being refined.
  abstract interface
    function lepp_criterion_fn(xy, region, user) bind(c) result(r)
      import :: c_double, c_int32_t, c_ptr, c_int
      real(c_double), intent(in) :: xy(6)
      integer(c_int32_t), value :: region
      type(c_ptr), value :: user
      integer(c_int) :: r
    end function lepp_criterion_fn
  end interface
  public :: lepp_criterion_fn
  public :: lepp_mesh_refine_with_budget, lepp_mesh_refine_quality_with_budget

  public :: lepp_version, lepp_status_str, lepp_last_error
  public :: lepp_mesh_create, lepp_mesh_free, lepp_mesh_clone, lepp_mesh_is_valid
  public :: lepp_mesh_num_vertices, lepp_mesh_num_triangles, lepp_mesh_num_marked, lepp_mesh_index_base
  public :: lepp_mesh_get_vertices, lepp_mesh_get_triangles, lepp_mesh_get_neighbors
  public :: lepp_mesh_set_edge_markers, lepp_mesh_get_edge_markers
  public :: lepp_mesh_set_triangle_markers, lepp_mesh_get_triangle_markers
  public :: lepp_mesh_mark, lepp_mesh_mark_by, lepp_mesh_mark_all, lepp_mesh_mark_area_above
  public :: lepp_mesh_mark_min_angle_below, lepp_mesh_mark_near, lepp_mesh_clear_marks
  public :: lepp_mesh_refine, lepp_mesh_get_triangle_parents, lepp_mesh_get_vertex_parents
  public :: lepp_mesh_quality, lepp_mesh_verify, lepp_mesh_last_error, lepp_mesh_write
  public :: lepp_mesh_from_pslg, lepp_quality_params_default, lepp_mesh_refine_quality
  public :: lepp_mesh_mark_coarsen, lepp_mesh_mark_coarsen_by, lepp_mesh_mark_coarsen_all
  public :: lepp_mesh_clear_coarsen_marks, lepp_mesh_num_coarsen_marked, lepp_mesh_coarsen
  public :: lepp_mesh_get_vertex_origins, lepp_mesh_get_triangle_targets, lepp_mesh_restrict_p1
  public :: lepp_mesh_read, lepp_mesh_num_flipped_input, lepp_mesh_get_flipped_input
  public :: lepp_mesh_set_edge_markers_by_vertices, lepp_mesh_num_boundary_edges, lepp_mesh_get_boundary_edges
  public :: lepp_mesh_interpolate, lepp_mesh_num_exterior_holes, lepp_mesh_get_exterior_holes
  public :: lepp_mesh_refine_quality_by
  public :: lepp_mesh_set_num_threads, lepp_mesh_num_threads

  !> lepp_mesh_interpolate(mesh, values, out, stat): values(nc, nv_before) or
  !> values(nv_before); out allocated to (nc, nv) or (nv).
  interface lepp_mesh_interpolate
    module procedure interpolate_2, interpolate_1
  end interface lepp_mesh_interpolate

  !> lepp_mesh_read(path, index_base, out, stat), in the order of C's
  !> lepp_mesh_read(path, index_base, &out), or lepp_mesh_read(mesh, path,
  !> stat, index_base) (0.4.0, index_base optional there): the first
  !> argument's type tells which.
  interface lepp_mesh_read
    module procedure read_mesh_path, read_path_base_mesh
  end interface lepp_mesh_read

  !> A tetrahedral mesh handle (since 0.4.0). Create with
  !> lepp_tetmesh_create, release with lepp_tetmesh_free.
  type, public :: lepp_tetmesh
    private
    type(c_ptr) :: ptr = c_null_ptr
  end type lepp_tetmesh

  !> What one tetrahedral refinement did (LeppTetRefineStats); `size` is set
  !> by the wrapper.
  type, bind(c), public :: lepp_tet_refine_stats
    integer(c_size_t) :: size
    integer(c_size_t) :: targets, processed, bisections, new_vertices, max_path_length
    integer(c_int32_t) :: complete, stop
    real(c_double) :: min_dihedral_before, min_dihedral_after
  end type lepp_tet_refine_stats

  public :: lepp_tetmesh_create, lepp_tetmesh_free, lepp_tetmesh_is_valid, lepp_tetmesh_last_error
  public :: lepp_tetmesh_num_vertices, lepp_tetmesh_num_tetrahedra, lepp_tetmesh_num_marked
  public :: lepp_tetmesh_get_vertices, lepp_tetmesh_get_tetrahedra, lepp_tetmesh_get_neighbors
  public :: lepp_tetmesh_mark, lepp_tetmesh_mark_all, lepp_tetmesh_mark_near, lepp_tetmesh_refine
  public :: lepp_tetmesh_get_tetrahedron_parents, lepp_tetmesh_get_vertex_parents, lepp_tetmesh_interpolate
  public :: lepp_tetmesh_set_regions, lepp_tetmesh_get_regions, lepp_tetmesh_set_face_markers
  public :: lepp_tetmesh_get_face_markers, lepp_tetmesh_verify

  ! Raw C interfaces (private).
  interface
    function c_version() bind(c, name='lepp_version') result(v)
      import :: c_int32_t
      integer(c_int32_t) :: v
    end function c_version
    function c_status_str(status) bind(c, name='lepp_status_str') result(p)
      import :: c_int, c_ptr
      integer(c_int), value :: status
      type(c_ptr) :: p
    end function c_status_str
    function c_from_triangles(xy, nv, tri, nt, base, out) bind(c, name='lepp_mesh_from_triangles') result(s)
      import :: c_double, c_size_t, c_int32_t, c_ptr, c_int
      real(c_double), intent(in) :: xy(*)
      integer(c_size_t), value :: nv, nt
      integer(c_int32_t), intent(in) :: tri(*)
      integer(c_int32_t), value :: base
      type(c_ptr), intent(inout) :: out
      integer(c_int) :: s
    end function c_from_triangles
    function c_from_pslg(xy, np, seg, ns, markers, holes, nh, regions, nr, base, flags, out) &
      bind(c, name='lepp_mesh_from_pslg_with_flags') result(s)
      import :: c_double, c_size_t, c_int32_t, c_ptr, c_int
      real(c_double), intent(in) :: xy(*)
      integer(c_size_t), value :: np, ns, nh, nr
      integer(c_int32_t), intent(in) :: seg(*)
      type(c_ptr), value :: markers, holes, regions
      integer(c_int32_t), value :: base
      integer(c_int32_t), value :: flags ! uint32_t in C; only bits 0 and 1 are used
      type(c_ptr), intent(inout) :: out
      integer(c_int) :: s
    end function c_from_pslg
    function c_refine_with_budget(mesh, budget, stats) bind(c, name='lepp_mesh_refine_with_budget') result(s)
      import :: c_ptr, c_int, lepp_budget
      type(c_ptr), value :: mesh
      type(lepp_budget), intent(in) :: budget
      type(c_ptr), value :: stats
      integer(c_int) :: s
    end function c_refine_with_budget
    function c_refine_quality_with_budget(mesh, params, budget, stats) &
      bind(c, name='lepp_mesh_refine_quality_with_budget') result(s)
      import :: c_ptr, c_int, lepp_quality_params, lepp_budget
      type(c_ptr), value :: mesh
      type(lepp_quality_params), intent(in) :: params
      type(lepp_budget), intent(in) :: budget
      type(c_ptr), value :: stats
      integer(c_int) :: s
    end function c_refine_quality_with_budget
    subroutine c_quality_params_default(p) bind(c, name='lepp_quality_params_default')
      import :: lepp_quality_params
      type(lepp_quality_params), intent(out) :: p
    end subroutine c_quality_params_default
    function c_refine_quality(mesh, params, stats) bind(c, name='lepp_mesh_refine_quality') result(s)
      import :: c_ptr, c_int, lepp_quality_params
      type(c_ptr), value :: mesh
      type(lepp_quality_params), intent(in) :: params
      type(c_ptr), value :: stats
      integer(c_int) :: s
    end function c_refine_quality
    subroutine c_free(mesh) bind(c, name='lepp_mesh_free')
      import :: c_ptr
      type(c_ptr), value :: mesh
    end subroutine c_free
    function c_clone(mesh, out) bind(c, name='lepp_mesh_clone') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      type(c_ptr), intent(inout) :: out
      integer(c_int) :: s
    end function c_clone
    function c_count(mesh) bind(c, name='lepp_mesh_num_vertices') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_count
    function c_num_triangles(mesh) bind(c, name='lepp_mesh_num_triangles') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_num_triangles
    function c_num_marked(mesh) bind(c, name='lepp_mesh_num_marked') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_num_marked
    function c_index_base(mesh) bind(c, name='lepp_mesh_index_base') result(b)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: b
    end function c_index_base
    function c_get_vertices(mesh, xy, capacity) bind(c, name='lepp_mesh_get_vertices') result(s)
      import :: c_ptr, c_double, c_size_t, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(out) :: xy(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_vertices
    function c_get_triangles(mesh, tri, capacity) bind(c, name='lepp_mesh_get_triangles') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: tri(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_triangles
    function c_get_neighbors(mesh, nbr, capacity) bind(c, name='lepp_mesh_get_neighbors') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: nbr(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_neighbors
    function c_set_edge_markers(mesh, m, n) bind(c, name='lepp_mesh_set_edge_markers') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: m(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_set_edge_markers
    function c_get_edge_markers(mesh, m, capacity) bind(c, name='lepp_mesh_get_edge_markers') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: m(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_edge_markers
    function c_set_triangle_markers(mesh, m, n) bind(c, name='lepp_mesh_set_triangle_markers') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: m(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_set_triangle_markers
    function c_get_triangle_markers(mesh, m, capacity) bind(c, name='lepp_mesh_get_triangle_markers') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: m(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_triangle_markers
    function c_mark(mesh, t, n) bind(c, name='lepp_mesh_mark') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: t(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_mark
    function c_mark_by(mesh, fn, user) bind(c, name='lepp_mesh_mark_by') result(s)
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh
      type(c_funptr), value :: fn
      type(c_ptr), value :: user
      integer(c_int) :: s
    end function c_mark_by
    function c_mark_all(mesh) bind(c, name='lepp_mesh_mark_all') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_mark_all
    function c_mark_area_above(mesh, a) bind(c, name='lepp_mesh_mark_area_above') result(s)
      import :: c_ptr, c_double, c_int
      type(c_ptr), value :: mesh
      real(c_double), value :: a
      integer(c_int) :: s
    end function c_mark_area_above
    function c_mark_min_angle_below(mesh, d) bind(c, name='lepp_mesh_mark_min_angle_below') result(s)
      import :: c_ptr, c_double, c_int
      type(c_ptr), value :: mesh
      real(c_double), value :: d
      integer(c_int) :: s
    end function c_mark_min_angle_below
    function c_mark_near(mesh, x, y, r) bind(c, name='lepp_mesh_mark_near') result(s)
      import :: c_ptr, c_double, c_int
      type(c_ptr), value :: mesh
      real(c_double), value :: x, y, r
      integer(c_int) :: s
    end function c_mark_near
    function c_mark_coarsen(mesh, t, n) bind(c, name='lepp_mesh_mark_coarsen') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: t(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_mark_coarsen
    function c_mark_coarsen_by(mesh, fn, user) bind(c, name='lepp_mesh_mark_coarsen_by') result(s)
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh
      type(c_funptr), value :: fn
      type(c_ptr), value :: user
      integer(c_int) :: s
    end function c_mark_coarsen_by
    function c_mark_coarsen_all(mesh) bind(c, name='lepp_mesh_mark_coarsen_all') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_mark_coarsen_all
    function c_clear_coarsen_marks(mesh) bind(c, name='lepp_mesh_clear_coarsen_marks') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_clear_coarsen_marks
    function c_num_coarsen_marked(mesh) bind(c, name='lepp_mesh_num_coarsen_marked') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_num_coarsen_marked
    function c_coarsen(mesh, stats) bind(c, name='lepp_mesh_coarsen') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh, stats
      integer(c_int) :: s
    end function c_coarsen
    function c_coarsen_previous_num_triangles(mesh) bind(c, name='lepp_mesh_coarsen_previous_num_triangles') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_coarsen_previous_num_triangles
    function c_get_vertex_origins(mesh, p, capacity) bind(c, name='lepp_mesh_get_vertex_origins') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: p(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_vertex_origins
    function c_get_triangle_targets(mesh, p, capacity) bind(c, name='lepp_mesh_get_triangle_targets') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: p(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_triangle_targets
    function c_restrict_p1(mesh, fine, n_fine, coarse, capacity) bind(c, name='lepp_mesh_restrict_p1') result(s)
      import :: c_ptr, c_double, c_size_t, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(in) :: fine(*)
      integer(c_size_t), value :: n_fine
      real(c_double), intent(out) :: coarse(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_restrict_p1
    function c_clear_marks(mesh) bind(c, name='lepp_mesh_clear_marks') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_clear_marks
    function c_set_num_threads(mesh, n) bind(c, name='lepp_mesh_set_num_threads') result(s)
      import :: c_ptr, c_int32_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), value :: n
      integer(c_int) :: s
    end function c_set_num_threads
    function c_num_threads(mesh) bind(c, name='lepp_mesh_num_threads') result(n)
      import :: c_ptr, c_int32_t
      type(c_ptr), value :: mesh
      integer(c_int32_t) :: n
    end function c_num_threads
    function c_refine(mesh, stats) bind(c, name='lepp_mesh_refine') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      type(c_ptr), value :: stats
      integer(c_int) :: s
    end function c_refine
    function c_get_triangle_parents(mesh, p, capacity) bind(c, name='lepp_mesh_get_triangle_parents') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: p(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_triangle_parents
    function c_get_vertex_parents(mesh, ab, capacity) bind(c, name='lepp_mesh_get_vertex_parents') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: ab(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_vertex_parents
    function c_quality(mesh, q) bind(c, name='lepp_mesh_quality') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      type(c_ptr), value :: q
      integer(c_int) :: s
    end function c_quality
    function c_verify(mesh) bind(c, name='lepp_mesh_verify') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_verify
    function c_write(mesh, path) bind(c, name='lepp_mesh_write') result(s)
      import :: c_ptr, c_int, c_char
      type(c_ptr), value :: mesh
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: s
    end function c_write
    function c_last_error(mesh, buf, capacity) bind(c, name='lepp_mesh_last_error') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      type(c_ptr), value :: buf
      integer(c_size_t), value :: capacity
      integer(c_size_t) :: n
    end function c_last_error
    function c_from_triangles_with_markers(xy, nv, tri, nt, em, tm, base, out) &
      bind(c, name='lepp_mesh_from_triangles_with_markers') result(s)
      import :: c_double, c_size_t, c_int32_t, c_ptr, c_int
      real(c_double), intent(in) :: xy(*)
      integer(c_size_t), value :: nv, nt
      integer(c_int32_t), intent(in) :: tri(*)
      type(c_ptr), value :: em, tm
      integer(c_int32_t), value :: base
      type(c_ptr), intent(inout) :: out
      integer(c_int) :: s
    end function c_from_triangles_with_markers
    function c_read(path, base, out) bind(c, name='lepp_mesh_read') result(s)
      import :: c_char, c_int32_t, c_ptr, c_int
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int32_t), value :: base
      type(c_ptr), intent(inout) :: out
      integer(c_int) :: s
    end function c_read
    function c_num_flipped_input(mesh) bind(c, name='lepp_mesh_num_flipped_input') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_num_flipped_input
    function c_get_flipped_input(mesh, t, capacity) bind(c, name='lepp_mesh_get_flipped_input') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_flipped_input
    function c_set_edge_markers_by_vertices(mesh, edges, markers, n) &
      bind(c, name='lepp_mesh_set_edge_markers_by_vertices') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: edges(*), markers(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_set_edge_markers_by_vertices
    function c_num_boundary_edges(mesh) bind(c, name='lepp_mesh_num_boundary_edges') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_num_boundary_edges
    function c_get_boundary_edges(mesh, edges, markers, capacity) bind(c, name='lepp_mesh_get_boundary_edges') &
      result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: edges(*)
      type(c_ptr), value :: markers
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_boundary_edges
    function c_interpolate(mesh, values, num_previous, num_components, out, capacity) &
      bind(c, name='lepp_mesh_interpolate') result(s)
      import :: c_ptr, c_double, c_size_t, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(in) :: values(*)
      integer(c_size_t), value :: num_previous, num_components
      real(c_double), intent(out) :: out(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_interpolate
    function c_num_exterior_holes(mesh) bind(c, name='lepp_mesh_num_exterior_holes') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_num_exterior_holes
    function c_get_exterior_holes(mesh, h, capacity) bind(c, name='lepp_mesh_get_exterior_holes') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: h(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_get_exterior_holes
    function c_refine_quality_by(mesh, params, fn, user, budget, stats) &
      bind(c, name='lepp_mesh_refine_quality_by') result(s)
      import :: c_ptr, c_funptr, c_int
      type(c_ptr), value :: mesh, params
      type(c_funptr), value :: fn
      type(c_ptr), value :: user, budget, stats
      integer(c_int) :: s
    end function c_refine_quality_by
    function c_strlen(s) bind(c, name='strlen') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: n
    end function c_strlen
    function c_tet_from(xyz, nv, tet, nt, base, out) bind(c, name='lepp_tetmesh_from_tetrahedra') result(s)
      import :: c_double, c_size_t, c_int32_t, c_ptr, c_int
      real(c_double), intent(in) :: xyz(*)
      integer(c_size_t), value :: nv, nt
      integer(c_int32_t), intent(in) :: tet(*)
      integer(c_int32_t), value :: base
      type(c_ptr), intent(inout) :: out
      integer(c_int) :: s
    end function c_tet_from
    subroutine c_tet_free(mesh) bind(c, name='lepp_tetmesh_free')
      import :: c_ptr
      type(c_ptr), value :: mesh
    end subroutine c_tet_free
    function c_tet_count(mesh) bind(c, name='lepp_tetmesh_num_vertices') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_tet_count
    function c_tet_num_tets(mesh) bind(c, name='lepp_tetmesh_num_tetrahedra') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_tet_num_tets
    function c_tet_num_marked(mesh) bind(c, name='lepp_tetmesh_num_marked') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh
      integer(c_size_t) :: n
    end function c_tet_num_marked
    function c_tet_get_real(mesh, x, capacity) bind(c, name='lepp_tetmesh_get_vertices') result(s)
      import :: c_ptr, c_double, c_size_t, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(out) :: x(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_real
    function c_tet_get_tets(mesh, t, capacity) bind(c, name='lepp_tetmesh_get_tetrahedra') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_tets
    function c_tet_get_nbrs(mesh, t, capacity) bind(c, name='lepp_tetmesh_get_neighbors') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_nbrs
    function c_tet_get_parents(mesh, t, capacity) bind(c, name='lepp_tetmesh_get_tetrahedron_parents') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_parents
    function c_tet_get_vparents(mesh, t, capacity) bind(c, name='lepp_tetmesh_get_vertex_parents') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_vparents
    function c_tet_get_regions(mesh, t, capacity) bind(c, name='lepp_tetmesh_get_regions') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_regions
    function c_tet_get_faces(mesh, t, capacity) bind(c, name='lepp_tetmesh_get_face_markers') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(out) :: t(*)
      integer(c_size_t), value :: capacity
      integer(c_int) :: s
    end function c_tet_get_faces
    function c_tet_set_regions(mesh, m, n) bind(c, name='lepp_tetmesh_set_regions') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: m(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_tet_set_regions
    function c_tet_set_faces(mesh, m, n) bind(c, name='lepp_tetmesh_set_face_markers') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: m(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_tet_set_faces
    function c_tet_mark(mesh, t, n) bind(c, name='lepp_tetmesh_mark') result(s)
      import :: c_ptr, c_int32_t, c_size_t, c_int
      type(c_ptr), value :: mesh
      integer(c_int32_t), intent(in) :: t(*)
      integer(c_size_t), value :: n
      integer(c_int) :: s
    end function c_tet_mark
    function c_tet_mark_all(mesh) bind(c, name='lepp_tetmesh_mark_all') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_tet_mark_all
    function c_tet_mark_near(mesh, x, y, z, r) bind(c, name='lepp_tetmesh_mark_near') result(s)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: mesh
      real(c_double), value :: x, y, z, r
      integer(c_int) :: s
    end function c_tet_mark_near
    function c_tet_refine(mesh, stats) bind(c, name='lepp_tetmesh_refine') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh, stats
      integer(c_int) :: s
    end function c_tet_refine
    function c_tet_interpolate(mesh, values, nprev, nc, out, capacity) bind(c, name='lepp_tetmesh_interpolate') result(s)
      import :: c_ptr, c_double, c_size_t, c_int
      type(c_ptr), value :: mesh
      real(c_double), intent(in) :: values(*)
      integer(c_size_t), value :: nprev, nc, capacity
      real(c_double), intent(out) :: out(*)
      integer(c_int) :: s
    end function c_tet_interpolate
    function c_tet_verify(mesh) bind(c, name='lepp_tetmesh_verify') result(s)
      import :: c_ptr, c_int
      type(c_ptr), value :: mesh
      integer(c_int) :: s
    end function c_tet_verify
    function c_tet_last_error(mesh, buf, capacity) bind(c, name='lepp_tetmesh_last_error') result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: mesh, buf
      integer(c_size_t), value :: capacity
      integer(c_size_t) :: n
    end function c_tet_last_error
  end interface

contains

  ! -- Library ---------------------------------------------------------------

  !> MAJOR*10000 + MINOR*100 + PATCH of the linked library.
  integer function lepp_version()
    lepp_version = int(c_version())
  end function lepp_version

  !> The static description of a status.
  function lepp_status_str(status) result(text)
    integer, intent(in) :: status
    character(:), allocatable :: text
    text = c_string(c_status_str(int(status, c_int)))
  end function lepp_status_str

  !> The message of the last failed call on this thread that had no mesh
  !> (lepp_mesh_create, or a call on a freed/never created mesh).
  function lepp_last_error() result(msg)
    character(:), allocatable :: msg
    msg = message(c_null_ptr)
  end function lepp_last_error

  !> The message of the last failed call on `mesh`.
  function lepp_mesh_last_error(mesh) result(msg)
    type(lepp_mesh), intent(in) :: mesh
    character(:), allocatable :: msg
    msg = message(mesh%ptr)
  end function lepp_mesh_last_error

  ! -- Creation --------------------------------------------------------------

  !> Creates `mesh` from coordinates xy(2, nv) and triangles(3, nt) whose
  !> vertex indices count from `index_base` (default 1). `mesh` must not hold a
  !> mesh already (free it first). On failure `mesh` is left unassociated and
  !> lepp_last_error() tells why. Optional (since 0.4.0): edge_markers(3, nt)
  !> in *your* corner order (edge_markers(k, t) belongs to the edge opposite
  !> your corner k, also for a triangle given clockwise, which lepp stores with
  !> corners 2 and 3 swapped: see lepp_mesh_get_flipped_input) and
  !> triangle_markers(nt) (lepp_mesh_from_triangles_with_markers).
  subroutine lepp_mesh_create(mesh, xy, triangles, stat, index_base, edge_markers, triangle_markers)
    type(lepp_mesh), intent(out) :: mesh
    real(c_double), intent(in) :: xy(:, :)
    integer(c_int32_t), intent(in) :: triangles(:, :)
    integer, intent(out), optional :: stat
    integer, intent(in), optional :: index_base
    integer(c_int32_t), intent(in), optional, target :: edge_markers(:, :), triangle_markers(:)
    integer(c_int32_t) :: base
    integer(c_int) :: s
    type(c_ptr) :: out, p_em, p_tm
    base = 1
    if (present(index_base)) base = int(index_base, c_int32_t)
    if (size(xy, 1) /= 2 .or. size(triangles, 1) /= 3) then
      call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                  'lepp_mesh_create: xy must be shaped (2, nv) and triangles (3, nt)')
      return
    end if
    out = c_null_ptr
    if (.not. present(edge_markers) .and. .not. present(triangle_markers)) then
      s = c_from_triangles(xy, int(size(xy, 2), c_size_t), triangles, int(size(triangles, 2), c_size_t), base, out)
    else
      p_em = c_null_ptr
      p_tm = c_null_ptr
      if (present(edge_markers)) then
        if (size(edge_markers, 1) /= 3 .or. size(edge_markers, 2) /= size(triangles, 2)) then
          call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                      'lepp_mesh_create: edge_markers must be shaped (3, nt)')
          return
        end if
        if (.not. is_contiguous(edge_markers)) then
          call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, 'lepp_mesh_create: edge_markers not contiguous')
          return
        end if
        if (size(edge_markers) > 0) p_em = c_loc(edge_markers)
      end if
      if (present(triangle_markers)) then
        if (size(triangle_markers) /= size(triangles, 2)) then
          call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                      'lepp_mesh_create: triangle_markers needs one entry per triangle')
          return
        end if
        if (.not. is_contiguous(triangle_markers)) then
          call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, 'lepp_mesh_create: triangle_markers not contiguous')
          return
        end if
        if (size(triangle_markers) > 0) p_tm = c_loc(triangle_markers)
      end if
      s = c_from_triangles_with_markers(xy, int(size(xy, 2), c_size_t), triangles, int(size(triangles, 2), c_size_t), &
                                        p_em, p_tm, base, out)
    end if
    if (s == LEPP_OK) mesh%ptr = out
    call finish(s, c_null_ptr, stat)
  end subroutine lepp_mesh_create

  !> Reads `mesh` from the file `path` (trailing blanks ignored), the format by
  !> its extension: .vtk, .vtu, .msh, .node / .ele or the stem, .poly (meshed,
  !> exterior holes ignored). Indices count from `index_base` (default 1).
  !> On failure `mesh` is left unassociated and lepp_last_error() tells why
  !> (LEPP_ERR_IO with the system's reason, LEPP_ERR_INVALID_ARGUMENT with
  !> file:line, ...). Since 0.4.0.
  !> Called as lepp_mesh_read(mesh, path, stat, index_base); see also
  !> read_path_base_mesh, in C's order.
  subroutine read_mesh_path(mesh, path, stat, index_base)
    type(lepp_mesh), intent(out) :: mesh
    character(*), intent(in) :: path
    integer, intent(out), optional :: stat
    integer, intent(in), optional :: index_base
    integer :: base
    base = 1
    if (present(index_base)) base = index_base
    call read_path_base_mesh(path, base, mesh, stat)
  end subroutine read_mesh_path

  !> lepp_mesh_read(path, index_base, out, stat): as C's lepp_mesh_read(path,
  !> index_base, &out), the same reading as read_mesh_path. Unreleased.
  subroutine read_path_base_mesh(path, index_base, out, stat)
    character(*), intent(in) :: path
    integer, intent(in) :: index_base
    type(lepp_mesh), intent(out) :: out
    integer, intent(out), optional :: stat
    integer(c_int) :: s
    type(c_ptr) :: handle
    handle = c_null_ptr
    s = c_read(trim(path)//c_null_char, int(index_base, c_int32_t), handle)
    if (s == LEPP_OK) out%ptr = handle
    call finish(s, c_null_ptr, stat)
  end subroutine read_path_base_mesh

  !> Creates `mesh` as the constrained Delaunay triangulation of a planar
  !> straight-line graph: points xy(2, np), segments(2, ns) of point indices
  !> counted from `index_base` (default 1), optional segment_markers(ns)
  !> (default all 0), hole points holes(2, nh), and regions(4, nr) = x, y,
  !> region id, max area (<= 0: none). With no segments the convex hull is
  !> meshed. `mesh` must not hold a mesh already. On failure `mesh` is left
  !> unassociated and lepp_last_error() names the offending entries
  !> (LEPP_ERR_DUPLICATE_POINT, LEPP_ERR_SEGMENTS_CROSS, ...; see lepp.h).
  subroutine lepp_mesh_from_pslg(mesh, xy, segments, stat, segment_markers, holes, regions, index_base, &
                                 convex_hull, ignore_exterior_holes)
    type(lepp_mesh), intent(out) :: mesh
    real(c_double), intent(in) :: xy(:, :)
    integer(c_int32_t), intent(in) :: segments(:, :)
    integer, intent(out), optional :: stat
    integer(c_int32_t), intent(in), optional :: segment_markers(:)
    real(c_double), intent(in), optional :: holes(:, :), regions(:, :)
    integer, intent(in), optional :: index_base
    !> .true.: mesh the convex hull of the points (LEPP_PSLG_CONVEX_HULL, Triangle's -c).
    logical, intent(in), optional :: convex_hull
    !> .true.: hole points outside the domain are ignored, as Triangle does,
    !> and listed by lepp_mesh_get_exterior_holes (LEPP_PSLG_IGNORE_EXTERIOR_HOLES;
    !> since 0.4.0). Otherwise they fail with LEPP_ERR_SEED_OUTSIDE_DOMAIN.
    logical, intent(in), optional :: ignore_exterior_holes
    integer(c_int32_t), allocatable, target :: mk(:)
    real(c_double), allocatable, target :: hl(:), rg(:)
    type(c_ptr) :: p_mk, p_hl, p_rg, out
    integer(c_size_t) :: nh, nr
    integer(c_int32_t) :: base, flags
    integer(c_int) :: s
    flags = 0
    if (present(convex_hull)) then
      if (convex_hull) flags = ior(flags, LEPP_PSLG_CONVEX_HULL)
    end if
    if (present(ignore_exterior_holes)) then
      if (ignore_exterior_holes) flags = ior(flags, LEPP_PSLG_IGNORE_EXTERIOR_HOLES)
    end if
    base = 1
    if (present(index_base)) base = int(index_base, c_int32_t)
    p_mk = c_null_ptr
    p_hl = c_null_ptr
    p_rg = c_null_ptr
    nh = 0
    nr = 0
    if (size(xy, 1) /= 2 .or. size(segments, 1) /= 2) then
      call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                  'lepp_mesh_from_pslg: xy must be shaped (2, np) and segments (2, ns)')
      return
    end if
    if (present(segment_markers)) then
      if (size(segment_markers) /= size(segments, 2)) then
        call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                    'lepp_mesh_from_pslg: segment_markers needs one entry per segment')
        return
      end if
      mk = segment_markers
      if (size(mk) > 0) p_mk = c_loc(mk)
    end if
    if (present(holes)) then
      if (size(holes, 1) /= 2) then
        call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, 'lepp_mesh_from_pslg: holes must be shaped (2, nh)')
        return
      end if
      nh = int(size(holes, 2), c_size_t)
      hl = reshape(holes, [size(holes)])
      if (nh > 0) p_hl = c_loc(hl)
    end if
    if (present(regions)) then
      if (size(regions, 1) /= 4) then
        call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                    'lepp_mesh_from_pslg: regions must be shaped (4, nr)')
        return
      end if
      nr = int(size(regions, 2), c_size_t)
      rg = reshape(regions, [size(regions)])
      if (nr > 0) p_rg = c_loc(rg)
    end if
    out = c_null_ptr
    s = c_from_pslg(xy, int(size(xy, 2), c_size_t), segments, int(size(segments, 2), c_size_t), p_mk, &
                    p_hl, nh, p_rg, nr, base, flags, out)
    if (s == LEPP_OK) mesh%ptr = out
    call finish(s, c_null_ptr, stat)
  end subroutine lepp_mesh_from_pslg

  !> The default parameters of lepp_mesh_refine_quality (size set): 20 degrees,
  !> no area bound, LEPP_STRATEGY_IMPROVED, constrained targets first.
  function lepp_quality_params_default() result(p)
    type(lepp_quality_params) :: p
    call c_quality_params_default(p)
  end function lepp_quality_params_default

  !> Lepp-Delaunay quality refinement of any mesh (see lepp.h). Without
  !> `params` the defaults apply. Bad parameters fail before the mesh is
  !> touched. Stopping on the budget is not an error: stat = LEPP_OK and
  !> stats%complete = 0.
  subroutine lepp_mesh_refine_quality(mesh, params, stats, stat)
    type(lepp_mesh), intent(inout) :: mesh
    type(lepp_quality_params), intent(in), optional :: params
    type(lepp_quality_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    type(lepp_quality_params) :: p
    type(c_ptr) :: ps
    if (present(params)) then
      p = params
    else
      p = lepp_quality_params_default()
    end if
    ps = c_null_ptr
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      ps = c_loc(stats)
    end if
    call finish(c_refine_quality(mesh%ptr, p, ps), mesh%ptr, stat)
  end subroutine lepp_mesh_refine_quality

  !> lepp_mesh_refine within `budget`: a limit stops it with a valid mesh,
  !> stat = LEPP_OK, stats%complete = 0 and stats%stop naming the limit; the
  !> marks not yet refined stay pending.
  subroutine lepp_mesh_refine_with_budget(mesh, budget, stats, stat)
    type(lepp_mesh), intent(inout) :: mesh
    type(lepp_budget), intent(in) :: budget
    type(lepp_refine_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    type(lepp_budget) :: b
    b = budget
    b%size = c_sizeof(b)
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      call finish(c_refine_with_budget(mesh%ptr, b, c_loc(stats)), mesh%ptr, stat)
    else
      call finish(c_refine_with_budget(mesh%ptr, b, c_null_ptr), mesh%ptr, stat)
    end if
  end subroutine lepp_mesh_refine_with_budget

  !> lepp_mesh_refine_quality within `budget` (see lepp_mesh_refine_with_budget).
  subroutine lepp_mesh_refine_quality_with_budget(mesh, params, budget, stats, stat)
    type(lepp_mesh), intent(inout) :: mesh
    type(lepp_quality_params), intent(in) :: params
    type(lepp_budget), intent(in) :: budget
    type(lepp_quality_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    type(c_ptr) :: ps
    type(lepp_budget) :: b
    b = budget
    b%size = c_sizeof(b)
    ps = c_null_ptr
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      ps = c_loc(stats)
    end if
    call finish(c_refine_quality_with_budget(mesh%ptr, params, b, ps), mesh%ptr, stat)
  end subroutine lepp_mesh_refine_quality_with_budget

  !> Releases the mesh (an unassociated one is fine).
  subroutine lepp_mesh_free(mesh)
    type(lepp_mesh), intent(inout) :: mesh
    call c_free(mesh%ptr)
    mesh%ptr = c_null_ptr
  end subroutine lepp_mesh_free

  !> A deep copy of `mesh` into `copy` (which must not hold a mesh).
  subroutine lepp_mesh_clone(mesh, copy, stat)
    type(lepp_mesh), intent(in) :: mesh
    type(lepp_mesh), intent(out) :: copy
    integer, intent(out), optional :: stat
    type(c_ptr) :: out
    integer(c_int) :: s
    out = c_null_ptr
    s = c_clone(mesh%ptr, out)
    if (s == LEPP_OK) copy%ptr = out
    call finish(s, mesh%ptr, stat)
  end subroutine lepp_mesh_clone

  !> True when `mesh` holds a handle.
  logical function lepp_mesh_is_valid(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_is_valid = c_associated(mesh%ptr)
  end function lepp_mesh_is_valid

  ! -- Counts ----------------------------------------------------------------

  integer(c_size_t) function lepp_mesh_num_vertices(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_vertices = c_count(mesh%ptr)
  end function lepp_mesh_num_vertices

  integer(c_size_t) function lepp_mesh_num_triangles(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_triangles = c_num_triangles(mesh%ptr)
  end function lepp_mesh_num_triangles

  integer(c_size_t) function lepp_mesh_num_marked(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_marked = c_num_marked(mesh%ptr)
  end function lepp_mesh_num_marked

  !> 0 or 1; -1 for an unassociated mesh.
  integer function lepp_mesh_index_base(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_index_base = int(c_index_base(mesh%ptr))
  end function lepp_mesh_index_base

  ! -- Getters (allocate their output) -----------------------------------------

  !> xy(2, nv).
  subroutine lepp_mesh_get_vertices(mesh, xy, stat)
    type(lepp_mesh), intent(in) :: mesh
    real(c_double), allocatable, intent(out) :: xy(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_count(mesh%ptr)
    allocate (xy(2, n))
    call finish(c_get_vertices(mesh%ptr, xy, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_vertices

  !> tri(3, nt), counter-clockwise, in the mesh's index base.
  subroutine lepp_mesh_get_triangles(mesh, tri, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: tri(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_triangles(mesh%ptr)
    allocate (tri(3, n))
    call finish(c_get_triangles(mesh%ptr, tri, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_triangles

  !> nbr(3, nt): nbr(i, t) lies across the edge opposite corner i; -1 on the boundary.
  subroutine lepp_mesh_get_neighbors(mesh, nbr, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: nbr(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_triangles(mesh%ptr)
    allocate (nbr(3, n))
    call finish(c_get_neighbors(mesh%ptr, nbr, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_neighbors

  !> markers(3, nt): marker i of triangle t belongs to the edge opposite corner i.
  subroutine lepp_mesh_set_edge_markers(mesh, markers, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: markers(:, :)
    integer, intent(out), optional :: stat
    if (size(markers, 1) /= 3) then
      call finish(LEPP_ERR_INVALID_ARGUMENT, mesh%ptr, stat, 'lepp_mesh_set_edge_markers: shape must be (3, nt)')
      return
    end if
    call finish(c_set_edge_markers(mesh%ptr, markers, int(size(markers, 2), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_mesh_set_edge_markers

  subroutine lepp_mesh_get_edge_markers(mesh, markers, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: markers(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_triangles(mesh%ptr)
    allocate (markers(3, n))
    call finish(c_get_edge_markers(mesh%ptr, markers, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_edge_markers

  !> markers(nt): one region id per triangle.
  subroutine lepp_mesh_set_triangle_markers(mesh, markers, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: markers(:)
    integer, intent(out), optional :: stat
    call finish(c_set_triangle_markers(mesh%ptr, markers, int(size(markers), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_mesh_set_triangle_markers

  subroutine lepp_mesh_get_triangle_markers(mesh, markers, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: markers(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_triangles(mesh%ptr)
    allocate (markers(n))
    call finish(c_get_triangle_markers(mesh%ptr, markers, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_triangle_markers

  ! -- Marking and refinement ----------------------------------------------------

  !> Marks the listed triangles (mesh's index base). Any invalid index: nothing marked.
  subroutine lepp_mesh_mark(mesh, triangles, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: triangles(:)
    integer, intent(out), optional :: stat
    call finish(c_mark(mesh%ptr, triangles, int(size(triangles), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_mesh_mark

  !> Calls fn(xy, triangle, user) once per triangle in index order; see lepp_mark_fn.
  subroutine lepp_mesh_mark_by(mesh, fn, user, stat)
    type(lepp_mesh), intent(inout) :: mesh
    procedure(lepp_mark_fn) :: fn
    type(c_ptr), intent(in), optional :: user
    integer, intent(out), optional :: stat
    type(c_ptr) :: u
    u = c_null_ptr
    if (present(user)) u = user
    call finish(c_mark_by(mesh%ptr, c_funloc(fn), u), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_by

  subroutine lepp_mesh_mark_all(mesh, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call finish(c_mark_all(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_all

  subroutine lepp_mesh_mark_area_above(mesh, max_area, stat)
    type(lepp_mesh), intent(inout) :: mesh
    real(c_double), intent(in) :: max_area
    integer, intent(out), optional :: stat
    call finish(c_mark_area_above(mesh%ptr, max_area), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_area_above

  subroutine lepp_mesh_mark_min_angle_below(mesh, degrees, stat)
    type(lepp_mesh), intent(inout) :: mesh
    real(c_double), intent(in) :: degrees
    integer, intent(out), optional :: stat
    call finish(c_mark_min_angle_below(mesh%ptr, degrees), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_min_angle_below

  subroutine lepp_mesh_mark_near(mesh, x, y, radius, stat)
    type(lepp_mesh), intent(inout) :: mesh
    real(c_double), intent(in) :: x, y, radius
    integer, intent(out), optional :: stat
    call finish(c_mark_near(mesh%ptr, x, y, radius), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_near

  subroutine lepp_mesh_clear_marks(mesh, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call finish(c_clear_marks(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_mesh_clear_marks

  !> Lets Lepp-Bisection (lepp_mesh_refine, lepp_mesh_refine_with_budget) on
  !> this mesh use up to `n` threads, 1 .. LEPP_MAX_THREADS (1, the default,
  !> runs on the calling thread only); the arrays are the same for every `n`.
  !> `n` out of range: LEPP_ERR_INVALID_ARGUMENT, and the setting stays.
  !> lepp_mesh_clone copies it. Since 0.4.0.
  subroutine lepp_mesh_set_num_threads(mesh, n, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer, intent(in) :: n
    integer, intent(out), optional :: stat
    call finish(c_set_num_threads(mesh%ptr, int(n, c_int32_t)), mesh%ptr, stat)
  end subroutine lepp_mesh_set_num_threads

  !> The count set by lepp_mesh_set_num_threads (1 by default; 0 for an
  !> unassociated mesh). Since 0.4.0.
  integer function lepp_mesh_num_threads(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_threads = int(c_num_threads(mesh%ptr))
  end function lepp_mesh_num_threads

  !> Refines the marked triangles. With `stats`, also reports what happened
  !> and the mesh statistics before and after.
  subroutine lepp_mesh_refine(mesh, stats, stat)
    type(lepp_mesh), intent(inout) :: mesh
    type(lepp_refine_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      call finish(c_refine(mesh%ptr, c_loc(stats)), mesh%ptr, stat)
    else
      call finish(c_refine(mesh%ptr, c_null_ptr), mesh%ptr, stat)
    end if
  end subroutine lepp_mesh_refine

  ! -- Coarsening (see lepp_mesh_coarsen in lepp.h) --------------------------------

  !> Marks the listed triangles (mesh's index base) for coarsening. Any invalid index: nothing marked.
  subroutine lepp_mesh_mark_coarsen(mesh, triangles, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: triangles(:)
    integer, intent(out), optional :: stat
    call finish(c_mark_coarsen(mesh%ptr, triangles, int(size(triangles), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_coarsen

  !> As lepp_mesh_mark_by, marking for coarsening.
  subroutine lepp_mesh_mark_coarsen_by(mesh, fn, user, stat)
    type(lepp_mesh), intent(inout) :: mesh
    procedure(lepp_mark_fn) :: fn
    type(c_ptr), intent(in), optional :: user
    integer, intent(out), optional :: stat
    type(c_ptr) :: u
    u = c_null_ptr
    if (present(user)) u = user
    call finish(c_mark_coarsen_by(mesh%ptr, c_funloc(fn), u), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_coarsen_by

  subroutine lepp_mesh_mark_coarsen_all(mesh, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call finish(c_mark_coarsen_all(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_mesh_mark_coarsen_all

  subroutine lepp_mesh_clear_coarsen_marks(mesh, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call finish(c_clear_coarsen_marks(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_mesh_clear_coarsen_marks

  integer(c_size_t) function lepp_mesh_num_coarsen_marked(mesh) result(n)
    type(lepp_mesh), intent(in) :: mesh
    n = c_num_coarsen_marked(mesh%ptr)
  end function lepp_mesh_num_coarsen_marked

  !> Undoes the bisections the marks allow. With `stats`, also reports what happened.
  subroutine lepp_mesh_coarsen(mesh, stats, stat)
    type(lepp_mesh), intent(inout) :: mesh
    type(lepp_coarsen_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      call finish(c_coarsen(mesh%ptr, c_loc(stats)), mesh%ptr, stat)
    else
      call finish(c_coarsen(mesh%ptr, c_null_ptr), mesh%ptr, stat)
    end if
  end subroutine lepp_mesh_coarsen

  !> origin(nv): each vertex's index in the mesh before the last coarsen.
  subroutine lepp_mesh_get_vertex_origins(mesh, origin, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: origin(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_count(mesh%ptr)
    allocate (origin(n))
    call finish(c_get_vertex_origins(mesh%ptr, origin, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_vertex_origins

  !> target(nt_before): for each triangle before the last coarsen, the triangle now containing it.
  subroutine lepp_mesh_get_triangle_targets(mesh, target, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: target(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_coarsen_previous_num_triangles(mesh%ptr)
    allocate (target(n))
    call finish(c_get_triangle_targets(mesh%ptr, target, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_triangle_targets

  !> coarse(nv): the P1 field `fine` of the mesh before the last coarsen, by injection.
  subroutine lepp_mesh_restrict_p1(mesh, fine, coarse, stat)
    type(lepp_mesh), intent(in) :: mesh
    real(c_double), intent(in) :: fine(:)
    real(c_double), allocatable, intent(out) :: coarse(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_count(mesh%ptr)
    allocate (coarse(n))
    call finish(c_restrict_p1(mesh%ptr, fine, int(size(fine), c_size_t), coarse, n), mesh%ptr, stat)
  end subroutine lepp_mesh_restrict_p1

  !> parent(nt): the triangle of the mesh before the last refine containing each one.
  subroutine lepp_mesh_get_triangle_parents(mesh, parent, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: parent(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_triangles(mesh%ptr)
    allocate (parent(n))
    call finish(c_get_triangle_parents(mesh%ptr, parent, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_triangle_parents

  !> ab(2, nv): an old vertex reports itself twice, a new one the endpoints
  !> of the edge it is the midpoint of (both smaller indices).
  subroutine lepp_mesh_get_vertex_parents(mesh, ab, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: ab(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_count(mesh%ptr)
    allocate (ab(2, n))
    call finish(c_get_vertex_parents(mesh%ptr, ab, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_vertex_parents

  subroutine lepp_mesh_quality(mesh, q, stat)
    type(lepp_mesh), intent(in) :: mesh
    type(lepp_quality), intent(out), target :: q
    integer, intent(out), optional :: stat
    q%size = c_sizeof(q)
    call finish(c_quality(mesh%ptr, c_loc(q)), mesh%ptr, stat)
  end subroutine lepp_mesh_quality

  !> Checks every invariant (LEPP_ERR_INTERNAL would be a bug in lepp).
  subroutine lepp_mesh_verify(mesh, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer, intent(out), optional :: stat
    call finish(c_verify(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_mesh_verify

  !> Writes the mesh to a file, the format by the extension of `path`
  !> (.vtk, .vtu, .msh, .node with its .ele, .svg); trailing blanks are ignored.
  subroutine lepp_mesh_write(mesh, path, stat)
    type(lepp_mesh), intent(in) :: mesh
    character(*), intent(in) :: path
    integer, intent(out), optional :: stat
    call finish(c_write(mesh%ptr, trim(path)//c_null_char), mesh%ptr, stat)
  end subroutine lepp_mesh_write

  ! -- Since 0.4.0 ----------------------------------------------------------------

  !> How many input triangles were given clockwise (0 for a PSLG or a file).
  integer(c_size_t) function lepp_mesh_num_flipped_input(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_flipped_input = c_num_flipped_input(mesh%ptr)
  end function lepp_mesh_num_flipped_input

  !> triangles(n): the input triangles given clockwise, increasing, in the
  !> mesh's base; lepp stores each with corners 2 and 3 swapped, so per-edge
  !> data in your corner order must swap edges 2 and 3 there.
  subroutine lepp_mesh_get_flipped_input(mesh, triangles, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: triangles(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_flipped_input(mesh%ptr)
    allocate (triangles(n))
    call finish(c_get_flipped_input(mesh%ptr, triangles, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_flipped_input

  !> Sets the marker of each listed edge: edges(2, ne) vertex indices (the
  !> mesh's base, either order), markers(ne), whatever the corner order of the
  !> triangles. A pair that is no edge fails (LEPP_ERR_INVALID_ARGUMENT, named
  !> in the message) and nothing changes.
  subroutine lepp_mesh_set_edge_markers_by_vertices(mesh, edges, markers, stat)
    type(lepp_mesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: edges(:, :), markers(:)
    integer, intent(out), optional :: stat
    if (size(edges, 1) /= 2 .or. size(markers) /= size(edges, 2)) then
      call finish(LEPP_ERR_INVALID_ARGUMENT, mesh%ptr, stat, &
                  'lepp_mesh_set_edge_markers_by_vertices: edges must be shaped (2, ne) and markers (ne)')
      return
    end if
    if (size(markers) == 0) then
      call finish(LEPP_OK, mesh%ptr, stat)
      return
    end if
    call finish(c_set_edge_markers_by_vertices(mesh%ptr, edges, markers, int(size(markers), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_mesh_set_edge_markers_by_vertices

  !> Number of boundary edges (edges of one triangle only).
  integer(c_size_t) function lepp_mesh_num_boundary_edges(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_boundary_edges = c_num_boundary_edges(mesh%ptr)
  end function lepp_mesh_num_boundary_edges

  !> edges(2, nb): each boundary edge once, the domain on its left, in
  !> triangle order (mesh's base); markers(nb) its marker, if wanted.
  subroutine lepp_mesh_get_boundary_edges(mesh, edges, markers, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: edges(:, :)
    integer(c_int32_t), allocatable, target, intent(out), optional :: markers(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    type(c_ptr) :: pm
    n = c_num_boundary_edges(mesh%ptr)
    allocate (edges(2, n))
    pm = c_null_ptr
    if (present(markers)) then
      allocate (markers(n))
      if (n > 0) pm = c_loc(markers)
    end if
    call finish(c_get_boundary_edges(mesh%ptr, edges, pm, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_boundary_edges

  !> Carries a vertex field over the last refine: values(nc, nv_before) ->
  !> out(nc, nv); old vertices keep their values, a new one gets the mean of
  !> its two vertex parents (exact for piecewise-linear fields). A field that
  !> is not for the vertices before the last refine fails with
  !> LEPP_ERR_INVALID_ARGUMENT.
  subroutine interpolate_2(mesh, values, out, stat)
    type(lepp_mesh), intent(in) :: mesh
    real(c_double), intent(in) :: values(:, :)
    real(c_double), allocatable, intent(out) :: out(:, :)
    integer, intent(out), optional :: stat
    real(c_double) :: none(1), sink(1)
    integer(c_size_t) :: n
    n = c_count(mesh%ptr)
    allocate (out(size(values, 1), n))
    none = 0
    sink = 0
    if (size(values) == 0 .or. size(out) == 0) then
      ! Empty arrays may have no address: let lepp judge the counts.
      call finish(c_interpolate(mesh%ptr, none, int(size(values, 2), c_size_t), int(size(values, 1), c_size_t), &
                                sink, n), mesh%ptr, stat)
      return
    end if
    call finish(c_interpolate(mesh%ptr, values, int(size(values, 2), c_size_t), int(size(values, 1), c_size_t), out, n), &
                mesh%ptr, stat)
  end subroutine interpolate_2

  !> One component: values(nv_before) -> out(nv).
  subroutine interpolate_1(mesh, values, out, stat)
    type(lepp_mesh), intent(in) :: mesh
    real(c_double), intent(in) :: values(:)
    real(c_double), allocatable, intent(out) :: out(:)
    integer, intent(out), optional :: stat
    real(c_double) :: none(1), sink(1)
    integer(c_size_t) :: n
    n = c_count(mesh%ptr)
    allocate (out(n))
    none = 0
    sink = 0
    if (size(values) == 0 .or. n == 0) then
      call finish(c_interpolate(mesh%ptr, none, int(size(values), c_size_t), 1_c_size_t, sink, n), mesh%ptr, stat)
      return
    end if
    call finish(c_interpolate(mesh%ptr, values, int(size(values), c_size_t), 1_c_size_t, out, n), mesh%ptr, stat)
  end subroutine interpolate_1

  !> How many hole points ignore_exterior_holes= ignored at creation.
  integer(c_size_t) function lepp_mesh_num_exterior_holes(mesh)
    type(lepp_mesh), intent(in) :: mesh
    lepp_mesh_num_exterior_holes = c_num_exterior_holes(mesh%ptr)
  end function lepp_mesh_num_exterior_holes

  !> holes(n): the indices (mesh's base, increasing) of the hole points that
  !> were ignored as outside the domain.
  subroutine lepp_mesh_get_exterior_holes(mesh, holes, stat)
    type(lepp_mesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: holes(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_num_exterior_holes(mesh%ptr)
    allocate (holes(n))
    call finish(c_get_exterior_holes(mesh%ptr, holes, n), mesh%ptr, stat)
  end subroutine lepp_mesh_get_exterior_holes

  !> lepp_mesh_refine_quality where a triangle is also refined when
  !> refine_if(xy, region, user) returns non-zero for it, as if above its area
  !> bound (see lepp_criterion_fn and lepp.h). Without `params` the defaults
  !> apply; `budget` as in lepp_mesh_refine_quality_with_budget. Bad
  !> parameters fail before the mesh is touched; stopping on the budget is
  !> not an error (stats%complete = 0).
  subroutine lepp_mesh_refine_quality_by(mesh, refine_if, params, user, budget, stats, stat)
    type(lepp_mesh), intent(inout) :: mesh
    procedure(lepp_criterion_fn) :: refine_if
    type(lepp_quality_params), intent(in), optional :: params
    type(c_ptr), intent(in), optional :: user
    type(lepp_budget), intent(in), optional :: budget
    type(lepp_quality_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    type(lepp_quality_params), target :: p
    type(lepp_budget), target :: b
    type(c_ptr) :: u, pb, ps
    if (present(params)) then
      p = params
    else
      p = lepp_quality_params_default()
    end if
    u = c_null_ptr
    if (present(user)) u = user
    pb = c_null_ptr
    if (present(budget)) then
      b = budget
      b%size = c_sizeof(b)
      pb = c_loc(b)
    end if
    ps = c_null_ptr
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      ps = c_loc(stats)
    end if
    call finish(c_refine_quality_by(mesh%ptr, c_loc(p), c_funloc(refine_if), u, pb, ps), mesh%ptr, stat)
  end subroutine lepp_mesh_refine_quality_by

  ! -- Tetrahedral meshes (since 0.4.0; see lepp_tetmesh_* in lepp.h) ---------------

  !> Creates `mesh` from coordinates xyz(3, nv) and tetrahedra(4, nt) whose
  !> vertex indices count from `index_base` (default 1). A negatively
  !> oriented tetrahedron is stored with corners 3 and 4 swapped. On failure
  !> `mesh` is left unassociated and lepp_tetmesh_last_error(mesh) (or
  !> lepp_last_error()) tells why.
  subroutine lepp_tetmesh_create(mesh, xyz, tetrahedra, stat, index_base)
    type(lepp_tetmesh), intent(out) :: mesh
    real(c_double), intent(in) :: xyz(:, :)
    integer(c_int32_t), intent(in) :: tetrahedra(:, :)
    integer, intent(out), optional :: stat
    integer, intent(in), optional :: index_base
    integer(c_int32_t) :: base
    integer(c_int) :: s
    type(c_ptr) :: out
    base = 1
    if (present(index_base)) base = int(index_base, c_int32_t)
    if (size(xyz, 1) /= 3 .or. size(tetrahedra, 1) /= 4) then
      call finish(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                  'lepp_tetmesh_create: xyz must be shaped (3, nv) and tetrahedra (4, nt)')
      return
    end if
    out = c_null_ptr
    s = c_tet_from(xyz, int(size(xyz, 2), c_size_t), tetrahedra, int(size(tetrahedra, 2), c_size_t), base, out)
    if (s == LEPP_OK) mesh%ptr = out
    call finish_tet(s, c_null_ptr, stat)
  end subroutine lepp_tetmesh_create

  !> Releases the mesh (an unassociated one is fine).
  subroutine lepp_tetmesh_free(mesh)
    type(lepp_tetmesh), intent(inout) :: mesh
    call c_tet_free(mesh%ptr)
    mesh%ptr = c_null_ptr
  end subroutine lepp_tetmesh_free

  logical function lepp_tetmesh_is_valid(mesh)
    type(lepp_tetmesh), intent(in) :: mesh
    lepp_tetmesh_is_valid = c_associated(mesh%ptr)
  end function lepp_tetmesh_is_valid

  !> The message of the last failed call on `mesh`.
  function lepp_tetmesh_last_error(mesh) result(msg)
    type(lepp_tetmesh), intent(in) :: mesh
    character(:), allocatable :: msg
    msg = tet_message(mesh%ptr)
  end function lepp_tetmesh_last_error

  integer(c_size_t) function lepp_tetmesh_num_vertices(mesh)
    type(lepp_tetmesh), intent(in) :: mesh
    lepp_tetmesh_num_vertices = c_tet_count(mesh%ptr)
  end function lepp_tetmesh_num_vertices

  integer(c_size_t) function lepp_tetmesh_num_tetrahedra(mesh)
    type(lepp_tetmesh), intent(in) :: mesh
    lepp_tetmesh_num_tetrahedra = c_tet_num_tets(mesh%ptr)
  end function lepp_tetmesh_num_tetrahedra

  integer(c_size_t) function lepp_tetmesh_num_marked(mesh)
    type(lepp_tetmesh), intent(in) :: mesh
    lepp_tetmesh_num_marked = c_tet_num_marked(mesh%ptr)
  end function lepp_tetmesh_num_marked

  !> xyz(3, nv).
  subroutine lepp_tetmesh_get_vertices(mesh, xyz, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    real(c_double), allocatable, intent(out) :: xyz(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_count(mesh%ptr)
    allocate (xyz(3, n))
    call finish_tet(c_tet_get_real(mesh%ptr, xyz, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_vertices

  !> tet(4, nt), positively oriented, in the mesh's index base.
  subroutine lepp_tetmesh_get_tetrahedra(mesh, tet, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: tet(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_num_tets(mesh%ptr)
    allocate (tet(4, n))
    call finish_tet(c_tet_get_tets(mesh%ptr, tet, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_tetrahedra

  !> nbr(4, nt): nbr(i, t) lies across the face opposite corner i; -1 on the boundary.
  subroutine lepp_tetmesh_get_neighbors(mesh, nbr, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: nbr(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_num_tets(mesh%ptr)
    allocate (nbr(4, n))
    call finish_tet(c_tet_get_nbrs(mesh%ptr, nbr, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_neighbors

  !> parent(nt): the tetrahedron of the mesh before the last refine containing each.
  subroutine lepp_tetmesh_get_tetrahedron_parents(mesh, parent, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: parent(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_num_tets(mesh%ptr)
    allocate (parent(n))
    call finish_tet(c_tet_get_parents(mesh%ptr, parent, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_tetrahedron_parents

  !> ab(2, nv): an old vertex reports itself twice, a new one the endpoints
  !> of the edge it is the midpoint of (both smaller indices).
  subroutine lepp_tetmesh_get_vertex_parents(mesh, ab, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: ab(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_count(mesh%ptr)
    allocate (ab(2, n))
    call finish_tet(c_tet_get_vparents(mesh%ptr, ab, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_vertex_parents

  !> regions(nt).
  subroutine lepp_tetmesh_set_regions(mesh, regions, stat)
    type(lepp_tetmesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: regions(:)
    integer, intent(out), optional :: stat
    call finish_tet(c_tet_set_regions(mesh%ptr, regions, int(size(regions), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_tetmesh_set_regions

  subroutine lepp_tetmesh_get_regions(mesh, regions, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: regions(:)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_num_tets(mesh%ptr)
    allocate (regions(n))
    call finish_tet(c_tet_get_regions(mesh%ptr, regions, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_regions

  !> markers(4, nt), by the corner each face is opposite.
  subroutine lepp_tetmesh_set_face_markers(mesh, markers, stat)
    type(lepp_tetmesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: markers(:, :)
    integer, intent(out), optional :: stat
    if (size(markers, 1) /= 4) then
      call finish_tet(LEPP_ERR_INVALID_ARGUMENT, c_null_ptr, stat, &
                      'lepp_tetmesh_set_face_markers: markers must be shaped (4, nt)')
      return
    end if
    call finish_tet(c_tet_set_faces(mesh%ptr, markers, int(size(markers, 2), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_tetmesh_set_face_markers

  subroutine lepp_tetmesh_get_face_markers(mesh, markers, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer(c_int32_t), allocatable, intent(out) :: markers(:, :)
    integer, intent(out), optional :: stat
    integer(c_size_t) :: n
    n = c_tet_num_tets(mesh%ptr)
    allocate (markers(4, n))
    call finish_tet(c_tet_get_faces(mesh%ptr, markers, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_get_face_markers

  !> Marks the listed tetrahedra (mesh's index base). Any invalid index: nothing marked.
  subroutine lepp_tetmesh_mark(mesh, tetrahedra, stat)
    type(lepp_tetmesh), intent(inout) :: mesh
    integer(c_int32_t), intent(in) :: tetrahedra(:)
    integer, intent(out), optional :: stat
    call finish_tet(c_tet_mark(mesh%ptr, tetrahedra, int(size(tetrahedra), c_size_t)), mesh%ptr, stat)
  end subroutine lepp_tetmesh_mark

  subroutine lepp_tetmesh_mark_all(mesh, stat)
    type(lepp_tetmesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call finish_tet(c_tet_mark_all(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_tetmesh_mark_all

  !> Marks the tetrahedra within `radius` of the point (x, y, z).
  subroutine lepp_tetmesh_mark_near(mesh, x, y, z, radius, stat)
    type(lepp_tetmesh), intent(inout) :: mesh
    real(c_double), intent(in) :: x, y, z, radius
    integer, intent(out), optional :: stat
    call finish_tet(c_tet_mark_near(mesh%ptr, x, y, z, radius), mesh%ptr, stat)
  end subroutine lepp_tetmesh_mark_near

  !> Refines the marked tetrahedra; with `stats`, also reports what happened.
  subroutine lepp_tetmesh_refine(mesh, stats, stat)
    type(lepp_tetmesh), intent(inout) :: mesh
    type(lepp_tet_refine_stats), intent(out), optional, target :: stats
    integer, intent(out), optional :: stat
    if (present(stats)) then
      stats%size = c_sizeof(stats)
      call finish_tet(c_tet_refine(mesh%ptr, c_loc(stats)), mesh%ptr, stat)
    else
      call finish_tet(c_tet_refine(mesh%ptr, c_null_ptr), mesh%ptr, stat)
    end if
  end subroutine lepp_tetmesh_refine

  !> One component: values(nv_before) -> out(nv), P1 data carried over the
  !> last refine.
  subroutine lepp_tetmesh_interpolate(mesh, values, out, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    real(c_double), intent(in) :: values(:)
    real(c_double), allocatable, intent(out) :: out(:)
    integer, intent(out), optional :: stat
    real(c_double) :: none(1), sink(1)
    integer(c_size_t) :: n
    n = c_tet_count(mesh%ptr)
    allocate (out(n))
    none = 0
    sink = 0
    if (size(values) == 0 .or. n == 0) then
      call finish_tet(c_tet_interpolate(mesh%ptr, none, int(size(values), c_size_t), 1_c_size_t, sink, n), mesh%ptr, stat)
      return
    end if
    call finish_tet(c_tet_interpolate(mesh%ptr, values, int(size(values), c_size_t), 1_c_size_t, out, n), mesh%ptr, stat)
  end subroutine lepp_tetmesh_interpolate

  !> Checks every invariant (LEPP_ERR_INTERNAL would be a bug in lepp).
  subroutine lepp_tetmesh_verify(mesh, stat)
    type(lepp_tetmesh), intent(in) :: mesh
    integer, intent(out), optional :: stat
    call finish_tet(c_tet_verify(mesh%ptr), mesh%ptr, stat)
  end subroutine lepp_tetmesh_verify

  !> finish() for a tetrahedral handle: its message is kept there.
  subroutine finish_tet(status, ptr, stat, text)
    integer(c_int), intent(in) :: status
    type(c_ptr), intent(in) :: ptr
    integer, intent(out), optional :: stat
    character(*), intent(in), optional :: text
    if (present(stat) .or. status == LEPP_OK .or. present(text)) then
      call finish(status, ptr, stat, text)
      return
    end if
    write (error_unit, '(a)') 'lepp: '//tet_message(ptr)
    error stop 'lepp: a call failed (pass stat= to handle errors)'
  end subroutine finish_tet

  function tet_message(ptr) result(msg)
    type(c_ptr), intent(in) :: ptr
    character(:), allocatable :: msg
    character(kind=c_char), allocatable, target :: buf(:)
    integer(c_size_t) :: n, i
    n = c_tet_last_error(ptr, c_null_ptr, 0_c_size_t)
    allocate (buf(n + 1))
    n = c_tet_last_error(ptr, c_loc(buf), n + 1)
    allocate (character(n) :: msg)
    do i = 1, n
      msg(i:i) = buf(i)
    end do
  end function tet_message

  ! -- Internals -----------------------------------------------------------------

  !> Hands `status` to `stat`, or stops with the message when there is none.
  subroutine finish(status, ptr, stat, text)
    integer(c_int), intent(in) :: status
    type(c_ptr), intent(in) :: ptr
    integer, intent(out), optional :: stat
    character(*), intent(in), optional :: text
    if (present(stat)) then
      stat = int(status)
      return
    end if
    if (status == LEPP_OK) return
    if (present(text)) then
      write (error_unit, '(a)') 'lepp: '//text
    else
      write (error_unit, '(a)') 'lepp: '//message(ptr)
    end if
    error stop 'lepp: a call failed (pass stat= to handle errors)'
  end subroutine finish

  function message(ptr) result(msg)
    type(c_ptr), intent(in) :: ptr
    character(:), allocatable :: msg
    character(kind=c_char), allocatable, target :: buf(:)
    integer(c_size_t) :: n, i
    n = c_last_error(ptr, c_null_ptr, 0_c_size_t)
    allocate (buf(n + 1))
    n = c_last_error(ptr, c_loc(buf), n + 1)
    allocate (character(n) :: msg)
    do i = 1, n
      msg(i:i) = buf(i)
    end do
  end function message

  function c_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer(c_size_t) :: n, i
    n = c_strlen(p)
    call c_f_pointer(p, chars, [n])
    allocate (character(n) :: s)
    do i = 1, n
      s(i:i) = chars(i)
    end do
  end function c_string

end module lepp
