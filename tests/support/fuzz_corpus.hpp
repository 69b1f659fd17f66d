// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Deterministic mutation corpora of the files Nacelle reads (issue 24, "keep it found"): the
// same seed gives the same mutants on every machine (own generator and arithmetic, no
// std::uniform_*_distribution, whose results the standard leaves to the library).

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace nacelle::testing {

/// splitmix64: tiny, fast, the same everywhere.
class FuzzRng {
 public:
  explicit FuzzRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// 0 .. n-1 (n > 0).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  template <class T>
  const T& pick(const std::vector<T>& items) {
    return items[below(items.size())];
  }

 private:
  std::uint64_t state_;
};

inline std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Mutant {
  std::string text;
  std::string how;  ///< the mutations applied, for a failure's message
};

namespace detail {

inline bool tokenChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-' || c == '+';
}

/// [begin, end) of every word or number outside comments: keys and values alike.
inline std::vector<std::pair<std::size_t, std::size_t>> tokens(const std::string& text) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  bool comment = false;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') comment = false;
    if (c == '#') comment = true;
    if (!comment && tokenChar(c)) {
      std::size_t j = i;
      while (j < text.size() && tokenChar(text[j])) ++j;
      out.emplace_back(i, j);
      i = j;
    } else {
      ++i;
    }
  }
  return out;
}

inline std::vector<std::size_t> lineStarts(const std::string& text) {
  std::vector<std::size_t> out{0};
  for (std::size_t i = 0; i + 1 < text.size(); ++i)
    if (text[i] == '\n') out.push_back(i + 1);
  return out;
}

inline std::size_t lineEnd(const std::string& text, std::size_t start) {
  const std::size_t end = text.find('\n', start);
  return end == std::string::npos ? text.size() : end + 1;
}

inline std::string nested(std::size_t depth, bool maps) {
  std::string out;
  for (std::size_t i = 0; i < depth; ++i) out += maps ? "{a: " : "[";
  out += "1";
  for (std::size_t i = 0; i < depth; ++i) out += maps ? "}" : "]";
  return out;
}

}  // namespace detail

