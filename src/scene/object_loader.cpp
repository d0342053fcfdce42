#include "scene/object_loader.h"

#include <fmt/format.h>

#include "geometry/shapes.h"
#include "mesh/mesh_object.h"
#include "scene/json/did_you_mean.h"
#include "scene/json/input_error.h"
#include "scene/json/json_reader.h"
#include "scene/scene_limits.h"
#include "volume/volume_loader.h"

namespace deflect {
namespace {

double positive(ObjectReader& r, const char* key) {
  const double v = r.required_number(key);
  if (!(v > 0)) fail_at(r.loc(key), r.pointer(key) + ": must be positive");
  return v;
}

Vec3 nonzero(ObjectReader& r, const char* key, const Vec3& fallback) {
  const Vec3 v = r.vec3(key, fallback);
  if (!(length(v) > 0)) fail_at(r.loc(key), r.pointer(key) + ": must not be the zero vector");
  return v;
}

Material read_material(const JsonDocument& doc, const std::string& pointer) {
  Material m;
  ObjectReader r(doc, pointer);
  m.color = r.vec3("color", m.color);
  m.ambient = r.number("ambient", m.ambient);
  m.diffuse = r.number("diffuse", m.diffuse);
  m.specular = r.number("specular", m.specular);
  m.shininess = r.number("shininess", m.shininess);
  if (r.has("checker")) {
    ObjectReader c(doc, r.pointer("checker"));
    SolidChecker checker;
    checker.scale = c.number("scale", checker.scale);
    if (!(checker.scale > 0)) fail_at(c.loc("scale"), c.pointer("scale") + ": must be positive");
    checker.other_color = c.vec3("color", checker.other_color);
    c.finish();
    m.checker = checker;
  }
  r.finish();
  return m;
}

const char* kShapeTypes[] = {"sphere", "box", "plane", "cylinder", "torus", "quadric", "metaballs", "csg", "mesh", "volume"};

ShapePtr read_shape(const JsonDocument& doc, ObjectReader& r, int depth) {
  const std::string type = r.required_string("type");
  const std::string where = r.path();
  // Keys are read into locals first: argument evaluation order is unspecified,
  // and error messages should not depend on the compiler.
  if (type == "sphere") {
    const Vec3 center = r.required_vec3("center");
    return std::make_unique<Sphere>(center, positive(r, "radius"));
  }
  if (type == "box") {
    r.expect({"min", "max"});
    const Vec3 lo = r.required_vec3("min"), hi = r.required_vec3("max");
    for (int i = 0; i < 3; ++i)
      if (!(lo[i] < hi[i])) fail_at(r.loc("max"), where + "/max: must exceed min in every coordinate");
    return std::make_unique<Box>(lo, hi);
  }
  if (type == "cylinder") {
    const Vec3 center = r.vec3("center", {}), axis = nonzero(r, "axis", {{0, 1, 0}});
    const double radius = positive(r, "radius");
    return std::make_unique<Cylinder>(center, axis, radius, positive(r, "height"));
  }
  if (type == "plane") {
    const Vec3 point = r.vec3("point", {});
    return std::make_unique<Plane>(point, nonzero(r, "normal", {{0, 1, 0}}));
  }
  if (type == "torus") {
    const Vec3 center = r.vec3("center", {}), axis = nonzero(r, "axis", {{0, 1, 0}});
    r.expect({"major_radius", "minor_radius"});
    const double major = positive(r, "major_radius"), minor = positive(r, "minor_radius");
    return std::make_unique<Torus>(center, axis, major, minor);
  }
  if (type == "quadric") {
    const std::vector<double> c = read_number_list(r, "coefficients");
    if (c.size() != 10)
      fail_at(r.loc("coefficients"),
              where + "/coefficients: expected 10 numbers a..j of a x^2 + b y^2 + c z^2 + d xy + e xz + f yz + "
                      "g x + h y + i z + j");
    std::array<double, 10> a{};
    std::copy(c.begin(), c.end(), a.begin());
    std::optional<Bounds> clip;
    if (r.has("clip")) {
      ObjectReader b(doc, r.pointer("clip"));
      b.expect({"min", "max"});
      clip = Bounds{b.required_vec3("min"), b.required_vec3("max")};
      b.finish();
      for (int i = 0; i < 3; ++i)
        if (!(clip->lo[i] <= clip->hi[i])) fail_at(b.loc("max"), b.path() + "/max: must not be below min");
    }
    return std::make_unique<Quadric>(a, clip);
  }
  if (type == "metaballs") {
    std::vector<Metaballs::Ball> balls;
    (void)r.required("balls");
    const std::size_t n = read_array_size(doc, r.pointer("balls"));
    if (n == 0) fail_at(r.loc("balls"), where + "/balls: needs at least one ball");
    for (std::size_t k = 0; k < n; ++k) {
      ObjectReader b(doc, fmt::format("{}/balls/{}", where, k));
      balls.push_back({b.required_vec3("center"), positive(b, "radius")});
      b.finish();
    }
    const double k = r.number("smoothness", 0.3);
    if (!(k >= 0)) fail_at(r.loc("smoothness"), where + "/smoothness: must not be negative");
    return std::make_unique<Metaballs>(std::move(balls), k);
  }
  // Top-level meshes and voxelize shapes are read by read_objects; a mesh may
  // be open, and CSG classifies by signed distances it has no reliable sign for.
  if (type == "mesh")
    fail_at(r.loc("type"), where + "/type: a mesh cannot be a CSG child (only a top-level object or a voxelize "
                                   "shape)");
  if (type == "volume") fail_at(r.loc("type"), where + "/type: a volume is not a surface (only top-level objects)");
  if (type == "csg") {
    if (depth >= kMaxCsgDepth)
      fail_at(r.loc("type"), fmt::format("{}: CSG nested deeper than {} levels", where, kMaxCsgDepth));
    const std::string op = r.required_string("operation");
    Csg::Op kind;
    if (op == "union") kind = Csg::Op::Union;
    else if (op == "intersection") kind = Csg::Op::Intersection;
    else if (op == "difference") kind = Csg::Op::Difference;
    else
      fail_at(r.loc("operation"), fmt::format("{}/operation: unknown operation \"{}\" (use \"union\", "
                                              "\"intersection\" or \"difference\")", where, op));
    (void)r.required("children");
    const std::size_t n = read_array_size(doc, r.pointer("children"));
    if (n < 2) fail_at(r.loc("children"), where + "/children: a CSG object needs at least two children");
    ShapePtr result;
    for (std::size_t k = 0; k < n; ++k) {
      ObjectReader child(doc, fmt::format("{}/children/{}", where, k));
      ShapePtr shape = read_shape(doc, child, depth + 1);
      child.finish();
      // More than two children fold from the left: ((a op b) op c) ...
      result = result ? std::make_unique<Csg>(kind, std::move(result), std::move(shape)) : std::move(shape);
    }
    return result;
  }
  std::vector<std::string> known(std::begin(kShapeTypes), std::end(kShapeTypes));
  std::string message = fmt::format("{}/type: unknown object type \"{}\"", where, type);
  if (auto guess = closest_match(type, known)) message += fmt::format("; did you mean \"{}\"?", *guess);
  fail_at(r.loc("type"), message);
}

}  // namespace

std::vector<SceneObject> read_objects(const JsonDocument& doc, const std::filesystem::path& base_dir,
                                     std::vector<SceneVolume>* volumes, std::uint64_t max_memory,
                                     std::vector<std::string>* warnings, std::vector<std::filesystem::path>* inputs) {
  std::vector<SceneObject> objects;
  if (!doc.json().contains("objects")) return objects;
  const std::size_t n = read_array_size(doc, "/objects");
  for (std::size_t k = 0; k < n; ++k) {
    ObjectReader r(doc, fmt::format("/objects/{}", k));
    SceneObject o;
    o.index = k;
    const nlohmann::json* type = r.find("type");
    if (type && type->is_string() && *type == "volume") {
      if (!volumes) fail_at(r.loc("type"), r.path() + ": volumes are not allowed here");
      // A voxelize source's shape may be a mesh (a closed one: the loader checks).
      const auto shape_of = [&](ObjectReader& s) -> ShapePtr {
        const nlohmann::json* t = s.find("type");
        if (t && t->is_string() && *t == "mesh") return read_mesh_object(s, base_dir, max_memory, warnings, inputs);
        return read_shape(doc, s, 0);
      };
      volumes->push_back(read_volume(r, base_dir, shape_of, max_memory, inputs, warnings));
      continue;
    }
    if (type && type->is_string() && *type == "mesh") o.shape = read_mesh_object(r, base_dir, max_memory, warnings, inputs);
    else o.shape = read_shape(doc, r, 0);
    if (r.has("material")) o.material = read_material(doc, r.pointer("material"));
    (void)r.string("name", "");
    r.finish();
    objects.push_back(std::move(o));
  }
  return objects;
}

}  // namespace deflect
