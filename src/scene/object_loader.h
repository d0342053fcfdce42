#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "render/scene.h"
#include "scene/json/json_document.h"
#include "scene/memory_limit.h"

namespace deflect {

// Reads "/objects": shapes with their materials; "volume" objects go to
// `volumes` (refused when it is null). Throws InputError. What is left off
// with a warning (a mesh's unreadable texture) adds a line to `warnings`;
// each file read (meshes, textures, volumes) is added to `inputs`.
std::vector<SceneObject> read_objects(const JsonDocument& doc, const std::filesystem::path& base_dir,
                                      std::vector<SceneVolume>* volumes = nullptr,
                                      std::uint64_t max_memory = default_memory_limit(),
                                      std::vector<std::string>* warnings = nullptr,
                                      std::vector<std::filesystem::path>* inputs = nullptr);

}  // namespace deflect
