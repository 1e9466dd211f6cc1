// hx export FILE --csv DIR: one CSV file per topic of a recording, for
// MATLAB (readtable) and R (read.csv), with the columns of hx.Recording's
// DataFrames (docs/python.md): log_time_ns, then every field flattened
// (header.seq, tension_n[3], fingers[0].target). Decoded by the recorder's
// read_topic_tables (hx/recorder/topic_tables.h), the same code as Python's.
//
// Numbers are written in their shortest exact form (std::to_chars), a
// non-finite one as NaN / Inf / -Inf, booleans as 1 / 0, strings quoted
// ("" inside), a sequence as its JSON text, quoted. The file of topic
// hx/cable/a/state is DIR/hx_cable_a_state.csv.
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli.h"
#include "hx/recorder/mcap_reader.h"
#include "hx/recorder/topic_tables.h"

namespace hx::cli {

namespace {

struct ExportOptions {
  std::string file;
  std::string csv_dir;
  std::vector<std::string> topics;
};

void csv_quoted(const std::string& text, std::string& out) {
  out += '"';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

template <class T>
void csv_number(const uint8_t* bytes, std::string& out) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) {
      out += std::isnan(value) ? "NaN" : (value > 0 ? "Inf" : "-Inf");
      return;
    }
  }
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  out.append(text, result.ptr);
}

void csv_cell(const CdrColumn& c, std::size_t row, std::string& out) {
  const uint8_t* bytes = c.width ? c.fixed.data() + row * c.width : nullptr;
  switch (c.type) {
    case CdrColumn::Type::kInt8: return csv_number<int8_t>(bytes, out);
    case CdrColumn::Type::kUInt8: return csv_number<uint8_t>(bytes, out);
    case CdrColumn::Type::kInt16: return csv_number<int16_t>(bytes, out);
    case CdrColumn::Type::kUInt16: return csv_number<uint16_t>(bytes, out);
    case CdrColumn::Type::kInt32: return csv_number<int32_t>(bytes, out);
    case CdrColumn::Type::kUInt32: return csv_number<uint32_t>(bytes, out);
    case CdrColumn::Type::kInt64: return csv_number<int64_t>(bytes, out);
    case CdrColumn::Type::kUInt64: return csv_number<uint64_t>(bytes, out);
    case CdrColumn::Type::kFloat32: return csv_number<float>(bytes, out);
    case CdrColumn::Type::kFloat64: return csv_number<double>(bytes, out);
    case CdrColumn::Type::kBool: out += bytes[0] ? '1' : '0'; return;
    case CdrColumn::Type::kText: return csv_quoted(c.texts[row], out);
    case CdrColumn::Type::kValue: return csv_quoted(to_json(c.values[row]), out);
  }
}

std::string csv_file_name(const std::string& topic) {
  std::string name;
  for (const char c : topic) name += (c == '/' || c == '*' || c == ' ') ? '_' : c;
  return name + ".csv";
}

bool write_topic_csv(recorder::TopicTable& t, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return false;
  std::vector<CdrColumn>& columns = t.table->columns();
  std::string line = "log_time_ns";
  for (const CdrColumn& c : columns) {
    line += ',';
    csv_quoted(c.name, line);
  }
  out << line << '\n';
  for (std::size_t row = 0; row < t.table->rows(); ++row) {
    line.clear();
    line += std::to_string(t.log_time_ns[row]);
    for (const CdrColumn& c : columns) {
      line += ',';
      csv_cell(c, row, line);
    }
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
  return static_cast<bool>(out);
}

int run_export(const ExportOptions& o) {
  std::unique_ptr<recorder::McapReader> reader;
  try {
    reader = std::make_unique<recorder::McapReader>(recorder::McapReader::openFile(o.file));
  } catch (const std::exception& e) {
    std::cerr << "hx export: " << e.what() << "\n";
    return 2;
  }
  if (!reader->isIndexed())
    std::cerr << "hx export: " << o.file << " has no usable summary (not closed?): read by a scan, every complete "
              << "chunk kept (hx recover " << o.file << " -o FIXED.mcap writes an indexed copy)\n";
  std::vector<recorder::TopicTable> tables;
  try {
    tables = recorder::read_topic_tables(*reader, o.topics);
  } catch (const std::invalid_argument& e) {
    std::cerr << "hx export: " << e.what() << "\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.csv_dir, ec);
  if (ec) {
    std::cerr << "hx export: cannot create " << o.csv_dir << ": " << ec.message() << "\n";
    return 2;
  }
  int problems = 0;
  for (recorder::TopicTable& t : tables) {
    if (!t.table) {
      std::cerr << "hx export: " << t.topic << " (" << t.type << "): not an hx type, skipped" << "\n";
      continue;
    }
    const std::filesystem::path path = std::filesystem::path(o.csv_dir) / csv_file_name(t.topic);
    if (!write_topic_csv(t, path)) {
      std::cerr << "hx export: cannot write " << path.string() << "\n";
      return 2;
    }
    std::cout << path.string() << ": " << t.table->rows() << " rows, " << t.table->columns().size() + 1
              << " columns\n";
    if (t.undecoded) {
      ++problems;
      std::cerr << "hx export: " << t.topic << ": " << t.undecoded << " messages not decoded (" << t.first_error
                << ")\n";
    }
  }
  return problems || !reader->ok() ? 1 : 0;
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a recording's topics as tables: one CSV per topic (MATLAB, R), the columns of hx.Recording");
  cmd->add_option("file", options->file, "MCAP recording")->required();
  cmd->add_option("--csv", options->csv_dir, "Folder for the CSV files (created): hx/cable/a/state -> hx_cable_a_state.csv")
      ->required();
  cmd->add_option("--topics", options->topics, "Only these topics (default: every topic)");
  cmd->callback([options] { exit_code() = run_export(*options); });
}

}  // namespace hx::cli
