#include "hx/cdr_decoder.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

namespace hx {

// ---------------------------------------------------------------- types

struct IdlTypes::TypeRef {
  enum class Kind { kPrimitive, kString, kSequence, kNamed };
  Kind kind = Kind::kPrimitive;
  std::string primitive;                 // "double", "unsigned long", ...
  std::string name;                      // kNamed: fully scoped "hx::Pose"
  std::shared_ptr<TypeRef> element;      // kSequence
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

// ---------------------------------------------------------------- lexer + parser

class IdlParser {
 public:
  IdlParser(const std::string& text, IdlTypes& out) : out_(out) { tokenize(text); }

  void parse() {
    while (!at_end()) parse_definition();
  }

 private:
  struct Token {
    std::string text;
    int line;
  };

  void tokenize(const std::string& s) {
    int line = 1;
    for (std::size_t i = 0; i < s.size();) {
      const char c = s[i];
      if (c == '\n') { ++line; ++i; continue; }
      if (std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
      if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') { while (i < s.size() && s[i] != '\n') ++i; continue; }
      if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
        i += 2;
        while (i + 1 < s.size() && !(s[i] == '*' && s[i + 1] == '/')) { if (s[i] == '\n') ++line; ++i; }
        i += 2;
        continue;
      }
      if (c == '#') { while (i < s.size() && s[i] != '\n') ++i; continue; }  // preprocessor lines
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '@') {
        std::size_t j = i + 1;
        while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_' || s[j] == '.')) ++j;
        tokens_.push_back({s.substr(i, j - i), line});
        i = j;
        continue;
      }
      if (c == ':' && i + 1 < s.size() && s[i + 1] == ':') { tokens_.push_back({"::", line}); i += 2; continue; }
      if (c == '"') {
        std::size_t j = i + 1;
        while (j < s.size() && s[j] != '"') ++j;
        tokens_.push_back({s.substr(i, j + 1 - i), line});
        i = j + 1;
        continue;
      }
      tokens_.push_back({std::string(1, c), line});
      ++i;
    }
  }

  bool at_end() const { return pos_ >= tokens_.size(); }
  const std::string& peek(std::size_t ahead = 0) const {
    static const std::string end;
    return pos_ + ahead < tokens_.size() ? tokens_[pos_ + ahead].text : end;
  }
  [[noreturn]] void fail(const std::string& what) const {
    const int line = tokens_.empty() ? 0 : tokens_[std::min(pos_, tokens_.size() - 1)].line;
    throw IdlError("IDL line " + std::to_string(line) + ": " + what + " (at '" + peek() + "')");
  }
  std::string next() {
    if (at_end()) fail("unexpected end of IDL");
    return tokens_[pos_++].text;
  }
  void expect(const std::string& t) {
    if (next() != t) { --pos_; fail("expected '" + t + "'"); }
  }
  std::string scoped(const std::string& name) const {
    std::string s;
    for (const auto& m : modules_) s += m + "::";
    return s + name;
  }

  void skip_annotations() {
    while (!at_end() && peek()[0] == '@') {
      next();
      if (peek() == "(") { while (next() != ")") {} }
    }
  }

  void parse_definition() {
    skip_annotations();
    const std::string kw = next();
    if (kw == "module") {
      modules_.push_back(next());
      expect("{");
      while (peek() != "}") parse_definition();
      expect("}");
      expect(";");
      modules_.pop_back();
    } else if (kw == "struct") {
      auto def = std::make_shared<IdlTypes::TypeDef>();
      const std::string name = next();
      if (peek() == ";") { next(); return; }  // forward declaration
      expect("{");
      while (peek() != "}") {
        skip_annotations();
        IdlTypes::TypeRef type = parse_type();
        while (true) {
          IdlTypes::Member m;
          m.type = type;
          m.name = next();
          while (peek() == "[") {
            next();
            m.array_dims.push_back(static_cast<uint32_t>(parse_constant_value()));
            expect("]");
          }
          def->members.push_back(std::move(m));
          if (peek() == ",") { next(); continue; }
          break;
        }
        expect(";");
      }
      expect("}");
      expect(";");
      out_.types_[scoped(name)] = def;
    } else if (kw == "typedef") {
      auto def = std::make_shared<IdlTypes::TypeDef>();
      def->kind = IdlTypes::TypeDef::Kind::kAlias;
      def->aliased = parse_type();
      const std::string name = next();
      expect(";");
      out_.types_[scoped(name)] = def;
    } else if (kw == "enum") {
      auto def = std::make_shared<IdlTypes::TypeDef>();
      def->kind = IdlTypes::TypeDef::Kind::kEnum;
      const std::string name = next();
      expect("{");
      while (peek() != "}") {
        skip_annotations();
        def->enumerators.push_back(next());
        if (peek() == ",") next();
      }
      expect("}");
      expect(";");
      out_.types_[scoped(name)] = def;
    } else if (kw == "const") {
      parse_type();
      const std::string name = next();
      expect("=");
      const long long value = parse_constant_value();
      expect(";");
      constants_[name] = value;
      constants_[scoped(name)] = value;
    } else {
      --pos_;
      fail("unsupported IDL construct");
    }
  }

