// A volume object with a "raw" description, through the scene loader, so the
// description is checked exactly as in a scene file. The input is the
// description's JSON text, a NUL, then the voxel file's bytes.
#include <string>

#include "scene/json/input_error.h"
#include "scene/scene_loader.h"
#include "scratch.h"

namespace deflect::fuzz {

Outcome raw_volume(Input data) {
  const Split parts = split_at_nul(data);
  const auto folder = scratch_folder("raw_volume");
  (void)write_scratch(folder, "voxels.raw", parts.tail);
  // Pasted in as text: a description that breaks out of its braces is a
  // scene syntax error, which is still a fair input for the loader.
  std::string text = R"({"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0]},
                         "objects": [{"type": "volume", "mode": "mip", "file": "voxels.raw", "raw": )";
  text.append(parts.head.begin(), parts.head.end());
  text += "}]}";
  try {
    LoadOptions options;
    options.max_memory = kMemoryBudget;
    (void)load_scene_text(std::move(text), "fuzz.json", folder, options);
    return Outcome::Accepted;
  } catch (const InputError&) {
    return Outcome::Refused;
  }
}

}  // namespace deflect::fuzz
