#pragma once
// Scene files: JSON (comments allowed) -> checked description -> Scene.
// Every error names file:line:col and the JSON path of the offending value.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/scene.h"
#include "scene/json/input_error.h"  // what the loaders throw
#include "scene/memory_limit.h"

namespace deflect {

struct LoadOptions {
  LoadOptions() = default;
  LoadOptions(bool allow, std::vector<std::string> assignments)
      : allow_foldover(allow), overrides(std::move(assignments)) {}

  bool allow_foldover = false;         // render deflectors past the one-to-one bound
  std::vector<std::string> overrides;  // "--set PATH=JSON" assignments, applied in order
  // --width, --height, --spp: applied after the overrides, creating "film" if absent.
  std::optional<int> film_width, film_height, film_spp;
  // --max-memory: the budget for the film, volumes and meshes (memory_limit.h).
  std::uint64_t max_memory = default_memory_limit();
  // Whether the film counts against max_memory: commands that render
  // nothing (transform, bake, voxelize) never allocate it.
  bool film_memory = true;
};

struct LoadedScene {
  Scene scene;
  std::vector<std::string> warnings;
  // The files the scene read (the scene file, meshes, their material
  // libraries and textures, volumes), which no output may replace.
  std::vector<std::filesystem::path> inputs;
  std::string json;  // the scene after overrides, compact, for output metadata
};

// Whether `file` names the standard input: "-", /dev/stdin, /dev/fd/0 or
// /proc/self/fd/0. load_scene reads such a scene (and any that is not a
// regular file, a pipe) with its relative files in the current folder.
bool names_standard_input(const std::filesystem::path& file);

// Throws InputError (a fully formatted message) on any bad input.
LoadedScene load_scene(const std::filesystem::path& file, const LoadOptions& options = {});
// The same from text already in memory; `name` is used in messages and
// relative paths resolve against `base_dir`.
LoadedScene load_scene_text(std::string text, const std::string& name,
                            const std::filesystem::path& base_dir, const LoadOptions& options = {});

}  // namespace deflect
