// A decoder of plain CDR (XCDR1, as Fast CDR 1.0 writes it) driven by the hx
// IDL texts, so that tools print samples of any hx type without compiled-in
// knowledge of it (`hx echo`, `hx info`).
//
//   hx::IdlTypes types = hx::IdlTypes::parse(hx::all_idl());
//   hx::Value v = types.decode("hx::CableState", bytes);   // bytes with encapsulation
//   std::cout << hx::to_json(v) << "\n" << hx::to_yaml(v);
//
// Supports what the hx contract uses: modules, @final structs, typedefs,
// consts, enums, primitives, bounded/unbounded strings and sequences, and
// one-dimensional arrays.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hx {

class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A decoded value: a number, a string, a boolean, a list or a struct.
struct Value {
  enum class Kind { kInteger, kUnsigned, kReal, kBoolean, kString, kList, kStruct };
  Kind kind = Kind::kInteger;
  int64_t integer = 0;
  uint64_t unsigned_integer = 0;
  double real = 0.0;
  bool boolean = false;
  std::string text;
  std::vector<Value> items;                          // kList
  std::vector<std::pair<std::string, Value>> fields; // kStruct

  /// The field `name` of a struct (dotted paths allowed: "header.seq").
  const Value* find(const std::string& path) const;
  double as_number() const;
};

class IdlTypes {
 public:
  /// Parses IDL text; throws IdlError "line N: ..." on what it cannot read.
  static IdlTypes parse(const std::string& idl_text);
  bool has(const std::string& type_name) const;
  std::vector<std::string> struct_names() const;
  /// Decodes one serialized sample (4-byte encapsulation header first).
  /// Throws IdlError naming the byte offset when the data is short or bad.
  Value decode(const std::string& type_name, const uint8_t* data, std::size_t size) const;
  Value decode(const std::string& type_name, const std::vector<uint8_t>& bytes) const {
    return decode(type_name, bytes.data(), bytes.size());
  }

  struct TypeRef;
  struct Member;
  struct TypeDef;

 private:
  std::map<std::string, std::shared_ptr<TypeDef>> types_;
  friend class IdlParser;
  friend class CdrCursor;
  friend class CdrTable;
  friend class CdrEncoder;
};

/// One JSON object on one line.
std::string to_json(const Value& value);
/// YAML block text (ends with a newline).
std::string to_yaml(const Value& value);

}  // namespace hx
