// Checks the columnar decoder against Fast CDR: samples serialized by the
// fastddsgen types land in flat columns with the fields' values; a bad
// sample adds no row and names the offset.
#include <gtest/gtest.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstring>

#include "hx/cablePubSubTypes.h"
#include "hx/cdr_columns.h"
#include "hx/diagnosticsPubSubTypes.h"
#include "hx/idl_text.h"

namespace hx {
namespace {

template <class PubSubType>
std::vector<uint8_t> serialize(typename PubSubType::type& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

const CdrColumn& column(CdrTable& t, const std::string& name) {
  for (const CdrColumn& c : t.columns())
    if (c.name == name) return c;
  throw std::runtime_error("no column " + name);
}

template <class T>
T at(const CdrColumn& c, std::size_t row) {
  EXPECT_EQ(c.width, sizeof(T)) << c.name;
  T v;
  std::memcpy(&v, c.fixed.data() + row * sizeof(T), sizeof(T));
  return v;
}

TEST(CdrColumns, CableStateRowsMatchFastCdr) {  // nested header, fixed arrays, octets after doubles
  const IdlTypes types = IdlTypes::parse(all_idl());
  CdrTable table(types, "hx::CableState");
  for (int row = 0; row < 100; ++row) {  // more rows than the first reserve (64)
    hx::CableState s;
    s.header().seq(1000 + row);
    s.header().stamp_ns(-row);
    s.header().source(row % 2 ? "b" : "cable_gateway");
    for (int i = 0; i < 8; ++i) s.tension_n()[i] = row + 0.125 * i;
    s.unit_status()[7] = static_cast<uint8_t>(row);
    s.mode(hx::CABLE_SAFE);
    s.grasp_stop_force_n(row * 0.5);
    const auto bytes = serialize<hx::CableStatePubSubType>(s);
    table.append(bytes.data(), bytes.size());
  }
  ASSERT_EQ(table.rows(), 100u);
  EXPECT_EQ(table.columns()[0].name, "header.seq");
  EXPECT_EQ(column(table, "header.seq").type, CdrColumn::Type::kUInt64);
  EXPECT_EQ(at<uint64_t>(column(table, "header.seq"), 99), 1099u);
  EXPECT_EQ(at<int64_t>(column(table, "header.stamp_ns"), 3), -3);
  EXPECT_EQ(column(table, "header.source").texts[1], "b");
  EXPECT_EQ(at<double>(column(table, "tension_n[3]"), 70), 70.375);
  EXPECT_EQ(at<uint8_t>(column(table, "unit_status[7]"), 42), 42);
  EXPECT_EQ(at<uint8_t>(column(table, "mode"), 0), hx::CABLE_SAFE);
  EXPECT_EQ(at<double>(column(table, "grasp_stop_force_n"), 99), 49.5);
  EXPECT_EQ(column(table, "tension_n[0]").fixed.size(), 100 * sizeof(double));
  EXPECT_STREQ(numpy_code(CdrColumn::Type::kFloat64), "f8");
}

TEST(CdrColumns, SequencesAreValueColumns) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  CdrTable table(types, "hx::ComponentStatus");
  hx::ComponentStatus st;
  st.name("solver");
  hx::NamedValue nv;
  nv.name("query_p99_us");
  nv.value(12.5);
  st.values().push_back(nv);
  st.jitter_p99_us(3.5);
  const auto bytes = serialize<hx::ComponentStatusPubSubType>(st);
  table.append(bytes.data(), bytes.size());
  EXPECT_EQ(column(table, "name").texts[0], "solver");
  const CdrColumn& values = column(table, "values");
  ASSERT_EQ(values.type, CdrColumn::Type::kValue);
  EXPECT_EQ(values.values[0].items[0].find("value")->real, 12.5);
  EXPECT_EQ(at<double>(column(table, "jitter_p99_us"), 0), 3.5);
}

TEST(CdrColumns, ABadSampleAddsNoRow) {
  const IdlTypes types = IdlTypes::parse(all_idl());
  CdrTable table(types, "hx::CableState");
  hx::CableState s;
  auto bytes = serialize<hx::CableStatePubSubType>(s);
  table.append(bytes.data(), bytes.size());
  bytes.resize(60);
  try {
    table.append(bytes.data(), bytes.size());
    FAIL() << "no error";
  } catch (const IdlError& e) {
    EXPECT_NE(std::string(e.what()).find("offset"), std::string::npos) << e.what();
  }
  EXPECT_EQ(table.rows(), 1u);
  EXPECT_EQ(column(table, "header.source").texts.size(), 1u);
  EXPECT_EQ(column(table, "tension_n[7]").fixed.size(), sizeof(double));
  EXPECT_THROW(CdrTable(types, "hx::Nope"), IdlError);
}

}  // namespace
}  // namespace hx
