// The YAML document limits (yaml_limits.hpp), counted on yaml-cpp's event stream. Every node adds
// one value; an alias adds the expanded size of the node it names, which was recorded when that
// node ended, so a 9-level alias bomb is refused at its first alias past the limit after reading
// a few hundred bytes, without building a tree.
#include "yaml_limits.hpp"

#include <cstdio>

#include "utf8.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <sstream>
#include <vector>

namespace vtla::detail {
namespace {

class LimitCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnAnchor(const YAML::Mark&, const std::string& name) override { pending_name_ = name; }

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const Anchor* a = anchor < anchors_.size() ? &anchors_[anchor] : nullptr;
    if (!a || a->open)  // yaml-cpp resolves an alias only to an anchor already seen: this one is still open
      throw YamlLimitExceeded{mark.line, mark.column,
                              "refused: alias '*" + (a ? a->name : std::to_string(anchor)) +
                                  "' is used inside the node it names (a cycle)"};
    check_depth(mark, stack_.size() + a->height);
    tally(mark, a->count);
    attach(a->count, a->height);
  }

 private:
  struct Frame {
    YAML::anchor_t anchor;
    uint64_t count = 1;  // this node and everything below it, expanded
    size_t height = 1;   // levels from this node to its deepest descendant, expanded
  };
  struct Anchor {
    std::string name;
    bool open = true;
    uint64_t count = 0;
    size_t height = 0;
  };

  static void check_depth(const YAML::Mark& mark, size_t depth) {
    if (depth > kMaxYamlDepth)
      throw YamlLimitExceeded{mark.line, mark.column,
                              "refused: lists and maps nest deeper than " + std::to_string(kMaxYamlDepth) +
                                  " levels, the limit for one config"};
  }

  // Counts `n` more values (a node, or an alias's expansion) into the document's total.
  void tally(const YAML::Mark& mark, uint64_t n) {
    total_ += n;
    if (total_ > kMaxYamlValues)
      throw YamlLimitExceeded{mark.line, mark.column,
                              "refused: the document expands to more than " + std::to_string(kMaxYamlValues) +
                                  " values, the limit for one config (keys count, and aliases count as the copies "
                                  "they make: a YAML alias bomb?)"};
  }

  // Adds a finished child (expanded) to the node being read.
  void attach(uint64_t count, size_t height) {
    if (stack_.empty()) return;
    stack_.back().count += count;
    stack_.back().height = std::max(stack_.back().height, height + 1);
  }

  void name_anchor(YAML::anchor_t anchor) {
    if (anchor == YAML::NullAnchor) return;
    if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
    anchors_[anchor].name = pending_name_;
    anchors_[anchor].open = true;
  }

  void finish_anchor(YAML::anchor_t anchor, uint64_t count, size_t height) {
    if (anchor == YAML::NullAnchor) return;
    Anchor& a = anchors_[anchor];
    a.open = false;
    a.count = count;
    a.height = height;
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    check_depth(mark, stack_.size() + 1);
    name_anchor(anchor);
    tally(mark, 1);
    attach(1, 1);
    finish_anchor(anchor, 1, 1);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    check_depth(mark, stack_.size() + 1);
    name_anchor(anchor);
    tally(mark, 1);  // the list or map itself; its parent takes its whole count when it closes
    stack_.push_back(Frame{anchor});
  }

  void close() {
    const Frame f = stack_.back();
    stack_.pop_back();
    finish_anchor(f.anchor, f.count, f.height);
    attach(f.count, f.height);
  }

  std::vector<Frame> stack_;
  std::vector<Anchor> anchors_;  // by yaml-cpp's anchor id (1, 2, ...; a redefined name gets a new id)
  std::string pending_name_;
  uint64_t total_ = 0;
};

// yaml-cpp reads UTF-16 and UTF-32 when the text starts with their byte order mark (or a NUL
// pattern); everything else is UTF-8 and must be valid, or to_yaml could not print it back.
bool declares_utf16_or_32(const std::string& text) {
  const auto b = [&](size_t i) { return i < text.size() ? static_cast<unsigned char>(text[i]) : 0x100u; };
  return (b(0) == 0xfe && b(1) == 0xff) || (b(0) == 0xff && b(1) == 0xfe) || b(0) == 0 || (text.size() > 1 && b(1) == 0);
}

void check_utf8(const std::string& text) {
  if (declares_utf16_or_32(text)) return;
  const size_t bad = first_invalid_utf8(text);
  if (bad == std::string::npos) return;
  YamlLimitExceeded e;
  e.line = 0;
  size_t line_start = 0;
  for (size_t i = 0; i < bad; ++i)
    if (text[i] == '\n') ++e.line, line_start = i + 1;
  e.column = static_cast<int>(bad - line_start);
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(static_cast<unsigned char>(text[bad])));
  e.what = std::string("refused: byte ") + hex + " is not valid UTF-8 (YAML text is Unicode)";
  throw e;
}

}  // namespace

void check_yaml_limits(const std::string& text) {
  check_utf8(text);
  std::istringstream in(text);
  YAML::Parser parser(in);
  LimitCounter counter;
  parser.HandleNextDocument(counter);
}

}  // namespace vtla::detail
