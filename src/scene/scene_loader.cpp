#include "scene/scene_loader.h"

#include <limits>
#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "scene/chain_reader.h"
#include "scene/deflector_bounds.h"
#include "scene/json/input_error.h"
#include "scene/json/json_document.h"
#include "scene/json/json_reader.h"
#include "scene/object_loader.h"
#include "scene/scene_limits.h"

namespace deflect {
namespace {

using nlohmann::json;

Camera read_camera(const JsonDocument& doc) {
  Camera c;
  if (!doc.json().contains("camera")) return c;
  ObjectReader r(doc, "/camera");
  const std::string type = r.string("type", "perspective");
  if (type == "perspective") {
    c.type = Camera::Type::Perspective;
    c.fov = r.number("fov", c.fov);
    if (!(c.fov > 0 && c.fov < 180)) fail_at(r.loc("fov"), "/camera/fov: must lie in (0, 180) degrees");
  } else if (type == "orthographic") {
    c.type = Camera::Type::Orthographic;
    c.height = r.number("height", c.height);
    if (!(c.height > 0)) fail_at(r.loc("height"), "/camera/height: must be positive");
  } else {
    fail_at(r.loc("type"),
            fmt::format("/camera/type: unknown camera \"{}\" (use \"perspective\" or \"orthographic\")", type));
  }
  c.position = r.vec3("position", c.position);
  c.look_at = r.vec3("look_at", c.look_at);
  c.up = r.vec3("up", c.up);
  r.finish();
  const Vec3 f = c.look_at - c.position;
  if (!(length(f) > 0)) fail_at(r.loc("look_at"), "/camera: position and look_at coincide");
  if (!std::isfinite(length(f)))
    fail_at(r.loc("position"), "/camera: position and look_at are too far apart (their distance overflows)");
  if (!(length(cross(normalize(f), normalize(c.up))) > 1e-9))
    fail_at(r.loc("up"), "/camera/up: must not be parallel to the viewing direction");
  return c;
}

Film read_film(const JsonDocument& doc, std::uint64_t max_memory) {
  Film f;
  if (!doc.json().contains("film")) return f;
  ObjectReader r(doc, "/film");
  f.width = r.integer("width", f.width);
  f.height = r.integer("height", f.height);
  f.spp = r.integer("spp", f.spp);
  r.finish();
  check_film_limits(f, r, max_memory);
  return f;
}

std::vector<Light> read_lights(const JsonDocument& doc, const Camera& camera) {
  std::vector<Light> lights;
  if (!doc.json().contains("lights")) {
    // No lights given: a point light at the camera, bright enough to give unit
    // irradiance at the point the camera looks at.
    const double d = length(camera.look_at - camera.position);
    lights.push_back({Light::Type::Point, camera.position, {}, splat<3>(d * d)});
    return lights;
  }
  const auto items = read_array_size(doc, "/lights");
  for (std::size_t k = 0; k < items; ++k) {
    ObjectReader r(doc, fmt::format("/lights/{}", k));
    Light l;
    const std::string type = r.required_string("type");
    if (type == "point") {
      l.type = Light::Type::Point;
      l.position = r.required_vec3("position");
    } else if (type == "directional") {
      l.type = Light::Type::Directional;
      l.direction = r.required_vec3("direction");
      if (!(length(l.direction) > 0)) fail_at(r.loc("direction"), r.pointer("direction") + ": must not be zero");
    } else {
      fail_at(r.loc("type"), fmt::format("{}: unknown light \"{}\" (use \"point\" or \"directional\")",
                                         r.pointer("type"), type));
    }
    l.intensity = r.vec3("intensity", l.intensity);
    r.finish();
    lights.push_back(l);
  }
  return lights;
}

void check_bound(const Deflector& d, const std::string& where, const SourceLoc& loc, const LoadOptions& options,
                 std::vector<std::string>& warnings) {
  if (!d.folds_over()) return;
  const StrengthText text = strength_text(d.strength());
  const std::string what = fmt::format(
      "{}: |G|/R = {} breaks the bound |G| < (3 sqrt 3 / 8) R = {} R, so space folds over itself", where,
      text.strength, text.bound);
  if (!options.allow_foldover)
    fail_at(loc, what + "; lower the gravity, enlarge the radius, or pass --allow-foldover");
  warnings.push_back(loc.str() + ": warning: " + what + " (rendering anyway: --allow-foldover)");
}

std::vector<Deflector> read_deflectors(const JsonDocument& doc, const LoadOptions& options,
                                       std::vector<std::string>& warnings) {
  std::vector<Deflector> out;
  if (!doc.json().contains("deflectors")) return out;
  const auto items = read_array_size(doc, "/deflectors");
  for (std::size_t k = 0; k < items; ++k) {
    const std::string where = fmt::format("/deflectors/{}", k);
    ObjectReader r(doc, where);
    const std::string type = r.string("type", "deflector");
    if (type == "chain") {
      for (const Deflector& d : read_chain<3>(r, where, kMaxDeflectors - std::min(kMaxDeflectors, out.size())))
        out.push_back(d);
    } else if (type == "deflector") {
      Deflector d;
      d.center = r.required_vec3("center");
      d.gravity = r.required_vec3("gravity");
      d.radius = r.required_number("radius");
      r.finish();
      if (!(d.radius > 0)) fail_at(r.loc("radius"), where + "/radius: must be positive");
      if (const auto problem = deflector_bounds_problem(d))
        fail_at(r.loc(problem->key), where + "/" + problem->key + ": " + problem->what);
      check_bound(d, where, r.loc("gravity"), options, warnings);
      out.push_back(d);
    } else {
      fail_at(r.loc("type"),
              fmt::format("{}/type: unknown deflector type \"{}\" (use \"deflector\" or \"chain\")", where, type));
    }
    check_deflector_count(out.size(), r);
  }
  return out;
}

LoadedScene build(JsonDocument& doc, const std::filesystem::path& base_dir, const LoadOptions& options) {
  for (const auto& assignment : options.overrides) doc.apply_override(assignment);
  const std::pair<const char*, std::optional<int>> film_flags[] = {
      {"width", options.film_width}, {"height", options.film_height}, {"spp", options.film_spp}};
  for (const auto& [key, value] : film_flags) {
    if (!value) continue;
    if (!doc.json().contains("film")) doc.json()["film"] = json::object();
    doc.apply_override(fmt::format("film/{}={}", key, *value), fmt::format("--{} {}", key, *value));
  }
  LoadedScene loaded;
  Scene& s = loaded.scene;
  ObjectReader root(doc, "");
  // Sections are read by their own functions; mark them here so finish() only
  // complains about keys nobody knows.
  for (const char* key : {"camera", "film", "objects", "lights", "deflectors"}) root.ignore(key);
  (void)root.string("description", "");
  if (root.has("tolerance")) {
    const double t = root.number("tolerance", 0.0);
    if (!(t > 0)) fail_at(root.loc("tolerance"), "/tolerance: must be a positive length in world units");
    s.tolerance = t;
  }
  s.background = root.vec3("background", s.background);
  const int max_pieces = root.integer("max_pieces_per_ray", static_cast<int>(s.max_pieces_per_ray));
  if (max_pieces < 1) fail_at(root.loc("max_pieces_per_ray"), "/max_pieces_per_ray: must be at least 1");
  s.max_pieces_per_ray = static_cast<std::size_t>(max_pieces);
  root.finish();

  s.camera = read_camera(doc);
  s.film = read_film(doc, options.film_memory ? options.max_memory : std::numeric_limits<std::uint64_t>::max());
  s.lights = read_lights(doc, s.camera);
  try {
    s.field = DeflectorField(read_deflectors(doc, options, loaded.warnings));
  } catch (const TooManyOverlaps& e) {
    fail_at(doc.location("/deflectors"), std::string("/deflectors: ") + e.what());
  }
  s.objects = read_objects(doc, base_dir, &s.volumes, options.max_memory, &loaded.warnings, &loaded.inputs);
  loaded.json = doc.json().dump();
  return loaded;
}

}  // namespace

LoadedScene load_scene_text(std::string text, const std::string& name, const std::filesystem::path& base_dir,
                            const LoadOptions& options) {
  JsonDocument doc = JsonDocument::parse(std::move(text), name);
  return build(doc, base_dir, options);
}

bool names_standard_input(const std::filesystem::path& file) {
  return file == "-" || file == "/dev/stdin" || file == "/dev/fd/0" || file == "/proc/self/fd/0";
}

LoadedScene load_scene(const std::filesystem::path& file, const LoadOptions& options) {
  JsonDocument doc = JsonDocument::load(file);
  // Relative files are the scene file's neighbours; a scene that comes down
  // a pipe ("-", /dev/stdin) has no folder of its own, so they are the
  // current folder's (they were looked for in /dev).
  std::error_code ec;
  const bool piped = names_standard_input(file) || !std::filesystem::is_regular_file(file, ec);
  LoadedScene loaded = build(doc, piped ? std::filesystem::current_path(ec) : file.parent_path(), options);
  if (file != "-") loaded.inputs.insert(loaded.inputs.begin(), file);
  return loaded;
}

}  // namespace deflect
