// Error types shared by every layer of brvean.
//
// Three tiers (house style, after Ceres): bad user input is an InputError
// (thrown at the IO/config boundary, caught in main -> exit 2); a numerical
// failure is a RunError (-> exit 1); a broken invariant inside the code is
// reported by BRVEAN_CHECK, which stays on in release builds.
#pragma once

#include <stdexcept>
#include <string>

namespace brvean {

// Messages quote user input (a YAML scalar, a CSV cell, a parser's view of
// the text), which may hold newlines or other control bytes; they are shown
// escaped (\n, \xNN) so that every message stays one printable line. (Found
// by the config fuzzer: yaml-cpp's "unknown escape character" quotes the
// offending byte, a newline among them.)
// A message is also cut at kMaxMessage bytes (a backstop: the readers quote
// at most ~80 bytes of a cell, but a 10 MB name must never make a 10 MB line).
constexpr size_t kMaxMessage = 1000;
inline std::string OneLineMessage(const std::string& message) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(message.size() < kMaxMessage ? message.size() : kMaxMessage);
  for (const char ch : message) {
    if (out.size() >= kMaxMessage) {
      size_t n = kMaxMessage;
      while (n > 0 && (static_cast<unsigned char>(out[n]) & 0xC0) == 0x80) --n;  // not inside a UTF-8 character
      out.resize(n);
      out += "\xE2\x80\xA6 (message cut at 1000 bytes)";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += ' ';
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

// The user gave something we cannot use. The message is one line that names
// the file, the key or line, and what is wrong.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(OneLineMessage(message)) {}
};

// A run that started on valid input but failed (no convergence, NaN, ...).
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& message) : std::runtime_error(OneLineMessage(message)) {}
};

// Internal invariant violated: a bug in brvean, not in the input.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

}  // namespace brvean

#define BRVEAN_CHECK(condition, message)                                                  \
  do {                                                                                    \
    if (!(condition))                                                                     \
      throw ::brvean::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                    ": check failed: " #condition ": " + (message));      \
  } while (0)
