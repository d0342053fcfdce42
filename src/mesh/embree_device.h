#pragma once
// The one Embree device of the process. Embree devices own thread pools and
// caches; one per mesh would multiply them, so every mesh shares this one.
#include <embree3/rtcore.h>

#include <string>

namespace deflect {

// Created on first use, never released (it lives as long as the process, and
// releasing it from a static destructor could race other statics' scenes).
RTCDevice embree_device();

// Throws std::runtime_error naming `what` when Embree recorded an error.
void check_embree(const std::string& what);

}  // namespace deflect
