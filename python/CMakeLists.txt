# The Python package hx (docs/python.md): python/hx/*.py and the C++
# extension _hx (pybind11), assembled in build/python/hx so that
# PYTHONPATH=build/python imports the build tree, and installed to
# HX_PYTHON_INSTALL_DIR. Debian's Python (/usr/bin/python3) sees Debian's
# numpy, pandas and pybind11; another python3 first on PATH (pyenv) does not,
# so it is the default.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "hx Python module not built: needs python3-dev and pybind11-dev (deploy/install-deps)")
  return()
endif()
set(HX_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "The Python of the hx module")
# The interpreter series the extension's ABI is for (python3-hx's Depends, cmake/HxInstall.cmake).
math(EXPR hx_python_next_minor "${Python3_VERSION_MINOR} + 1")
set(HX_PYTHON_DEPENDS "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${hx_python_next_minor})"
    CACHE INTERNAL "The Debian interpreter dependency of python3-hx")
# Debian's python3 reads /usr/lib/python3/dist-packages (not the multiarch
# CMAKE_INSTALL_LIBDIR, lib/x86_64-linux-gnu): the package goes there.
set(HX_PYTHON_INSTALL_DIR lib/python3/dist-packages/hx CACHE STRING
    "Where the Python package hx is installed (relative to the prefix)")

set(package_dir ${CMAKE_BINARY_DIR}/python/hx)
pybind11_add_module(_hx MODULE src/module.cc src/values.cc src/recording_binding.cc src/lab_binding.cc
                    src/endpoints.cc src/publish_checks.cc)
# The validation units of the inputs a script may publish (publish_checks.h)
# and their message conversions, which are static libraries of the nodes:
# position-independent here, to go into the extension.
set_target_properties(hx_tension_messages hx_glove_messages hx_cable_messages PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(_hx PRIVATE hx_recorder_core hx_idl_text hx_core hx_tension_messages hx_glove_messages
                      hx_cable_messages)
set_target_properties(_hx PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
hx_warnings(_hx)

file(GLOB hx_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hx/*.py)
set(copied)
foreach(src ${hx_python_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${package_dir}/${name}
                     DEPENDS ${src} VERBATIM)
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(hx_python ALL DEPENDS ${copied} _hx)

# Component "python": a package of its own (python3-hx, beside hx and hx-dev)
# is the packager's choice (cmake/HxInstall.cmake, deploy/package).
install(TARGETS _hx LIBRARY DESTINATION ${HX_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES ${hx_python_sources} DESTINATION ${HX_PYTHON_INSTALL_DIR} COMPONENT python)

# The pytest suites (python/tests), against real processes of this build,
# each on its own DDS domains (160-164, 173-176 under security: conftest.py): label "python", one at
# a time (RUN_SERIAL, like the integration tests). Needs python3-pytest
# (deploy/install-deps --tests); matplotlib for the docs' case.
if(HX_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE hx_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(hx_no_pytest)
    message(STATUS "hx Python tests not registered: ${Python3_EXECUTABLE} has no pytest (deploy/install-deps --tests)")
  else()
    foreach(suite recording live wall docs security bridge_security)
      add_test(NAME python_${suite}_test
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${suite}.py)
      set_tests_properties(python_${suite}_test PROPERTIES LABELS python RUN_SERIAL TRUE TIMEOUT 300
        ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;HX_SOURCE_DIR=${PROJECT_SOURCE_DIR};HX_BINARY_DIR=${PROJECT_BINARY_DIR};FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml;MPLBACKEND=Agg")
    endforeach()
    # Under DDS Security (domains 173-176): hx.Lab with identities of a
    # secure lab, and hx bridge's publish path (a Foxglove client pausing a
    # secure hx replay, tests/bridge_client/replay_control.mjs).
    set_tests_properties(python_security_test python_bridge_security_test PROPERTIES LABELS "python;security")
    set_property(TEST python_bridge_security_test APPEND PROPERTY LABELS bridge)
  endif()
endif()
