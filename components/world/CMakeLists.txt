# hx_world: the dynamics of the world's movable objects (Bullet rigid bodies
# against the static scene). Pure, no DDS. The node hx_world steps it at
# 1 kHz and publishes hx/world/objects.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)

hx_add_library(hx_world
  SOURCES src/world_dynamics.cc
  DEPS hx_scene Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)

hx_add_test(world_dynamics_test SOURCES test/world_dynamics_test.cc DEPS hx_world)
