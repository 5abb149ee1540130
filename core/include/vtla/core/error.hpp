#pragma once
// vtla::Error: the one exception type the SDK throws on bad input. It carries context (file, line,
// key, tensor shape, library ...) so a user sees *where* the problem is, in one line.
#include <stdexcept>
#include <string>
#include <vector>

#include "vtla/core/export.hpp"

namespace vtla {

class VTLA_CORE_API Error : public std::runtime_error {
 public:
  explicit Error(std::string message);
  Error(std::string context, std::string message);
  ~Error() override;

  // The message without the context prefix, and the context entries, outermost first.
  const std::string& message() const noexcept { return message_; }
  const std::vector<std::string>& context() const noexcept { return context_; }

  // A copy with one more context entry in front ("while loading weights from x.safetensors").
  Error with_context(const std::string& outer) const;

 private:
  Error(std::vector<std::string> context, std::string message);
  static std::string render(const std::vector<std::string>& context, const std::string& message);
  std::vector<std::string> context_;
  std::string message_;
};

// Formats a tensor-like shape as "[2, 3, 4]".
VTLA_CORE_API std::string shape_string(const std::vector<int64_t>& shape);

}  // namespace vtla
