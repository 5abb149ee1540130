// Analytic FLOPs of one act() from the checked config (flops.hpp says what is counted). Each model
// below mirrors its plugin's forward (plugins/*/...): keep them in step when a plugin changes;
// tests/unit/policy/test_flops.cpp compares them with the matmuls a real act() dispatches.
#include "vtla/policy/flops.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/composition.hpp"

namespace vtla {

namespace {

// A linear layer over `tokens` rows: tokens x in x out multiply-adds.
double linear(double tokens, double in, double out) { return 2.0 * tokens * in * out; }
// Scores Q K^T plus the weighted sum A V: heads x queries x keys x head_dim multiply-adds each.
double attention(double heads, double queries, double keys, double head_dim) {
  return 2.0 * (2.0 * heads * queries * keys * head_dim);
}
// A square 2-D convolution with a square output of side `out_side`.
double conv2d(int64_t out_side, int64_t in, int64_t out, int64_t kernel) {
  return 2.0 * static_cast<double>(out_side * out_side) * static_cast<double>(out) *
         static_cast<double>(in * kernel * kernel);
}
double conv1d(int64_t out_length, int64_t in, int64_t out, int64_t kernel) {
  return 2.0 * static_cast<double>(out_length) * static_cast<double>(out) * static_cast<double>(in * kernel);
}
int64_t conv_out(int64_t in, int64_t kernel, int64_t stride, int64_t padding) {
  return (in + 2 * padding - kernel) / stride + 1;
}

int64_t int_of(const ConfigNode& block, const char* key) { return block.at(key).as_int(); }
const ConfigNode* given(const ConfigNode& block, const char* key) {
  const ConfigNode* n = block.find(key);
  return n && !n->is_null() ? n : nullptr;
}
std::string num(int64_t v) { return std::to_string(v); }

struct Count {
  double flops = 0;
  int64_t tokens = 0;
  std::string detail;
  bool modelled = true;
};

class Model {
 public:
  explicit Model(FlopReport& report) : report_(report) {}

  // An encoder block (top level or a dual child); `path` names it in details.
  Count encoder(const ConfigNode& b, const std::string& path) {
    const std::string type = b.at("type").as_string();
    try {
      if (type == "encoder.vit") return vit(b);
      if (type == "encoder.text") return text(b);
      if (type == "encoder.state") return state(b);
      if (type == "encoder.dual") return dual(b, path);
      if (type == "encoder.resnet") return resnet(b);
    } catch (const Error& e) {
      throw e.with_context("analytic_flops: " + path + " (" + type + ")");
    }
    return unmodelled(type);
  }

  Count unmodelled(const std::string& type) {
    if (std::find(report_.unmodelled.begin(), report_.unmodelled.end(), type) == report_.unmodelled.end())
      report_.unmodelled.push_back(type);
    Count c;
    c.detail = "no FLOP model for " + type + ": not counted (tokens unknown)";
    c.modelled = false;
    return c;
  }

