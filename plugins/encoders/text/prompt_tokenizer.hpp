#pragma once
// pi0's prompt tokenization over a SentencePiece model (openpi PaligemmaTokenizer): clean the
// prompt (strip surrounding whitespace; '_' and '\n' -> ' '), encode it with BOS, append the
// encoding of "\n", then truncate or pad with id 0 to max_length, with a mask of real tokens.
// SentencePiece is reached through vtla_text_spm.so (spm_shim.cpp says why); no LibTorch here.
#include <string>
#include <vector>

namespace vtla::text {

struct EncodedPrompt {
  std::vector<int> ids;     // max_length ids, 0-padded
  std::vector<bool> mask;   // true for real tokens
};

class PromptTokenizer {
 public:
  // Loads a SentencePiece .model; a missing or unreadable file is an Error naming it.
  explicit PromptTokenizer(const std::string& model_path);
  ~PromptTokenizer();
  PromptTokenizer(const PromptTokenizer&) = delete;
  PromptTokenizer& operator=(const PromptTokenizer&) = delete;

  static std::string clean(const std::string& prompt);
  EncodedPrompt encode(const std::string& prompt, int max_length) const;
  int piece_count() const;
  const std::string& path() const { return path_; }

 private:
  std::vector<int> raw_encode(const std::string& text) const;
  std::string path_;
  void* sp_ = nullptr;  // the shim's processor handle
};

}  // namespace vtla::text
