// The IDL type model and the CDR cursor shared by the tree decoder
// (cdr_decoder.cc) and the columnar one (cdr_columns.cc). Internal to
// hx_idl_text: not installed, not included outside idl/.
#pragma once

#include <cstring>
#include <iomanip>
#include <sstream>

#include "hx/cdr_decoder.h"

namespace hx {

// ---------------------------------------------------------------- types

struct IdlTypes::TypeRef {
  enum class Kind { kPrimitive, kString, kSequence, kNamed };
  Kind kind = Kind::kPrimitive;
  std::string primitive;                 // "double", "unsigned long", ...
  std::string name;                      // kNamed: fully scoped "hx::Pose"
  std::shared_ptr<TypeRef> element;      // kSequence
  uint32_t bound = 0;                    // kString, kSequence: the IDL's bound (0: unbounded)
};

struct IdlTypes::Member {
  std::string name;
  TypeRef type;
  std::vector<uint32_t> array_dims;
};

struct IdlTypes::TypeDef {
  enum class Kind { kStruct, kAlias, kEnum };
  Kind kind = Kind::kStruct;
  std::vector<Member> members;     // kStruct
  TypeRef aliased;                 // kAlias
  std::vector<std::string> enumerators;  // kEnum
};

// ---------------------------------------------------------------- CDR

class CdrCursor {
 public:
  CdrCursor(const IdlTypes& types, const uint8_t* data, std::size_t size) : types_(types), data_(data), size_(size) {
    if (size < 4) throw IdlError("sample of " + std::to_string(size) + " bytes has no encapsulation header");
    if (data[0] != 0x00 || (data[1] != 0x00 && data[1] != 0x01))
      throw IdlError("unsupported encapsulation 0x" + hex(data[0]) + hex(data[1]) + " at offset 0 (plain CDR expected)");
    little_ = data[1] == 0x01;
    pos_ = 4;
  }

  Value read_named(const std::string& name, int depth) {
    if (depth > 32) throw IdlError("type nesting too deep at " + name);
    auto it = types_.types_.find(name);
    if (it == types_.types_.end()) throw IdlError("unknown type '" + name + "'");
    const IdlTypes::TypeDef& def = *it->second;
    switch (def.kind) {
      case IdlTypes::TypeDef::Kind::kAlias:
        return read(def.aliased, depth + 1);
      case IdlTypes::TypeDef::Kind::kEnum: {
        Value v;
        v.kind = Value::Kind::kString;
        const uint32_t index = static_cast<uint32_t>(read_unsigned(4));
        v.text = index < def.enumerators.size() ? def.enumerators[index] : std::to_string(index);
        return v;
      }
      case IdlTypes::TypeDef::Kind::kStruct: {
        Value v;
        v.kind = Value::Kind::kStruct;
        for (const IdlTypes::Member& m : def.members) v.fields.emplace_back(m.name, read_member(m, depth + 1));
        return v;
      }
    }
    return {};
  }

  std::size_t position() const { return pos_; }

  // Public to the columnar decoder (cdr_columns.cc), which reads primitives
  // through the same alignment and bounds checks.
  static std::string hex(uint8_t b) {
    std::ostringstream o;
    o << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(b);
    return o.str();
  }

  Value read_member(const IdlTypes::Member& m, int depth) {
    if (m.array_dims.empty()) return read(m.type, depth);
    std::size_t count = 1;
    for (uint32_t d : m.array_dims) count *= d;
    Value list;
    list.kind = Value::Kind::kList;
    for (std::size_t i = 0; i < count; ++i) list.items.push_back(read(m.type, depth));
    return list;
  }

