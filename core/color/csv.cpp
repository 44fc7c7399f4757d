#include "color/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/error.h"
#include "base/limits.h"

namespace morpho {

namespace {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

[[noreturn]] void fail(std::string_view source, int line, const std::string& reason) {
  std::ostringstream message;
  message << source << ":" << line << ": " << reason;
  throw InputError(message.str());
}

// Strict number parsing: the whole field must be a finite decimal number.
double parse_number(std::string_view field, std::string_view source, int line, int column) {
  if (field.empty()) fail(source, line, "empty field in column " + std::to_string(column + 1));
  if (field.front() == '+') field.remove_prefix(1);  // from_chars does not accept a leading '+'
  double value = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error == std::errc::result_out_of_range)
    fail(source, line, "number out of range '" + std::string(field) + "'");
  if (error != std::errc() || end != field.data() + field.size())
    fail(source, line, "not a number: '" + std::string(field) + "' in column " + std::to_string(column + 1));
  if (!std::isfinite(value))
    fail(source, line, "not a finite number: '" + std::string(field) + "' in column " + std::to_string(column + 1));
  return value;
}

// The line and byte of the first byte sequence that is not UTF-8, or line 0 when all of it is.
std::pair<int, size_t> first_invalid_utf8(std::string_view text) {
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || i + length > text.size() || (length == 2 && c < 0xC2)) return {line, i};
    for (size_t k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return {line, i};
    }
    i += length;
  }
  return {0, 0};
}

}  // namespace

int CsvTable::column_index(std::string_view name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  std::string available;
  for (const auto& c : columns) available += (available.empty() ? "" : ", ") + c;
  throw InputError(source + ": no column '" + std::string(name) + "' (columns: " + available + ")");
}

std::vector<double> CsvTable::column(int index) const {
  if (index < 0 || index >= static_cast<int>(columns.size()))
    throw InputError(source + ": column index " + std::to_string(index) + " out of range");
  std::vector<double> values;
  values.reserve(rows.size());
  for (const auto& row : rows) values.push_back(row[index]);
  return values;
}

std::vector<double> CsvTable::column(std::string_view name) const { return column(column_index(name)); }

CsvTable parse_csv(std::string_view text, std::string_view source_name, const CsvOptions& options) {
  CsvTable table;
  table.source = std::string(source_name);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark
  if (text.find('\0') != std::string_view::npos) fail(source_name, 1, "binary data (NUL byte), not a CSV text");
  if (const auto [line, byte] = first_invalid_utf8(text); line > 0) {
    char hex[8];
    std::snprintf(hex, sizeof(hex), "0x%02x", static_cast<unsigned char>(text[byte]));
    fail(source_name, line, std::string("not UTF-8 text (byte ") + hex + "); save the file as UTF-8");
  }

  int line_number = 0;
  size_t position = 0;
  bool have_header = false;
  while (position <= text.size()) {
    const size_t newline = text.find('\n', position);
    const std::string_view raw = text.substr(position, newline == std::string_view::npos ? std::string_view::npos : newline - position);
    position = newline == std::string_view::npos ? text.size() + 1 : newline + 1;
    ++line_number;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;

    const auto fields = split_fields(line);
    if (!have_header) {
      if (static_cast<int>(fields.size()) < options.min_columns)
        fail(source_name, line_number, "header needs at least " + std::to_string(options.min_columns) +
                                           " comma-separated columns, got '" + std::string(line) + "'");
      for (const auto& f : fields) {
        if (f.empty()) fail(source_name, line_number, "empty column name in header");
        table.columns.emplace_back(f);
      }
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns.size())
      fail(source_name, line_number, "expected " + std::to_string(table.columns.size()) + " fields, got " +
                                         std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (size_t j = 0; j < fields.size(); ++j) row[j] = parse_number(fields[j], source_name, line_number, static_cast<int>(j));
    if (options.require_increasing_first_column && !table.rows.empty() && !(row[0] > table.rows.back()[0])) {
      std::ostringstream reason;
      reason << "first column must be strictly increasing (" << row[0] << " after " << table.rows.back()[0] << ")";
      fail(source_name, line_number, reason.str());
    }
    table.rows.push_back(std::move(row));
    table.line_numbers.push_back(line_number);
  }
  if (!have_header) fail(source_name, std::max(line_number, 1), "empty file: no header line");
  if (table.rows.empty()) fail(source_name, line_number, "no data rows after the header");
  return table;
}

CsvTable read_csv_file(const std::string& path, const CsvOptions& options) {
  if (path.empty()) throw InputError("CSV file: the path is empty");
  if (path.find('\0') != std::string::npos) throw InputError("CSV file: the path contains a NUL character");
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) throw InputError(path + ": cannot open file: no such file");
  if (status.type() == std::filesystem::file_type::directory) throw InputError(path + ": cannot open file: it is a directory");
  if (status.type() != std::filesystem::file_type::regular && status.type() != std::filesystem::file_type::unknown &&
      status.type() != std::filesystem::file_type::none) {
    // A device (/dev/zero), FIFO or socket: no size to check, and a FIFO would block.
    throw InputError(path + ": cannot open file: not a regular file");
  }
  if (status.type() == std::filesystem::file_type::regular) {
    const auto size = std::filesystem::file_size(path, error);
    if (!error && int64_t(size) > limits::kMaxCsvBytes) {
      throw InputError(path + ": " + std::to_string(size >> 20) + " MiB, larger than " +
                       std::to_string(limits::kMaxCsvBytes >> 20) + " MiB; not a spectral CSV file");
    }
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open file (" + (error ? error.message() : std::string("permission denied?")) + ")");
  // Read at most the limit (a FIFO or /dev/zero has no size to check first).
  std::string contents;
  char buffer[1 << 16];
  while (file.read(buffer, sizeof(buffer)) || file.gcount() > 0) {
    contents.append(buffer, size_t(file.gcount()));
    if (int64_t(contents.size()) > limits::kMaxCsvBytes) {
      throw InputError(path + ": larger than " + std::to_string(limits::kMaxCsvBytes >> 20) + " MiB; not a spectral CSV file");
    }
  }
  if (file.bad()) throw InputError(path + ": read error");
  return parse_csv(contents, path, options);
}

}  // namespace morpho
