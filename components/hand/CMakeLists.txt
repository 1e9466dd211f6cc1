# hx_hand: DH hand model, forward model F, Dexmo torque characteristic. No DDS.
hx_add_library(hx_hand
  SOURCES src/hand_model.cc src/forward_kinematics.cc src/dexmo_torque.cc
  DEPS hx_core_util Eigen3::Eigen)

hx_add_test(hand_model_test SOURCES test/hand_model_test.cc DEPS hx_hand)
hx_add_test(forward_kinematics_test SOURCES test/forward_kinematics_test.cc DEPS hx_hand)
hx_add_test(dexmo_torque_test SOURCES test/dexmo_torque_test.cc DEPS hx_hand)
foreach(t hand_model_test forward_kinematics_test)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE HX_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
# The curve hit's DDS conversion (header-only, for nodes): needs the generated types.
hx_add_test(curve_hit_messages_test SOURCES test/curve_hit_messages_test.cc DEPS hx_hand hx_core)
