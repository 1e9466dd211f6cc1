# Pure libraries (no DDS headers) and their thin nodes.
add_subdirectory(core)
foreach(component tension hand lookup scene recorder)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
