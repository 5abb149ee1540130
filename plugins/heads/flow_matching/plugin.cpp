// The factory table of action_head.flow_matching (the head is flow_matching_head.cpp).
#include "flow_matching_head.hpp"

namespace {

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("horizon", "int").def("50").min(1).doc("action chunk length H (pi0: 50)"),
    vtla::Param("action_dim", "int").def("32").min(1).doc("action width A (pi0 pads to 32)"),
    vtla::Param("state_dim", "int").def("32").min(0).doc("state width S (pi0 pads to 32); 0 = no state token, state ignored"),
    vtla::Param("width", "int").def("1024").min(2).doc("expert width (gemma_300m: 1024); even"),
    vtla::Param("depth", "int").def("18").min(1).doc("expert layers; must equal the backbone's depth"),
    vtla::Param("mlp_dim", "int").def("4096").min(1).doc("expert GeGLU hidden width"),
    vtla::Param("heads", "int").def("8").min(1).doc("query heads (same as the backbone)"),
    vtla::Param("kv_heads", "int").def("1").min(1).doc("key/value heads (same as the backbone; 1 = multi-query)"),
    vtla::Param("head_dim", "int").def("256").min(2).doc("head width (same as the backbone)"),
    vtla::Param("rms_eps", "float").def("1e-6").min(0).doc("RMSNorm epsilon"),
    vtla::Param("rope_max_wavelength", "float").def("10000").min(1).doc("RoPE maximum wavelength"),
    vtla::Param("min_period", "float").def("4e-3").min(0).doc("smallest period of the sinusoidal time embedding"),
    vtla::Param("max_period", "float").def("4.0").min(0).doc("largest period of the sinusoidal time embedding"),
    vtla::Param("steps", "int").def("10").min(1).doc("Euler steps used when sample() is called with steps <= 0"),
    vtla::Param("time_beta_a", "float").def("1.5").min(0).doc("training time t = Beta(a, b) * 0.999 + 0.001: a"),
    vtla::Param("time_beta_b", "float").def("1.0").min(0).doc("training time Beta: b"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::ActionHead, vtla::heads::FlowMatchingHead>(
        vtla::heads::FlowMatchingHead::kType, "1.0.0",
        "pi0 action expert: Gemma stream over [state, action+time tokens] attending to the prefix KV cache; "
        "flow matching, Euler sampling",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("flow_matching", kFactories)
