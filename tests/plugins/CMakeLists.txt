# Driver plugins that misbehave on purpose (misbehaviour.h), for the
# containment tests (tests/driver_plugin_test.cc): build/lib/hx/test_drivers.
hx_add_driver_plugin(hx_test_misbehaving_cable TEST SOURCES misbehaving_cable_driver.cc DEPS hx_cable_gateway)
hx_add_driver_plugin(hx_test_wrong_version_cable TEST SOURCES misbehaving_cable_driver.cc DEPS hx_cable_gateway
  DEFINITIONS HX_TEST_WRONG_VERSION)
hx_add_driver_plugin(hx_test_no_entry_cable TEST SOURCES misbehaving_cable_driver.cc DEPS hx_cable_gateway
  DEFINITIONS HX_TEST_NO_ENTRY)
hx_add_driver_plugin(hx_test_misbehaving_dexmo TEST SOURCES misbehaving_dexmo_driver.cc DEPS hx_dexmo_gateway)
set(HX_TEST_DRIVER_PLUGINS hx_test_misbehaving_cable hx_test_wrong_version_cable hx_test_no_entry_cable
    hx_test_misbehaving_dexmo PARENT_SCOPE)

# The out-of-tree example driver (examples/cable_driver, its own CMakeLists.txt
# does find_package(hx)), built in-tree from the same source into
# build/lib/hx/drivers, where the gateway finds it by name.
hx_add_driver_plugin(hx_example_cable_units NOINSTALL SOURCES ${PROJECT_SOURCE_DIR}/examples/cable_driver/example_units.cc
  DEPS hx_cable_gateway)
