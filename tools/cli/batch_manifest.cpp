// brvean batch's manifest: see batch_manifest.h.
#include "cli/batch_manifest.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "brvean/errors.h"
#include "io/csv_table.h"

namespace brvean {
namespace {

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

bool ValidId(const std::string& id) {
  if (id.empty() || id.size() > 100 || id[0] == '.' || id == "batch.csv" || id == "batch.yaml") return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

std::string ConfigPath(const std::string& column) {
  if (column == "speed") return "vehicles[0].speed";
  if (column == "entry_time") return "vehicles[0].entry_time";
  return column;
}

}  // namespace

Manifest ParseManifest(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  return ParseManifest(in, file);
}

Manifest ParseManifest(std::istream& in, const std::string& file) {
  Manifest m;
  m.file = file;
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  LineReader lines(in, file);
  std::string raw;
  int line = 0, record_col = -1, id_col = -1;
  std::set<std::string> ids;
  while (lines.next(&raw)) {
    line = lines.line_number();
    const std::string where = lines.where();
    const std::string trimmed = Trim(raw);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> fields = SplitCsvLine(raw, where);
    if (m.columns.empty()) {
      std::set<std::string> seen;
      for (size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty()) throw InputError(where + ": column " + std::to_string(c + 1) + " has no name");
        if (!seen.insert(fields[c]).second) throw InputError(where + ": column '" + Excerpt(fields[c]) + "' appears twice");
        // The record column names the record: a column that set the config's
        // record too would be used while batch.csv reported the other.
        const std::string tail = "measured.file";
        if (fields[c].size() >= tail.size() && fields[c].compare(fields[c].size() - tail.size(), tail.size(), tail) == 0)
          throw InputError(where + ": column '" + Excerpt(fields[c]) +
                           "' would override the record column; give each row's record in 'record'");
        if (fields[c] == "record") record_col = static_cast<int>(c);
        if (fields[c] == "id") id_col = static_cast<int>(c);
      }
      if (record_col < 0) throw InputError(where + ": the header has no 'record' column (the records' paths)");
      m.columns = fields;
      continue;
    }
    if (fields.size() != m.columns.size())
      throw InputError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(m.columns.size()));
    if (m.rows.size() >= 1000000) throw InputError(where + ": more than a million rows");
    ManifestRow row;
    row.line = line;
    row.record = fields[record_col];
    if (row.record.empty()) throw InputError(where + ": record: empty (a record file's path is needed)");
    std::filesystem::path p(row.record);
    if (p.is_relative()) p = dir / p;
    row.record_path = p.lexically_normal().string();
    const std::string problem = InputFileProblem(row.record_path);
    if (!problem.empty()) throw InputError(where + ": record '" + Excerpt(row.record) + "': " + problem);
    for (size_t c = 0; c < fields.size(); ++c) {
      if (static_cast<int>(c) == record_col || static_cast<int>(c) == id_col || fields[c].empty()) continue;
      row.overrides.emplace_back(ConfigPath(m.columns[c]), fields[c]);
    }
    if (id_col >= 0) {
      row.id = fields[id_col];
      if (!ValidId(row.id))
        throw InputError(where + ": id '" + Excerpt(row.id) +
                         "': a folder name of letters, digits, '.', '_', '-' (not starting with '.', at most 100)");
      if (!ids.insert(row.id).second) throw InputError(where + ": id '" + Excerpt(row.id) + "' appears twice");
    }
    m.rows.push_back(std::move(row));
  }
  if (m.columns.empty()) throw InputError(file + ": empty (expected a header with a 'record' column)");
  if (m.rows.empty()) throw InputError(file + ": no records (only a header)");
  if (id_col < 0) {
    const int width = std::max<int>(4, static_cast<int>(std::to_string(m.rows.size()).size()));
    for (size_t r = 0; r < m.rows.size(); ++r) {
      const std::string number = std::to_string(r + 1);
      m.rows[r].id = "row_" + std::string(width - number.size(), '0') + number;
    }
  }
  return m;
}

Manifest ReadManifest(const std::string& file) {
  const std::string problem = InputFileProblem(file);
  if (!problem.empty()) throw InputError("manifest '" + file + "': " + problem);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("manifest '" + file + "': cannot be read");
  return ParseManifest(in, file);
}

}  // namespace brvean
