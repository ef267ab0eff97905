// A primitive cut down to the vertices its triangles use. glTF draws nothing
// else, and a vertex accessor shared by several primitives would otherwise put
// every other primitive's vertices into each one's base mesh, at about 37 bits
// each. `pwmesh convert` encodes this, and `pwmesh compare` gives it to every
// codec, since Draco leaves those vertices out too. A bare stream keeps them:
// `pwmesh encode` is lossless.
#pragma once

#include <cstdint>

#include "pwmesh/mesh.h"

namespace pwmesh {

// p when its triangles use every vertex; else p without the others, built in
// `storage` (the vertices kept in their order, every attribute and index
// following them). *unreferenced, when given: how many were left out.
const Primitive& referencedVerticesOf(const Primitive& p, Primitive& storage, uint32_t* unreferenced = nullptr);

}  // namespace pwmesh
