# hx_dexmo_gateway: glove driver interface, `sim` driver, command safety.
# No DDS (the lead adds the node main.cc).
hx_add_library(hx_dexmo_gateway
  SOURCES src/sim_glove.cc src/command_safety.cc
  DEPS hx_hand hx_core_util)

hx_add_test(sim_glove_test SOURCES test/sim_glove_test.cc DEPS hx_dexmo_gateway)
hx_add_test(command_safety_test SOURCES test/command_safety_test.cc DEPS hx_dexmo_gateway)
# The closed glove loop in-process: sim glove + lookup F⁻¹ + analytic world.
hx_add_test(glove_grasp_test SOURCES test/glove_grasp_test.cc DEPS hx_dexmo_gateway hx_lookup)
foreach(t sim_glove_test command_safety_test glove_grasp_test)
  if(TARGET ${t})
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../components/hand/test)
    target_compile_definitions(${t} PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
