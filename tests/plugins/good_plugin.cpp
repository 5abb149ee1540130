// A well-formed test plugin: `encoder.test_constant` emits `length` tokens of width `width`, each
// equal to the learnable vector `w` (initialised to `value`). Used by the loader tests.
#include <torch/torch.h>

#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"

namespace {

std::atomic<int> g_live_objects{0};

class ConstantEncoder : public vtla::Encoder {
 public:
  explicit ConstantEncoder(const vtla::PluginArgs& args)
      : vtla::Encoder("ConstantEncoder"),
        width_(args.config.at("width").as_int()),
        length_(args.config.at("length").as_int()) {
    if (args.config.at("fail").as_bool()) throw vtla::Error("encoder.test_constant", "asked to fail");
    w_ = register_parameter("w", torch::full({width_}, args.config.at("value").as_float(), args.build.tensor_options));
    ++g_live_objects;
  }
  ~ConstantEncoder() override { --g_live_objects; }

  std::vector<std::string> input_keys() const override { return {"state"}; }
  int64_t output_width() const override { return width_; }
  vtla::Tokens encode(const vtla::Observation& obs) override {
    const int64_t b = obs.batch_size();
    vtla::Tokens t;
    t.x = w_.view({1, 1, width_}).expand({b, length_, width_});
    t.valid = torch::ones({b, length_}, torch::kBool);
    t.ar = torch::zeros({length_}, torch::kInt32);
    t.source = "encoder.test_constant";
    return t;
  }

 private:
  int64_t width_, length_;
  torch::Tensor w_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("width", "int").def("4").min(1).max(4096).doc("token width"),
    vtla::Param("length", "int").def("2").min(1).doc("number of tokens"),
    vtla::Param("value", "float").def("0.5").doc("initial value of every token entry"),
    vtla::Param("fail", "bool").def("false").doc("throw from the constructor (to test error propagation)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, ConstantEncoder>("encoder.test_constant", "1.2.3", "constant tokens", kParams),
};

}  // namespace

// Lets the tests observe object lifetimes across the library boundary.
VTLA_PLUGIN_EXPORT int vtla_test_live_objects() noexcept { return g_live_objects.load(); }

VTLA_DEFINE_PLUGIN("test_good", kFactories)
