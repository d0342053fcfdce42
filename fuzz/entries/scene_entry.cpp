// The scene loader as `deflect render scene.json --set ...` drives it:
// parse (comments, locations), the overrides in order, then every section.
#include <string>
#include <vector>

#include "scene/json/input_error.h"
#include "scene/scene_loader.h"
#include "scratch.h"

namespace deflect::fuzz {

Outcome scene(Input data) {
  const Split parts = split_at_nul(data);
  LoadOptions options;
  // Smaller than the other targets' budget: the seeds include the examples,
  // and the MRI head's real volume (150 MB with its shading volume) took 86 s
  // to load under ASan, past the 10 s timeout. Volume files have targets of
  // their own; here it is refused by the budget, which is itself under test.
  options.max_memory = kMemoryBudget / 8;
  std::string line;
  for (const std::uint8_t c : parts.tail) {
    if (c == '\n') {
      options.overrides.push_back(line);
      line.clear();
    } else {
      line += static_cast<char>(c);
    }
  }
  if (!line.empty()) options.overrides.push_back(line);
  // An empty folder: files the scene names are missing, which the loader
  // must report like any other mistake.
  const auto folder = scratch_folder("scene");
  try {
    (void)load_scene_text(std::string(parts.head.begin(), parts.head.end()), "fuzz.json", folder, options);
    return Outcome::Accepted;
  } catch (const InputError&) {
    return Outcome::Refused;
  }
}

}  // namespace deflect::fuzz
