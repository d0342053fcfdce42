#pragma once
// assimp's readers recurse as deep as a file nests (Collada <node>s, glTF
// node trees, JSON arrays, FBX and other formats' scopes): 10,000 nested
// Collada nodes, 130 KB, overflowed the main thread's 8 MiB stack and the
// process died of SIGSEGV. The formats we check ourselves refuse absurd depths
// before assimp sees them (collada_data.h, gltf_data.h); for the rest the
// import runs on a thread whose stack is large enough for any depth a file
// within the memory budget can reasonably reach. The stack is reserved
// address space; only the pages a reader touches are ever committed.
#include <cstddef>
#include <functional>

namespace deflect {

inline constexpr std::size_t kImportStackBytes = std::size_t(1) << 30;  // 1 GiB of address space
// How deep the files we check may nest (Collada elements, glTF JSON values
// and node trees): far beyond any real model, far within that stack.
inline constexpr std::size_t kMaxMeshFileDepth = 4096;

// Runs `work` on a thread with a stack of `bytes` and waits for it; an
// exception it throws is thrown here. Falls back to this thread if no such
// thread can be made (an address-space limit).
void run_on_large_stack(const std::function<void()>& work, std::size_t bytes = kImportStackBytes);

}  // namespace deflect
