# Integration tests: real node processes (build/bin) over the loopback DDS
# profile. Each test uses its own DDS domain, and they run one at a time so
# that timing figures are not disturbed by each other.
function(hx_add_integration_test name)
  hx_add_test(${name} ${ARGN} LABELS integration TIMEOUT 300)
  if(TARGET ${name})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

hx_add_integration_test(dds_exchange_test SOURCES dds_exchange_test.cc DEPS yaml-cpp)
add_dependencies(dds_exchange_test hx_probe)
hx_add_integration_test(cli_test SOURCES cli_test.cc DEPS yaml-cpp)
add_dependencies(cli_test hx hx_probe)
