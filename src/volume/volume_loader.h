#pragma once
// The "volume" object of a scene file:
//   {"type": "volume", "file": "head.nii.gz" | "source": {"voxelize": {...}},
//    "mode": "dvr" | "mip" | "iso", "transfer_function": "skin" | {...},
//    "step": 0.5, "iso_value": 80, "shading": true | {...}, "raw": {...},
//    "max_memory_mb": 4096, "name": "..."}
// docs/volumes.md documents every key. Errors throw InputError located in the
// scene file; problems inside a volume file also name that file.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "geometry/shape.h"
#include "scene/json/json_reader.h"
#include "volume/scene_volume.h"

namespace deflect {

// Reads a shape object (the scene loader's own reader), for voxelize sources.
using ShapeReader = std::function<ShapePtr(ObjectReader&)>;

// Reads the volume object `r` (whose "type" is "volume") and finishes it.
// The volume must fit in `max_memory` bytes unless it sets its own "max_memory_mb".
// Its file, if it has one, is added to `inputs`; what is worth telling but
// not wrong goes to `warnings`.
SceneVolume read_volume(ObjectReader& r, const std::filesystem::path& base_dir, const ShapeReader& read_shape,
                        std::uint64_t max_memory, std::vector<std::filesystem::path>* inputs = nullptr,
                        std::vector<std::string>* warnings = nullptr);

}  // namespace deflect
