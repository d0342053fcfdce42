#pragma once
#include <filesystem>
#include <vector>

#include "render/scene.h"
#include "scene/json/json_document.h"
#include "scene/memory_limit.h"

namespace deflect {

// Reads "/objects": shapes with their materials; "volume" objects go to
// `volumes` (refused when it is null). Throws InputError.
std::vector<SceneObject> read_objects(const JsonDocument& doc, const std::filesystem::path& base_dir,
                                      std::vector<SceneVolume>* volumes = nullptr,
                                      std::uint64_t max_memory = default_memory_limit());

}  // namespace deflect
