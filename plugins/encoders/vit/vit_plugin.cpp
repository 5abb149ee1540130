// encoder.vit's parameter schema, the flavour defaults and the plugin entry point.
#include <algorithm>

#include "vit_encoder.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"

namespace vtla::vit {

namespace {

const char* kType = "encoder.vit";

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

[[noreturn]] void bad(const ConfigNode& block, const std::string& key, const std::string& msg) {
  const ConfigNode* node = block.find(key);
  const std::string at = node ? node->loc().str() : block.loc().str();
  throw Error((at.empty() ? "" : at + ": ") + std::string(kType) + ": '" + key + "': " + msg);
}

}  // namespace

int64_t VitConfig::sensor_row() const {
  if (sensor == "universal") return 0;
  auto it = std::find(sensors.begin(), sensors.end(), sensor);
  return it == sensors.end() ? -1 : 1 + (it - sensors.begin());
}

VitConfig VitConfig::from_block(const ConfigNode& b) {
  VitConfig c;
  c.flavour = b.at("flavour").as_string();
  const bool siglip = c.flavour == "siglip";
  // Flavour defaults (clip and tac share CLIP's architecture), then the explicit overrides.
  c.activation = siglip ? "gelu_tanh" : "quick_gelu";
  c.pre_norm = !siglip;
  c.class_token = !siglip;
  c.patch_bias = siglip;
  c.projection_bias = siglip;
  c.layer_norm_eps = siglip ? 1e-6 : 1e-5;
  auto given = [&](const char* key) { const ConfigNode* n = b.find(key); return n && !n->is_null() ? n : nullptr; };
  if (auto* n = given("activation")) c.activation = n->as_string();
  if (auto* n = given("pre_norm")) c.pre_norm = n->as_bool();
  if (auto* n = given("class_token")) c.class_token = n->as_bool();
  if (auto* n = given("patch_bias")) c.patch_bias = n->as_bool();
  if (auto* n = given("projection_bias")) c.projection_bias = n->as_bool();
  if (auto* n = given("layer_norm_eps")) c.layer_norm_eps = n->as_float();

  c.inputs = b.at("inputs").as_string_list();
  c.image_size = b.at("image_size").as_int();
  c.patch_size = b.at("patch_size").as_int();
  c.width = b.at("width").as_int();
  c.depth = b.at("depth").as_int();
  c.heads = b.at("heads").as_int();
  c.mlp_dim = b.at("mlp_dim").as_int();
  if (c.mlp_dim == 0) c.mlp_dim = 4 * c.width;
  c.pooling = b.at("pooling").as_string();
  c.projection = b.at("projection").as_int();
  c.freeze = b.at("freeze").as_bool();
  c.init = b.at("init").as_string();
  if (c.flavour == "tac") {
    c.tokens_per_sensor = b.at("tokens_per_sensor").as_int();
    c.sensors = b.at("sensors").as_string_list();
    c.sensor = b.at("sensor").as_string();
    c.universal_prob = b.at("universal_prob").as_float();
  }

  if (c.inputs.empty()) bad(b, "inputs", "needs at least one observation key");
  for (size_t i = 0; i < c.inputs.size(); ++i)
    if (std::find(c.inputs.begin(), c.inputs.begin() + i, c.inputs[i]) != c.inputs.begin() + i)
      bad(b, "inputs", "lists '" + c.inputs[i] + "' twice");
  if (c.image_size % c.patch_size != 0)
    bad(b, "patch_size", std::to_string(c.patch_size) + " does not divide image_size " + std::to_string(c.image_size));
  if (c.width % c.heads != 0)
    bad(b, "heads", std::to_string(c.heads) + " does not divide width " + std::to_string(c.width));
  if (c.pooling == "cls" && !c.class_token)
    bad(b, "pooling", "'cls' needs a class token (flavour " + c.flavour + " has none; set class_token: true)");
  if (c.flavour == "tac") {
    for (const auto& s : c.sensors)
      if (s == "universal") bad(b, "sensors", "'universal' is always row 0 of the table; do not list it");
    if (c.sensor_row() < 0)
      bad(b, "sensor", "unknown sensor '" + c.sensor + "'; known: universal" +
                           (c.sensors.empty() ? "" : ", " + join(c.sensors)) +
                           " (use 'universal' for a sensor the table has no row for)");
  }
  return c;
}

}  // namespace vtla::vit

