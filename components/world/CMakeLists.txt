# hx_world_dynamics: the dynamics of the world's movable objects (Bullet rigid bodies
# against the static scene). Pure, no DDS. The node hx_world steps it at
# 1 kHz and publishes hx/world/objects.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)

hx_add_library(hx_world_dynamics
  SOURCES src/world_dynamics.cc
  DEPS hx_scene Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)

hx_add_test(world_dynamics_test SOURCES test/world_dynamics_test.cc DEPS hx_world_dynamics)

hx_add_library(hx_world_config SOURCES src/world_config.cc src/resume_file.cc DEPS hx_world_dynamics hx_core_util)
hx_add_test(resume_file_test SOURCES test/resume_file_test.cc DEPS hx_world_config)
hx_add_test(world_config_test SOURCES test/world_config_test.cc DEPS hx_world_config)

# A recording's world re-stepped by the engine (hx_world --replay).
hx_add_library(hx_world_replay SOURCES src/world_replay.cc DEPS hx_world_dynamics hx_mcap hx_idl)

# The node (DDS).
add_executable(hx_world node/world_main.cc)
target_link_libraries(hx_world PRIVATE hx_world_config hx_world_replay hx_scene_devices hx_core)
hx_warnings(hx_world)

# The dynamics step with 1, 10, 100 boxes on the small and the paper-scale scene
# (docs/performance.md, "The world's step").
hx_add_benchmark(world_bench SOURCES bench/world_bench.cc DEPS hx_world_config)
