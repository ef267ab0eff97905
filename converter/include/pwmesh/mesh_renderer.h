// Shaded pictures of a triangle mesh: a camera framed on a mesh, and Lambert
// shading (flat or Gouraud) drawn through the software rasterizer. The camera
// is a value, so several meshes (the levels of one stream) can share it.
#pragma once

#include <cstdint>

#include "pwmesh/software_rasterizer.h"

namespace pwmesh {

enum class Projection { Orthographic, Perspective };
enum class Shading { Flat, Gouraud };

struct ViewOptions {
  Projection projection = Projection::Perspective;
  int upAxis = 1;               // 0 x, 1 y, 2 z: the model's up (glTF's is +y)
  bool upNegative = false;      // up is -axis instead
  float azimuthDegrees = 28;    // turn about the up axis, away from the axis the camera faces
  float elevationDegrees = 16;  // look down on the model a little
  float fieldOfViewDegrees = 28;  // perspective only: vertical, before framing
  float margin = 0.06f;         // empty border on each side, as a fraction of the picture
};

// World to sample coordinates. Camera space: x right, y up, the camera looks
// along -z; the picture's y runs down.
struct Camera {
  Projection projection = Projection::Perspective;
  float eye[3] = {0, 0, 0};
  float right[3] = {1, 0, 0}, up[3] = {0, 1, 0}, back[3] = {0, 0, 1};
  float scale = 1;                  // samples per unit of the projected plane
  float offsetX = 0, offsetY = 0;   // where the projected origin lands, in samples

  // Camera-space coordinates of a world point.
  void toCamera(const float p[3], float out[3]) const;
  // Sample coordinates and rasterizer depth; false if the point is not in front of the camera.
  bool project(const float p[3], float& x, float& y, float& z) const;
};

// A camera that shows these points whole and centred in a width x height
// picture. It looks at the bounding box from the side where the box is widest,
// with the view's up axis up, or from above when the box is flat along it.
Camera frameCamera(const float* positions, uint32_t vertexCount, int width, int height, const ViewOptions& view = {});

struct ShadingOptions {
  Shading shading = Shading::Gouraud;
  LinearColor front{0.50f, 0.60f, 0.78f};  // the outside of the surface, as wound
  LinearColor back{0.72f, 0.56f, 0.42f};   // the inside, seen through holes of open meshes
  float ambient = 0.14f;                   // light everywhere, so faces turned away are not black
  float keyLight[3] = {-0.42f, 0.62f, 0.66f};  // direction towards the light, in camera space
  float fillLight = 0.22f;                 // a weak second light from the camera, keeps contours readable
  bool wireframe = false;
  EdgeStyle edges{1.4f, {0.06f, 0.07f, 0.10f}, 0.55f};  // width in samples (the contact sheet gives it in pixels)
};

// Draws the mesh. Both sides of every triangle are lit (open meshes look
// right); Gouraud uses area-weighted vertex normals. Returns the samples written.
uint64_t renderMesh(SoftwareRasterizer& target, const Camera& camera, const float* positions, uint32_t vertexCount,
                    const uint32_t* triangles, uint32_t triangleCount, const ShadingOptions& options = {});

}  // namespace pwmesh
