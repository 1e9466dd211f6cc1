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
# The multihost tests (network namespaces: root), each on its own: hx_add_test's
# arguments, then TIMEOUT seconds.
function(hx_add_multihost_test name timeout)
  hx_add_test(${name} ${ARGN} LABELS multihost TIMEOUT ${timeout})
  if(TARGET ${name})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

hx_add_integration_test(dds_exchange_test SOURCES dds_exchange_test.cc DEPS yaml-cpp)
add_dependencies(dds_exchange_test hx_probe)
hx_add_integration_test(cli_test SOURCES cli_test.cc DEPS yaml-cpp)
add_dependencies(cli_test hx hx_probe)
if(TARGET hx_lookup AND TARGET hx_dexmo_gateway_node)
  # The glove loop (gateway/dexmo + components/lookup nodes), domains 91-95 and 151.
  hx_add_integration_test(glove_scenario_test SOURCES glove_scenario_test.cc DEPS hx_core hx_lookup)
  add_dependencies(glove_scenario_test hx_dexmo_gateway_node hx_lookup_service hx_analytic_scene)
endif()
if(TARGET hx_scene_service)
  # The frame tree between hx_frames, the scene service and the lookup, domain 116.
  hx_add_integration_test(frames_test SOURCES frames_test.cc DEPS hx_core hx_lookup)
  add_dependencies(frames_test hx_frames hx_scene_service hx_lookup_service)
endif()
if(TARGET hx_scene_service AND TARGET hx_dexmo_gateway_node)
  # One scene service for two gloves (two gateways, two lookups), no cross-talk, domain 121.
  hx_add_integration_test(many_hands_test SOURCES many_hands_test.cc DEPS hx_core)
  add_dependencies(many_hands_test hx_scene_service hx_lookup_service hx_dexmo_gateway_node)
endif()
if(TARGET hx_cable_gateway_node)
  # The glove placed by the moving platform, with and without pose prediction, domain 117.
  hx_add_integration_test(glove_on_platform_test SOURCES glove_on_platform_test.cc DEPS hx_core hx_hand yaml-cpp)
  add_dependencies(glove_on_platform_test hx_frames hx_cable_gateway_node hx_tension_solver hx_analytic_scene
                   hx_lookup_service)
endif()
hx_add_integration_test(recorder_test SOURCES recorder_test.cc DEPS hx_recorder_core yaml-cpp)
if(TARGET recorder_test)
  add_dependencies(recorder_test hx hx_recorder hx_probe)
  # The compatibility case runs tests/mcap_compat/check.mjs (deploy/install-deps installs node and the packages).
  find_program(HX_NODE_EXECUTABLE node)
  set_property(TEST recorder_test APPEND PROPERTY ENVIRONMENT "HX_NODE=${HX_NODE_EXECUTABLE}")
endif()
if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver AND TARGET hx_demo_environment)
  # The 8-string platform loop (gateway/cable + components/tension + components/demo_env nodes), domains 100-105.
  hx_add_integration_test(cable_scenario_test SOURCES cable_scenario_test.cc DEPS hx_core yaml-cpp Eigen3::Eigen)
  add_dependencies(cable_scenario_test hx_cable_gateway_node hx_tension_solver hx_demo_environment)
endif()
if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver AND TARGET hx_demo_environment AND TARGET hx_world)
  # The grasp and lift (config/deploy/grasp_lift.yaml under hx launch), domain 179.
  hx_add_integration_test(world_grasp_test SOURCES world_grasp_test.cc DEPS hx_core Eigen3::Eigen)
  add_dependencies(world_grasp_test hx hx_frames hx_world hx_scene_service hx_demo_environment hx_tension_solver
                   hx_lookup_service hx_cable_gateway_node hx_dexmo_gateway_node)
  # Issue 27's push: the platform hand pushes hx_world's box across the table, and the world killed mid-push, domain 169.
  hx_add_integration_test(world_push_test SOURCES world_push_test.cc DEPS hx_core hx_world_config yaml-cpp Eigen3::Eigen)
  add_dependencies(world_push_test hx_cable_gateway_node hx_tension_solver hx_demo_environment hx_world)
