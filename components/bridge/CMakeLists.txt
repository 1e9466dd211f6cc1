# hx bridge: the Foxglove WebSocket protocol over the live DDS domain
# (docs/bridge.md). hx_bridge_core is the DDS-free and socket-free part
# (protocol messages, channel table, downsampling, the drop-oldest queue,
# static files); the node hx_bridge wires it to DDS and to websocketpp
# (Debian's libwebsocketpp-dev on standalone asio, libasio-dev).
find_package(nlohmann_json 3 REQUIRED)
find_path(HX_WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)
find_path(HX_ASIO_INCLUDE asio.hpp REQUIRED)

hx_add_library(hx_bridge_core
  SOURCES src/protocol.cc src/rate_limiter.cc src/channel_table.cc src/static_files.cc
  DEPS hx_idl_text hx_recorder_core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

hx_add_test(bridge_core_test SOURCES test/bridge_core_test.cc DEPS hx_bridge_core nlohmann_json::nlohmann_json)

add_executable(hx_bridge node/bridge_main.cc)
target_include_directories(hx_bridge SYSTEM PRIVATE ${HX_WEBSOCKETPP_INCLUDE} ${HX_ASIO_INCLUDE})
target_compile_definitions(hx_bridge PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(hx_bridge PRIVATE hx_bridge_core hx_core hx_idl_text nlohmann_json::nlohmann_json)
hx_warnings(hx_bridge)

# The Foxglove client check (tests/bridge_client, @foxglove/ws-protocol and
# @foxglove/omgidl-serialization from npm, pinned) against a running
# simulated platform: the C++ driver starts the nodes, node runs the client.
if(HX_BUILD_TESTS)
  find_program(NODE node)
  get_filename_component(HX_BRIDGE_CLIENT_DIR ${PROJECT_SOURCE_DIR}/tests/bridge_client ABSOLUTE)
  hx_add_test(bridge_client_test SOURCES test/bridge_client_test.cc DEPS hx_idl_text nlohmann_json::nlohmann_json
              LABELS "compat;bridge" TIMEOUT 180)
  if(TARGET bridge_client_test)
    target_include_directories(bridge_client_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    set_tests_properties(bridge_client_test PROPERTIES RUN_SERIAL TRUE
      ENVIRONMENT "HX_NODE=${NODE};HX_BRIDGE_CLIENT_DIR=${HX_BRIDGE_CLIENT_DIR};HX_SOURCE_DIR=${PROJECT_SOURCE_DIR};HX_BINARY_DIR=${PROJECT_BINARY_DIR};FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml")
    add_dependencies(bridge_client_test hx_bridge hx_cable_gateway_node hx_tension_solver hx_frames hx)
  endif()
endif()
