# hx_view_core: the live view's content as Foxglove's schemas (display
# decimation, strings, hand), no DDS participant. hx_view wires it to topics.
hx_add_library(hx_view_core
  SOURCES src/view.cc
  DEPS hx_scene hx_tension hx_idl hx_core)

hx_add_test(view_test SOURCES test/view_test.cc DEPS hx_view_core hx_idl_text)
if(TARGET view_test)
  target_compile_definitions(view_test PRIVATE HX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_executable(hx_view node/view_main.cc)
target_link_libraries(hx_view PRIVATE hx_view_core hx_core)
hx_warnings(hx_view)
