#include "prompt_tokenizer.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>

#include "vtla/core/error.hpp"

namespace vtla::text {

namespace {

// The shim's entry points, resolved once from vtla_text_spm.so next to this plugin.
struct Shim {
  void* (*load)(const char*, char*, int) = nullptr;
  void (*free)(void*) = nullptr;
  int (*piece_size)(void*) = nullptr;
  int (*bos_id)(void*) = nullptr;
  int (*encode)(void*, const char*, int*, int, char*, int) = nullptr;
};

const Shim& shim() {
  static const Shim s = [] {
    Dl_info info{};
    dladdr(reinterpret_cast<void*>(&shim), &info);
    const std::string path =
        (std::filesystem::path(info.dli_fname ? info.dli_fname : ".").parent_path() / "vtla_text_spm.so").string();
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
    if (!h) throw Error("encoder.text", "cannot load the SentencePiece shim " + path + ": " + dlerror());
    Shim r;
    r.load = reinterpret_cast<decltype(r.load)>(dlsym(h, "vtla_spm_load"));
    r.free = reinterpret_cast<decltype(r.free)>(dlsym(h, "vtla_spm_free"));
    r.piece_size = reinterpret_cast<decltype(r.piece_size)>(dlsym(h, "vtla_spm_piece_size"));
    r.bos_id = reinterpret_cast<decltype(r.bos_id)>(dlsym(h, "vtla_spm_bos_id"));
    r.encode = reinterpret_cast<decltype(r.encode)>(dlsym(h, "vtla_spm_encode"));
    if (!r.load || !r.free || !r.piece_size || !r.bos_id || !r.encode)
      throw Error("encoder.text", "the SentencePiece shim " + path + " lacks its entry points");
    return r;
  }();
  return s;
}

}  // namespace

PromptTokenizer::PromptTokenizer(const std::string& model_path) : path_(model_path) {
  char err[512] = {0};
  sp_ = shim().load(model_path.c_str(), err, sizeof err);
  if (!sp_) throw Error("tokenizer " + model_path, std::string("cannot load the SentencePiece model: ") + err);
  if (shim().bos_id(sp_) < 0) {
    shim().free(sp_);
    throw Error("tokenizer " + model_path, "the SentencePiece model has no BOS piece");
  }
}

PromptTokenizer::~PromptTokenizer() {
  if (sp_) shim().free(sp_);
}

std::string PromptTokenizer::clean(const std::string& prompt) {
  const char* ws = " \t\n\r\v\f";
  const size_t begin = prompt.find_first_not_of(ws);
  if (begin == std::string::npos) return "";
  std::string s = prompt.substr(begin, prompt.find_last_not_of(ws) - begin + 1);
  std::replace(s.begin(), s.end(), '_', ' ');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

std::vector<int> PromptTokenizer::raw_encode(const std::string& text) const {
  std::vector<int> ids(64);
  char err[512] = {0};
  int n = shim().encode(sp_, text.c_str(), ids.data(), static_cast<int>(ids.size()), err, sizeof err);
  if (n > static_cast<int>(ids.size())) {
    ids.resize(static_cast<size_t>(n));
    n = shim().encode(sp_, text.c_str(), ids.data(), n, err, sizeof err);
  }
  if (n < 0) throw Error("tokenizer " + path_, "cannot encode '" + text + "': " + err);
  ids.resize(static_cast<size_t>(n));
  return ids;
}

EncodedPrompt PromptTokenizer::encode(const std::string& prompt, int max_length) const {
  std::vector<int> ids{shim().bos_id(sp_)};
  const std::vector<int> body = raw_encode(clean(prompt));
  const std::vector<int> newline = raw_encode("\n");
  ids.insert(ids.end(), body.begin(), body.end());
  ids.insert(ids.end(), newline.begin(), newline.end());
  const size_t n = std::min(ids.size(), static_cast<size_t>(max_length));
  EncodedPrompt out;
  out.ids.assign(static_cast<size_t>(max_length), 0);
  out.mask.assign(static_cast<size_t>(max_length), false);
  std::copy(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(n), out.ids.begin());
  std::fill(out.mask.begin(), out.mask.begin() + static_cast<std::ptrdiff_t>(n), true);
  return out;
}

int PromptTokenizer::piece_count() const { return shim().piece_size(sp_); }

}  // namespace vtla::text