endif()
if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver AND TARGET hx_scene_service AND TARGET hx_world)
  # Issue 27's push with the scene service as the platform's environment (its effector against the box), domain 177.
  hx_add_integration_test(world_scene_push_test SOURCES world_scene_push_test.cc DEPS hx_core hx_scene yaml-cpp
                          Eigen3::Eigen)
  add_dependencies(world_scene_push_test hx_cable_gateway_node hx_tension_solver hx_scene_service hx_world hx_frames)
endif()
if(TARGET hx_world AND TARGET hx_scene_service)
  # The glove's curves against hx_world's moving box, in the scene service, domain 172.
  hx_add_integration_test(world_curves_test SOURCES world_curves_test.cc DEPS hx_core hx_world_config Eigen3::Eigen)
  add_dependencies(world_curves_test hx_world hx_scene_service)
endif()
if(TARGET hx_world)
  # kill -9 of hx_world: the restart resumes from hx/world/last_state, domain 170.
  hx_add_integration_test(world_restart_test SOURCES world_restart_test.cc DEPS hx_core Eigen3::Eigen)
  add_dependencies(world_restart_test hx_world)
endif()
if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver AND TARGET hx_demo_environment AND TARGET hx_lookup)
  # hx replay --inputs-of / --compare / --lockstep into a solver and a lookup service under test, domains 88-89.
  hx_add_integration_test(replay_into_test SOURCES replay_into_test.cc DEPS hx_recorder_core yaml-cpp)
  add_dependencies(replay_into_test hx hx_recorder hx_cable_gateway_node hx_tension_solver hx_demo_environment
                   hx_lookup_service hx_analytic_scene hx_dexmo_gateway_node)
endif()
if(TARGET hx_cable_gateway_node AND TARGET hx_dexmo_gateway_node)
  # Bad commands from a third-party writer into both gateways, domains 106-109 and 120.
  hx_add_integration_test(bad_command_test SOURCES bad_command_test.cc DEPS hx_core)
  add_dependencies(bad_command_test hx_cable_gateway_node hx_dexmo_gateway_node)
endif()
if(TARGET hx_analytic_scene AND TARGET hx_lookup_service AND TARGET hx_dexmo_gateway_node)
  # Devices are instances: two gloves of two names, and a second of one name, domains 125-126.
  hx_add_integration_test(instances_test SOURCES instances_test.cc DEPS hx_core)
  add_dependencies(instances_test hx_analytic_scene hx_lookup_service hx_dexmo_gateway_node)
endif()
if(TARGET hx_scene_service AND TARGET hx_lookup_service AND TARGET hx_dexmo_gateway_node)
  # Two hands, one book: config/deploy/two_hands.yaml under hx launch, recorded, domain 129.
  hx_add_integration_test(two_hands_test SOURCES two_hands_test.cc DEPS hx_core hx_hand hx_mcap)
  add_dependencies(two_hands_test hx hx_frames hx_scene_service hx_lookup_service hx_dexmo_gateway_node hx_recorder)
endif()
if(TARGET hx_scene_service AND TARGET hx_lookup_service AND TARGET hx_cable_gateway_node)
  # hx launch's supervisor: restarts, giving up, stop_on_exit, a killed supervisor, domains 110-114.
  hx_add_integration_test(supervisor_test SOURCES supervisor_test.cc DEPS yaml-cpp)
  add_dependencies(supervisor_test hx hx_scene_service hx_lookup_service hx_tension_solver hx_cable_gateway_node
                   hx_dexmo_gateway_node)
endif()

if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver)
  # Supervision per instance: kill -9 of platform a's solver in a two-platform lab file, domain 123.
  hx_add_integration_test(two_platforms_test SOURCES two_platforms_test.cc DEPS yaml-cpp)
  add_dependencies(two_platforms_test hx hx_tension_solver hx_cable_gateway_node)
