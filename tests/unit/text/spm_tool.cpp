// SentencePiece helper for test_text_encoder, run as a separate process: the test process loads
// LibTorch (and its libprotobuf), and linking libsentencepiece into the same executable crashes at
// start-up on Debian 12 (its protobuf symbols interpose libprotobuf's). The plugin is fine: it is
// dlopen'ed after LibTorch. Modes:
//   spm_tool train <corpus> <prefix> <vocab>   SentencePieceTrainer::Train (BPE, "\n" user piece)
//   spm_tool info <model>                      "<piece count> <bos id> <unk id>"
//   spm_tool encode <model> <text>             the processor's ids of <text>, space separated
#include <sentencepiece_processor.h>
#include <sentencepiece_trainer.h>

#include <iostream>
#include <string>
#include <unordered_map>
#include <vector>

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "train" && argc == 5) {
    const std::unordered_map<std::string, std::string> kwargs = {
        {"input", argv[2]}, {"model_prefix", argv[3]}, {"vocab_size", argv[4]}, {"model_type", "bpe"},
        {"user_defined_symbols", "\n"}, {"hard_vocab_limit", "false"}, {"num_threads", "1"}, {"minloglevel", "2"}};
    const auto status = sentencepiece::SentencePieceTrainer::Train(kwargs);
    if (!status.ok()) std::cerr << status.ToString() << "\n";
    return status.ok() ? 0 : 1;
  }
  sentencepiece::SentencePieceProcessor sp;
  if (argc < 3 || !sp.Load(argv[2]).ok()) return 2;
  if (mode == "info") {
    std::cout << sp.GetPieceSize() << " " << sp.bos_id() << " " << sp.unk_id() << "\n";
    return 0;
  }
  if (mode == "encode" && argc == 4) {
    std::vector<int> ids;
    if (!sp.Encode(argv[3], &ids).ok()) return 1;
    for (int id : ids) std::cout << id << " ";
    std::cout << "\n";
    return 0;
  }
  return 2;
}
