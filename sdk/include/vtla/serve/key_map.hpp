#pragma once
// A key map (configs/serve/*.yaml) turns the names a client sends into the policy's observation
// keys, so openpi's clients work unchanged (docs/deploy.md, "Key maps"):
//
//   format: vtla-key-map
//   keys:                          # client path -> policy key (images/<cam>, tactile/<group>, state, prompt)
//     observation/image: images/base
//     images/cam_high: images/base # a nested {"images": {"cam_high": ...}} is addressed by its path
//   ignore: [images/cam_low]       # accepted and dropped
//   passthrough: false             # true: policy keys sent under their own names are accepted too
//   resize_images: none            # none | pad: other image sizes are resized with padding
//
// Shipped maps: libero, aloha, vtla (the project's own names). No LibTorch in this header.
#include <string>
#include <utility>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::serve {

struct VTLA_API KeyMap {
  std::string source = "(identity)";                     // the file, for errors
  std::vector<std::pair<std::string, std::string>> keys;  // client path -> policy key, in file order
  std::vector<std::string> ignore;
  bool passthrough = true;
  bool resize_images = false;                             // resize_images: pad

  // The map's policy key for a client path: "" when the path is neither mapped nor (with
  // passthrough) a name in `policy_keys`; "-" when it is ignored.
  std::string policy_key(const std::string& client_path, const std::vector<std::string>& policy_keys) const;
  // The client path that feeds a policy key (the first mapped one; itself with passthrough).
  std::string client_key(const std::string& policy_key) const;

  // A file, or a shipped map's name (libero, aloha, vtla) looked up as serve/<name>.yaml in the
  // config directories. Errors name the file and key (format tag, unknown keys, a target that is not
  // a policy key form, two client paths on one target).
  static KeyMap load(const std::string& name_or_path);
  static KeyMap identity();  // passthrough only (what `vtla serve` uses without --map)
};

}  // namespace vtla::serve
