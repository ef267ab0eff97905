// Writing a GltfSource back as one self-contained GLB with nothing lost.
//
// rewriteAsGlb is the base the converter extends. Its steps are public so the
// converter can run the same pipeline with changes:
//   1. GlbBuilder builder(documentWithoutBinary(source));
//   2. remap = copyBufferViews(source, builder, keep)  — keep[i] false for the
//      bufferViews only the replaced primitives used;
//   3. remapBufferViewReferences(builder.document(), remap);
//   4. embedImages(source, builder);
//   5. (converter) add new accessors/bufferViews, point the replaced
//      primitives at them, add its extension to the primitive and to
//      extensionsUsed;
//   6. builder.finish().
// Everything else in the document (scenes, nodes, meshes, materials, textures,
// samplers, skins, animations, cameras, asset, extras, extensions on any
// object, extensionsUsed/Required) is copied verbatim. Accessor and image
// indices never change; bufferView indices change only for dropped views.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "pwmesh/glb_writer.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/status.h"

namespace pwmesh {

// The source JSON without "buffers" and "bufferViews" (copyBufferViews and
// GlbBuilder::finish write those afresh).
nlohmann::json documentWithoutBinary(const GltfSource& source);

// Appends the source's bufferViews to the builder in index order, each one's
// bytes copied into the BIN chunk and its JSON kept (name, byteStride, target,
// extras, extensions) except buffer/byteOffset/byteLength. A view starts at
// the same offset modulo 4 as in the source, so accessor alignment is as it
// was. Bytes of a source buffer that no bufferView covers are not copied: they
// are unreferenced, and dropping them is the only loss.
// EXT_/KHR_meshopt_compression on a view points at compressed bytes in some
// buffer; those bytes are copied too and the extension re-pointed at the BIN
// chunk. (No other extension is known to reference buffers directly.)
// keep: empty keeps all, else keep[i] says whether to copy view i.
// Returns old index -> new index, -1 for dropped views.
Result<std::vector<int>> copyBufferViews(const GltfSource& source, GlbBuilder& builder,
                                         const std::vector<bool>& keep = {});

// Rewrites bufferView indices in accessors (including sparse indices and
// values), images and KHR_draco_mesh_compression primitive extensions. A
// reference to a dropped view is an InvalidArgument error.
Status remapBufferViewReferences(nlohmann::json& document, const std::vector<int>& remap);

// Images that had a uri (external file or data URI) become bufferViews in the
// BIN chunk with their mimeType; images already in a bufferView are left as
// they are. The rest of each image object (name, extras, ...) is kept.
Status embedImages(const GltfSource& source, GlbBuilder& builder);

// The whole source document as one GLB: all bufferViews re-packed into the
// single BIN buffer, URIs embedded, everything else verbatim.
Result<std::vector<uint8_t>> rewriteAsGlb(const GltfSource& source);

}  // namespace pwmesh
