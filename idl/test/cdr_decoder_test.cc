// Checks the IDL-driven CDR decoder against Fast CDR: samples serialized by
// the fastddsgen types decode to the same field values; every type's
// self-contained IDL parses on its own; bad input names the offset.
#include <gtest/gtest.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <random>

#include "hx/cablePubSubTypes.h"
#include "hx/cdr_decoder.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/idl_text.h"
#include "hx/lookupPubSubTypes.h"

namespace hx {
namespace {

template <class PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

TEST(CdrDecoder, CableStateMatchesFastCdr) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  hx::CableState s;
  s.header().seq(123456789012345ull);
  s.header().stamp_ns(-42);
  s.header().source("cable_gateway");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int i = 0; i < 8; ++i) {
    s.length_m()[i] = u(rng);
    s.tension_n()[i] = u(rng);
    s.unit_status()[i] = static_cast<uint8_t>(i * 30);
  }
  s.mode(hx::CABLE_SAFE);
  s.commands_rejected(9);
  const Value v = types.decode("hx::CableState", serialize<hx::CableStatePubSubType>(s));
  EXPECT_EQ(v.find("header.seq")->unsigned_integer, 123456789012345ull);
  EXPECT_EQ(v.find("header.stamp_ns")->integer, -42);
  EXPECT_EQ(v.find("header.source")->text, "cable_gateway");
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(v.find("length_m")->items[i].real, s.length_m()[i]);
    EXPECT_EQ(v.find("tension_n")->items[i].real, s.tension_n()[i]);
    EXPECT_EQ(v.find("unit_status")->items[i].unsigned_integer, s.unit_status()[i]);
  }
  EXPECT_EQ(v.find("mode")->unsigned_integer, 2u);
  EXPECT_EQ(v.find("commands_rejected")->unsigned_integer, 9u);
}

TEST(CdrDecoder, CableCommandWithGraspStopMatchesFastCdr) {  // a nested struct after octet and boolean fields
  const IdlTypes types = IdlTypes::parse(all_idl());
  hx::CableCommand c;
  c.header().seq(5);
  c.mode(hx::CABLE_HYBRID);
  c.feasible(true);
  c.wrench_scale(0.75);
  c.grasp_stop().active(true);
  c.grasp_stop().radius_m(0.06);
  c.grasp_stop().integral_n_per_m_s(2e5);
  c.grasp_stop().force_limit_n(30.0);
  c.grasp_reference_radius_m(0.0612);
  for (int i = 0; i < 8; ++i) {
    c.tension_n()[i] = 1.0 + i;
    c.grasp_radius_per_length()[i] = -0.1 * i;
    c.grasp_tension_per_n()[i] = 0.01 * i;
  }
  const Value v = types.decode("hx::CableCommand", serialize<hx::CableCommandPubSubType>(c));
  EXPECT_EQ(v.find("header.seq")->unsigned_integer, 5u);
  EXPECT_EQ(v.find("wrench_scale")->real, 0.75);
  EXPECT_TRUE(v.find("grasp_stop.active")->boolean);
  EXPECT_EQ(v.find("grasp_stop.radius_m")->real, 0.06);
  EXPECT_EQ(v.find("grasp_stop.integral_n_per_m_s")->real, 2e5);
  EXPECT_EQ(v.find("grasp_stop.force_limit_n")->real, 30.0);
  EXPECT_EQ(v.find("grasp_reference_radius_m")->real, 0.0612);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(v.find("tension_n")->items[i].real, c.tension_n()[i]);
    EXPECT_EQ(v.find("grasp_radius_per_length")->items[i].real, c.grasp_radius_per_length()[i]);
    EXPECT_EQ(v.find("grasp_tension_per_n")->items[i].real, c.grasp_tension_per_n()[i]);
  }
}

TEST(CdrDecoder, SequencesStringsAndNestedStructsMatchFastCdr) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  hx::LookupTables t;
  t.model_version(77);
  t.curves()[2].points().resize(3);
  t.curves()[2].points()[1].y(0.125);
  t.curves()[2].attribute_names().push_back("beta");
  t.curves()[2].attribute_values() = {0.0, 0.5, 1.0};
  t.curves()[2].power_grasp_radius_m(0.09);
  const Value v = types.decode("hx::LookupTables", serialize<hx::LookupTablesPubSubType>(t));
  const Value& curve = v.find("curves")->items[2];
  EXPECT_EQ(curve.find("points")->items.size(), 3u);
  EXPECT_EQ(curve.find("points")->items[1].find("y")->real, 0.125);
  EXPECT_EQ(curve.find("attribute_names")->items[0].text, "beta");
  EXPECT_EQ(curve.find("attribute_values")->items[2].real, 1.0);
  EXPECT_EQ(curve.find("power_grasp_radius_m")->real, 0.09);
  EXPECT_EQ(v.find("model_version")->unsigned_integer, 77u);

  hx::ComponentStatus st;
  st.name("solver");
  st.last_error("boom");
  hx::NamedValue nv;
  nv.name("query_p99_us");
  nv.value(12.5);
  st.values().push_back(nv);
  st.jitter_p99_us(3.5);
  const Value s = types.decode("hx::ComponentStatus", serialize<hx::ComponentStatusPubSubType>(st));
  EXPECT_EQ(s.find("name")->text, "solver");
  EXPECT_EQ(s.find("last_error")->text, "boom");
  EXPECT_EQ(s.find("values")->items[0].find("value")->real, 12.5);
  EXPECT_EQ(s.find("jitter_p99_us")->real, 3.5);
}

TEST(CdrDecoder, EveryStructHasASelfContainedIdl) {
  const IdlTypes all = IdlTypes::parse(all_idl());
  for (const std::string& name : all.struct_names()) {
    const std::string text = self_contained_idl(name);
    ASSERT_FALSE(text.empty()) << name;
    EXPECT_EQ(text.find("#include"), std::string::npos) << name;
    EXPECT_TRUE(IdlTypes::parse(text).has(name)) << name;
  }
}

TEST(CdrDecoder, TruncatedSampleNamesTheOffset) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  hx::CableState s;
  std::vector<uint8_t> bytes = serialize<hx::CableStatePubSubType>(s);
  bytes.resize(40);
  try {
    types.decode("hx::CableState", bytes);
    FAIL() << "no error";
  } catch (const IdlError& e) {
    EXPECT_NE(std::string(e.what()).find("offset"), std::string::npos) << e.what();
  }
  EXPECT_THROW(types.decode("hx::Nope", bytes), IdlError);
  EXPECT_THROW(IdlTypes::parse("module hx { struct A { Unknown x; }; };"), IdlError);
}

TEST(CdrDecoder, JsonAndYamlRendering) {
  const IdlTypes types = IdlTypes::parse("module m { struct P { double x; long n[2]; string s; }; };");
  const std::vector<uint8_t> bytes = {0, 1, 0, 0,  0, 0, 0, 0, 0, 0, 0xf8, 0x3f,  1, 0, 0, 0, 0xfe, 0xff, 0xff, 0xff,
                                      3, 0, 0, 0, 'h', 'i', 0};
  const Value v = types.decode("m::P", bytes);
  EXPECT_EQ(to_json(v), R"({"x":1.5,"n":[1,-2],"s":"hi"})");
  EXPECT_EQ(to_yaml(v), "x: 1.5\nn: [1, -2]\ns: \"hi\"\n");
}

}  // namespace
}  // namespace hx
