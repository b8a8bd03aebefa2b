// libFuzzer target: the config layer on arbitrary bytes. Whatever the input,
// the loader must either return a validated Config (and, where the document
// has them, calibration / identification setups) or throw InputError with a
// one-line message. Any other exception, a crash, a hang, a leak or undefined
// behaviour is a finding. Files named in the document are not read
// (ConfigDocument::read_files = false), so the run stays off the filesystem;
// the CSV reader has its own target (fuzz_csv.cpp).
//
// The input is the YAML text, optionally followed by a line "#--set" and
// one override per line, which exercises ApplyOverride and ParseConfigPath.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "brvean/errors.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"

namespace {
bool OneLine(const std::string& message) {
  return !message.empty() && message.find('\n') == std::string::npos;
}
void Check(const brvean::InputError& e) {
  if (!OneLine(e.what())) {
    std::cerr << "error message is not one line: [" << e.what() << "]\n";
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string overrides;
  const size_t split = text.find("\n#--set\n");
  if (split != std::string::npos) {
    overrides = text.substr(split + 8);
    text.resize(split);
  }
  brvean::ConfigDocument doc;
  try {
    doc = brvean::ConfigDocumentFromString(text, "fuzz.yaml");
  } catch (const brvean::InputError& e) {
    Check(e);
    return 0;
  }
  doc.read_files = false;
  try {
    size_t begin = 0;
    while (begin < overrides.size()) {
      size_t end = overrides.find('\n', begin);
      if (end == std::string::npos) end = overrides.size();
      brvean::ApplyOverride(&doc, overrides.substr(begin, end - begin));
      begin = end + 1;
    }
    const brvean::Config config = brvean::ParseConfig(doc);
    (void)config;
  } catch (const brvean::InputError& e) {
    Check(e);
    return 0;
  }
  // Sections that need a measured record stop at its `file` key; what comes
  // before it (channels, parameters, methods) is still parsed.
  if (doc.root["calibration"]) {
    try {
      (void)brvean::LoadCalibration(doc);
    } catch (const brvean::InputError& e) {
      Check(e);
    }
  }
  if (doc.root["identification"]) {
    try {
      (void)brvean::LoadIdentification(doc);
    } catch (const brvean::InputError& e) {
      Check(e);
    }
  }
  return 0;
}
