// The manifest of `brvean batch` (docs/user_guide.md): a CSV file, one row
// per record. Columns:
//   record       the record's path (relative to the manifest's directory), required
//   id           optional: the row's folder name in the output directory
//                (letters, digits, '.', '_', '-'; unique; default row_0001, ...)
//   speed        shorthand for vehicles[0].speed
//   entry_time   shorthand for vehicles[0].entry_time
//   any other    a config path (as --set), the cell its value; an empty cell
//                leaves the config's value; a column naming the record
//                (*.measured.file) is refused: the record column says it
// Fields are comma-separated, optionally in double quotes ("" for a quote
// inside, so a list value can be written "[1.8e6, 3.5e6]"); blank lines and
// lines starting with '#' are skipped. Any defect is an InputError naming
// the file and line.
#pragma once

#include <istream>
#include <string>
#include <utility>
#include <vector>

namespace brvean {

struct ManifestRow {
  int line = 0;                // in the manifest file
  std::string id;              // folder name
  std::string record;          // as written in the manifest
  std::string record_path;     // resolved against the manifest's directory
  std::vector<std::pair<std::string, std::string>> overrides;  // config path, value text
};

struct Manifest {
  std::string file;
  std::vector<std::string> columns;  // as in the header
  std::vector<ManifestRow> rows;
  std::string where(const ManifestRow& row) const { return file + ":" + std::to_string(row.line); }
};

// Reads and checks the manifest: the header, every row's field count, ids,
// and that every record file can be read (InputFileProblem).
Manifest ReadManifest(const std::string& file);
// The same from text or a stream; `file` names it and its directory
// resolves records. Lines are read by the CSV line reader (bounded length,
// BOM, CRLF; csv_table.h).
Manifest ParseManifest(const std::string& text, const std::string& file);
Manifest ParseManifest(std::istream& in, const std::string& file);

}  // namespace brvean
