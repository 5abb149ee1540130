#include "vtla/policy/pretrained_weights.hpp"

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla {

namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

std::string first_few(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < 6; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 6) s += " ... (" + std::to_string(names.size()) + " in all)";
  return s;
}

}  // namespace

bool is_block_adapter(const std::string& name) {
  return starts_with(name, "proj.") || starts_with(name, "head.") || name == "sensor_tokens";
}

PretrainedLoad load_pretrained_encoder(Encoder& encoder, TensorMap tensors, const std::string& what,
                                       const std::string& prefix) {
  const TensorMap own = encoder.state_dict();
  auto local = [&](const std::string& name) { return starts_with(name, prefix) ? name.substr(prefix.size()) : name; };
  PretrainedLoad out;
  for (auto it = tensors.begin(); it != tensors.end();) {
    const auto mine = own.find(it->first);
    const bool adapter = starts_with(it->first, prefix) && is_block_adapter(local(it->first));
    if (adapter && (mine == own.end() || mine->second.sizes() != it->second.sizes())) {
      out.left_out.push_back(it->first);
      it = tensors.erase(it);
    } else {
      ++it;
    }
  }
  LoadReport report;
  try {
    report = encoder.load_weights(tensors, /*strict=*/false);
  } catch (const Error& e) {
    throw e.with_context(what);
  }
  std::vector<std::string> missing;
  for (const auto& m : report.missing) {
    if (!starts_with(m, prefix)) continue;  // a sibling of the tower (another child of the block)
    if (is_block_adapter(local(m))) out.fresh_adapters.push_back(m);
    else missing.push_back(m);
  }
  if (!missing.empty() || !report.unexpected.empty()) {
    std::string msg = "wrong architecture for this block:";
    if (!missing.empty()) msg += " missing " + first_few(missing);
    if (!report.unexpected.empty())
      msg += std::string(missing.empty() ? "" : ";") + " unexpected " + first_few(report.unexpected);
    throw Error(what, msg);
  }
  out.loaded = report.loaded;
  return out;
}

}  // namespace vtla
