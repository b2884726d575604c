#pragma once
// Drawing one primitive of a Scene with the fixed-function pipeline, in its own frame (the
// renderer sets the model-view and the surface): the geometry and texture coordinates of each
// shape kind. Only called while the renderer holds the GL context (render/context.hpp).
#include "render/meshes.hpp"
#include "render/scene.hpp"

namespace mite::render {

// The texture matrix: `s_repeats` x `t_repeats` copies of the bound texture across [0, 1]^2.
void set_texture_repeat(double s_repeats, double t_repeats);

// Draws `primitive`'s shape at the origin of the current model-view, round shapes from `meshes`.
void draw_shape(const UnitMeshLevel& meshes, const Primitive& primitive);

}  // namespace mite::render