  Value read(const IdlTypes::TypeRef& t, int depth) {
    switch (t.kind) {
      case IdlTypes::TypeRef::Kind::kPrimitive: return read_primitive(t.primitive);
      case IdlTypes::TypeRef::Kind::kString: {
        Value v;
        v.kind = Value::Kind::kString;
        read_text(v.text);
        return v;
      }
      case IdlTypes::TypeRef::Kind::kSequence: {
        const uint32_t count = static_cast<uint32_t>(read_unsigned(4));
        if (count > size_) throw IdlError("sequence length " + std::to_string(count) + " at offset " +
                                          std::to_string(pos_ - 4) + " exceeds the sample");
        Value list;
        list.kind = Value::Kind::kList;
        for (uint32_t i = 0; i < count; ++i) list.items.push_back(read(*t.element, depth));
        return list;
      }
      case IdlTypes::TypeRef::Kind::kNamed: return read_named(t.name, depth);
    }
    return {};
  }

  /// A CDR string (length, bytes, terminating NUL) into `out`.
  void read_text(std::string& out) {
    const uint32_t length = static_cast<uint32_t>(read_unsigned(4));
    need(length, "string");
    std::size_t n = length;
    if (n > 0 && data_[pos_ + n - 1] == '\0') --n;
    out.assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += length;
  }

  /// A fixed-width primitive's `n` bytes in host order (little endian), for
  /// the columnar decoder: one copy, no per-byte loop when the sample is
  /// little endian too.
  void read_fixed(std::size_t n, uint8_t* out) {
    align(n);
    need(n, "a number");
    if (little_) {
      std::memcpy(out, data_ + pos_, n);
    } else {
      for (std::size_t i = 0; i < n; ++i) out[i] = data_[pos_ + n - 1 - i];
    }
    pos_ += n;
  }

  void align(std::size_t n) {
    const std::size_t offset = pos_ - 4;  // alignment is relative to after the encapsulation
    pos_ += (n - offset % n) % n;
  }
  void need(std::size_t n, const char* what) {
    if (pos_ + n > size_)
      throw IdlError(std::string("sample ends at offset ") + std::to_string(size_) + " while reading " + what +
                     " at offset " + std::to_string(pos_));
  }
  uint64_t read_unsigned(std::size_t n) {
    align(n);
    need(n, "a number");
    uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const uint64_t byte = data_[pos_ + (little_ ? i : n - 1 - i)];
      v |= byte << (8 * i);
    }
    pos_ += n;
    return v;
  }
  Value read_primitive(const std::string& p) {
    Value v;
    auto signed_of = [&](std::size_t n) {
      const uint64_t u = read_unsigned(n);
      const int shift = static_cast<int>(64 - 8 * n);
      v.kind = Value::Kind::kInteger;
      v.integer = static_cast<int64_t>(u << shift) >> shift;
      return v;
    };
    auto unsigned_of = [&](std::size_t n) {
      v.kind = Value::Kind::kUnsigned;
      v.unsigned_integer = read_unsigned(n);
      return v;
    };
    if (p == "boolean") { v.kind = Value::Kind::kBoolean; v.boolean = read_unsigned(1) != 0; return v; }
    if (p == "octet" || p == "uint8") return unsigned_of(1);
    if (p == "char" || p == "int8") return signed_of(1);
    if (p == "short" || p == "int16") return signed_of(2);
    if (p == "unsigned short" || p == "uint16") return unsigned_of(2);
    if (p == "long" || p == "int32") return signed_of(4);
    if (p == "unsigned long" || p == "uint32") return unsigned_of(4);
    if (p == "long long" || p == "int64") return signed_of(8);
    if (p == "unsigned long long" || p == "uint64") return unsigned_of(8);
    if (p == "float") {
      const uint32_t bits = static_cast<uint32_t>(read_unsigned(4));
      float f;
      std::memcpy(&f, &bits, 4);
      v.kind = Value::Kind::kReal;
      v.real = f;
      return v;
    }
    if (p == "double") {
      const uint64_t bits = read_unsigned(8);
      double d;
      std::memcpy(&d, &bits, 8);
      v.kind = Value::Kind::kReal;
      v.real = d;
      return v;
    }
    throw IdlError("unsupported primitive '" + p + "'");
  }

 private:
  const IdlTypes& types_;
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool little_ = true;
};

}  // namespace hx
