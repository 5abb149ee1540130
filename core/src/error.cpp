#include "vtla/core/error.hpp"

#include <sstream>

namespace vtla {

Error::Error(std::string message) : Error(std::vector<std::string>{}, std::move(message)) {}

Error::Error(std::string context, std::string message)
    : Error(std::vector<std::string>{std::move(context)}, std::move(message)) {}

Error::Error(std::vector<std::string> context, std::string message)
    : std::runtime_error(render(context, message)), context_(std::move(context)), message_(std::move(message)) {}

Error::~Error() = default;

Error Error::with_context(const std::string& outer) const {
  std::vector<std::string> ctx;
  ctx.reserve(context_.size() + 1);
  ctx.push_back(outer);
  ctx.insert(ctx.end(), context_.begin(), context_.end());
  return Error(std::move(ctx), message_);
}

std::string Error::render(const std::vector<std::string>& context, const std::string& message) {
  std::string out;
  for (const auto& c : context) {
    if (c.empty()) continue;
    out += c;
    out += ": ";
  }
  out += message;
  return out;
}

std::string shape_string(const std::vector<int64_t>& shape) {
  std::ostringstream os;
  os << '[';
  for (size_t i = 0; i < shape.size(); ++i) os << (i ? ", " : "") << shape[i];
  os << ']';
  return os.str();
}

}  // namespace vtla
