// Captions of a corpus image, from templates over what is visible: each object's phrase (size,
// colour, material, shape: "a small red metal sphere"), counts, the surface, spatial relations
// that hold in the picture (vl_relation_holds on the rendered camera), the left-to-right order,
// size comparisons, the light and the viewpoint. An object is referred to ("the red sphere") only
// when that phrase fits no other object of the image. Every caption names at least one palette
// colour. Lower case, no final period, as image-text corpora mostly are.
#include <algorithm>
#include <random>
#include <set>
#include <tuple>

#include "synth/vl_tables.hpp"
#include "vtla/core/error.hpp"
#include "vtla/synth/objtac.hpp"
#include "vtla/synth/vl_corpus.hpp"

namespace vtla::synth {

using namespace vl;

namespace {

const char* const kCount[] = {"no", "one", "two", "three", "four"};

std::string article(const std::string& np) {
  const char c = np.empty() ? 'x' : np[0];
  return (c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' ? "an " : "a ") + np;
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return s;
}

const std::string& colour_name(int c) { return colours()[static_cast<size_t>(c)].name; }

// The words of one image's objects, drawn once per caption set so that one object keeps its noun.
struct Words {
  std::string noun, plural, size, finish;  // finish: colour with the material ("red metal")
  std::string colour, partner;
};

Words words(const VlObject& o, std::mt19937_64& r) {
  Words w;
  const Shape& sh = shapes()[static_cast<size_t>(o.shape)];
  size_t i = 0;
  if (sh.names.size() > 1 && uniform(r) >= 0.6) i = 1 + static_cast<size_t>(below(r, static_cast<int>(sh.names.size()) - 1));
  w.noun = sh.names[i], w.plural = sh.plurals[i];
  if (o.shape == kBox && o.cube) w.noun = "cube", w.plural = "cubes";
  w.size = o.size == 0 ? (uniform(r) < 0.8 ? "small" : "little") : o.size == 2 ? (uniform(r) < 0.8 ? "large" : "big")
                                                             : (uniform(r) < 0.15 ? "medium-sized" : "");
  w.colour = colour_name(o.colour);
  w.partner = colour_name(colours()[static_cast<size_t>(o.colour)].partner);
  const bool alt = uniform(r) < 0.35;
  switch (o.material) {
    case kMatte: w.finish = "matte " + w.colour; break;
    case kShiny: w.finish = (alt ? "glossy " : "shiny ") + w.colour; break;
    case kMetal: w.finish = alt ? "metallic " + w.colour : w.colour + " metal"; break;
    case kStriped: w.finish = alt ? w.colour + " striped" : w.colour + " and " + w.partner + " striped"; break;
    case kCheckered: w.finish = alt ? w.colour + " checkered" : w.colour + " and " + w.partner + " checkered"; break;
    default: w.finish = alt ? w.colour + " dotted" : w.colour + " polka-dot"; break;
  }
  return w;
}

std::string full(const Words& w) { return (w.size.empty() ? "" : w.size + " ") + w.finish + " " + w.noun; }
std::string brief(const Words& w) { return w.colour + " " + w.noun; }

std::string material_clause(const VlObject& o, const Words& w) {
  switch (o.material) {
    case kMatte: return article(w.noun) + " with a matte " + w.colour + " finish";
    case kShiny: return article(w.noun) + " with a shiny " + w.colour + " surface";
    case kMetal: return article(w.noun) + " made of " + w.colour + " metal";
    case kStriped: return article(w.noun) + " with " + w.colour + " and " + w.partner + " stripes";
    case kCheckered: return article(w.noun) + " with a " + w.colour + " and " + w.partner + " checkered pattern";
    default: return article(w.colour + " " + w.noun) + " with " + w.partner + " dots";
  }
}

std::string light_words(const VlLighting& L) {
  if (L.tint == 1) return "in warm light";
  if (L.tint == 2) return "in cool bluish light";
  if (L.brightness() < 0.8) return "in dim light";
  if (L.brightness() > 1.35) return "in bright light";
  return "";
}

std::string view_words(const VlCamera& c) {
  if (c.elevation_deg >= 62) return "seen from above";
  if (c.elevation_deg <= 30) return "seen from a low angle";
  return "";
}

}  // namespace

std::string vl_object_phrase(const VlObject& o) {
  std::mt19937_64 r(0);
  Words w = words(o, r);
  // The canonical, most detailed form: first synonym, the size word, colour, the material's long form.
  const Shape& sh = shapes()[static_cast<size_t>(o.shape)];
  w.noun = (o.shape == kBox && o.cube) ? "cube" : sh.names[0];
  w.size = o.size == 0 ? "small" : o.size == 2 ? "large" : "";
  switch (o.material) {
    case kMatte: w.finish = "matte " + w.colour; break;
    case kShiny: w.finish = "shiny " + w.colour; break;
    case kMetal: w.finish = w.colour + " metal"; break;
    case kStriped: w.finish = w.colour + " and " + w.partner + " striped"; break;
    case kCheckered: w.finish = w.colour + " and " + w.partner + " checkered"; break;
    default: w.finish = w.colour + " polka-dot"; break;
  }
  return full(w);
}

std::vector<std::string> vl_captions(const VlScene& s, const std::vector<VlView>& views, uint64_t seed) {
  const size_t n = s.objects.size();
  if (n == 0 || n > 4) throw Error("vl-corpus", "captions need 1-4 objects, got " + std::to_string(n));
  if (views.size() != n) throw Error("vl-corpus", "captions need one view per object");
  std::mt19937_64 r(derive_seed(seed, 3));
  std::vector<Words> w;
  for (const VlObject& o : s.objects) w.push_back(words(o, r));
  const std::string surface = vl_surfaces()[static_cast<size_t>(s.surface)];
  const std::string light = light_words(s.light), view = view_words(s.camera);

  // Referring phrases: "red sphere" when no other object is a red sphere, else the full phrase
  // when that is unique, else none (the object is not named in relations).
  auto key_short = [&](size_t i) { const VlObject& o = s.objects[i]; return std::make_tuple(o.colour, o.shape, o.cube); };
  auto key_full = [&](size_t i) { const VlObject& o = s.objects[i]; return std::make_tuple(o.colour, o.shape, o.cube, o.size, o.material); };
  std::vector<std::string> ref(n);
  for (size_t i = 0; i < n; ++i) {
    bool su = true, fu = true;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      su = su && key_short(i) != key_short(j);
      fu = fu && key_full(i) != key_full(j);
    }
    ref[i] = su ? brief(w[i]) : fu ? full(w[i]) : "";
  }
  // Left to right.
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return views[a].u < views[b].u; });
  std::vector<std::string> fulls, briefs;
  for (size_t i : order) fulls.push_back(article(full(w[i]))), briefs.push_back(article(brief(w[i])));

  std::string first;
  std::vector<std::string> pool;
  if (n == 1) {
    const VlObject& o = s.objects[0];
    const VlView& v = views[0];
    first = article(full(w[0])) + " on a " + surface;
    pool.push_back("a photo of " + article(full(w[0])));
    pool.push_back(article(brief(w[0])));
    pool.push_back(material_clause(o, w[0]));
    const std::string where = v.u < 0.38 ? "on the left" : v.u > 0.62 ? "on the right" : "in the middle";
    pool.push_back(article(brief(w[0])) + " " + where + " of the picture");
    if (!light.empty()) pool.push_back(article(full(w[0])) + " " + light);
    if (!view.empty()) pool.push_back(article(brief(w[0])) + " " + view);
    pool.push_back("a single " + brief(w[0]) + " on a " + surface);
  } else {
    const std::string count = kCount[n];
    first = count + " objects: " + join(fulls);
    // Relations that hold, between objects with a referring phrase.
    struct Rel { size_t a, b; VlRelation rel; };
    std::vector<Rel> rels;
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b) {
        if (a == b || ref[a].empty() || ref[b].empty()) continue;
        for (VlRelation rel : {VlRelation::LeftOf, VlRelation::RightOf, VlRelation::InFrontOf, VlRelation::Behind})
          if (vl_relation_holds(rel, views[a], views[b])) rels.push_back({a, b, rel});
      }
    for (int k = 0; k < 2 && !rels.empty(); ++k) {
      const size_t pick = static_cast<size_t>(below(r, static_cast<int>(rels.size())));
      const Rel x = rels[pick];
      rels.erase(rels.begin() + static_cast<std::ptrdiff_t>(pick));
      std::string words = vl_relation_words(x.rel);
      const int form = below(r, 3);
      if (form == 0) pool.push_back(article(ref[x.a]) + " " + words + " " + article(ref[x.b]));
      else {
        if (form == 2 && (x.rel == VlRelation::LeftOf || x.rel == VlRelation::RightOf)) words = "to the " + words;
        pool.push_back("the " + ref[x.a] + " is " + words + " the " + ref[x.b]);
      }
    }
    std::vector<std::string> colour_list;
    for (size_t i : order) colour_list.push_back(w[i].colour);
    pool.push_back(count + " objects on a " + surface + ": " + join(briefs));
    pool.push_back(join(briefs) + (light.empty() ? "" : " " + light));
    bool ordered = true;
    for (size_t k = 0; k + 1 < n; ++k) ordered = ordered && vl_relation_holds(VlRelation::LeftOf, views[order[k]], views[order[k + 1]]);
    if (ordered) pool.push_back("from left to right: " + join(briefs));
    // Size comparisons: bounding radii at least 1.6x apart.
    std::vector<std::pair<size_t, size_t>> bigger;
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b)
        if (a != b && !ref[a].empty() && !ref[b].empty() && s.objects[a].radius >= 1.6 * s.objects[b].radius) bigger.push_back({a, b});
    if (!bigger.empty()) {
      const auto [a, b] = bigger[static_cast<size_t>(below(r, static_cast<int>(bigger.size())))];
      pool.push_back(below(r, 2) ? "the " + ref[a] + " is larger than the " + ref[b] : "the " + ref[b] + " is smaller than the " + ref[a]);
    }
    // All one shape, or all one colour.
    bool same_shape = true, same_colour = true;
    for (size_t i = 1; i < n; ++i) {
      same_shape = same_shape && s.objects[i].shape == s.objects[0].shape && s.objects[i].cube == s.objects[0].cube;
      same_colour = same_colour && s.objects[i].colour == s.objects[0].colour;
    }
    if (same_shape) {
      std::vector<std::string> each;
      for (size_t i : order) each.push_back("one " + w[i].colour);
      pool.push_back(count + " " + w[0].plural + ", " + join(each));
    }
    if (same_colour) {
      std::vector<std::string> nouns;
      for (size_t i : order) nouns.push_back(article(w[i].noun));
      pool.push_back(count + " " + w[0].colour + " objects: " + join(nouns));
    }
    // The object nearest the camera, when it is clearly in front of all the others.
    for (size_t a = 0; a < n; ++a) {
      if (ref[a].empty()) continue;
      bool front = true;
      for (size_t b = 0; b < n; ++b) front = front && (a == b || vl_relation_holds(VlRelation::InFrontOf, views[a], views[b]));
      if (front) pool.push_back("the " + ref[a] + " is closest to the camera");
    }
    if (!view.empty()) pool.push_back(join(briefs) + " " + view);
  }
  // The first caption, then 2-4 of the others in a seeded order.
  for (size_t i = pool.size(); i > 1; --i) std::swap(pool[i - 1], pool[static_cast<size_t>(r() % i)]);
  const size_t want = 3 + static_cast<size_t>(below(r, 3));
  std::vector<std::string> out{first};
  std::set<std::string> seen{first};
  for (const std::string& c : pool)
    if (out.size() < want && seen.insert(c).second) out.push_back(c);
  return out;
}

}  // namespace vtla::synth
