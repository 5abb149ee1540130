// encoder.text: pi0 cleaning, BOS, the "\n" suffix, padding/truncation and mask checked against the
// SentencePiece processor's own encode (spm_tool, a separate process) on a model trained on the fly
// with SentencePieceTrainer::Train; the vocab_size check, lazy loading (meta construction at
// PaliGemma size needs no file), errors, and the committed configs/tokenizers/tiny.model.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <torch/types.h>

#include "error_of.hpp"
#include "plugin_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using vtla::test::error_of;
using vtla::test::make;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<int> run_ints(const std::string& args) {
  FILE* p = popen((std::string(VTLA_SPM_TOOL) + " " + args).c_str(), "r");
  EXPECT_NE(p, nullptr);
  std::string text;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(p ? pclose(p) : -1, 0) << args;
  std::istringstream in(text);
  std::vector<int> v;
  for (int x; in >> x;) v.push_back(x);
  return v;
}

std::vector<int> spm_encode(const std::string& model, const std::string& text) {
  return run_ints("encode " + quote(model) + " " + quote(text));
}

// pi0's ids: BOS + encode(cleaned) + encode("\n"), 0-padded / truncated to n.
std::vector<int> expected_ids(const std::string& model, const std::string& cleaned, size_t n) {
  std::vector<int> ids{run_ints("info " + quote(model)).at(1)};
  for (int id : spm_encode(model, cleaned)) ids.push_back(id);
  for (int id : spm_encode(model, "\n")) ids.push_back(id);
  return ids;
}

class TextTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("vtla_text_test_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    std::ofstream corpus(*dir_ / "corpus.txt");
    const char* objects[] = {"can", "gum tin", "milk carton", "sponge", "towel", "coffee bottle", "square peg"};
    const char* verbs[] = {"pick up the", "place the", "grasp the", "insert the", "lift the"};
    for (const char* v : verbs)
      for (const char* o : objects) corpus << v << " " << o << " and put it on the plate\n";
    corpus.close();
    model_ = new std::string((*dir_ / "m.model").string());
    const std::string cmd = std::string(VTLA_SPM_TOOL) + " train " + quote((*dir_ / "corpus.txt").string()) + " " +
                            quote((*dir_ / "m").string()) + " 80";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete model_;
  }
  static std::string yaml(const std::string& extra = "") {
    return "type: encoder.text\ntokenizer: " + *model_ + "\nwidth: 8\nmax_length: 16\nvocab_size: 128\n" + extra;
  }
  static fs::path* dir_;
  static std::string* model_;
};
fs::path* TextTest::dir_ = nullptr;
std::string* TextTest::model_ = nullptr;

TEST_F(TextTest, TokensAreBosCleanedPromptNewlinePaddedWithMask) {
  auto enc = make<vtla::Encoder>(yaml());
  EXPECT_EQ(enc->input_keys(), std::vector<std::string>{"prompt"});
  vtla::Observation obs;
  // pi0 cleaning: strip, '_' and '\n' -> ' '.
  obs.prompt = {"  grasp_the towel\n", "insert the square peg\nand put it on the plate and lift the gum tin and the can"};
  const std::vector<std::string> cleaned = {"grasp the towel",
                                            "insert the square peg and put it on the plate and lift the gum tin and the can"};
  const vtla::Tokens tok = enc->encode(obs);
  tok.check();
  ASSERT_EQ(tok.x.sizes(), (std::vector<int64_t>{2, 16, 8}));
  EXPECT_EQ(tok.ar.sum().item<int64_t>(), 0);
  const torch::Tensor w = enc->state_dict().at("embed_tokens.weight");
  const std::vector<int> nl = spm_encode(*model_, "\n");
  EXPECT_FALSE(nl.empty());  // the user-defined "\n" piece (after the dummy prefix here)
  for (size_t b = 0; b < 2; ++b) {
    const std::vector<int> want = expected_ids(*model_, cleaned[b], 16);
    if (b == 0) ASSERT_LT(want.size(), 16u);  // padded
    if (b == 1) ASSERT_GT(want.size(), 16u);  // truncated
    for (size_t i = 0; i < 16; ++i) {
      const bool real = i < want.size();
      EXPECT_EQ(tok.valid[b][i].item<bool>(), real) << b << "," << i;
      const int id = real ? want[i] : 0;
      EXPECT_TRUE(torch::allclose(tok.x[b][i], w[id] * std::sqrt(8.0))) << b << "," << i;
    }
  }
  tok.x.sum().backward();
  EXPECT_TRUE(enc->state_dict().at("embed_tokens.weight").grad().defined());
  auto frozen = make<vtla::Encoder>(yaml("freeze: true\n"));
  EXPECT_EQ(frozen->parameter_count(true), 0);
}

