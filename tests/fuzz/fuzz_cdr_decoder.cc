// Fuzz target: the IDL-driven CDR decoder behind `hx echo` and `hx info`
// (idl/include/hx/cdr_decoder.h). Input: byte 0 picks the type among
// IdlTypes::struct_names() (modulo their count), the rest is one serialized
// sample (4-byte encapsulation header first), as it comes off the wire or
// out of a recording. decode() may throw hx::IdlError (documented); the
// text renderings must then work on whatever was decoded.
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "hx/cdr_decoder.h"
#include "hx/idl_text.h"

namespace {

const hx::IdlTypes& types() {
  static const hx::IdlTypes parsed = hx::IdlTypes::parse(hx::all_idl());
  return parsed;
}
const std::vector<std::string>& names() {
  static const std::vector<std::string> all = types().struct_names();
  return all;
}

// Every value reachable, numbers read (as_number on every kind).
std::size_t walk(const hx::Value& v) {
  std::size_t n = 1;
  (void)v.as_number();
  for (const hx::Value& item : v.items) n += walk(item);
  for (const auto& field : v.fields) n += walk(field.second);
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  HX_FUZZ_CHECK(!names().empty());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string& type = names()[data[0] % names().size()];
  try {
    const hx::Value value = types().decode(type, data + 1, size - 1);
    HX_FUZZ_CHECK(value.kind == hx::Value::Kind::kStruct);
    walk(value);
    const std::string json = hx::to_json(value);
    HX_FUZZ_CHECK(!json.empty() && json.front() == '{' && json.back() == '}');
    const std::string yaml = hx::to_yaml(value);
    HX_FUZZ_CHECK(yaml.empty() || yaml.back() == '\n');
    (void)value.find("header.seq");
    (void)value.find("header.source");
  } catch (const hx::IdlError&) {
  }
  return 0;
}
