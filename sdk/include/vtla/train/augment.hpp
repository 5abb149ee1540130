#pragma once
// Camera augmentation while training (docs/training.md, "Augmentation"), as openpi applies it:
// non-wrist cameras are cropped to `crop_scale` of each side at a random offset, rotated by a
// random angle within +-rotate_deg about the crop's centre and resized back (one affine warp,
// bilinear, black outside); every camera then gets colour jitter: brightness, contrast and
// saturation factors uniform in [1 - x, 1 + x], applied in that order. Tactile images are never
// augmented. Draws come from a caller's generator, so a run's augmentation is fixed by its seed.
#include <cstdint>
#include <random>

#include "vtla/export.hpp"
#include "vtla/train/recipe.hpp"

namespace vtla::train {

struct VTLA_API AugmentDraw {
  double crop = 1.0;                 // fraction of each side kept
  double offset_x = 0.5, offset_y = 0.5;  // where the crop sits in the free room, 0..1
  double angle_deg = 0.0;
  double brightness = 1.0, contrast = 1.0, saturation = 1.0;
};

// One image's random parameters (identity when the spec is disabled).
VTLA_API AugmentDraw draw_augmentation(const AugmentSpec& spec, bool wrist, std::mt19937_64& rng);

// Applies `draw` to an RGB image, H x W x 3 uint8 rows top first, writing H x W x 3 to `dst`
// (which may not alias `src`).
VTLA_API void augment_image(const uint8_t* src, int height, int width, const AugmentDraw& draw, uint8_t* dst);

}  // namespace vtla::train
