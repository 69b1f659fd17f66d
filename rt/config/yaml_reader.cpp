// SPDX-License-Identifier: GPL-3.0-or-later
#include "config/yaml_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

namespace nacelle::config {
namespace {

int lineOf(const YAML::Mark& mark) {
  return mark.line < 0 ? 0 : mark.line + 1;
}

std::string join(const std::string& path, const std::string& separator, const std::string& key) {
  return path.empty() ? key : path + separator + key;
}

/// Walks the parser's events before the tree is built, for what the tree no longer shows:
/// duplicate keys (yaml-cpp keeps both, lookups find the first), keys that are not words, and
/// aliases (a node may be its own child: `&a [*a]`).
class StructureCheck : public YAML::EventHandler {
 public:
  explicit StructureCheck(const YamlFile& file) : file_(file) {}
  /// Where the last document began.
  int documentLine() const { return document_line_; }
  /// The key (path) the parser was in when it stopped: where to look for a syntax error.
  std::string where() const { return childPath(); }

  void OnDocumentStart(const YAML::Mark& mark) override { document_line_ = lineOf(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, Kind::kNull, ""); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    file_.fail(lineOf(mark), childPath(),
               "aliases (*name) are not accepted: write the value where it is used");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    node(mark, Kind::kScalar, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    push(mark, false);
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    push(mark, true);
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  enum class Kind { kNull, kScalar, kCollection };
  struct Frame {
    bool map = false;
    bool want_key = true;
    std::string path, key;
    std::size_t index = 0;
    std::map<std::string, int> key_lines;
  };

  std::string childPath() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (f.map) return f.want_key ? f.path : join(f.path, file_.separator(), f.key);
    return f.path + "[" + std::to_string(f.index) + "]";
  }

  void push(const YAML::Mark& mark, bool map) {
    const std::string path = childPath();
    // Nacelle's files nest a few levels; thousands would exhaust yaml-cpp's recursion, which
    // says only "bad file".
    if (stack_.size() >= kMaxDepth)
      file_.fail(lineOf(mark), path,
                 "nested more than " + std::to_string(kMaxDepth) +
                     " levels deep: a Nacelle file needs a few");
    node(mark, Kind::kCollection, "");
    Frame frame;
    frame.map = map;
    frame.path = path;
    stack_.push_back(std::move(frame));
  }

  void node(const YAML::Mark& mark, Kind kind, const std::string& value) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (!f.map) {
      ++f.index;
      return;
    }
    if (!f.want_key) {
      f.want_key = true;
      return;
    }
    const int line = lineOf(mark);
    if (kind != Kind::kScalar)
      file_.fail(line, f.path,
                 kind == Kind::kNull ? "a key is empty" : "a key must be a word, not a collection");
    const auto [at, fresh] = f.key_lines.emplace(value, line);
    if (!fresh)
      file_.fail(line, join(f.path, file_.separator(), shortened(value)),
                 "given twice (first at line " + std::to_string(at->second) + ")");
    f.key = shortened(value);
    f.want_key = false;
  }

  static constexpr std::size_t kMaxDepth = 32;

  const YamlFile& file_;
  std::vector<Frame> stack_;
  int document_line_ = 0;
};

std::string formatNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

/// The length of the valid UTF-8 sequence at `i`, 0 if there is none.
std::size_t utf8Length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  std::size_t n = 0;
  unsigned char low = 0x80, high = 0xBF;  // the second byte's range (overlongs, surrogates)
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) low = 0xA0;
    if (c == 0xED) high = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) low = 0x90;
    if (c == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string printable(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += text[i++];
    } else if (const std::size_t n = c >= 0x80 ? utf8Length(text, i) : 0; n > 0) {
      out.append(text, i, n);
      i += n;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
      out += escaped;
      ++i;
    }
  }
  return out;
}

std::string shortened(const std::string& text) {
  constexpr std::size_t kShown = 40;
  if (text.size() <= kShown) return text;
  // Cut at a character boundary: the message stays UTF-8.
  std::size_t cut = kShown;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "... (" + std::to_string(text.size()) + " characters)";
}

std::string inQuotes(const std::string& text) {
  return "'" + shortened(text) + "'";
}

std::string describeRange(double low, double high, const std::string& unit) {
  // "1" is the configs' unit of a plain number: "0.5 to 2", not "0.5 to 2 1".
  return formatNumber(low) + " to " + formatNumber(high) +
         (unit.empty() || unit == "1" ? "" : " " + unit);
}

YamlFile::YamlFile(std::string name, const std::string& text, std::string separator)
    : name_(std::move(name)), separator_(std::move(separator)) {
  StructureCheck check(*this);
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    if (parser.HandleNextDocument(check) && parser.HandleNextDocument(check))
      fail(check.documentLine(), "", "more than one YAML document (---): expected one");
    root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // yaml-cpp's what() repeats "yaml-cpp: error at line ..."; the line goes where editors
    // look for it.
    // The key it was in says where to look (the line is where the parser noticed, often the
    // next one).
    fail(lineOf(e.mark), check.where(),
         "not valid YAML: " + e.msg + " (column " + std::to_string(e.mark.column + 1) + ")");
  } catch (const YAML::Exception& e) {
    fail(lineOf(e.mark), check.where(), "not valid YAML: " + e.msg);
  }
}

