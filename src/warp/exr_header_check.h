#pragma once
// A walk over an OpenEXR file's header before OpenEXR reads it. OpenEXR
// allocates each attribute at the size its header claims: a 317-byte file
// whose first attribute claimed 1.7 GB took 15 s and 1.8 GB to refuse (found
// by fuzzing). Here every attribute must fit in what the file holds.
#include <filesystem>
#include <optional>
#include <string>

namespace deflect::warp {

// For a file that starts with OpenEXR's magic number (others: nothing), what
// is wrong with the header's layout (an attribute larger than the rest
// of the file, a name without its end, a header that never ends), or nothing.
// Says nothing of the values: OpenEXR checks those.
std::optional<std::string> exr_header_problem(const std::filesystem::path& file);

}  // namespace deflect::warp
