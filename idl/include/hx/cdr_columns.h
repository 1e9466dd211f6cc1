// A columnar CDR decoder: the samples of one hx type, decoded from the IDL
// description (as IdlTypes::decode does) into flat columns, one per leaf
// field, for tables (hx.Recording's numpy arrays and DataFrames, `hx export
// --csv`). Nested structs and fixed arrays are flattened into their leaves
// ("header.seq", "tension_n[3]", "fingers[0].target"); a string is a text
// column; a sequence is a column of decoded Values (its length varies).
//
//   hx::CdrTable table(types, "hx::CableState");
//   for (each sample) table.append(bytes.data(), bytes.size());
//   table.columns()[i].name, .type, .fixed (rows x width bytes, host order)
//
// The type is compiled once into a flat list of reads, so a row costs one
// pass over the bytes and no allocation for fixed-size fields (270,000
// samples of the simulated lab in ~0.3 s: docs/performance.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hx/cdr_decoder.h"

namespace hx {

struct CdrColumn {
  enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64, kFloat32, kFloat64, kBool,
                    kText, kValue };
  std::string name;
  Type type = Type::kFloat64;
  std::size_t width = 0;            ///< bytes per row of `fixed`; 0 for kText and kValue
  std::vector<uint8_t> fixed;       ///< rows x width, host byte order (room for more while decoding)
  std::vector<std::string> texts;   ///< kText
  std::vector<Value> values;        ///< kValue (a sequence's items)
};

/// "f8", "u4", "?", "O": the numpy type code of a column.
const char* numpy_code(CdrColumn::Type type);

class CdrTable {
 public:
  /// Compiles `type_name` of `types` (kept by reference: it must outlive
  /// the table). Throws IdlError for an unknown type.
  CdrTable(const IdlTypes& types, const std::string& type_name);
  /// Decodes one sample (encapsulation header first) into a new row. Throws
  /// IdlError naming the offset when it is short or bad; the table is then
  /// as before the call.
  void append(const uint8_t* data, std::size_t size);
  std::size_t rows() const { return rows_; }
  const std::string& type_name() const { return type_name_; }
  /// The columns, each with rows() rows.
  std::vector<CdrColumn>& columns();
  /// Reserves room for `rows` rows in every fixed column.
  void reserve(std::size_t rows);

  /// One step of the compiled type: a fixed-width primitive, a string, or
  /// a sequence decoded whole into a Value, written into `column`.
  struct Read {
    CdrColumn::Type type;
    std::size_t width;              // bytes on the wire (and alignment) of a fixed type
    std::size_t column;
    const void* sequence = nullptr;  // kValue: its IdlTypes::TypeRef
  };

 private:
  void compile(const std::string& name, const std::string& prefix, int depth);
  void compile_ref(const void* type_ref, const std::string& column_name, int depth);
  void add_read(CdrColumn::Type type, std::size_t width, const std::string& name, const void* type_ref = nullptr);
  void rollback();

  const IdlTypes& types_;
  std::string type_name_;
  std::vector<CdrColumn> columns_;
  std::vector<Read> plan_;
  std::size_t rows_ = 0;
  std::size_t capacity_rows_ = 0;  // rows the fixed columns have room for
};

}  // namespace hx
