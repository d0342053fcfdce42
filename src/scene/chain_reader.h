#pragma once
// A {"type": "chain", "points": [...], "radius": R, "spacing": s} entry of a
// "deflectors" list, read and expanded into its deflectors: in 3-D for
// scenes, in 2-D (pixels) for image warps. One reader, so both take the same
// keys and give the same messages.
#include <string>
#include <vector>

#include "core/deflector.h"
#include "scene/json/json_reader.h"

namespace deflect {

// `where` is the entry's JSON path ("/deflectors/3"); the chain may make at
// most `max_deflectors`. Throws InputError at the offending key.
template <std::size_t N>
std::vector<DeflectorN<N>> read_chain(ObjectReader& r, const std::string& where, std::size_t max_deflectors);

extern template std::vector<DeflectorN<2>> read_chain(ObjectReader&, const std::string&, std::size_t);
extern template std::vector<DeflectorN<3>> read_chain(ObjectReader&, const std::string&, std::size_t);

}  // namespace deflect
