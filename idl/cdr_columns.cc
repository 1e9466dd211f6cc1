#include "hx/cdr_columns.h"

#include "cdr_cursor.h"

namespace hx {


const char* numpy_code(CdrColumn::Type type) {
  switch (type) {
    case CdrColumn::Type::kInt8: return "i1";
    case CdrColumn::Type::kUInt8: return "u1";
    case CdrColumn::Type::kInt16: return "i2";
    case CdrColumn::Type::kUInt16: return "u2";
    case CdrColumn::Type::kInt32: return "i4";
    case CdrColumn::Type::kUInt32: return "u4";
    case CdrColumn::Type::kInt64: return "i8";
    case CdrColumn::Type::kUInt64: return "u8";
    case CdrColumn::Type::kFloat32: return "f4";
    case CdrColumn::Type::kFloat64: return "f8";
    case CdrColumn::Type::kBool: return "?";
    case CdrColumn::Type::kText:
    case CdrColumn::Type::kValue: return "O";
  }
  return "O";
}

namespace {

struct PrimitiveKind {
  const char* idl;
  CdrColumn::Type type;
  std::size_t width;
};

constexpr PrimitiveKind kPrimitives[] = {
    {"boolean", CdrColumn::Type::kBool, 1},
    {"octet", CdrColumn::Type::kUInt8, 1},          {"uint8", CdrColumn::Type::kUInt8, 1},
    {"char", CdrColumn::Type::kInt8, 1},            {"int8", CdrColumn::Type::kInt8, 1},
    {"short", CdrColumn::Type::kInt16, 2},          {"int16", CdrColumn::Type::kInt16, 2},
    {"unsigned short", CdrColumn::Type::kUInt16, 2}, {"uint16", CdrColumn::Type::kUInt16, 2},
    {"long", CdrColumn::Type::kInt32, 4},           {"int32", CdrColumn::Type::kInt32, 4},
    {"unsigned long", CdrColumn::Type::kUInt32, 4}, {"uint32", CdrColumn::Type::kUInt32, 4},
    {"long long", CdrColumn::Type::kInt64, 8},      {"int64", CdrColumn::Type::kInt64, 8},
    {"unsigned long long", CdrColumn::Type::kUInt64, 8}, {"uint64", CdrColumn::Type::kUInt64, 8},
    {"float", CdrColumn::Type::kFloat32, 4},        {"double", CdrColumn::Type::kFloat64, 8},
};

}  // namespace

CdrTable::CdrTable(const IdlTypes& types, const std::string& type_name) : types_(types), type_name_(type_name) {
  if (!types.has(type_name)) throw IdlError("unknown type '" + type_name + "'");
  compile(type_name, "", 0);
}

void CdrTable::add_read(CdrColumn::Type type, std::size_t width, const std::string& name, const void* type_ref) {
  CdrColumn column;
  column.name = name;
  column.type = type;
  column.width = (type == CdrColumn::Type::kText || type == CdrColumn::Type::kValue) ? 0 : width;
  columns_.push_back(std::move(column));
  plan_.push_back({type, width, columns_.size() - 1, type_ref});
}

// A named type at `prefix` ("" for the root; "header." inside a struct).
void CdrTable::compile(const std::string& name, const std::string& prefix, int depth) {
  if (depth > 32) throw IdlError("type nesting too deep at " + name);
  const auto it = types_.types_.find(name);
  if (it == types_.types_.end()) throw IdlError("unknown type '" + name + "'");
  const IdlTypes::TypeDef& def = *it->second;
  const std::string column = prefix.empty() ? prefix : prefix.substr(0, prefix.size() - 1);
  switch (def.kind) {
    case IdlTypes::TypeDef::Kind::kAlias: compile_ref(&def.aliased, column, depth + 1); return;
    case IdlTypes::TypeDef::Kind::kEnum: add_read(CdrColumn::Type::kUInt32, 4, column); return;
    case IdlTypes::TypeDef::Kind::kStruct:
      for (const IdlTypes::Member& m : def.members) {
        std::size_t count = 1;
        for (uint32_t d : m.array_dims) count *= d;
        if (m.array_dims.empty()) {
          compile_ref(&m.type, prefix + m.name, depth + 1);
        } else {
          for (std::size_t i = 0; i < count; ++i)
            compile_ref(&m.type, prefix + m.name + "[" + std::to_string(i) + "]", depth + 1);
        }
      }
      return;
  }
}

void CdrTable::compile_ref(const void* type_ref, const std::string& column_name, int depth) {
  const auto& t = *static_cast<const IdlTypes::TypeRef*>(type_ref);
  switch (t.kind) {
    case IdlTypes::TypeRef::Kind::kPrimitive:
      for (const PrimitiveKind& p : kPrimitives)
        if (t.primitive == p.idl) return add_read(p.type, p.width, column_name);
      throw IdlError("unsupported primitive '" + t.primitive + "'");
    case IdlTypes::TypeRef::Kind::kString: return add_read(CdrColumn::Type::kText, 0, column_name);
    case IdlTypes::TypeRef::Kind::kSequence: return add_read(CdrColumn::Type::kValue, 0, column_name, &t);
    case IdlTypes::TypeRef::Kind::kNamed: return compile(t.name, column_name + ".", depth);
  }
}

void CdrTable::reserve(std::size_t rows) {
  if (rows <= capacity_rows_) return;
  for (CdrColumn& c : columns_) {
    if (c.width) c.fixed.resize(rows * c.width);
  }
  capacity_rows_ = rows;
}

std::vector<CdrColumn>& CdrTable::columns() {
  if (capacity_rows_ != rows_) {
    for (CdrColumn& c : columns_) {
      if (c.width) c.fixed.resize(rows_ * c.width);
    }
    capacity_rows_ = rows_;
  }
  return columns_;
}

void CdrTable::rollback() {
  for (CdrColumn& c : columns_) {
    if (c.texts.size() > rows_) c.texts.resize(rows_);
    if (c.values.size() > rows_) c.values.resize(rows_);
  }
}

void CdrTable::append(const uint8_t* data, std::size_t size) {
  // Fixed columns are written in place: their room grows by doubling (a
  // resize per field and row was half of the decode's time), and columns()
  // trims it.
  if (rows_ == capacity_rows_) reserve(capacity_rows_ < 64 ? 64 : 2 * capacity_rows_);
  try {
    CdrCursor cursor(types_, data, size);
    for (const Read& read : plan_) {
      CdrColumn& column = columns_[read.column];
      switch (read.type) {
        case CdrColumn::Type::kText:
          column.texts.emplace_back();
          cursor.read_text(column.texts.back());
          break;
        case CdrColumn::Type::kValue: column.values.push_back(cursor.read(*static_cast<const IdlTypes::TypeRef*>(read.sequence), 0)); break;
        default: cursor.read_fixed(read.width, column.fixed.data() + rows_ * read.width);
      }
    }
  } catch (...) {
    rollback();
    throw;
  }
  ++rows_;
}

}  // namespace hx
