# hx_dexmo_gateway: glove driver interface, `sim` driver, command safety.
# The library has no DDS; node/main.cc (hx_dexmo_gateway) wires it to topics.
hx_add_library(hx_dexmo_gateway
  SOURCES src/sim_glove.cc src/command_validation.cc src/command_safety.cc src/gateway_config.cc src/glove_gateway.cc
      src/driver_plugin.cc
  DEPS hx_hand hx_core_util)

hx_add_test(sim_glove_test SOURCES test/sim_glove_test.cc DEPS hx_dexmo_gateway)
hx_add_test(sim_person_test SOURCES test/sim_person_test.cc DEPS hx_dexmo_gateway)
hx_add_test(command_safety_test SOURCES test/command_safety_test.cc DEPS hx_dexmo_gateway)
hx_add_test(glove_gateway_test SOURCES test/glove_gateway_test.cc DEPS hx_dexmo_gateway)
hx_add_test(glove_command_property_test SOURCES test/command_property_test.cc DEPS hx_dexmo_gateway)
hx_add_test(glove_gateway_config_test SOURCES test/gateway_config_test.cc DEPS hx_dexmo_gateway)
# The closed glove loop in-process: sim glove + lookup F⁻¹ + analytic world.
hx_add_test(glove_grasp_test SOURCES test/glove_grasp_test.cc DEPS hx_dexmo_gateway hx_lookup)
foreach(t sim_glove_test sim_person_test command_safety_test glove_grasp_test glove_gateway_test glove_gateway_config_test)
  if(TARGET ${t})
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../components/hand/test)
    target_compile_definitions(${t} PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

# The gateway node (DDS side): hx_dexmo_gateway.
add_library(hx_glove_messages STATIC node/glove_messages.cc)
target_link_libraries(hx_glove_messages PUBLIC hx_dexmo_gateway hx_idl)
target_include_directories(hx_glove_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
hx_warnings(hx_glove_messages)
add_executable(hx_dexmo_gateway_node node/main.cc)
set_target_properties(hx_dexmo_gateway_node PROPERTIES OUTPUT_NAME hx_dexmo_gateway)
target_link_libraries(hx_dexmo_gateway_node PRIVATE hx_glove_messages hx_core)
hx_warnings(hx_dexmo_gateway_node)
