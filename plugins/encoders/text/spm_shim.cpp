// A C entry layer over libsentencepiece, built as its own library (vtla_text_spm.so beside the
// plugin) and dlopen'ed by encoder.text with RTLD_DEEPBIND. Why: Debian's libsentencepiece carries a
// private protobuf-lite 3.14 whose symbols are not hidden; in a process that already has LibTorch's
// libprotobuf 3.21 loaded, normal symbol binding sends SentencePiece's protobuf calls to 3.21 and
// loading a model aborts or crashes. Deep binding keeps SentencePiece on its own copy. Nothing
// C++ crosses this boundary; errors come back as text.
#include <sentencepiece_processor.h>

#include <cstring>
#include <string>
#include <vector>

namespace {
void put_error(char* err, int cap, const std::string& msg) {
  if (err && cap > 0) {
    std::strncpy(err, msg.c_str(), static_cast<size_t>(cap - 1));
    err[cap - 1] = '\0';
  }
}
}  // namespace

extern "C" {

__attribute__((visibility("default"))) void* vtla_spm_load(const char* path, char* err, int cap) {
  auto* sp = new sentencepiece::SentencePieceProcessor();
  const auto status = sp->Load(path);
  if (!status.ok()) {
    put_error(err, cap, status.ToString());
    delete sp;
    return nullptr;
  }
  return sp;
}

__attribute__((visibility("default"))) void vtla_spm_free(void* sp) {
  delete static_cast<sentencepiece::SentencePieceProcessor*>(sp);
}

__attribute__((visibility("default"))) int vtla_spm_piece_size(void* sp) {
  return static_cast<sentencepiece::SentencePieceProcessor*>(sp)->GetPieceSize();
}

__attribute__((visibility("default"))) int vtla_spm_bos_id(void* sp) {
  return static_cast<sentencepiece::SentencePieceProcessor*>(sp)->bos_id();
}

// Writes up to `cap` ids of `text` to `out`; returns the total count (which may exceed cap: call
// again with more room), or -1 with the message in `err`.
__attribute__((visibility("default"))) int vtla_spm_encode(void* sp, const char* text, int* out, int cap, char* err,
                                                           int err_cap) {
  std::vector<int> ids;
  const auto status = static_cast<sentencepiece::SentencePieceProcessor*>(sp)->Encode(text, &ids);
  if (!status.ok()) {
    put_error(err, err_cap, status.ToString());
    return -1;
  }
  for (size_t i = 0; i < ids.size() && static_cast<int>(i) < cap; ++i) out[i] = ids[i];
  return static_cast<int>(ids.size());
}

}  // extern "C"
