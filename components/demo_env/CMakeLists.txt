# hx_demo_env: the paper's section-6 demonstration scene (cubic frame of
# walls with a god-object proxy, graspable cylinder). Pure, no DDS.
hx_add_library(hx_demo_env
  SOURCES src/demo_environment.cc
  DEPS hx_tension hx_core_util hx_box_contact Eigen3::Eigen)  # hx_box_contact: components/scene

hx_add_test(demo_environment_test SOURCES test/demo_environment_test.cc DEPS hx_demo_env)

# The demo environment node (DDS).
add_executable(hx_demo_environment node/demo_environment_main.cc)
target_link_libraries(hx_demo_environment PRIVATE hx_demo_env hx_tension_messages hx_core)
hx_warnings(hx_demo_environment)
