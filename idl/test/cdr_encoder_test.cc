// Checks the IDL-driven encoder against Fast CDR: what it writes, the
// fastddsgen types read back with the same values; every bad field throws
// naming its path and nothing is returned.
#include <gtest/gtest.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cmath>

#include "hx/cablePubSubTypes.h"
#include "hx/cdr_encoder.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/idl_text.h"

namespace hx {
namespace {

template <class PubSubType>
typename PubSubType::type deserialize(const std::vector<uint8_t>& bytes) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  typename PubSubType::type out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

Value real(double d) { Value v; v.kind = Value::Kind::kReal; v.real = d; return v; }
Value integer(int64_t i) { Value v; v.kind = Value::Kind::kInteger; v.integer = i; return v; }
Value text(const std::string& s) { Value v; v.kind = Value::Kind::kString; v.text = s; return v; }
Value boolean(bool b) { Value v; v.kind = Value::Kind::kBoolean; v.boolean = b; return v; }
Value structure(std::vector<std::pair<std::string, Value>> fields) {
  Value v;
  v.kind = Value::Kind::kStruct;
  v.fields = std::move(fields);
  return v;
}
Value list(std::vector<Value> items) { Value v; v.kind = Value::Kind::kList; v.items = std::move(items); return v; }

std::string error_of(const CdrEncoder& e, const std::string& type, const Value& v) {
  try {
    e.encode(type, v);
  } catch (const IdlError& error) {
    return error.what();
  }
  return "";
}

TEST(CdrEncoder, WrenchRequestReadsBackInFastCdr) {  // nested structs, a boolean between doubles, missing = zero
  const IdlTypes types = IdlTypes::parse(all_idl());
  const CdrEncoder encoder(types);
  const Value v = structure({{"header", structure({{"seq", integer(7)}, {"source", text("python")}})},
                             {"effector_seq", integer(41)},
                             {"force_n", structure({{"x", real(1.5)}, {"z", integer(-2)}})},
                             {"grasp_enabled", boolean(true)},
                             {"grasp_stop", structure({{"active", boolean(true)}, {"radius_m", real(0.03)}})}});
  const auto r = deserialize<hx::WrenchRequestPubSubType>(encoder.encode("hx::WrenchRequest", v));
  EXPECT_EQ(r.header().seq(), 7u);
  EXPECT_EQ(r.header().source().to_string(), "python");
  EXPECT_EQ(r.effector_seq(), 41u);
  EXPECT_EQ(r.force_n().x(), 1.5);
  EXPECT_EQ(r.force_n().y(), 0.0);
  EXPECT_EQ(r.force_n().z(), -2.0);
  EXPECT_TRUE(r.grasp_enabled());
  EXPECT_TRUE(r.grasp_stop().active());
  EXPECT_EQ(r.grasp_stop().radius_m(), 0.03);
}

TEST(CdrEncoder, ArraysAndSequencesReadBackInFastCdr) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  const CdrEncoder encoder(types);
  std::vector<Value> tensions;
  for (int i = 0; i < 8; ++i) tensions.push_back(real(i + 0.5));
  const auto c = deserialize<hx::CableCommandPubSubType>(
      encoder.encode("hx::CableCommand", structure({{"tension_n", list(tensions)}, {"mode", integer(1)}})));
  EXPECT_EQ(c.tension_n()[7], 7.5);
  EXPECT_EQ(c.mode(), 1);
  const auto s = deserialize<hx::ComponentStatusPubSubType>(encoder.encode(
      "hx::ComponentStatus",
      structure({{"name", text("py")},
                 {"values", list({structure({{"name", text("a")}, {"value", real(2.5)}})})},
                 {"jitter_p99_us", real(3.0)}})));
  EXPECT_EQ(s.name().to_string(), "py");
  ASSERT_EQ(s.values().size(), 1u);
  EXPECT_EQ(s.values()[0].value(), 2.5);
  EXPECT_EQ(s.jitter_p99_us(), 3.0);
}

TEST(CdrEncoder, BadFieldsNameTheirPath) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  const CdrEncoder encoder(types);
  EXPECT_EQ(error_of(encoder, "hx::WrenchRequest", structure({{"force_n", structure({{"y", real(NAN)}})}})),
            "force_n.y: nan is not a finite number");
  EXPECT_NE(error_of(encoder, "hx::WrenchRequest", structure({{"force", real(1)}})).find("has no field 'force'"),
            std::string::npos);
  EXPECT_NE(error_of(encoder, "hx::CableCommand", structure({{"mode", integer(300)}})).find("mode: 300 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(encoder, "hx::CableCommand", structure({{"tension_n", list({real(1)})}}))
                .find("tension_n: 1 values for an array of 8"),
            std::string::npos);
  EXPECT_NE(error_of(encoder, "hx::WrenchRequest", structure({{"header", structure({{"source", text(std::string(65, 'x'))}})}}))
                .find("header.source: 65 characters, at most 64"),
            std::string::npos);
  EXPECT_NE(error_of(encoder, "hx::WrenchRequest", structure({{"effector_seq", real(1.5)}})).find("not an integer"),
            std::string::npos);
  EXPECT_THROW(encoder.encode("hx::Nope", structure({})), IdlError);
}

}  // namespace
}  // namespace hx
