#pragma once
// The classic alternative to deflecting rays: resample the deformed volume
// V o T_all on the volume's own grid, then render it with straight rays. It
// costs a pass over every voxel after each change of the deflectors, and it
// loses detail where T compresses space (paper, Section 5); the benchmarks
// compare it with rendering through the deflectors.
#include "core/deflector_field.h"
#include "volume/volume_grid.h"

namespace deflect {

// W(x) = V(T_all(x)) at every voxel centre x of V's grid; 0 where T_all(x)
// leaves V's extent. Parallel over slices.
VolumeGrid pull_back(const VolumeGrid& volume, const DeflectorField& field);

}  // namespace deflect