/// One mutation of `text`: a scalar replaced by a map, a list, nothing, a huge, tiny,
/// non-finite, negative or textual value, a number scaled by powers of ten, a key deleted or
/// duplicated, the file truncated, random bytes, invalid UTF-8, deep nesting, aliases, a second
/// document, a line re-indented or moved.
inline std::string mutateOnce(const std::string& text, FuzzRng& rng, std::string& how) {
  using namespace detail;
  static const std::vector<std::string> kReplacements = {"{a: 1}",
                                                         "[1, 2]",
                                                         "[]",
                                                         "{}",
                                                         "",
                                                         "~",
                                                         "null",
                                                         "1e308",
                                                         "-1e308",
                                                         "1e400",
                                                         "-1e400",
                                                         "9223372036854775808",
                                                         "9.2e18",
                                                         "7.5e11",
                                                         "5.5e-11",
                                                         "1e-9",
                                                         "5e-324",
                                                         "1e-400",
                                                         ".nan",
                                                         ".inf",
                                                         "-.inf",
                                                         "NaN",
                                                         "-1",
                                                         "0",
                                                         "-0",
                                                         "-0.0",
                                                         "abc",
                                                         "\"\"",
                                                         "'0.5'",
                                                         "0x10",
                                                         "0o17",
                                                         "1_000",
                                                         "true",
                                                         "+1",
                                                         "1.",
                                                         ".5",
                                                         "1e",
                                                         "--1",
                                                         "*x",
                                                         "&a",
                                                         "!!binary aGVsbG8=",
                                                         "\"\\u0000\"",
                                                         "\"\\xff\"",
                                                         "!!str 1",
                                                         "? x",
                                                         "- 1",
                                                         ": 1",
                                                         "{a: 1, a: 2}",
                                                         "[1, [2, [3]]]",
                                                         std::string(3000, 'x'),
                                                         std::string(400, '9'),
                                                         "0." + std::string(400, '0') + "1"};
  static const std::vector<std::string> kBadUtf8 = {"\xB6",         "\xC3\x28",         "\xFF\xFE",
                                                    "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xC0\xAF"};
  std::string out = text;
  const auto token_list = tokens(out);
  const auto starts = lineStarts(out);
  switch (rng.below(14)) {
    case 0:
    case 1: {  // a token replaced
      if (token_list.empty()) break;
      const auto [b, e] = rng.pick(token_list);
      const std::string& by = rng.pick(kReplacements);
      how += "replace '" + out.substr(b, e - b) + "' by '" + by.substr(0, 40) + "'; ";
      out.replace(b, e - b, by);
      break;
    }
    case 2:
    case 3: {  // a number scaled by 10^k or negated: probes every range
      std::vector<std::pair<std::size_t, std::size_t>> numbers;
      for (const auto& t : token_list) {
        const std::string s = out.substr(t.first, t.second - t.first);
        char* end = nullptr;
        std::strtod(s.c_str(), &end);
        if (!s.empty() && end == s.c_str() + s.size()) numbers.push_back(t);
      }
      if (numbers.empty()) break;
      const auto [b, e] = rng.pick(numbers);
      const double v = std::strtod(out.substr(b, e - b).c_str(), nullptr);
      const int k = static_cast<int>(rng.below(25)) - 12;
      const double scaled =
          rng.below(4) == 0 ? -v : (v == 0.0 ? std::pow(10.0, k) : v * std::pow(10.0, k));
      std::ostringstream s;
      s.precision(17);
      s << scaled;
      how += "scale '" + out.substr(b, e - b) + "' to " + s.str() + "; ";
      out.replace(b, e - b, s.str());
      break;
    }
    case 4: {  // a key (its line) deleted
      const std::size_t start = rng.pick(starts);
      how += "delete line at " + std::to_string(start) + "; ";
      out.erase(start, lineEnd(out, start) - start);
      break;
    }
    case 5: {  // a key duplicated
      const std::size_t start = rng.pick(starts);
      const std::string line = out.substr(start, lineEnd(out, start) - start);
      how += "duplicate line at " + std::to_string(start) + "; ";
      out.insert(start, line.empty() || line.back() != '\n' ? line + "\n" : line);
      break;
    }
    case 6: {  // truncated
      const std::size_t at = rng.below(out.size() + 1);
      how += "truncate at " + std::to_string(at) + "; ";
      out.resize(at);
      break;
    }
    case 7: {  // random bytes
      const std::size_t at = rng.below(out.size() + 1);
      std::string bytes;
      for (std::size_t n = 1 + rng.below(16); n > 0; --n)
        bytes += static_cast<char>(rng.below(256));
      how += "random bytes at " + std::to_string(at) + "; ";
      out.insert(at, bytes);
      break;
    }
    case 8: {  // invalid UTF-8, in a value or anywhere
      const std::string& bad = rng.pick(kBadUtf8);
      if (!token_list.empty() && rng.below(2) == 0) {
        const auto [b, e] = rng.pick(token_list);
        how += "invalid UTF-8 in '" + out.substr(b, e - b) + "'; ";
        out.insert(e, bad);
      } else {
        const std::size_t at = rng.below(out.size() + 1);
        how += "invalid UTF-8 at " + std::to_string(at) + "; ";
        out.insert(at, bad);
      }
      break;
    }
    case 9: {  // deep nesting, below and beyond yaml-cpp's depth guard (2000)
      if (token_list.empty()) break;
      const auto [b, e] = rng.pick(token_list);
      static const std::vector<std::size_t> kDepths = {10, 500, 1999, 2500, 20000};
      const std::size_t depth = rng.pick(kDepths);
      const bool maps = rng.below(2) == 0;
      how += "nest " + std::to_string(depth) + (maps ? " maps" : " lists") + " for '" +
             out.substr(b, e - b) + "'; ";
      out.replace(b, e - b, nested(depth, maps));
      break;
    }
    case 10: {  // aliases: one that refers to itself, or to an anchor elsewhere
      if (token_list.size() < 2) break;
      const auto first = rng.pick(token_list);
      const auto second = rng.pick(token_list);
      if (first.first == second.first) break;
      const auto [early, late] =
          first.first < second.first ? std::pair(first, second) : std::pair(second, first);
      how += "aliases; ";
      out.replace(late.first, late.second - late.first, rng.below(2) ? "*x" : "&y [*y]");
      out.insert(early.first, "&x ");
      break;
    }
    case 11: {  // a line re-indented
      const std::size_t start = rng.pick(starts);
      how += "indent line at " + std::to_string(start) + "; ";
      if (rng.below(2) == 0)
        out.insert(start, std::string(1 + rng.below(4), rng.below(4) == 0 ? '\t' : ' '));
      else
        while (start < out.size() && out[start] == ' ') out.erase(start, 1);
      break;
    }
    case 12: {  // a second document, or directives
      how += "documents; ";
      if (rng.below(2) == 0)
        out += "---\nformat: nacelle-robot\n";
      else
        out = "%YAML 1.2\n---\n" + out;
      break;
    }
    default: {  // two lines swapped
      if (starts.size() < 2) break;
      std::size_t a = rng.pick(starts), b = rng.pick(starts);
      if (a == b) break;
      if (a > b) std::swap(a, b);
      const std::string la = out.substr(a, lineEnd(out, a) - a);
      const std::string lb = out.substr(b, lineEnd(out, b) - b);
      if (la.empty() || lb.empty() || la.back() != '\n' || lb.back() != '\n') break;
      how += "swap lines at " + std::to_string(a) + " and " + std::to_string(b) + "; ";
      out.replace(b, lb.size(), la);
      out.replace(a, la.size(), lb);
      break;
    }
  }
  return out;
}

/// `count` mutants of `seed_text`, each of one to three mutations, from `seed`.
inline std::vector<Mutant> mutants(const std::string& seed_text, std::uint64_t seed,
                                   std::size_t count) {
  FuzzRng rng(seed);
  std::vector<Mutant> out;
  for (std::size_t i = 0; i < count; ++i) {
    Mutant m{seed_text, ""};
    for (std::size_t n = 1 + (rng.below(4) == 0 ? 1 + rng.below(2) : 0); n > 0; --n)
      m.text = mutateOnce(m.text, rng, m.how);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace nacelle::testing