endif()

if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver)
  # DDS Security: hx security init/add, a secure platform loop, outsiders refused, the recorder and replay,
  # the simulated lab from a secure deployment file; domains 140-147. ctest -L security.
  hx_add_test(security_test SOURCES security_test.cc DEPS hx_core yaml-cpp LABELS security TIMEOUT 400)
  if(TARGET security_test)
    target_include_directories(security_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(security_test PROPERTIES RUN_SERIAL TRUE)
    add_dependencies(security_test hx hx_cable_gateway_node hx_tension_solver hx_recorder hx_scene_service
                     hx_lookup_service hx_dexmo_gateway_node)
  endif()
endif()

# Another vendor's secure client (Debian's Cyclone DDS 0.10, test-only:
# deploy/install-deps --tests installs cyclonedds-dev and cyclonedds-tools):
# it parses the documents of an hx identity; the handshake with an hx
# participant is recorded. Domain 147, loopback only. ctest -L security.
find_package(CycloneDDS CONFIG QUIET)
if(HX_BUILD_TESTS AND CycloneDDS_FOUND)
  add_executable(hx_cyclone_secure_participant cyclone/cyclone_secure_participant.cc)
  target_link_libraries(hx_cyclone_secure_participant PRIVATE CycloneDDS::ddsc)
  hx_warnings(hx_cyclone_secure_participant)
  hx_add_test(cyclone_security_test SOURCES cyclone_security_test.cc DEPS hx_core LABELS security TIMEOUT 120)
  target_include_directories(cyclone_security_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(cyclone_security_test PRIVATE
    HX_CYCLONE_SECURITY_AUTH="$<TARGET_FILE:CycloneDDS::dds_security_auth>"
    HX_CYCLONE_SECURITY_AC="$<TARGET_FILE:CycloneDDS::dds_security_ac>"
    HX_CYCLONE_SECURITY_CRYPTO="$<TARGET_FILE:CycloneDDS::dds_security_crypto>")
  set_tests_properties(cyclone_security_test PROPERTIES RUN_SERIAL TRUE)
  add_dependencies(cyclone_security_test hx hx_cyclone_secure_participant)
elseif(HX_BUILD_TESTS)
  message(STATUS "cyclone_security_test: not built, Cyclone DDS not found (Debian: cyclonedds-dev cyclonedds-tools; "
                 "deploy/install-deps --tests installs them)")
endif()

# The scenario figures under DDS Security: the same test executables with
# HX_SCENARIO_SECURITY=1 (tests/support/secure_run.h), label security.
function(hx_add_secure_scenario name executable filter)
  if(NOT TARGET ${executable})
    return()
  endif()
  add_dependencies(${executable} hx)
  add_test(NAME ${name} COMMAND ${executable} --gtest_filter=${filter})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS security RUN_SERIAL TRUE
    ENVIRONMENT "HX_SCENARIO_SECURITY=1;HX_SOURCE_DIR=${PROJECT_SOURCE_DIR};HX_BINARY_DIR=${PROJECT_BINARY_DIR};FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml")
endfunction()
# The kill test is not among them: after the kill, the test's own observer
# lost 70-200 consecutive states in 1 of 5 secure runs, so the 15 ms bound
# could not be judged (security_test checks that the secure gateway goes safe).
hx_add_secure_scenario(cable_scenario_secure_test cable_scenario_test
  "CableScenario.Wall*:CableScenario.Grasp*")
hx_add_secure_scenario(glove_scenario_secure_test glove_scenario_test "GloveScenario.Intersection*")

if(TARGET hx_scene_service AND TARGET hx_cable_gateway_node AND TARGET hx_dexmo_gateway_node AND TARGET hx_view
   AND TARGET hx_demo_environment)
  # Roles and ports: every node's --list-ports against its security role (both ways), domain 119.
  hx_add_integration_test(ports_test SOURCES ports_test.cc DEPS hx_core)
  add_dependencies(ports_test hx_cable_gateway_node hx_dexmo_gateway_node hx_tension_solver hx_lookup_service
                   hx_frames hx_scene_service hx_analytic_scene hx_view hx_demo_environment hx_world)
endif()

# hx deploy: systemd units checked by systemd-analyze, lab file errors.
hx_add_integration_test(deploy_test SOURCES deploy_test.cc)
add_dependencies(deploy_test hx)

# A third-party subscriber that knows only the lab's addresses (plain Fast
# DDS, no hx library): the multihost tests' outside client.
add_executable(hx_peer_client support/peer_client.cc)
target_link_libraries(hx_peer_client PRIVATE hx_idl)
hx_warnings(hx_peer_client)

# The lab across three hosts in network namespaces (needs root: ip netns),
# domains 130-131. ctest -L multihost.
if(TARGET hx_scene_service AND TARGET hx_cable_gateway_node AND TARGET hx_dexmo_gateway_node)
  hx_add_multihost_test(multihost_test 420 SOURCES multihost_test.cc DEPS hx_recorder_core hx_idl yaml-cpp)
  if(TARGET multihost_test)
    add_dependencies(multihost_test hx hx_peer_client hx_recorder hx_scene_service hx_lookup_service
                     hx_tension_solver hx_cable_gateway_node hx_dexmo_gateway_node)
  endif()
endif()

# Two people, two platforms, across hosts: config/deploy/two_people.yaml in
# four network namespaces (needs root: ip netns), domain 150. ctest -L multihost.
if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver AND TARGET hx_demo_environment)
  hx_add_multihost_test(two_people_test 300 SOURCES two_people_test.cc DEPS hx_recorder_core hx_idl yaml-cpp)
  if(TARGET two_people_test)
    add_dependencies(two_people_test hx hx_recorder hx_frames hx_demo_environment hx_tension_solver
                     hx_cable_gateway_node)
  endif()
