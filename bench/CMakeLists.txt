# Cross-process benchmarks (the per-library Google Benchmark targets live
# next to each library, under components/*/bench).
if(HX_BUILD_TESTS)
  add_test(NAME dds_latency_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_latency.sh ${PROJECT_BINARY_DIR} 1)
  set_tests_properties(dds_latency_smoke PROPERTIES LABELS bench TIMEOUT 120 RUN_SERIAL TRUE
    ENVIRONMENT "HX_DDS_PROFILES=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml")
endif()

# Hop latencies of the running loops from a recording (bench/loop_latency.sh).
add_executable(hx_loop_latency loop_latency.cc)
target_link_libraries(hx_loop_latency PRIVATE hx_recorder_core hx_core CLI11::CLI11)
hx_warnings(hx_loop_latency)
