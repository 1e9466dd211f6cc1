# hx_tension: pure library of the 8-string 7-DOF platform (geometry, forward
# kinematics, structure matrix, optimal tension distribution). No DDS, no GLPK.
hx_add_library(hx_tension
  SOURCES
    src/geometry.cc
    src/structure_matrix.cc
    src/forward_kinematics.cc
    src/small_lp.cc
    src/tension_distribution.cc
    src/grasp_stop.cc
    src/wrench_request.cc
    src/platform_solver.cc
  DEPS hx_core_util Eigen3::Eigen)

# GLPK is the independent LP reference of the tests and benchmarks only.
find_library(GLPK_LIBRARY glpk)
find_path(GLPK_INCLUDE_DIR glpk.h)
if(GLPK_LIBRARY AND GLPK_INCLUDE_DIR)
  add_library(hx_tension_glpk_reference STATIC test/glpk_reference.cc)
  target_include_directories(hx_tension_glpk_reference PUBLIC ${GLPK_INCLUDE_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(hx_tension_glpk_reference PUBLIC hx_tension ${GLPK_LIBRARY})
  hx_warnings(hx_tension_glpk_reference)
elseif(HX_BUILD_TESTS OR HX_BUILD_BENCHMARKS)
  message(FATAL_ERROR "GLPK (libglpk-dev) not found: the tension reference test needs it; run deploy/install-deps")
endif()

hx_add_test(tension_geometry_test SOURCES test/geometry_test.cc DEPS hx_tension)
hx_add_test(tension_structure_matrix_test SOURCES test/structure_matrix_test.cc DEPS hx_tension)
hx_add_test(tension_forward_kinematics_test SOURCES test/forward_kinematics_test.cc DEPS hx_tension)
hx_add_test(tension_grasp_stop_test SOURCES test/grasp_stop_test.cc DEPS hx_tension)
hx_add_test(platform_solver_test SOURCES test/platform_solver_test.cc DEPS hx_tension)
if(TARGET hx_tension_glpk_reference)
  hx_add_test(tension_distribution_test SOURCES test/tension_distribution_test.cc
    DEPS hx_tension_glpk_reference TIMEOUT 300)
  hx_add_benchmark(tension_bench SOURCES bench/tension_bench.cc DEPS hx_tension_glpk_reference)
endif()

# Fallback for test_support.h when a test runs outside ctest.
foreach(target tension_geometry_test tension_structure_matrix_test tension_forward_kinematics_test tension_grasp_stop_test tension_distribution_test platform_solver_test
               tension_bench)
  if(TARGET ${target})
    target_compile_definitions(${target} PRIVATE HX_TENSION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

# The solver node (DDS).
add_library(hx_tension_messages STATIC node/tension_messages.cc)
target_link_libraries(hx_tension_messages PUBLIC hx_tension hx_idl)
target_include_directories(hx_tension_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
hx_warnings(hx_tension_messages)
add_executable(hx_tension_solver node/tension_solver_main.cc)
target_link_libraries(hx_tension_solver PRIVATE hx_tension_messages hx_core)
hx_warnings(hx_tension_solver)