TEST_F(TextTest, VocabSizeBelowPieceCountIsAnError) {
  auto enc = make<vtla::Encoder>("type: encoder.text\ntokenizer: " + *model_ + "\nvocab_size: 10\nwidth: 4\n");
  vtla::Observation obs;
  obs.prompt = {"lift the can"};
  const std::string msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("vocab_size is 10"), std::string::npos) << msg;
  EXPECT_NE(msg.find(*model_), std::string::npos) << msg;
}

TEST_F(TextTest, LazyLoadingAndErrors) {
  // PaliGemma size on meta: no tokenizer file is read.
  auto big = make<vtla::Encoder>("type: encoder.text\ntokenizer: /nonexistent/paligemma.model\nvocab_size: 257152\nwidth: 2048\n",
                                 vtla::test::cpu_build(0, true));
  EXPECT_EQ(big->parameter_count(), int64_t{257152} * 2048);
  auto missing = make<vtla::Encoder>("type: encoder.text\ntokenizer: /nonexistent/paligemma.model\nwidth: 4\n");
  vtla::Observation obs;
  obs.prompt = {"lift the can"};
  std::string msg = error_of([&] { missing->encode(obs); });
  EXPECT_NE(msg.find("/nonexistent/paligemma.model"), std::string::npos) << msg;

  auto enc = make<vtla::Encoder>(yaml());
  vtla::Observation none;
  EXPECT_NE(error_of([&] { enc->encode(none); }).find("'prompt'"), std::string::npos);
  obs.prompt = {"a", "b"};
  obs.state = torch::zeros({3, 2});
  msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("2 prompts for batch 3"), std::string::npos) << msg;
}

TEST(CommittedTokenizer, TinyModelCoversTheBenchmarkCorpus) {
  const std::string dir = std::string(VTLA_SOURCE_DIR) + "/configs/tokenizers/";
  const std::vector<int> info = run_ints("info " + quote(dir + "tiny.model"));
  ASSERT_EQ(info.size(), 3u);
  EXPECT_LE(info[0], 512);  // encoder.text's default vocab_size
  EXPECT_EQ(spm_encode(dir + "tiny.model", "\n").size(), 1u);
  std::ifstream corpus(dir + "corpus.txt");
  std::string line;
  int lines = 0;
  while (std::getline(corpus, line) && lines < 8) {
    for (int id : spm_encode(dir + "tiny.model", line)) EXPECT_NE(id, info[2]) << line;
    ++lines;
  }
  EXPECT_EQ(lines, 8);
  // The plugin's default tokenizer path finds it through the config dirs.
  auto enc = make<vtla::Encoder>("type: encoder.text\nwidth: 4\n");
  vtla::Observation obs;
  obs.prompt = {"pick up the gum tin and place it on the plate"};
  const vtla::Tokens tok = enc->encode(obs);
  EXPECT_EQ(tok.x.sizes(), (std::vector<int64_t>{1, 48, 4}));
  EXPECT_EQ(tok.valid.sum().item<int64_t>(),
            static_cast<int64_t>(expected_ids(dir + "tiny.model", obs.prompt[0], 48).size()));
}

}  // namespace
