#include "volume/volume_loader.h"

#include <fmt/format.h>

#include <new>

#include <cmath>
#include <fstream>
#include <sstream>

#include "scene/json/input_error.h"
#include "volume/volume_readers.h"
#include "volume/voxelizer.h"

namespace deflect {
namespace {

const JsonDocument& doc_of(const ObjectReader& r) { return r.document(); }

std::filesystem::path resolve(const std::filesystem::path& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? p : base_dir / p;
}

RawVolumeSpec read_raw_spec(ObjectReader& raw) {
  RawVolumeSpec spec;
  const std::string at = raw.pointer("dimensions");
  (void)raw.required("dimensions");
  if (read_array_size(doc_of(raw), at) != 3) raw.fail("dimensions", "expected 3 whole numbers [nx, ny, nz]");
  for (int a = 0; a < 3; ++a) {
    spec.size[a] = read_integer(doc_of(raw), at + "/" + std::to_string(a));
    if (spec.size[a] < 2) raw.fail("dimensions", "every dimension must be at least 2");
  }
  const std::string type = raw.required_string("type");
  const auto scalar = scalar_from_name(type);
  if (!scalar) raw.fail("type", fmt::format("unknown voxel type \"{}\" (use {})", type, scalar_names()));
  spec.type = *scalar;
  const std::string endian = raw.string("endian", "little");
  if (endian != "little" && endian != "big") raw.fail("endian", "must be \"little\" or \"big\"");
  spec.endian = endian == "little" ? Endian::Little : Endian::Big;
  spec.spacing = raw.vec3("spacing", spec.spacing);
  for (int a = 0; a < 3; ++a)
    if (!(spec.spacing[a] > 0)) raw.fail("spacing", "voxel sizes must be positive");
  spec.origin = raw.vec3("origin", spec.origin);
  // A number, not a JSON int: headers past 2 GiB (a raw dump after a large preamble) are fine.
  const double header = raw.number("header_bytes", 0);
  if (!(header >= 0 && header <= 0x1p53) || header != std::floor(header))
    raw.fail("header_bytes", "must be a whole number of bytes >= 0");
  spec.header_bytes = static_cast<std::uint64_t>(header);
  raw.finish();
  return spec;
}

std::shared_ptr<const VolumeGrid> read_voxelized(ObjectReader& r, const ShapeReader& read_shape,
                                                 const VolumeReadOptions& options) {
  ObjectReader source(doc_of(r), r.pointer("source"));
  ObjectReader spec_reader(doc_of(r), source.pointer("voxelize"));
  (void)source.required("voxelize");
  source.finish();
  ObjectReader shape_reader(doc_of(r), spec_reader.pointer("shape"));
  (void)spec_reader.required("shape");
  const ShapePtr shape = read_shape(shape_reader);
  shape_reader.finish();
  if (!shape->has_inside())
    spec_reader.fail("shape", "an open mesh (some edges belong to one triangle) has no inside to voxelize");
  VoxelizeSpec spec;
  spec.resolution = spec_reader.integer("resolution", spec.resolution);
  if (spec.resolution < 2 || spec.resolution > 2048) spec_reader.fail("resolution", "must lie in 2..2048");
  spec.softness = spec_reader.number("softness", spec.softness);
  if (!(spec.softness >= 0)) spec_reader.fail("softness", "must not be negative");
  try {
    if (spec_reader.has("min") || spec_reader.has("max")) {
      spec.region = {spec_reader.required_vec3("min"), spec_reader.required_vec3("max")};
      for (int a = 0; a < 3; ++a)
        if (!(spec.region.lo[a] < spec.region.hi[a])) spec_reader.fail("max", "must exceed min in every coordinate");
    } else {
      spec.region = voxelize_region(*shape, spec.resolution, 2.0 + spec.softness);
    }
    spec_reader.finish();
    try {
      check_volume_memory("voxelize", voxelize_size(spec), options);
    } catch (const VolumeFileError& e) {
      spec_reader.fail("resolution", e.what());
    }
    return std::make_shared<const VolumeGrid>(voxelize(*shape, spec));
  } catch (const std::invalid_argument& e) {
    fail_at(r.loc("source"), r.pointer("source") + "/voxelize: " + e.what());
  }
}

std::vector<double> numbers_at(const ObjectReader& r, const std::string& at, std::size_t n, const char* shape) {
  if (read_array_size(doc_of(r), at) != n)
    fail_at(doc_of(r).location(at), fmt::format("{}: expected {}", at, shape));
  std::vector<double> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(read_number(doc_of(r), at + "/" + std::to_string(k)));
  return out;
}

// Points come in order of value (equal values make a step): a list out of
// order is more likely a typing slip than a wish to have it sorted.
void check_in_order(const ObjectReader& tf, const std::string& point, double value, double before) {
  if (value < before)
    fail_at(doc_of(tf).location(point + "/0"),
            fmt::format("{}: value {} comes after {}; list the points in order of value", point, value, before));
}

std::vector<ColorPoint> read_colors(ObjectReader& tf) {
  std::vector<ColorPoint> out;
  const std::string at = tf.pointer("color");
  (void)tf.required("color");
  for (std::size_t k = 0, n = read_array_size(doc_of(tf), at); k < n; ++k) {
    const std::string point = fmt::format("{}/{}", at, k);
    const auto v = numbers_at(tf, point, 4, "[value, r, g, b]");
    if (!out.empty()) check_in_order(tf, point, v[0], out.back().value);
    out.push_back({v[0], {{v[1], v[2], v[3]}}});
  }
  return out;
}

std::vector<OpacityPoint> read_opacities(ObjectReader& tf) {
  std::vector<OpacityPoint> out;
  const std::string at = tf.pointer("opacity");
  (void)tf.required("opacity");
  for (std::size_t k = 0, n = read_array_size(doc_of(tf), at); k < n; ++k) {
    const std::string point = fmt::format("{}/{}", at, k);
    const auto v = numbers_at(tf, point, 2, "[value, alpha]");
    if (!out.empty()) check_in_order(tf, point, v[0], out.back().value);
    out.push_back({v[0], v[1]});
  }
  return out;
}

// Maps points from their own value span onto [lo, hi] (ParaView maps are often 0..1).
template <typename Point>
void rescale(std::vector<Point>& points, double from_lo, double from_hi, double lo, double hi) {
  const double span = from_hi - from_lo;
  for (Point& p : points) p.value = lo + (span > 0 ? (p.value - from_lo) / span : 0.0) * (hi - lo);
}

// `over_data_range`: set when the function is a preset placed over the data's
// own range (none given, a preset's name, or a preset without "range" or
// its own "opacity").
TransferFunction read_transfer(ObjectReader& r, const VolumeGrid& grid, const std::filesystem::path& base_dir,
                               bool& over_data_range) {
  const char* key = "transfer_function";
  over_data_range = true;
  const nlohmann::json* value = r.find(key);
  std::string known;
  for (const char* p : kTransferPresets) known += fmt::format("{}\"{}\"", known.empty() ? "" : ", ", p);
  TransferFunction tf;
  if (!value) {
    transfer_preset("grey", grid.min_value(), grid.max_value(), tf);
    return tf;
  }
  if (value->is_string()) {
    const std::string name = r.string(key, "");
    if (!transfer_preset(name, grid.min_value(), grid.max_value(), tf))
      r.fail(key, fmt::format("unknown preset \"{}\" (use {})", name, known));
    return tf;
  }
  ObjectReader t(doc_of(r), r.pointer(key));
  double lo = grid.min_value(), hi = grid.max_value();
  const bool ranged = t.has("range");
  over_data_range = !ranged && t.has("preset") && !t.has("opacity");
  if (ranged) {
    const auto range = numbers_at(t, t.pointer("range"), 2, "[low, high]");
    lo = range[0], hi = range[1];
    if (!(lo < hi)) t.fail("range", "the low value must be below the high one");
  }
  std::vector<ColorPoint> colors;
  std::vector<OpacityPoint> opacities;
  const int sources = t.has("preset") + t.has("paraview") + t.has("color");
  if (sources != 1) fail_at(r.loc(key), r.pointer(key) + ": give exactly one of \"preset\", \"paraview\" or \"color\"");
  try {
    if (t.has("preset")) {
      const std::string name = t.string("preset", "");
      if (!transfer_preset(name, lo, hi, tf)) t.fail("preset", fmt::format("unknown preset \"{}\" (use {})", name, known));
      colors = tf.color_points();
      opacities = tf.opacity_points();
    } else if (t.has("paraview")) {
      const std::filesystem::path file = resolve(base_dir, t.string("paraview", ""));
      std::ifstream in(file);
      if (!in) t.fail("paraview", fmt::format("{}: cannot open the colour map file", file.string()));
      std::stringstream text;
      text << in.rdbuf();
      ParaViewColorMap map;
      try {
        map = parse_paraview_colormap(text.str(), t.string("name", ""));
      } catch (const std::invalid_argument& e) {
        t.fail("paraview", fmt::format("{}: {}", file.string(), e.what()));
      }
      colors = map.colors;
      opacities = map.opacities;
      if (ranged) {
        // Colour and opacity share one span, as in ParaView's "rescale to range".
        double from_lo = colors.front().value, from_hi = colors.back().value;
        for (const auto& c : colors) from_lo = std::min(from_lo, c.value), from_hi = std::max(from_hi, c.value);
        rescale(colors, from_lo, from_hi, lo, hi);
        rescale(opacities, from_lo, from_hi, lo, hi);
      }
    } else {
      colors = read_colors(t);
    }
    if (t.has("opacity")) opacities = read_opacities(t);
    if (opacities.empty()) fail_at(t.loc("opacity"), t.pointer("opacity") + ": the colour map has no opacities; give them");
    t.finish();
    return TransferFunction(std::move(colors), std::move(opacities));
  } catch (const std::invalid_argument& e) {
    fail_at(r.loc(key), r.pointer(key) + ": " + e.what());
  }
}

VolumeShading read_shading(ObjectReader& r, VolumeMode mode) {
  VolumeShading s;
  s.enabled = mode != VolumeMode::Mip;
  const nlohmann::json* value = r.find("shading");
  if (!value) return s;
  if (value->is_boolean()) {
    s.enabled = r.boolean("shading", true);
  } else {
    ObjectReader sr(doc_of(r), r.pointer("shading"));
    s.ambient = sr.number("ambient", s.ambient);
    s.diffuse = sr.number("diffuse", s.diffuse);
    s.specular = sr.number("specular", s.specular);
    s.shininess = sr.number("shininess", s.shininess);
    sr.finish();
  }
  if (s.enabled && mode == VolumeMode::Mip) r.fail("shading", "mip volumes are not shaded");
  if (!s.enabled && mode == VolumeMode::Iso) r.fail("shading", "iso-surfaces are always shaded");
  return s;
}

}  // namespace

SceneVolume read_volume(ObjectReader& r, const std::filesystem::path& base_dir, const ShapeReader& read_shape,
                        std::uint64_t max_memory, std::vector<std::filesystem::path>* inputs,
                        std::vector<std::string>* warnings) {
  VolumeSettings settings;
  settings.name = r.string("name", "");
  VolumeReadOptions options;
  options.max_bytes = max_memory;
  if (r.has("max_memory_mb")) {
    const double memory_mb = r.number("max_memory_mb", 0);
    if (!(memory_mb > 0) || memory_mb > 1e12) r.fail("max_memory_mb", "must be a positive number of MiB, at most 1e12");
    options.max_bytes = static_cast<std::uint64_t>(memory_mb * (1 << 20));
  }

  // Cheap checks first: a typo should not wait for a large file to load.
  const std::string mode = r.string("mode", "dvr");
  if (mode == "dvr") settings.mode = VolumeMode::Dvr;
  else if (mode == "mip") settings.mode = VolumeMode::Mip;
  else if (mode == "iso") settings.mode = VolumeMode::Iso;
  else r.fail("mode", fmt::format("unknown mode \"{}\" (use \"dvr\", \"mip\" or \"iso\")", mode));
  settings.step = r.number("step", settings.step);
  if (!(settings.step > 0)) r.fail("step", "the sample spacing (in voxels) must be positive");
  if (settings.step * 1e6 < 1.0) r.fail("step", "below a millionth of a voxel: too many samples to take");
  settings.shading = read_shading(r, settings.mode);
  options.shading_volume = settings.mode == VolumeMode::Dvr && settings.shading.enabled;

  std::shared_ptr<const VolumeGrid> grid;
  if (r.has("file") == r.has("source"))
    fail_at(r.loc("type"), r.path() + ": a volume needs exactly one of \"file\" and \"source\"");
  if (r.has("file")) {
    const std::string name = r.required_string("file");
    if (name.empty()) r.fail("file", "must name a volume file");
    const std::filesystem::path file = resolve(base_dir, name);
    if (inputs) inputs->push_back(file);
    options.files_read = inputs;
    try {
      if (r.has("raw")) {
        ObjectReader raw(doc_of(r), r.pointer("raw"));
        grid = std::make_shared<const VolumeGrid>(read_raw(file, read_raw_spec(raw), options));
      } else {
        grid = std::make_shared<const VolumeGrid>(read_volume_file(file, options));
      }
    } catch (const VolumeFileError& e) {
      r.fail("file", e.what());  // at the value, as for meshes and every other bad value
    } catch (const std::bad_alloc&) {  // within the budget, beyond what the machine has
      r.fail("file", fmt::format("volume file '{}': not enough memory for it: the machine could not give what "
                                 "--max-memory allows; lower --max-memory or free memory",
                                 file.string()));
    }
  } else {
    if (r.has("raw")) r.fail("raw", "only volumes read from a \"file\" take raw settings");
    grid = read_voxelized(r, read_shape, options);
  }

  settings.iso_value = r.number("iso_value", 0.5 * (grid->min_value() + grid->max_value()));
  if (settings.mode != VolumeMode::Iso && r.has("iso_value")) r.fail("iso_value", "only iso volumes take an iso_value");
  bool over_data_range = false;
  settings.transfer = read_transfer(r, *grid, base_dir, over_data_range);
  // A preset spreads over the data's range; data of one value have none, and
  // every sample falls on the preset's first point: nothing shows. (iso takes
  // only colours from it, and such data have no iso-surface anyway.)
  if (warnings && settings.mode != VolumeMode::Iso && grid->min_value() == grid->max_value() && over_data_range)
    warnings->push_back(fmt::format("{}: warning: {}: its data hold one value ({}) everywhere, so a transfer function "
                                    "spread over their range shows nothing; give \"transfer_function\": "
                                    "{{\"preset\": ..., \"range\": [low, high]}} or its own points",
                                    r.loc("type").str(), r.path(), grid->min_value()));
  r.finish();
  return SceneVolume(std::move(grid), std::move(settings));
}

}  // namespace deflect
