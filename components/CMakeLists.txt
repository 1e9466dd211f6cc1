# Pure libraries (no DDS headers) and their thin nodes.
# HX_SKIP_COMPONENTS (a list) leaves components out of a build, e.g. while one is under work.
add_subdirectory(core)
foreach(component tension demo_env hand lookup scene world recorder bridge view)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt AND NOT component IN_LIST HX_SKIP_COMPONENTS)
    add_subdirectory(${component})
  endif()
endforeach()
