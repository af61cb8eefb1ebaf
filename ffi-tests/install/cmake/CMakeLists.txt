# An outside CMake project: lepp only through find_package from an installed
# prefix (-DCMAKE_PREFIX_PATH=...). ffi-tests/install/run.sh passes the
# version it expects and versions that must be refused.
cmake_minimum_required(VERSION 3.16)
project(lepp_outside C CXX)

# Requests the package must refuse (another major, or newer than installed).
foreach(v IN LISTS LEPP_REFUSE)
  find_package(lepp ${v} CONFIG QUIET)
  if(lepp_FOUND)
    message(FATAL_ERROR "find_package(lepp ${v}) accepted lepp ${lepp_VERSION}")
  endif()
  message(STATUS "find_package(lepp ${v}) refused, as it should")
endforeach()

find_package(lepp ${LEPP_REQUEST} CONFIG REQUIRED)
if(NOT lepp_VERSION STREQUAL LEPP_EXPECT_VERSION)
  message(FATAL_ERROR "lepp_VERSION is ${lepp_VERSION}, expected ${LEPP_EXPECT_VERSION}")
endif()
if(NOT EXISTS "${LEPP_LIBRARY_DIR}/liblepp.so")
  message(FATAL_ERROR "LEPP_LIBRARY_DIR: no liblepp.so in ${LEPP_LIBRARY_DIR}")
endif()
if(NOT EXISTS "${LEPP_FORTRAN_MODULE_SOURCE}")
  message(FATAL_ERROR "LEPP_FORTRAN_MODULE_SOURCE: ${LEPP_FORTRAN_MODULE_SOURCE} does not exist")
endif()
message(STATUS "lepp ${lepp_VERSION} from ${lepp_DIR}")

add_executable(app_shared ../refine.c)
target_link_libraries(app_shared PRIVATE lepp::lepp)
add_executable(app_static ../refine.c)
target_link_libraries(app_static PRIVATE lepp::lepp_static)
add_executable(app_cpp ../refine.cpp)
set_target_properties(app_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(app_cpp PRIVATE lepp::lepp)

# Installed (run.sh: cmake --install into a directory of its own, then the
# programs run without LD_LIBRARY_PATH). `cmake --install` drops the build
# RUNPATH; the two ways leppConfig.cmake names give an installed program one
# that finds liblepp.so. app_no_rpath sets neither, for comparison: run.sh
# only notes whether it starts.
set_target_properties(app_shared PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
set_target_properties(app_cpp PROPERTIES INSTALL_RPATH "${LEPP_LIBRARY_DIR}")
add_executable(app_no_rpath ../refine.c)
target_link_libraries(app_no_rpath PRIVATE lepp::lepp)
install(TARGETS app_shared app_static app_cpp app_no_rpath RUNTIME DESTINATION bin)
