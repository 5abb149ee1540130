// encoder.text with depth > 0: the contrastive text tower (CLIP causal + end-of-text pooling,
// SigLIP bidirectional + last-position pooling), its shapes, masks and errors.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "error_of.hpp"
#include "plugin_fixture.hpp"

namespace {

using vtla::test::error_of;
using vtla::test::make;

std::string tower(const std::string& extra) {
  return "type: encoder.text\ntokenizer: " + std::string(VTLA_SOURCE_DIR) +
         "/configs/tokenizers/tiny.model\nvocab_size: 512\nwidth: 32\nmax_length: 12\ndepth: 2\nheads: 2\n" + extra;
}

vtla::Tokens encode(vtla::Encoder& e, const std::vector<std::string>& prompts) {
  vtla::Observation obs;
  obs.prompt = prompts;
  obs.state = torch::zeros({static_cast<int64_t>(prompts.size()), 1});
  torch::NoGradGuard no_grad;
  return e.encode(obs);
}

}  // namespace

TEST(TextTower, CausalTokensDoNotSeeLaterWords) {
  auto enc = make<vtla::Encoder>(tower("causal: true\n"));
  const vtla::Tokens a = encode(*enc, {"pick up the red can"}), b = encode(*enc, {"pick up the blue box"});
  a.check();
  EXPECT_EQ(vtla::shape_of(a.x), (std::vector<int64_t>{1, 12, 32}));
  // "pick up the" is the same prefix: its positions agree; the last real tokens do not.
  EXPECT_LT((a.x.narrow(1, 0, 3) - b.x.narrow(1, 0, 3)).abs().max().item<double>(), 1e-6);
  EXPECT_GT((a.x - b.x).abs().max().item<double>(), 1e-3);
  // Bidirectional: the first token already sees the end of the prompt.
  auto bi = make<vtla::Encoder>(tower("causal: false\n"));
  const vtla::Tokens c = encode(*bi, {"pick up the red can"}), d = encode(*bi, {"pick up the blue box"});
  EXPECT_GT((c.x.narrow(1, 0, 1) - d.x.narrow(1, 0, 1)).abs().max().item<double>(), 1e-4);
}

TEST(TextTower, EotPoolsTheLastRealTokenAndLastPoolsTheFinalPosition) {
  auto tokens = make<vtla::Encoder>(tower("causal: true\n"));
  auto eot = make<vtla::Encoder>(tower("causal: true\npooling: eot\n"));  // same seed: same weights
  auto last = make<vtla::Encoder>(tower("causal: true\npooling: last\n"));
  const std::vector<std::string> prompts = {"a red ball", "two small blue boxes left of a green cylinder"};
  const vtla::Tokens t = encode(*tokens, prompts), e = encode(*eot, prompts), l = encode(*last, prompts);
  EXPECT_EQ(vtla::shape_of(e.x), (std::vector<int64_t>{2, 1, 32}));
  EXPECT_TRUE(e.valid.all().item<bool>());
  for (int64_t b = 0; b < 2; ++b) {
    const int64_t n = t.valid[b].sum().item<int64_t>();
    EXPECT_LT((e.x[b][0] - t.x[b][n - 1]).abs().max().item<double>(), 1e-6) << b;
    EXPECT_LT((l.x[b][0] - t.x[b][11]).abs().max().item<double>(), 1e-6) << b;
  }
  EXPECT_LT(t.valid[0].sum().item<int64_t>(), 12);  // the short prompt is padded
}

TEST(TextTower, ProjectionSetsTheOutputWidth) {
  auto enc = make<vtla::Encoder>(tower("pooling: eot\nprojection: 16\n"));
  EXPECT_EQ(enc->output_width(), 16);
  EXPECT_EQ(vtla::shape_of(encode(*enc, {"a box"}).x), (std::vector<int64_t>{1, 1, 16}));
  EXPECT_EQ(enc->state_dict().count("proj.weight"), 1u);
  EXPECT_EQ(enc->state_dict().count("pos_embed"), 1u);
  EXPECT_EQ(enc->state_dict().count("blocks.1.attn.q.weight"), 1u);
}

TEST(TextTower, PoolingWithoutTheTowerIsAnError) {
  const std::string e = error_of([] {
    make<vtla::Encoder>("type: encoder.text\ntokenizer: " + std::string(VTLA_SOURCE_DIR) +
                        "/configs/tokenizers/tiny.model\npooling: eot\n");
  });
  EXPECT_NE(e.find("need the text tower (depth > 0)"), std::string::npos) << e;
  const std::string h = error_of([] {
    std::string yaml = tower("");
    yaml.replace(yaml.find("heads: 2"), 8, "heads: 3");
    make<vtla::Encoder>(yaml);
  });
  EXPECT_NE(h.find("does not divide width 32"), std::string::npos) << h;
}
