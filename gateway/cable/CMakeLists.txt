# hx_cable_gateway: pure library of the cable gateway (driver interface, sim
# driver = physical simulation of the 8 actuating units and the user's hand,
# inner hybrid position/force loop, safety guard). No DDS; the node
# (main.cc) wires it to topics.
hx_add_library(hx_cable_gateway
  SOURCES
    src/bvh.cc
    src/hand_trajectory.cc
    src/actuating_unit.cc
    src/string_wrench.cc
    src/inner_loop.cc
    src/sim_driver.cc
    src/command_validation.cc
    src/command_guard.cc
    src/cable_gateway.cc
    src/driver_plugin.cc
  DEPS hx_tension hx_core_util Eigen3::Eigen)

hx_add_test(bvh_test SOURCES test/bvh_test.cc DEPS hx_cable_gateway assimp)
hx_add_test(hand_trajectory_test SOURCES test/hand_trajectory_test.cc DEPS hx_cable_gateway)
hx_add_test(actuating_unit_test SOURCES test/actuating_unit_test.cc DEPS hx_cable_gateway)
hx_add_test(command_guard_test SOURCES test/command_guard_test.cc DEPS hx_cable_gateway)
hx_add_test(cable_command_property_test SOURCES test/command_property_test.cc DEPS hx_cable_gateway)
hx_add_test(sim_driver_test SOURCES test/sim_driver_test.cc DEPS hx_cable_gateway TIMEOUT 300)
hx_add_test(grasp_stop_loop_test SOURCES test/grasp_stop_loop_test.cc DEPS hx_cable_gateway)
hx_add_test(commanded_tension_test SOURCES test/commanded_tension_test.cc DEPS hx_cable_gateway)
foreach(target sim_driver_test grasp_stop_loop_test commanded_tension_test)
  if(TARGET ${target})
    target_compile_definitions(${target} PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

hx_add_benchmark(cable_gateway_bench SOURCES bench/cable_gateway_bench.cc DEPS hx_cable_gateway)

# Closed loop on the paper's demo scene (needs components/demo_env).
if(TARGET hx_demo_env)
  hx_add_test(wall_contact_test SOURCES test/wall_contact_test.cc DEPS hx_cable_gateway hx_demo_env)
  hx_add_test(safe_state_test SOURCES test/safe_state_test.cc DEPS hx_cable_gateway hx_demo_env)
  target_compile_definitions(safe_state_test PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
endif()

# hx/cable/{platform}/command <-> library types (node side: links the IDL types).
add_library(hx_cable_messages STATIC node/cable_messages.cc)
target_link_libraries(hx_cable_messages PUBLIC hx_cable_gateway hx_idl)
target_include_directories(hx_cable_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
hx_warnings(hx_cable_messages)

# The gateway node (DDS): executable hx_cable_gateway.
add_executable(hx_cable_gateway_node node/cable_gateway_main.cc)
set_target_properties(hx_cable_gateway_node PROPERTIES OUTPUT_NAME hx_cable_gateway)
target_link_libraries(hx_cable_gateway_node PRIVATE hx_cable_messages hx_core)
hx_warnings(hx_cable_gateway_node)
