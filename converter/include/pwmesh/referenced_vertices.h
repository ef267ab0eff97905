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

// How many of p's vertices no triangle uses.
uint32_t unreferencedVertexCount(const Primitive& p);

// p without those vertices: the others keep their order, and every attribute
// and index follows them.
Primitive withReferencedVerticesOnly(const Primitive& p);

}  // namespace pwmesh
