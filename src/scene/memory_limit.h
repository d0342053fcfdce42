#pragma once
// One budget for everything whose size comes from outside and costs memory:
// the film, volumes, meshes, warp images. Each is checked against it before
// anything is allocated, and the message says how to raise it (--max-memory).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace deflect {

// Half the machine's physical memory, at least 1 GiB: room for the rest of the
// system, and a header that asks for terabytes is refused, not attempted.
std::uint64_t default_memory_limit();

// "8G", "512M", "1.5GiB", "64k", "1000000" (bytes); units are powers of 1024.
// nullopt when the text is not such a size or is not positive.
std::optional<std::uint64_t> parse_memory_size(std::string_view text);

// "3.2 GiB", "512.0 MiB", "9600 bytes": for messages.
std::string format_bytes(double bytes);

// The message for `what` needing `bytes` over `limit`, naming the limit and how
// to raise it: "a 20000x20000 film needs 7.5 GiB, more than the memory limit
// of 4.0 GiB; if the machine has the memory, raise it with --max-memory 8G".
// Empty when `bytes` fits.
std::string memory_excess(double bytes, std::uint64_t limit, std::string_view what);

}  // namespace deflect
