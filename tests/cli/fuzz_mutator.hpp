#pragma once
// A small deterministic mutation fuzzer for the input parsers (issue 15): from a seed input,
// each case applies 1-4 mutations (bit flips, "interesting" bytes and tokens, deletions,
// duplications, truncation) drawn from SplitMix64 with a fixed seed, so a failure found once is
// found again on every machine. The number of cases is RCNAV_FUZZ_INPUTS (default given by the
// caller); set it higher to fuzz longer on demand.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace fuzz {

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }

  std::string mutate(std::string s) {
    static const std::vector<std::string> tokens = {
        "inf", "-inf", "nan", "-1", "0", "1e308", "1e-9", "9223372036854775807", "4611686018427387904",
        "9007199254740993", "18446744073709551616", "[]", "[[", "]]", "{", "}", "(", ")", ",", "=", "\"", "'",
        "\n", "\r", "\t", "\\", "\\u0000", "True", "False", "<f8", ">f8", "|u1", "<c16", "shape", "descr",
        "size", "leak", "pools", "[[mover]]", "[[wall]]", "[map]", "sides = 1000000000", "\xff\xfe", "\x1b[2J"};
    static const std::string bytes = std::string("\0\x01\x7f\x80\xff\n\r'\"{}[](),=:#.-+e ", 24);
    const std::size_t count = 1 + below(4);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t at = below(s.size() + 1);
      switch (below(7)) {
        case 0:  // flip one bit
          if (!s.empty()) s[at % s.size()] = static_cast<char>(s[at % s.size()] ^ (1 << below(8)));
          break;
        case 1:  // an interesting byte in place
          if (!s.empty()) s[at % s.size()] = bytes[below(bytes.size())];
          break;
        case 2:  // an interesting token inserted
          s.insert(at, tokens[below(tokens.size())]);
          break;
        case 3: {  // a token replacing a run of characters
          const std::size_t n = below(8);
          s.replace(at, std::min(n, s.size() - at), tokens[below(tokens.size())]);
          break;
        }
        case 4: {  // delete a range
          const std::size_t n = 1 + below(16);
          if (at < s.size()) s.erase(at, std::min(n, s.size() - at));
          break;
        }
        case 5: {  // duplicate a range
          const std::size_t n = 1 + below(32);
          if (at < s.size()) s.insert(at, s.substr(at, n));
          break;
        }
        default:  // truncate
          s.resize(at);
          break;
      }
    }
    return s;
  }

 private:
  std::uint64_t state_;
};

// RCNAV_FUZZ_INPUTS if set to a positive number, else `fallback`.
inline int input_count(int fallback, const char* variable = "RCNAV_FUZZ_INPUTS") {
  const char* env = std::getenv(variable);
  if (env == nullptr || *env == '\0') return fallback;
  const long n = std::strtol(env, nullptr, 10);
  return n > 0 ? static_cast<int>(n) : fallback;
}

// A message fit for one line of stderr: no line breaks, no other control characters.
inline bool one_printable_line(std::string_view message) {
  for (unsigned char c : message)
    if (c < 0x20 || c == 0x7f) return false;
  return true;
}

}  // namespace fuzz
