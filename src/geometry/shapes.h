#pragma once
// Every shape in one include, for scene construction.
#include "geometry/box.h"
#include "geometry/csg.h"
#include "geometry/cylinder.h"
#include "geometry/metaballs.h"
#include "geometry/plane.h"
#include "geometry/quadric.h"
#include "geometry/sdf_shape.h"
#include "geometry/shape.h"
#include "geometry/sphere.h"
#include "geometry/torus.h"