YamlField YamlFile::root() const {
  return YamlField(*this, root_, "", 1);
}

void YamlFile::fail(int line, const std::string& path, const std::string& problem) const {
  // A key path of a deeply nested file can be thousands of characters: its start and its end
  // say where it is.
  constexpr std::size_t kPathShown = 160;
  const std::string shown =
      path.size() <= kPathShown
          ? path
          : path.substr(0, kPathShown / 2) + "…" + path.substr(path.size() - kPathShown / 2);
  throw ConfigError(printable(name_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                              (shown.empty() ? "" : shown + ": ") + problem));
}

YamlField::YamlField(const YamlFile& file, YAML::Node node, std::string path, int line)
    : file_(&file), node_(std::move(node)), path_(std::move(path)), line_(line) {
  if (node_.IsDefined()) {
    const int own = lineOf(node_.Mark());
    if (own > 0) line_ = own;
  }
}

bool YamlField::present() const {
  return node_.IsDefined() && !node_.IsNull();
}

std::string YamlField::shape() const {
  if (!present()) return "nothing";
  if (node_.IsMap()) return "a mapping";
  if (node_.IsSequence()) return "a list";
  return inQuotes(node_.Scalar());
}

YamlField YamlField::named(std::string path) const {
  YamlField field = *this;
  field.path_ = std::move(path);
  return field;
}

YamlField YamlField::at(const std::string& key) const {
  const std::string path = join(path_, file_->separator(), key);
  if (!isMap()) fail("expected a mapping with '" + key + "', got " + shape());
  // Not node_[key]: that converts every key to compare and may throw; the keys are known to be
  // unique words (StructureCheck).
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key)
      return YamlField(*file_, it->second, path, lineOf(it->first.Mark()));
  return YamlField(*file_, YAML::Node(YAML::NodeType::Undefined), path, line_);
}

YamlField YamlField::at(std::size_t index) const {
  if (!isList()) fail("expected a list, got " + shape());
  if (index >= node_.size()) fail("expected more than " + std::to_string(index) + " items");
  std::size_t i = 0;
  for (auto it = node_.begin(); it != node_.end(); ++it, ++i)
    if (i == index) return YamlField(*file_, *it, path_ + "[" + std::to_string(index) + "]", line_);
  fail("expected more than " + std::to_string(index) + " items");
}

std::size_t YamlField::size() const {
  return isMap() || isList() ? node_.size() : 0;
}

std::vector<std::pair<std::string, YamlField>> YamlField::entries() const {
  if (!isMap()) fail("expected a mapping, got " + shape());
  std::vector<std::pair<std::string, YamlField>> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    out.emplace_back(key, YamlField(*file_, it->second, join(path_, file_->separator(), key),
                                    lineOf(it->first.Mark())));
  }
  return out;
}

void YamlField::onlyKeys(const std::set<std::string>& allowed) const {
  for (const auto& [key, value] : entries()) {
    if (allowed.count(key) == 0) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      file_->fail(value.line(), path_, "unknown key " + inQuotes(key) + " (expected " + list + ")");
    }
  }
}

std::string YamlField::text() const {
  if (!present()) fail("missing");
  if (!node_.IsScalar()) fail("expected a text, got " + shape());
  return node_.Scalar();
}

double YamlField::number() const {
  if (!present()) fail("missing");
  if (!node_.IsScalar()) fail("expected a number, got " + shape());
  const std::string text = node_.Scalar();
  std::string lower;
  for (const char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // YAML spells non-finite numbers .nan, .inf, -.inf: name them as such, not as non-numbers.
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
    fail("expected a finite number, got " + inQuotes(text));
  // from_chars, not strtod: the console sets the user's locale, in which "0.88" may not parse.
  const char* first = text.data();
  const char* const last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0.0;
  const auto [end, error] = std::from_chars(first, last, value);
  if (error == std::errc::result_out_of_range && end == last) {
    // Below the smallest double it is zero for any physical purpose; the range check that
    // follows says whether zero is acceptable. Above the largest it is not a number we use.
    const std::size_t e = lower.find('e');
    if (e == std::string::npos || lower.find('-', e) == std::string::npos)
      fail("expected a number of a sane size, got " + inQuotes(text));
    value = text.find('-') < e ? -0.0 : 0.0;
  } else if (error != std::errc() || end != last || first == last) {
    fail("expected a number, got " + inQuotes(text));
  }
  if (!std::isfinite(value)) fail("expected a finite number, got " + inQuotes(text));
  return value;
}

double YamlField::number(double low, double high, const std::string& unit) const {
  const double value = number();
  if (!(value >= low && value <= high))
    fail("expected " + describeRange(low, high, unit) + ", got " + shortened(node_.Scalar()));
  return value;
}

void YamlField::fail(const std::string& problem) const {
  file_->fail(line_, path_, problem);
}

}  // namespace nacelle::config
