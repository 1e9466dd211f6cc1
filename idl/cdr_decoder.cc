#include "hx/cdr_decoder.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "cdr_cursor.h"

namespace hx {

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
      if (peek() == "<") { next(); ref.bound = static_cast<uint32_t>(parse_constant_value()); expect(">"); }
      return ref;
    }
    if (t == "sequence") {
      ref.kind = IdlTypes::TypeRef::Kind::kSequence;
      expect("<");
      ref.element = std::make_shared<IdlTypes::TypeRef>(parse_type());
      if (peek() == ",") { next(); ref.bound = static_cast<uint32_t>(parse_constant_value()); }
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
