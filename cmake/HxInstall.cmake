# Installation (FHS, GNUInstallDirs), the SDK (find_package(hx)) and the
# Debian packages (CPack DEB): docs/install.md. Included last by the top
# CMakeLists.txt, once every target exists.
#
#   <prefix>/bin/                 the nodes and the hx command          (hx)
#   <prefix>/share/hx/config/     configs and example deployments       (hx)
#   <prefix>/share/hx/web/        the live view page (hx bridge)        (hx)
#   <prefix>/share/doc/hx/        docs/*.md, the README                 (hx)
#   <prefix>/share/man/man1/      one page per program, from its --help (hx)
#   /etc/hx/ (<prefix>/etc/hx when the prefix is not /usr)
#                                 the lab files a lab edits             (hx)
#   <prefix>/include/hx/          headers of the SDK libraries and the
#                                 generated IDL types                   (hx-dev)
#   <prefix>/lib/libhx_*.a        the SDK libraries (static, -fPIC)     (hx-dev)
#   <prefix>/lib/cmake/hx/        hxConfig.cmake, the exported targets  (hx-dev)
#   <prefix>/share/hx/idl/hx/     the IDL                               (hx-dev)
#
# No installed file names the source or build tree: the programs find their
# data relative to themselves (hx/core/config_path.h), and the build tree
# mirrors the installed layout with links (build/share/hx/config ->
# config/, ...), so build/bin/* find the same files the same way.
include(CMakePackageConfigHelpers)

# --- The build tree as an installed tree --------------------------------------
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/hx ${CMAKE_BINARY_DIR}/share/doc)
foreach(link "share/hx/config=config" "share/hx/web=web" "share/doc/hx=docs")
  string(REPLACE "=" ";" link "${link}")
  list(GET link 0 in_build)
  list(GET link 1 in_source)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${in_source} ${CMAKE_BINARY_DIR}/${in_build} SYMBOLIC)
endforeach()

# --- Programs (package hx) ------------------------------------------------------
# What a lab runs: every node a deployment file names, and the hx command.
# Tests, benchmarks and fuzzers are not installed.
set(HX_INSTALLED_PROGRAMS
  hx hx_frames hx_probe hx_scene_service hx_lookup_service hx_analytic_scene hx_recorder hx_demo_environment
  hx_view hx_bridge hx_tension_solver hx_cable_gateway_node hx_dexmo_gateway_node hx_world)
set(installed_programs)
foreach(program ${HX_INSTALLED_PROGRAMS})
  if(TARGET ${program})  # HX_SKIP_COMPONENTS may leave some out
    list(APPEND installed_programs ${program})
  endif()
endforeach()
install(TARGETS ${installed_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# `deploy/package` builds exactly this before packing (CMAKE_SKIP_INSTALL_ALL_DEPENDENCY:
# packing does not build the tests).
add_custom_target(hx_installed DEPENDS ${installed_programs})
if(TARGET hx_python)  # the Python package (python/CMakeLists.txt: its install rules, component python)
  add_dependencies(hx_installed hx_python)
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hx/config COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/web/index.html ${PROJECT_SOURCE_DIR}/web/style.css
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hx/web COMPONENT runtime)
if(EXISTS ${PROJECT_SOURCE_DIR}/web/dist)  # built by deploy/install-deps (npm)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/dist DESTINATION ${CMAKE_INSTALL_DATADIR}/hx/web COMPONENT runtime)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime
        FILES_MATCHING PATTERN "*.md")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

