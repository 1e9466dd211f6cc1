# hx_lookup: lookup tables (sampled forward model), placement, F⁻¹
# (intersection / god-object), materials and force maps, an analytic
# in-process WorldQuery. No DDS; the nodes in node/ wire it to topics.
hx_add_library(hx_lookup
  SOURCES src/lookup_table.cc src/inverse_mapping.cc src/analytic_world.cc src/force_rendering.cc src/service_config.cc
  DEPS hx_hand hx_core_util Eigen3::Eigen)

foreach(unit lookup_table inverse_mapping analytic_world force_rendering frame_loop grasp)
  hx_add_test(${unit}_test SOURCES test/${unit}_test.cc DEPS hx_lookup)
  if(TARGET ${unit}_test)
    target_include_directories(${unit}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../hand/test)
    target_compile_definitions(${unit}_test PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
# The service file (hx/lookup/service_config.h).
hx_add_test(lookup_service_config_test SOURCES test/service_config_test.cc DEPS hx_lookup)
if(TARGET lookup_service_config_test)
  target_include_directories(lookup_service_config_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../hand/test)
  target_compile_definitions(lookup_service_config_test PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
endif()

hx_add_benchmark(lookup_bench SOURCES bench/lookup_bench.cc DEPS hx_lookup)
if(TARGET lookup_bench)
  target_compile_definitions(lookup_bench PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  target_include_directories(lookup_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../hand/test)
endif()

# The service nodes (DDS side; the library above stays DDS-free):
#   hx_lookup_service  — inverse-mapping service (tables, frames, commands)
#   hx_analytic_scene  — TEST/DEMO STAND-IN for the scene service (analytic boxes)
add_library(hx_lookup_messages STATIC node/lookup_messages.cc)
target_link_libraries(hx_lookup_messages PUBLIC hx_lookup hx_idl)
target_include_directories(hx_lookup_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
hx_warnings(hx_lookup_messages)
foreach(node lookup_service analytic_scene)
  add_executable(hx_${node} node/${node}.cc)
  target_link_libraries(hx_${node} PRIVATE hx_lookup_messages hx_core)
  hx_warnings(hx_${node})
endforeach()