 private:
  // plugins/encoders/vit: VitConfig::from_block's defaults, ViTEncoder::forward_images.
  Count vit(const ConfigNode& b) {
    const std::string flavour = b.at("flavour").as_string();
    bool class_token = flavour != "siglip";
    if (const ConfigNode* n = given(b, "class_token")) class_token = n->as_bool();
    const int64_t inputs = static_cast<int64_t>(b.at("inputs").size());
    const int64_t S = int_of(b, "image_size"), P = int_of(b, "patch_size"), D = int_of(b, "width");
    const int64_t depth = int_of(b, "depth");
    int64_t M = int_of(b, "mlp_dim");
    if (M == 0) M = 4 * D;
    const std::string pooling = b.at("pooling").as_string();
    const int64_t projection = int_of(b, "projection");
    const int64_t sensor_tokens = flavour == "tac" ? int_of(b, "tokens_per_sensor") : 0;
    const int64_t channels = 3;  // VitConfig::channels: RGB images and rendered tactile images
    const int64_t patches = (S / P) * (S / P);
    const int64_t T = patches + (class_token ? 1 : 0) + sensor_tokens;
    const double patch_embed = 2.0 * patches * D * (channels * P * P);
    // Block: q, k, v, proj (D x D), attention over all T tokens (heads x D/heads = D), fc1, fc2.
    const double block = 4 * linear(T, D, D) + attention(1, T, T, D) + linear(T, D, M) + linear(T, M, D);
    double head = 0;
    if (pooling == "map")  // MapHead: the probe's q, k and v of every token, out_proj, the MLP on one token
      head = linear(1, D, D) + 2 * linear(T, D, D) + attention(1, 1, T, D) + linear(1, D, D) + linear(1, D, M) +
             linear(1, M, D);
    const int64_t out_tokens = pooling == "tokens" ? T : 1;
    const double proj = projection > 0 ? linear(out_tokens, D, projection) : 0;
    const double per_input = patch_embed + depth * block + head + proj;
    Count c;
    c.flops = inputs * per_input;
    c.tokens = inputs * out_tokens;
    std::ostringstream d;
    d << inputs << " x " << human_flops(per_input) << ": " << T << " tokens (" << patches << " patches"
      << (class_token ? " + cls" : "") << (sensor_tokens ? " + " + num(sensor_tokens) + " sensor" : "") << ") x "
      << depth << " blocks (width " << D << ", mlp " << M << ")" << (pooling == "map" ? ", MAP head" : "");
    if (projection > 0) d << ", projection " << D << "->" << projection;
    if (pooling != "tokens") d << ", " << pooling << " pooling -> 1 token";
    c.detail = d.str();
    return c;
  }

  Count text(const ConfigNode& b) {
    Count c;
    c.tokens = int_of(b, "max_length");
    c.detail = num(c.tokens) + " tokens (embedding lookup, no matmul)";
    return c;
  }

  Count state(const ConfigNode& b) {
    Count c;
    c.flops = linear(1, int_of(b, "state_dim"), int_of(b, "width"));
    c.tokens = 1;
    c.detail = "1 token: Linear " + num(int_of(b, "state_dim")) + "->" + num(int_of(b, "width"));
    return c;
  }

  Count dual(const ConfigNode& b, const std::string& path) {
    const ConfigNode& children = b.at("encoders");
    Count c;
    for (size_t i = 0; i < children.size(); ++i) {
      const std::string child = "encoders." + std::to_string(i);
      Count k = encoder(children[i], path + "." + child);
      c.flops += k.flops;
      c.tokens += k.tokens;
      const std::string type = children[i].at("type").as_string();
      const std::string count =
          k.modelled ? human_flops(k.flops) + " (" + num(k.tokens) + " tokens)" : "(no FLOP model for " + type + ")";
      c.detail += (i ? " + " : "") + child + " " + type + " " + count;
    }
    return c;
  }

  // plugins/encoders/resnet: ResNet18GN (7x7/2 conv, 3x3/2 max pool, 4 stages of 2 basic blocks),
  // SpatialSoftmax's 1x1 conv to K maps, Linear(2K, out_width); one network pass per input.
  Count resnet(const ConfigNode& b) {
    const int64_t inputs = static_cast<int64_t>(b.at("inputs").size());
    const int64_t S = int_of(b, "image_size"), width = int_of(b, "width");
    const int64_t K = int_of(b, "num_keypoints"), out_width = int_of(b, "out_width");
    int64_t side = conv_out(S, 7, 2, 3);
    double f = conv2d(side, 3, width, 7);
    side = conv_out(side, 3, 2, 1);  // max pool
    int64_t in = width;
    for (int stage = 0; stage < 4; ++stage) {
      const int64_t out = width << stage;
      for (int block = 0; block < 2; ++block) {
        const int64_t stride = (stage > 0 && block == 0) ? 2 : 1;
        const int64_t next = conv_out(side, 3, stride, 1);
        f += conv2d(next, in, out, 3) + conv2d(next, out, out, 3);
        if (stride != 1 || in != out) f += conv2d(conv_out(side, 1, stride, 0), in, out, 1);
        side = next;
        in = out;
      }
    }
    f += conv2d(side, 8 * width, K, 1) + linear(1, 2 * K, out_width);
    Count c;
    c.flops = inputs * f;
    c.tokens = inputs;
    c.detail = num(inputs) + " x " + human_flops(f) + ": ResNet-18 (width " + num(width) + ") at " + num(S) +
               " px -> " + num(side) + "x" + num(side) + " maps, " + num(K) + " keypoints, Linear " + num(2 * K) +
               "->" + num(out_width);
    return c;
  }

