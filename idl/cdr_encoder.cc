#include "hx/cdr_encoder.h"

#include <cmath>
#include <limits>

#include "cdr_cursor.h"

namespace hx {

namespace {

class CdrWriter {
 public:
  CdrWriter(const std::map<std::string, std::shared_ptr<IdlTypes::TypeDef>>& types) : types_(types) {
    out_ = {0x00, 0x01, 0x00, 0x00};  // plain CDR, little endian
  }

  void named(const std::string& name, const Value* v, const std::string& path, int depth) {
    if (depth > 32) throw IdlError(path + ": type nesting too deep");
    const auto it = types_.find(name);
    if (it == types_.end()) throw IdlError(path + ": unknown type '" + name + "'");
    const IdlTypes::TypeDef& def = *it->second;
    switch (def.kind) {
      case IdlTypes::TypeDef::Kind::kAlias: return ref(def.aliased, v, path, depth + 1);
      case IdlTypes::TypeDef::Kind::kEnum: return enumerator(def, v, path);
      case IdlTypes::TypeDef::Kind::kStruct: return structure(name, def, v, path, depth);
    }
  }

  std::vector<uint8_t> take() { return std::move(out_); }

 private:
  static std::string joined(const std::string& path, const std::string& member) {
    return path.empty() ? member : path + "." + member;
  }

  void structure(const std::string& name, const IdlTypes::TypeDef& def, const Value* v, const std::string& path,
                 int depth) {
    if (v && v->kind != Value::Kind::kStruct)
      throw IdlError((path.empty() ? name : path) + ": a " + name + " is a struct (a dict of its fields)");
    if (v) {
      for (const auto& [field, ignored] : v->fields) {
        bool known = false;
        for (const IdlTypes::Member& m : def.members) known = known || m.name == field;
        if (!known) {
          std::string names;
          for (const IdlTypes::Member& m : def.members) names += (names.empty() ? "" : ", ") + m.name;
          throw IdlError(joined(path, field) + ": " + name + " has no field '" + field + "' (its fields: " + names +
                         ")");
        }
      }
    }
    for (const IdlTypes::Member& m : def.members) {
      const Value* field = nullptr;
      if (v)
        for (const auto& [n, f] : v->fields)
          if (n == m.name) field = &f;
      member(m, field, joined(path, m.name), depth + 1);
    }
  }

  void member(const IdlTypes::Member& m, const Value* v, const std::string& path, int depth) {
    if (m.array_dims.empty()) return ref(m.type, v, path, depth);
    std::size_t count = 1;
    for (uint32_t d : m.array_dims) count *= d;
    if (v && v->kind != Value::Kind::kList) throw IdlError(path + ": an array of " + std::to_string(count) + " values");
    if (v && v->items.size() != count)
      throw IdlError(path + ": " + std::to_string(v->items.size()) + " values for an array of " + std::to_string(count));
    for (std::size_t i = 0; i < count; ++i)
      ref(m.type, v ? &v->items[i] : nullptr, path + "[" + std::to_string(i) + "]", depth);
  }

  void ref(const IdlTypes::TypeRef& t, const Value* v, const std::string& path, int depth) {
    switch (t.kind) {
      case IdlTypes::TypeRef::Kind::kPrimitive: return primitive(t.primitive, v, path);
      case IdlTypes::TypeRef::Kind::kString: {
        if (v && v->kind != Value::Kind::kString) throw IdlError(path + ": a string");
        const std::string text = v ? v->text : std::string();
        if (t.bound && text.size() > t.bound)
          throw IdlError(path + ": " + std::to_string(text.size()) + " characters, at most " + std::to_string(t.bound));
        if (text.find('\0') != std::string::npos) throw IdlError(path + ": a string with a NUL character");
        put(static_cast<uint64_t>(text.size() + 1), 4);
        out_.insert(out_.end(), text.begin(), text.end());
        out_.push_back(0);
        return;
      }
      case IdlTypes::TypeRef::Kind::kSequence: {
        if (v && v->kind != Value::Kind::kList) throw IdlError(path + ": a sequence (a list)");
        const std::size_t count = v ? v->items.size() : 0;
        if (t.bound && count > t.bound)
          throw IdlError(path + ": " + std::to_string(count) + " items, at most " + std::to_string(t.bound));
        put(count, 4);
        for (std::size_t i = 0; i < count; ++i) ref(*t.element, &v->items[i], path + "[" + std::to_string(i) + "]", depth);
        return;
      }
      case IdlTypes::TypeRef::Kind::kNamed: return named(t.name, v, path, depth);
    }
  }