# The lab files, in /etc/hx: what a lab edits (its hosts, addresses, nodes).
# Each is config/deploy's file with working_directory made the path from
# /etc/hx to <prefix>/share/hx, so that its relative paths (config/glove/...)
# name the installed configs. Decided at install time, when the prefix is
# known (CPack installs with DESTDIR and the final prefix).
file(GLOB HX_LAB_FILES RELATIVE ${PROJECT_SOURCE_DIR}/config/deploy ${PROJECT_SOURCE_DIR}/config/deploy/*.yaml)
install(CODE "
  set(HX_LAB_SOURCE_DIR ${PROJECT_SOURCE_DIR}/config/deploy)
  set(HX_LAB_FILES ${HX_LAB_FILES})
  set(HX_STAGING_DIR ${CMAKE_BINARY_DIR}/etc-hx)
  set(HX_DATADIR ${CMAKE_INSTALL_DATADIR})
  include(${PROJECT_SOURCE_DIR}/cmake/InstallLabFiles.cmake)
" COMPONENT runtime)
list(TRANSFORM HX_LAB_FILES PREPEND "/etc/hx/" OUTPUT_VARIABLE HX_CONFFILES)
string(REPLACE ";" "\n" HX_CONFFILES "${HX_CONFFILES}")
file(WRITE ${CMAKE_BINARY_DIR}/debian-hx/conffiles "${HX_CONFFILES}\n")

# Man pages, one per program, from its --help (cmake/HelpToMan.cmake): run at
# install time so that the defaults they print name the installed prefix.
foreach(program ${installed_programs})
  install(CODE "
    execute_process(COMMAND \${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=$<TARGET_FILE_NAME:${program}>
                            -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=\${CMAKE_INSTALL_PREFIX}
                            -DOUT=${CMAKE_BINARY_DIR}/man1/$<TARGET_FILE_NAME:${program}>.1
                            -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/HelpToMan.cmake
                    COMMAND_ERROR_IS_FATAL ANY)
    file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1\" TYPE FILE
         FILES ${CMAKE_BINARY_DIR}/man1/$<TARGET_FILE_NAME:${program}>.1)
  " COMPONENT runtime)
endforeach()

# --- The SDK (package hx-dev) -------------------------------------------------
# Imported targets hx::NAME for the libraries a third party links: the IDL
# types (hx::idl), the topic registry and typed endpoints (hx::core), the
# DDS-free libraries and the gateways' pure libraries (a driver built out of
# tree). A library added here has its include/ installed with it, and a
# header added to one of those include/ folders is installed as it is: a
# driver SDK (hx/core/driver_plugin.h, the gateways' reading and command
# types) needs no other change here; a new library is one more name (and its
# dependencies below, if new). Plugins a package ships would go to
# HX_INSTALL_DRIVERDIR (component runtime).
set(HX_INSTALL_DRIVERDIR ${CMAKE_INSTALL_LIBDIR}/hx/drivers)
set(HX_SDK_LIBRARIES)
foreach(library hx_idl hx_core_util hx_core hx_tension hx_hand hx_lookup hx_cable_gateway hx_dexmo_gateway)
  if(TARGET ${library})  # HX_SKIP_COMPONENTS may leave some out
    list(APPEND HX_SDK_LIBRARIES ${library})
  endif()
endforeach()
# What the SDK's targets link, as find_package arguments and the Debian
# package that provides each: hxConfig.cmake finds the first, hx-dev depends
# on the second. Static archives carry no NEEDED entries, so dpkg-shlibdeps
# cannot compute these: this list is their one place.
set(HX_SDK_DEPENDENCIES
  "Eigen3 3.4 NO_MODULE|libeigen3-dev"
  "yaml-cpp|libyaml-cpp-dev"
  "spdlog|libspdlog-dev"
  "CLI11|libcli11-dev"          # hx_core's private link, named in its link interface
  "fastcdr|libfastcdr-dev"
  "fastrtps|libfastrtps-dev"
  "tinyxml2|libtinyxml2-dev"
  "OpenSSL|libssl-dev"
  "Threads|")
set(sdk_include_dirs)
foreach(library ${HX_SDK_LIBRARIES})
  string(REGEX REPLACE "^hx_" "" export_name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON)
  add_library(hx::${export_name} ALIAS ${library})
  get_target_property(source_dir ${library} SOURCE_DIR)
  if(EXISTS ${source_dir}/include)
    list(APPEND sdk_include_dirs ${source_dir}/include)
  endif()
endforeach()
list(REMOVE_DUPLICATES sdk_include_dirs)
install(TARGETS ${HX_SDK_LIBRARIES} EXPORT hxTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
# `cmake --install --strip` and the packages (CPACK_STRIP_FILES) strip the
# programs; CMake leaves static archives alone (stripping their symbols would
# unlink them), so their debug information, which names the build tree, goes
# here (--strip-debug keeps the symbol tables).
foreach(library ${HX_SDK_LIBRARIES})
  install(CODE "
    if(CMAKE_INSTALL_DO_STRIP)
      execute_process(COMMAND ${CMAKE_STRIP} --strip-debug
                      \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_FILE_NAME:${library}>\"
                      COMMAND_ERROR_IS_FATAL ANY)
    endif()" COMPONENT dev)
endforeach()
foreach(dir ${sdk_include_dirs})
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY ${CMAKE_BINARY_DIR}/idl/gen/hx DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/hx DESTINATION ${CMAKE_INSTALL_DATADIR}/hx/idl COMPONENT dev
        FILES_MATCHING PATTERN "*.idl")

install(EXPORT hxTargets NAMESPACE hx:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hx COMPONENT dev)
set(HX_FIND_DEPENDENCIES "")
set(dev_depends "hx (= ${PROJECT_VERSION})")
foreach(dependency ${HX_SDK_DEPENDENCIES})
  string(REPLACE "|" ";" dependency "${dependency}")
  list(GET dependency 0 find_arguments)
  list(GET dependency 1 debian_package)
  string(APPEND HX_FIND_DEPENDENCIES "find_dependency(${find_arguments})\n")
  if(debian_package)
    string(APPEND dev_depends ", ${debian_package}")
  endif()
endforeach()
set(HX_INSTALL_IDL_DIR ${CMAKE_INSTALL_DATADIR}/hx/idl)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hxConfig.cmake.in ${CMAKE_BINARY_DIR}/hxConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hx PATH_VARS HX_INSTALL_IDL_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hxConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hxConfig.cmake ${CMAKE_BINARY_DIR}/hxConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hx COMPONENT dev)

# --- Debian packages: hx and hx-dev (deploy/package) ---------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hx)
set(CPACK_PACKAGE_VENDOR "hx")
set(CPACK_PACKAGE_CONTACT "hx maintainers <hx@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "hx: a distributed control system for haptics labs (Fast DDS)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
if(TARGET hx_python)
  list(APPEND CPACK_COMPONENTS_ALL python)  # python3-hx: import hx (python/, docs/python.md)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Installed with DESTDIR and the final prefix, so that /etc/hx is /etc/hx.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # the programs; debug info stays in the build tree
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # dpkg-shlibdeps: Depends from what the programs link
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME hx)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "hx nodes, the hx command, configs and the live view page\n The gateways, services and tools of an hx lab, one package for every host.")
# Programs run, not linked (no shlibdeps can see them): the discovery servers
# of a lab file (fast-discovery-server) and the meshes and mocap the shipped
# scenes and simulated hand read (/usr/share/assimp/models).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "fastdds-tools, assimp-testmodels")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/debian-hx/conffiles)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME hx-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_DESCRIPTION "hx SDK: headers, static libraries, IDL and find_package(hx)\n Imported targets hx::core, hx::idl, hx::tension, hx::hand, hx::lookup, hx::cable_gateway, hx::dexmo_gateway.")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "${dev_depends}")
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-hx)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_DEBIAN_PYTHON_DESCRIPTION "hx for Python: import hx (live topics, recordings as arrays)\n Subscribe and publish any topic of an hx lab by name, and read recordings as numpy arrays and pandas DataFrames.")
# The extension's libraries come from shlibdeps; what it imports or reads is
# listed: the interpreter its ABI is built for, numpy (arrays), and hx (the
# configuration in share/hx/config the module reads). pandas and matplotlib
# only for DataFrames and the docs' plots.
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
    "hx (= ${PROJECT_VERSION}), ${HX_PYTHON_DEPENDS}, python3-numpy")
set(CPACK_DEBIAN_PYTHON_PACKAGE_RECOMMENDS "python3-pandas, python3-matplotlib")
set(CPACK_COMPONENT_PYTHON_DESCRIPTION "${CPACK_DEBIAN_PYTHON_DESCRIPTION}")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "${CPACK_DEBIAN_RUNTIME_DESCRIPTION}")
set(CPACK_COMPONENT_DEV_DESCRIPTION "${CPACK_DEBIAN_DEV_DESCRIPTION}")
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_BINARY_DIR}/packages)
include(CPack)
