# Cross-process benchmarks (the per-library Google Benchmark targets live
# next to each library, under components/*/bench).
if(HX_BUILD_TESTS)
  add_test(NAME dds_latency_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_latency.sh ${PROJECT_BINARY_DIR} 1)
  set_tests_properties(dds_latency_smoke PROPERTIES LABELS bench TIMEOUT 120 RUN_SERIAL TRUE
    ENVIRONMENT "HX_DDS_PROFILES=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml")
endif()