  void enumerator(const IdlTypes::TypeDef& def, const Value* v, const std::string& path) {
    uint64_t index = 0;
    if (v && v->kind == Value::Kind::kString) {
      index = def.enumerators.size();
      for (std::size_t i = 0; i < def.enumerators.size(); ++i)
        if (def.enumerators[i] == v->text) index = i;
      if (index == def.enumerators.size()) throw IdlError(path + ": '" + v->text + "' is not one of its values");
    } else if (v) {
      index = integer(*v, path, 0, static_cast<double>(def.enumerators.size()) - 1);
    }
    put(index, 4);
  }

  // An integer value in [lo, hi], as the two's complement bits.
  static uint64_t integer(const Value& v, const std::string& path, double lo, double hi) {
    auto out_of_range = [&](const std::string& text) {
      return IdlError(path + ": " + text + " is out of range [" + number(lo) + ", " + number(hi) + "]");
    };
    switch (v.kind) {
      case Value::Kind::kBoolean: return v.boolean ? 1 : 0;
      case Value::Kind::kInteger:
        if (static_cast<double>(v.integer) < lo || static_cast<double>(v.integer) > hi)
          throw out_of_range(std::to_string(v.integer));
        return static_cast<uint64_t>(v.integer);
      case Value::Kind::kUnsigned:
        if (static_cast<double>(v.unsigned_integer) > hi) throw out_of_range(std::to_string(v.unsigned_integer));
        return v.unsigned_integer;
      case Value::Kind::kReal:
        if (!std::isfinite(v.real)) throw IdlError(path + ": " + number(v.real) + " is not a finite number");
        if (v.real != std::floor(v.real)) throw IdlError(path + ": " + number(v.real) + " is not an integer");
        if (v.real < lo || v.real > hi) throw out_of_range(number(v.real));
        return v.real < 0 ? static_cast<uint64_t>(static_cast<int64_t>(v.real)) : static_cast<uint64_t>(v.real);
      default: throw IdlError(path + ": a number");
    }
  }

  static std::string number(double d) {
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", d);
    return text;
  }

  void primitive(const std::string& p, const Value* v, const std::string& path) {
    if (p == "float" || p == "double") {
      double d = 0.0;
      if (v) {
        if (v->kind == Value::Kind::kString || v->kind == Value::Kind::kList || v->kind == Value::Kind::kStruct)
          throw IdlError(path + ": a number");
        d = v->as_number();
      }
      if (!std::isfinite(d)) throw IdlError(path + ": " + number(d) + " is not a finite number");
      if (p == "float") {
        const float f = static_cast<float>(d);
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        return put(bits, 4);
      }
      uint64_t bits;
      std::memcpy(&bits, &d, 8);
      return put(bits, 8);
    }
    struct Range {
      const char* name;
      std::size_t width;
      double lo, hi;
    };
    static const Range kRanges[] = {
        {"boolean", 1, 0, 1}, {"octet", 1, 0, 255}, {"uint8", 1, 0, 255}, {"char", 1, -128, 127},
        {"int8", 1, -128, 127}, {"short", 2, -32768, 32767}, {"int16", 2, -32768, 32767},
        {"unsigned short", 2, 0, 65535}, {"uint16", 2, 0, 65535}, {"long", 4, -2147483648.0, 2147483647.0},
        {"int32", 4, -2147483648.0, 2147483647.0}, {"unsigned long", 4, 0, 4294967295.0},
        {"uint32", 4, 0, 4294967295.0}, {"long long", 8, -9223372036854775808.0, 9223372036854775807.0},
        {"int64", 8, -9223372036854775808.0, 9223372036854775807.0},
        {"unsigned long long", 8, 0, 18446744073709551615.0}, {"uint64", 8, 0, 18446744073709551615.0}};
    for (const Range& r : kRanges) {
      if (p != r.name) continue;
      if (p == "boolean" && v && v->kind != Value::Kind::kBoolean && v->kind != Value::Kind::kInteger &&
          v->kind != Value::Kind::kUnsigned)
        throw IdlError(path + ": a boolean");
      return put(v ? integer(*v, path, r.lo, r.hi) : 0, r.width);
    }
    throw IdlError(path + ": unsupported primitive '" + p + "'");
  }

  void put(uint64_t bits, std::size_t width) {
    const std::size_t offset = out_.size() - 4;  // alignment is relative to after the encapsulation
    out_.resize(out_.size() + (width - offset % width) % width, 0);
    for (std::size_t i = 0; i < width; ++i) out_.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  }

  const std::map<std::string, std::shared_ptr<IdlTypes::TypeDef>>& types_;
  std::vector<uint8_t> out_;
};

}  // namespace

std::vector<uint8_t> CdrEncoder::encode(const std::string& type_name, const Value& value) const {
  if (!types_.has(type_name)) throw IdlError("unknown type '" + type_name + "'");
  CdrWriter writer(types_.types_);
  writer.named(type_name, &value, "", 0);
  return writer.take();
}

}  // namespace hx
