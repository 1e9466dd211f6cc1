// The other way of hx/cdr_decoder.h: a Value (nested structs, lists,
// numbers, strings) serialized as a sample of an hx type, driven by the IDL
// texts, for the tools that publish by topic name (the Python module's
// hx.Lab.publish). Plain little-endian CDR (XCDR1, encapsulation 0x0001), as
// Fast CDR 1.0 writes it: what a fastddsgen type's deserialize reads.
//
//   hx::CdrEncoder encoder(types);
//   std::vector<uint8_t> bytes = encoder.encode("hx::WrenchRequest", value);
//
// Every field is checked on the way: a member missing from the value is
// zero (an empty string or sequence), but a field the type does not have, a
// number that is not finite, an integer outside its type's range, a string
// or sequence over its bound, or an array of the wrong length throws
// IdlError naming the field's path ("force_n.x: nan is not a finite
// number"), so nothing half-made is ever written.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hx/cdr_decoder.h"

namespace hx {

class CdrEncoder {
 public:
  /// `types` must outlive the encoder.
  explicit CdrEncoder(const IdlTypes& types) : types_(types) {}
  /// `value` is a kStruct holding `type_name`'s members by name.
  std::vector<uint8_t> encode(const std::string& type_name, const Value& value) const;

 private:
  const IdlTypes& types_;
};

}  // namespace hx