  long long parse_constant_value() {
    const std::string t = next();
    if (std::isdigit(static_cast<unsigned char>(t[0]))) return std::stoll(t, nullptr, 0);
    if (auto it = constants_.find(t); it != constants_.end()) return it->second;
    --pos_;
    fail("unknown constant");
  }

  IdlTypes::TypeRef parse_type() {
    IdlTypes::TypeRef ref;
    std::string t = next();
    if (t == "unsigned") {
      std::string u = next();
      if (u == "long" && peek() == "long") { next(); u = "long long"; }
      ref.primitive = "unsigned " + u;
      return ref;
    }
    if (t == "long" && peek() == "long") { next(); ref.primitive = "long long"; return ref; }
    if (t == "long" && peek() == "double") { next(); ref.primitive = "long double"; return ref; }
    static const char* primitives[] = {"boolean", "octet", "char", "short", "long", "float", "double",
                                       "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
                                       "uint64", "wchar"};
    for (const char* p : primitives)
      if (t == p) { ref.primitive = t; return ref; }
    if (t == "string") {
      ref.kind = IdlTypes::TypeRef::Kind::kString;
      if (peek() == "<") { next(); parse_constant_value(); expect(">"); }
      return ref;
    }
    if (t == "sequence") {
      ref.kind = IdlTypes::TypeRef::Kind::kSequence;
      expect("<");
      ref.element = std::make_shared<IdlTypes::TypeRef>(parse_type());
      if (peek() == ",") { next(); parse_constant_value(); }
      expect(">");
      return ref;
    }
    // A scoped name: resolve against the enclosing modules, innermost first.
    std::string name = t;
    bool absolute = false;
    if (t == "::") { absolute = true; name = next(); }
    while (peek() == "::") { next(); name += "::" + next(); }
    ref.kind = IdlTypes::TypeRef::Kind::kNamed;
    if (!absolute) {
      for (std::size_t depth = modules_.size() + 1; depth-- > 0;) {
        std::string candidate;
        for (std::size_t i = 0; i < depth; ++i) candidate += modules_[i] + "::";
        candidate += name;
        if (out_.types_.count(candidate)) { ref.name = candidate; return ref; }
      }
    }
    if (!out_.types_.count(name)) { --pos_; fail("unknown type '" + name + "'"); }
    ref.name = name;
    return ref;
  }

  IdlTypes& out_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::vector<std::string> modules_;
  std::map<std::string, long long> constants_;
};

IdlTypes IdlTypes::parse(const std::string& idl_text) {
  IdlTypes types;
  IdlParser(idl_text, types).parse();
  return types;
}

bool IdlTypes::has(const std::string& type_name) const { return types_.count(type_name) > 0; }

std::vector<std::string> IdlTypes::struct_names() const {
  std::vector<std::string> out;
  for (const auto& [name, def] : types_)
    if (def->kind == TypeDef::Kind::kStruct) out.push_back(name);
  return out;
}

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

 private:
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
        const uint32_t length = static_cast<uint32_t>(read_unsigned(4));
        need(length, "string");
        Value v;
        v.kind = Value::Kind::kString;
        std::size_t n = length;
        if (n > 0 && data_[pos_ + n - 1] == '\0') --n;
        v.text.assign(reinterpret_cast<const char*>(data_ + pos_), n);
        pos_ += length;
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