  FlopReport& report_;
};

struct Gemma {
  int64_t width = 0, mlp = 0, heads = 0, kv_heads = 0, head_dim = 0, depth = 0;
  static Gemma of(const ConfigNode& b) {
    return {int_of(b, "width"), int_of(b, "mlp_dim"), int_of(b, "heads"), int_of(b, "kv_heads"), int_of(b, "head_dim"),
            int_of(b, "depth")};
  }
  // One nn::GemmaLayer over n tokens whose queries see `keys` keys; kv_only: project() without the
  // query and no finish() (the backbone's last layer).
  double layer(int64_t n, int64_t keys, bool kv_only = false) const {
    const int64_t q = heads * head_dim, kv = kv_heads * head_dim;
    const double f = 2 * linear(n, width, kv);
    if (kv_only) return f;
    return f + linear(n, width, q) + attention(heads, n, keys, head_dim) + linear(n, q, width) +
           3 * linear(n, width, mlp);
  }
  std::string str() const {
    return "width " + num(width) + ", mlp " + num(mlp) + ", " + num(heads) + " heads / " + num(kv_heads) + " kv x " +
           num(head_dim);
  }
};

// One ConditionalUnet1D forward (plugins/heads/diffusion/unet1d.cpp) on a [1, horizon, A] chunk.
double unet1d(const ConfigNode& b) {
  const int64_t A = int_of(b, "action_dim"), H = int_of(b, "horizon"), global = int_of(b, "global_cond_dim");
  const int64_t k = int_of(b, "kernel_size"), dsed = int_of(b, "diffusion_step_embed_dim");
  const std::vector<int64_t> dims = b.at("down_dims").as_int_list();
  const int64_t cond = dsed + global;
  // ConditionalResidualBlock1D at length L: two k-convs, the FiLM linear, a 1x1 residual conv when widths differ.
  auto residual = [&](int64_t L, int64_t in, int64_t out) {
    return conv1d(L, in, out, k) + linear(1, cond, 2 * out) + conv1d(L, out, out, k) +
           (in != out ? conv1d(L, in, out, 1) : 0);
  };
  double f = linear(1, dsed, 4 * dsed) + linear(1, 4 * dsed, dsed);  // diffusion step encoder
  std::vector<int64_t> all{A};
  all.insert(all.end(), dims.begin(), dims.end());
  const size_t levels = dims.size();
  int64_t L = H;
  for (size_t i = 0; i < levels; ++i) {
    f += residual(L, all[i], all[i + 1]) + residual(L, all[i + 1], all[i + 1]);
    if (i + 1 < levels) {  // Downsample1d: Conv1d(3, stride 2, pad 1)
      L = conv_out(L, 3, 2, 1);
      f += conv1d(L, all[i + 1], all[i + 1], 3);
    }
  }
  f += 2 * residual(L, all.back(), all.back());  // mid modules
  for (size_t i = 0; i + 1 < levels; ++i) {
    const size_t j = levels - 1 - i;
    f += residual(L, 2 * all[j + 1], all[j]) + residual(L, all[j], all[j]);
    f += 2.0 * L * all[j] * all[j] * 4;  // Upsample1d: ConvTranspose1d(4, stride 2, pad 1), per input position
    L = 2 * L;
  }
  f += conv1d(L, dims.front(), dims.front(), k) + conv1d(L, dims.front(), A, 1);  // final conv
  return f;
}

FlopReport build_report(const ConfigNode& checked, int steps, bool use_cache) {
  FlopReport r;
  r.use_cache = use_cache;
  Model model(r);
  const ConfigNode& policy = checked.at("policy");

  // An observation history of T steps runs every encoder over each step.
  const ConfigNode* observation = policy.find("observation");
  const ConfigNode* history = observation && observation->is_map() ? observation->find("history") : nullptr;
  const int64_t T = history ? history->as_int() : 1;
  const ConfigNode* encoders = policy.find("encoders");
  for (size_t i = 0; encoders && i < encoders->size(); ++i) {
    const std::string path = "policy.encoders." + std::to_string(i);
    Count c = model.encoder((*encoders)[i], path);
    const std::string detail = T > 1 ? num(T) + " observation steps x " + c.detail : c.detail;
    r.modules.push_back({path, (*encoders)[i].at("type").as_string(), T * c.flops, T * c.tokens, T, detail});
    r.prefix_tokens += T * c.tokens;
  }
  const int64_t N = r.prefix_tokens;
  const bool lower_bound_prefix = !r.unmodelled.empty();

  // The head decides how many passes everything after the encoders makes.
  const ConfigNode* head = policy.find("action_head");
  const std::string head_type = head ? head->at("type").as_string() : "";
  bool iterative = false;  // sample() loops and, without the cache, recomputes the context each step
  r.steps = 1;
  if (head_type == "action_head.flow_matching" || head_type == "action_head.diffusion") {
    iterative = true;
    const char* default_steps = head_type == "action_head.diffusion" ? "sample_steps" : "steps";
    r.steps = steps > 0 ? steps : static_cast<int>(int_of(*head, default_steps));
  } else if (head && head_type != "action_head.regression") {
    r.steps = steps > 0 ? steps : 0;  // unknown head: its steps are unknown too
  }
  const int64_t context_passes = (!use_cache && iterative) ? r.steps : 1;

  if (const ConfigNode* f = policy.find("fusion")) {
    FlopCount m{"policy.fusion", f->at("type").as_string(), 0, N, context_passes, ""};
    try {
      if (m.type == "fusion.prefix_transformer") {
        const Gemma g = Gemma::of(*f);
        const double pass = (g.depth - 1) * g.layer(N, N) + g.layer(N, N, /*kv_only=*/true);
        m.flops = context_passes * pass;
        m.detail = (context_passes > 1 ? num(context_passes) + " passes (no cache) x " : std::string()) +
                   human_flops(pass) + ": " + num(N) + (lower_bound_prefix ? "+" : "") + " prefix tokens x " +
                   num(g.depth) + " Gemma layers (" + g.str() + "), the last K/V only";
      } else if (m.type == "fusion.concat") {
        m.detail = "flatten / mean-pool and concatenate, no matmul";
      } else {
        m.detail = model.unmodelled(m.type).detail;
      }
    } catch (const Error& e) {
      throw e.with_context("analytic_flops: policy.fusion (" + m.type + ")");
    }
    r.modules.push_back(m);
  }

  if (head) {
    FlopCount m{"policy.action_head", head_type, 0, 0, r.steps, ""};
    try {
      if (head_type == "action_head.flow_matching") {
        const Gemma g = Gemma::of(*head);
        const int64_t H = int_of(*head, "horizon"), A = int_of(*head, "action_dim"), sd = int_of(*head, "state_dim");
        const int64_t W = g.width, S = H + (sd > 0 ? 1 : 0);
        // The state token is made once per plan(): once per act() with the cache, every step without.
        const double state_proj = sd > 0 ? linear(1, sd, W) : 0;
        const double step = linear(H, A, W) + linear(H, 2 * W, W) + linear(H, W, W) + g.depth * g.layer(S, N + S) +
                            linear(H, W, A);
        m.flops = state_proj * context_passes + r.steps * step;
        m.tokens = S;
        m.detail = num(r.steps) + " steps x " + human_flops(step) + ": " + num(S) + " suffix tokens x " + num(g.depth) +
                   " Gemma layers (" + g.str() + ") over " + num(N) + (lower_bound_prefix ? "+" : "") +
                   " prefix + " + num(S) + " suffix keys, action in/time MLP/out projections";
      } else if (head_type == "action_head.diffusion") {
        const double step = unet1d(*head);
        m.flops = r.steps * step;
        m.tokens = int_of(*head, "horizon");
        m.detail = num(r.steps) + " DDIM steps x " + human_flops(step) + ": ConditionalUnet1D on a " +
                   num(m.tokens) + " x " + num(int_of(*head, "action_dim")) + " chunk";
      } else if (head_type == "action_head.regression") {
        std::vector<int64_t> dims = head->at("hidden").as_int_list();
        dims.push_back(int_of(*head, "horizon") * int_of(*head, "action_dim"));
        int64_t in = int_of(*head, "cond_dim");
        std::string shape = num(in);
        for (int64_t d : dims) {
          m.flops += linear(1, in, d);
          in = d;
          shape += "->" + num(d);
        }
        m.passes = 1;
        m.detail = "MLP " + shape + ", once";
      } else {
        m.passes = 1;
        m.detail = model.unmodelled(head_type).detail;
      }
    } catch (const Error& e) {
      throw e.with_context("analytic_flops: policy.action_head (" + head_type + ")");
    }
    r.modules.push_back(m);
  }
  for (const FlopCount& m : r.modules) r.total += m.flops;
  return r;
}

}  // namespace

FlopReport analytic_flops(const ConfigNode& checked_config, int steps, bool use_cache) {
  return build_report(checked_config, steps, use_cache);
}

FlopReport analytic_flops(const Composition& composition, int steps, bool use_cache) {
  return build_report(composition.checked_config(), steps, use_cache);
}

std::string human_flops(double flops) {
  struct Unit {
    double scale;
    const char* name;
  };
  constexpr Unit kUnits[] = {{1e15, "PFLOP"}, {1e12, "TFLOP"}, {1e9, "GFLOP"}, {1e6, "MFLOP"}, {1e3, "KFLOP"}};
  std::ostringstream os;
  for (const Unit& u : kUnits)
    if (flops >= u.scale) {
      os << std::fixed << std::setprecision(2) << flops / u.scale << " " << u.name;
      return os.str();
    }
  os << std::fixed << std::setprecision(0) << flops << " FLOP";
  return os.str();
}

std::string format_flops(const FlopReport& r) {
  std::ostringstream os;
  os << "analytic FLOPs per act(): " << human_flops(r.total) << " (batch 1, " << r.steps << " step"
     << (r.steps == 1 ? "" : "s") << (r.use_cache ? ", KV cache" : ", no cache") << ", " << r.prefix_tokens
     << " prefix tokens; matmul-class work, multiply-add = 2)";
  if (!r.unmodelled.empty()) {
    os << "\n  lower bound: no FLOP model for";
    for (size_t i = 0; i < r.unmodelled.size(); ++i) os << (i ? ", " : " ") << r.unmodelled[i];
  }
  os << "\n";
  size_t wn = 6, wt = 4;
  for (const auto& m : r.modules) {
    wn = std::max(wn, m.module.size());
    wt = std::max(wt, m.type.size());
  }
  for (const auto& m : r.modules) {
    const double share = r.total > 0 ? 100.0 * m.flops / r.total : 0.0;
    os << "  " << std::left << std::setw(static_cast<int>(wn)) << m.module << "  " << std::setw(static_cast<int>(wt))
       << m.type << "  " << std::right << std::setw(13) << human_flops(m.flops) << "  " << std::fixed
       << std::setprecision(1) << std::setw(5) << share << "%  " << m.detail << "\n";
  }
  return os.str();
}

std::string flops_json(const FlopReport& r) {
  nlohmann::json j;
  j["total"] = r.total;
  j["steps"] = r.steps;
  j["use_cache"] = r.use_cache;
  j["prefix_tokens"] = r.prefix_tokens;
  j["unmodelled"] = r.unmodelled;
  j["modules"] = nlohmann::json::array();
  for (const auto& m : r.modules)
    j["modules"].push_back({{"module", m.module}, {"type", m.type}, {"flops", m.flops}, {"tokens", m.tokens},
                            {"passes", m.passes}, {"detail", m.detail}});
  return j.dump();
}

}  // namespace vtla
