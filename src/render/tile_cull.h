#pragma once
// Whether any sight ray through a rectangle of the film can cross a deflector's
// ball. A perspective camera's rays through a film rectangle fill the convex
// cone spanned by its four corner rays, and the circular cone around their mean
// direction that holds the corners holds them all. A ray in that cone meets a
// ball only if the ball's direction from the camera lies within the cone's
// half-angle plus the ball's angular radius; a ball outside that reach bends
// none of the rays. Where every ball is outside it the rectangle's rays are
// straight from end to end, and the renderer traces them without splitting
// each one into parts (CurvedRay) first: the same hits, bit for bit.
#include "core/deflector_field.h"
#include "render/camera.h"

namespace deflect {

// Film positions (px, py) with px in [x0, x1] and py in [y0, y1], as `rays`
// (made for `camera`) generates them. True only when none of those rays can
// cross a ball with gravity; false when unsure: orthographic cameras, very wide
// rectangles, and fields with more balls than are worth testing per tile.
bool film_rect_misses_fields(const DeflectorField& field, const Camera& camera, const CameraRays& rays, double x0,
                             double y0, double x1, double y1);

}  // namespace deflect