  const IdlTypes& types_;
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool little_ = true;
};

Value IdlTypes::decode(const std::string& type_name, const uint8_t* data, std::size_t size) const {
  if (!has(type_name)) throw IdlError("unknown type '" + type_name + "'");
  CdrCursor cursor(*this, data, size);
  return cursor.read_named(type_name, 0);
}

// ---------------------------------------------------------------- values

const Value* Value::find(const std::string& path) const {
  const Value* v = this;
  std::size_t start = 0;
  while (v && start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const Value* next = nullptr;
    for (const auto& [name, field] : v->fields)
      if (name == key) next = &field;
    v = next;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return v;
}

double Value::as_number() const {
  switch (kind) {
    case Kind::kInteger: return static_cast<double>(integer);
    case Kind::kUnsigned: return static_cast<double>(unsigned_integer);
    case Kind::kReal: return real;
    case Kind::kBoolean: return boolean ? 1.0 : 0.0;
    default: return NAN;
  }
}

namespace {

std::string number_text(double d) {
  if (!std::isfinite(d)) return std::isnan(d) ? "NaN" : (d > 0 ? "Infinity" : "-Infinity");
  std::ostringstream o;
  o << std::setprecision(17) << d;
  return o.str();
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') { out += '\\'; out += c; }
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

void json(const Value& v, std::string& out) {
  switch (v.kind) {
    case Value::Kind::kInteger: out += std::to_string(v.integer); break;
    case Value::Kind::kUnsigned: out += std::to_string(v.unsigned_integer); break;
    case Value::Kind::kReal: {
      const std::string t = number_text(v.real);
      out += std::isfinite(v.real) ? t : json_string(t);  // JSON has no NaN
      break;
    }
    case Value::Kind::kBoolean: out += v.boolean ? "true" : "false"; break;
    case Value::Kind::kString: out += json_string(v.text); break;
    case Value::Kind::kList:
      out += '[';
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        if (i) out += ',';
        json(v.items[i], out);
      }
      out += ']';
      break;
    case Value::Kind::kStruct:
      out += '{';
      for (std::size_t i = 0; i < v.fields.size(); ++i) {
        if (i) out += ',';
        out += json_string(v.fields[i].first) + ':';
        json(v.fields[i].second, out);
      }
      out += '}';
      break;
  }
}

bool is_scalar(const Value& v) { return v.kind != Value::Kind::kList && v.kind != Value::Kind::kStruct; }

std::string scalar_yaml(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kReal:
      if (std::isnan(v.real)) return ".nan";
      if (std::isinf(v.real)) return v.real > 0 ? ".inf" : "-.inf";
      return number_text(v.real);
    case Value::Kind::kString: return json_string(v.text);
    default: {
      std::string out;
      json(v, out);
      return out;
    }
  }
}

void yaml(const Value& v, int indent, std::string& out) {
  const std::string pad(indent, ' ');
  if (v.kind == Value::Kind::kStruct) {
    for (const auto& [name, field] : v.fields) {
      if (is_scalar(field)) {
        out += pad + name + ": " + scalar_yaml(field) + "\n";
      } else if (field.kind == Value::Kind::kList && (field.items.empty() || is_scalar(field.items[0]))) {
        out += pad + name + ": [";
        for (std::size_t i = 0; i < field.items.size(); ++i) out += (i ? ", " : "") + scalar_yaml(field.items[i]);
        out += "]\n";
      } else {
        out += pad + name + ":\n";
        yaml(field, indent + 2, out);
      }
    }
  } else if (v.kind == Value::Kind::kList) {
    for (const Value& item : v.items) {
      if (is_scalar(item)) {
        out += pad + "- " + scalar_yaml(item) + "\n";
      } else {
        std::string inner;
        yaml(item, indent + 2, inner);
        // "- " replaces the first two spaces of the item's first line.
        if (inner.size() >= static_cast<std::size_t>(indent + 2)) inner.replace(indent, 2, "- ");
        out += inner;
      }
    }
  } else {
    out += pad + scalar_yaml(v) + "\n";
  }
}

}  // namespace

std::string to_json(const Value& value) {
  std::string out;
  json(value, out);
  return out;
}

std::string to_yaml(const Value& value) {
  std::string out;
  yaml(value, 0, out);
  return out;
}

}  // namespace hx