endif()

# Two people lift one bar across three hosts: config/deploy/two_people_lift.yaml
# in three network namespaces (needs root), domain 171. ctest -L multihost.
if(TARGET hx_cable_gateway_node AND TARGET hx_tension_solver AND TARGET hx_demo_environment AND TARGET hx_world)
  hx_add_multihost_test(world_lift_test 300 SOURCES world_lift_test.cc DEPS hx_recorder_core hx_idl yaml-cpp
                        Eigen3::Eigen)
  if(TARGET world_lift_test)
    add_dependencies(world_lift_test hx hx_recorder hx_world hx_demo_environment hx_tension_solver
                     hx_cable_gateway_node)
  endif()
endif()

# The live view page (web/) in Debian's chromium, headless, driven by
# puppeteer-core (tests/browser, npm, pinned), against the simulated lab and
# hx bridge; domain 127. ctest -L browser; deploy/install-deps --tests installs
# chromium and the npm packages. The screenshot: <build>/test-artifacts/live_view.png.
if(TARGET hx_scene_service AND TARGET hx_cable_gateway_node AND TARGET hx_dexmo_gateway_node)
  find_program(HX_NODE_EXECUTABLE node)
  find_program(HX_CHROMIUM_EXECUTABLE chromium)
  hx_add_test(live_view_test SOURCES browser/live_view_test.cc DEPS yaml-cpp LABELS browser TIMEOUT 240)
  if(TARGET live_view_test)
    target_include_directories(live_view_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(live_view_test PROPERTIES RUN_SERIAL TRUE)
    set_property(TEST live_view_test APPEND PROPERTY ENVIRONMENT
                 "HX_NODE=${HX_NODE_EXECUTABLE}" "HX_CHROMIUM=${HX_CHROMIUM_EXECUTABLE}")
    add_dependencies(live_view_test hx hx_frames hx_scene_service hx_tension_solver hx_cable_gateway_node
                     hx_lookup_service hx_dexmo_gateway_node)
    # The bridge (components/bridge) and the view publisher, where this tree has them.
    foreach(target hx_bridge hx_view)
      if(TARGET ${target})
        add_dependencies(live_view_test ${target})
      endif()
    endforeach()
  endif()
endif()

# The live view driving a replay (tests/browser/replay_view.mjs): a short
# recording of the platform demo on domain 165, replayed on 166 into hx bridge
# with --allow-publish hx/replay/control; the page pauses, steps and seeks it.
if(TARGET hx_cable_gateway_node AND TARGET hx_demo_environment AND TARGET hx_bridge AND TARGET hx_view)
  hx_add_test(replay_view_test SOURCES browser/replay_view_test.cc DEPS yaml-cpp LABELS browser TIMEOUT 240)
  if(TARGET replay_view_test)
    target_include_directories(replay_view_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(replay_view_test PROPERTIES RUN_SERIAL TRUE)
    set_property(TEST replay_view_test APPEND PROPERTY ENVIRONMENT
                 "HX_NODE=${HX_NODE_EXECUTABLE}" "HX_CHROMIUM=${HX_CHROMIUM_EXECUTABLE}")
    add_dependencies(replay_view_test hx hx_recorder hx_tension_solver hx_cable_gateway_node hx_demo_environment
                     hx_bridge hx_view)
  endif()
endif()

# hx_world's moving box in the live view and in Foxglove's path
# (tests/browser/world_view.mjs): hx_bridge and hx_view on a table with a box
# that hx_world drops; the page draws it at its poses (pixels of a screenshot),
# hx/view/live carries it at hx_world's poses at 30 Hz; domain 180.
if(TARGET hx_world AND TARGET hx_bridge AND TARGET hx_view)
  find_program(HX_NODE_EXECUTABLE node)
  find_program(HX_CHROMIUM_EXECUTABLE chromium)
  hx_add_test(world_view_test SOURCES browser/world_view_test.cc LABELS browser TIMEOUT 120)
  if(TARGET world_view_test)
    target_include_directories(world_view_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(world_view_test PROPERTIES RUN_SERIAL TRUE)
    set_property(TEST world_view_test APPEND PROPERTY ENVIRONMENT
                 "HX_NODE=${HX_NODE_EXECUTABLE}" "HX_CHROMIUM=${HX_CHROMIUM_EXECUTABLE}")
    add_dependencies(world_view_test hx_world hx_bridge hx_view)
  endif()
endif()

if(TARGET hx_cable_gateway_node AND TARGET hx_dexmo_gateway_node AND TARGET hx_tension_solver
   AND TARGET hx_demo_environment)
  # Device drivers as plugins (hx/core/driver_plugin.h): refused plugins, contained faults, the supervisor's
  # restart, and the example driver (examples/cable_driver) in the platform loop, domains 155-159.
  add_subdirectory(plugins)
  hx_add_integration_test(driver_plugin_test SOURCES driver_plugin_test.cc DEPS yaml-cpp)
  add_dependencies(driver_plugin_test hx hx_cable_gateway_node hx_dexmo_gateway_node hx_tension_solver
                   hx_demo_environment hx_example_cable_units ${HX_TEST_DRIVER_PLUGINS})
endif()

# Fuzz targets (tests/fuzz): in this build each replays its checked-in corpus
# and regressions (ctest -L fuzz); bench/fuzz.sh builds them with libFuzzer.
add_subdirectory(fuzz)

# The Debian packages as a lab installs them: built from this build dir
# (deploy/package), apt-installed in a private overlay of / and chroot with
# the source tree hidden, the extracted tree moved to another prefix, and
# examples/client built against the installed hx-dev, each running the
# simulated lab: domains 152 (installed), 153 (moved); examples/cable_driver
# built against it drives the installed hx_cable_gateway, domain 154
# (tests/package_test.sh). Needs root.
add_test(NAME package_test COMMAND ${PROJECT_SOURCE_DIR}/tests/package_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(package_test PROPERTIES LABELS "integration;package" RUN_SERIAL TRUE TIMEOUT 900)