namespace {

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("flavour", "choice").choices("clip|siglip|tac").def("clip")
        .doc("architecture defaults: clip (class token, pre-LN, quick_gelu, eps 1e-5), siglip (no class token, "
             "no pre-LN, gelu_tanh, eps 1e-6, patch bias), tac (clip + AnyTouch sensor tokens)"),
    vtla::Param("inputs", "string_list").required()
        .doc("observation keys encoded by the same weights, tokens concatenated in this order "
             "(e.g. [images/base, images/wrist] or [tactile/gripper])"),
    vtla::Param("image_size", "int").def("224").min(1).doc("input height = width S in pixels"),
    vtla::Param("patch_size", "int").def("14").min(1).doc("patch side P; S must be a multiple of P"),
    vtla::Param("width", "int").def("768").min(1).doc("token width D"),
    vtla::Param("depth", "int").def("12").min(0).doc("number of transformer blocks"),
    vtla::Param("heads", "int").def("12").min(1).doc("attention heads (must divide width)"),
    vtla::Param("mlp_dim", "int").def("0").min(0).doc("MLP hidden width; 0 = 4 * width"),
    vtla::Param("activation", "choice").choices("quick_gelu|gelu|gelu_tanh")
        .doc("MLP activation; default from the flavour (clip/tac quick_gelu, siglip gelu_tanh)"),
    vtla::Param("pre_norm", "bool").doc("LayerNorm after the embeddings (CLIP pre_layrnorm); default clip/tac true, siglip false"),
    vtla::Param("class_token", "bool").doc("prepend a learned class token; default clip/tac true, siglip false"),
    vtla::Param("patch_bias", "bool").doc("bias in the patch convolution; default clip/tac false, siglip true"),
    vtla::Param("layer_norm_eps", "float").min(0).doc("epsilon of every LayerNorm; default clip/tac 1e-5, siglip 1e-6"),
    vtla::Param("pooling", "choice").choices("tokens|cls|mean|map").def("tokens")
        .doc("per input: tokens = all tokens, cls = the class token, mean = mean of the patch tokens, "
             "map = SigLIP attention-pooling head"),
    vtla::Param("projection", "int").def("0").min(0).doc("output width of a final linear projection; 0 = none"),
    vtla::Param("projection_bias", "bool").doc("bias in the projection; default siglip true (pi0), clip/tac false (CLIP visual_projection)"),
    vtla::Param("freeze", "bool").def("false").doc("parameters get requires_grad = false"),
    vtla::Param("init", "string").def("scratch")
        .doc("where the weights come from, for the composer: scratch | pretrained-siglip | pretrained-clip | "
             "tac-vit | sa-vit | a safetensors path; the encoder itself always starts from seeded random init"),
    vtla::Param("tokens_per_sensor", "int").def("5").min(1).doc("tac: learned sensor tokens inserted after the class token"),
    vtla::Param("sensors", "string_list").def("[paxini_gripper, paxini_hand]")
        .doc("tac: sensors with a row in the sensor-token table (rows 1..n; row 0 is 'universal')"),
    vtla::Param("sensor", "string").def("universal")
        .doc("tac: the table row used at encode time: a name from sensors, or universal; an unknown name is an error"),
    vtla::Param("universal_prob", "float").def("0").min(0).max(1)
        .doc("tac, training mode only: probability that a sample uses the universal row instead of sensor's"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, vtla::vit::ViTEncoder>(
        "encoder.vit", "1.1.0",
        "ViT image/tactile encoder (CLIP, SigLIP with optional MAP head, AnyTouch-style sensor tokens); "
        "one set of weights over several observation keys",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("vit", kFactories)
