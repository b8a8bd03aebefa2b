// Golden outputs: the regression net under every refactor.
//
// A run's output files are reduced to a small digest: every CSV to its
// header, its row count and 17 rows spread evenly over it (first and last
// included); every YAML file to its numeric and text values by key path
// (timings and file paths left out). Each number carries its tolerance:
//   CSV value:  1e-9 x the largest |value| of its column (the column's scale,
//               so a sample near a zero crossing is held to the same absolute
//               accuracy as the peak); a column below 1e-12 throughout
//               (zero but for round-off: a symmetric vehicle's roll) 1e-12;
//   YAML value: 2e-9 x |value| (or x the largest |value| of its list): 1e-9
//               for the number and 1e-9 for the 10- or 12-digit printing;
//   a library call's numbers: 1e-9 x |value|, except the estimates of an
//               iterative fit along poorly determined directions (a
//               roughness profile's knots: 0 +- 3 cm), which the optimiser
//               fixes only to its tolerance and which round-off elsewhere
//               moves by ~1e-8 of their std dev: 1e-6 x their std dev, and
//               their std devs 1e-6 relative (golden_library_test.cpp).
// A digest is stored as text in tests/golden/<case>.digest, one entry a line:
//   key <TAB> value <TAB> tolerance
// CheckGolden compares a fresh digest with the stored one; with the
// environment variable BRVEAN_GOLDEN_REFRESH=1 it writes the fresh one instead
// (tools/scripts/refresh_golden.sh, for a change that is meant to move
// numbers: say which and why in the commit message).
#pragma once

#include <string>
#include <vector>

#include "brvean/linear_algebra.h"

namespace brvean_test {

struct DigestEntry {
  std::string key;
  bool numeric = true;
  double value = 0.0;  // numeric entries (NaN allowed: must match NaN)
  double tolerance = 0.0;
  std::string text;  // text entries: must match exactly
};

class Digest {
 public:
  // The CSV file `path`, its entries keyed "<label>|<column>|row <r>".
  void add_csv(const std::string& path, const std::string& label, int samples = 17);
  // The YAML file `path`, keyed "<label>|<key path>"; keys in `skip` (at any
  // depth) and their subtrees are left out.
  void add_yaml(const std::string& path, const std::string& label, const std::vector<std::string>& skip);
  // A matrix from a library call (rows sampled like a CSV's columns).
  void add_matrix(const std::string& label, const std::vector<std::string>& columns, const brvean::Matrix& m,
                  int samples = 17);
  void add_number(const std::string& key, double value, double relative_tolerance = 1e-9);
  // A number whose scale is not its own size (an estimate's is its std dev).
  void add_number_within(const std::string& key, double value, double absolute_tolerance);
  void add_text(const std::string& key, const std::string& text);

  std::string serialize() const;
  static Digest parse(const std::string& text);
  const std::vector<DigestEntry>& entries() const { return entries_; }

 private:
  std::vector<DigestEntry> entries_;
};

// Differences between a stored digest and a fresh one, one line each (empty:
// they agree). At most `limit` lines, then a count of the rest.
std::vector<std::string> CompareDigests(const Digest& golden, const Digest& fresh, int limit = 30);

// Compares `fresh` with tests/golden/<name>.digest (a test failure listing the
// differences), or writes it there when BRVEAN_GOLDEN_REFRESH=1.
void CheckGolden(const std::string& name, const Digest& fresh);

}  // namespace brvean_test
