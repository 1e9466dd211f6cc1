# hx_scene: the scene collision service's pure library (no DDS).
#   scene_model  — scene YAML + assimp import (one collider per mesh instance)
#   curve_query  — Embree BVH, first hit of each finger's lookup curve
#   contact      — FCL: god-object proxy, effector contact, haptic wrench
#   service_config — the service's file (config/scenes/service.yaml)
# hx_scene_devices: the gloves and platforms one service serves (--gloves, --platforms).
# hx_box_contact: a hand against a movable box (sphere / capsule vs oriented box,
#   the coupling's force), Eigen only: the demo environment links it too.
hx_add_library(hx_box_contact SOURCES src/box_contact.cc DEPS Eigen3::Eigen)
hx_add_test(box_contact_test SOURCES test/box_contact_test.cc DEPS hx_box_contact)

find_package(embree 3 REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)

hx_add_library(hx_scene
  SOURCES src/scene_model.cc src/isolated_import.cc src/curve_query.cc src/contact.cc src/service_config.cc
  DEPS hx_box_contact hx_core_util hx_hand Eigen3::Eigen embree fcl spdlog::spdlog
  PRIVATE_DEPS assimp::assimp)

hx_add_test(scene_model_test SOURCES test/scene_model_test.cc DEPS hx_scene)
hx_add_test(curve_query_test SOURCES test/curve_query_test.cc DEPS hx_scene)
hx_add_test(contact_test SOURCES test/contact_test.cc DEPS hx_scene)
hx_add_test(isolated_import_test SOURCES test/isolated_import_test.cc DEPS hx_scene)
hx_add_test(scene_service_config_test SOURCES test/service_config_test.cc DEPS hx_scene)

# Device names are checked by hx_core's registry (hx::device_name_error).
hx_add_library(hx_scene_devices SOURCES src/served_devices.cc DEPS hx_core)
hx_add_test(served_devices_test SOURCES test/served_devices_test.cc DEPS hx_scene_devices)

if(HX_BUILD_BENCHMARKS)
  # Bullet is only the comparison baseline of the benchmark.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
  hx_add_benchmark(scene_bench SOURCES bench/scene_bench.cc DEPS hx_scene PkgConfig::BULLET)
endif()

# The service node (DDS).
add_executable(hx_scene_service node/scene_service_main.cc)
target_link_libraries(hx_scene_service PRIVATE hx_scene hx_scene_devices hx_core)
hx_warnings(hx_scene_service)
