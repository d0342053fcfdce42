#pragma once
#include <filesystem>
#include <vector>

#include "render/scene.h"
#include "scene/json/json_document.h"

namespace deflect {

// Reads "/objects": shapes with their materials; "volume" objects go to
// `volumes` (refused when it is null). Throws InputError.
std::vector<SceneObject> read_objects(const JsonDocument& doc, const std::filesystem::path& base_dir,
                                      std::vector<SceneVolume>* volumes = nullptr);

}  // namespace deflect
