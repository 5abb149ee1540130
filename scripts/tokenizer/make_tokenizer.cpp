// Trains the SDK's tiny SentencePiece tokenizer (configs/tokenizers/tiny.model) from a corpus of
// task prompts with the SentencePiece trainer library. Independent of the SDK: build and run it with
// scripts/tokenizer/make_tiny_tokenizer.sh (which also trains configs/tokenizers/vl.model from the
// vision-language captions with the same settings). Gemma-like settings: BPE, identity normalisation,
// "\n" as a user-defined piece, byte fallback (no prompt is ever <unk>), digits split, no dummy
// prefix, ids pad 0 / eos 1 / bos 2 / unk 3 as Gemma's.
//   make_tokenizer <corpus.txt> <output prefix> [vocab_size]
#include <sentencepiece_trainer.h>

#include <iostream>
#include <string>
#include <unordered_map>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: make_tokenizer <corpus.txt> <output prefix> [vocab_size]\n";
    return 2;
  }
  const std::unordered_map<std::string, std::string> kwargs = {
      {"input", argv[1]},
      {"model_prefix", argv[2]},
      {"vocab_size", argc > 3 ? argv[3] : "512"},
      {"model_type", "bpe"},
      {"character_coverage", "1.0"},
      {"normalization_rule_name", "identity"},
      {"add_dummy_prefix", "false"},
      {"remove_extra_whitespaces", "false"},
      {"split_digits", "true"},
      {"byte_fallback", "true"},
      {"hard_vocab_limit", "false"},
      {"user_defined_symbols", "\n"},
      {"pad_id", "0"}, {"eos_id", "1"}, {"bos_id", "2"}, {"unk_id", "3"},
      {"num_threads", "1"},
      {"minloglevel", "1"},
  };
  const auto status = sentencepiece::SentencePieceTrainer::Train(kwargs);
  if (!status.ok()) {
    std::cerr << "make_tokenizer: " << status.ToString() << "\n";
    return 1;
  }
  std::cout << "wrote " << argv[2] << ".model and " << argv[2] << ".vocab\n";
  return 0;
}
