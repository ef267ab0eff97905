// pwmesh render IN OUT.png: a contact sheet of a progressive mesh, one shaded
// picture per level with its vertex and triangle counts and cumulative size.
// IN is a .pwm stream, a glTF asset converted with EXT_mesh_progressive_wavelet
// (one of its primitives), or a mesh file, encoded here at Q=12.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include "command.h"
#include "pwmesh/bare_mesh.h"
#include "pwmesh/contact_sheet.h"
#include "pwmesh/encoder.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/level_meshes.h"
#include "pwmesh/loader.h"
#include "pwmesh/png_writer.h"
#include "pwmesh/scene_reader.h"
#include "stream_file.h"

namespace pwmesh::cli {
namespace {

constexpr int kRenderQuantBits = 12;  // meshes are encoded at the project's default grid

struct RenderArgs {
  std::string input, output;
  std::string levels = "all";
  std::string size = "320x320";
  bool wireframe = false;
  bool flat = false;
  bool orthographic = false;
  std::string up = "+y";
  uint32_t primitive = 0;
};

// "all" -> empty (every level); "0,3,7" -> {0, 3, 7}.
Result<std::vector<uint32_t>> parseLevelList(const std::string& text) {
  std::vector<uint32_t> levels;
  if (text == "all") return levels;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    if (item.empty() || item.size() > 4 || item.find_first_not_of("0123456789") != std::string::npos)
      return Status(StatusCode::InvalidArgument, "--levels: expected 'all' or level numbers like 0,2,5, got '" + text + "'");
    levels.push_back(uint32_t(std::stoul(item)));
    start = comma + 1;
  }
  return levels;
}

// "320x240" -> {320, 240}.
Status parseSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find('x');
  const std::string w = text.substr(0, x), h = x == std::string::npos ? "" : text.substr(x + 1);
  auto number = [](const std::string& s) {
    return !s.empty() && s.size() <= 5 && s.find_first_not_of("0123456789") == std::string::npos ? std::stoi(s) : -1;
  };
  width = number(w);
  height = number(h);
  if (width < kMinTileSide || height < kMinTileSide || width > kMaxTileSide || height > kMaxTileSide)
    return Status(StatusCode::InvalidArgument, "--size: expected WxH with sides " + std::to_string(kMinTileSide) + " to " +
                                                   std::to_string(kMaxTileSide) + ", got '" + text + "'");
  return Status::ok();
}

// "+y", "-z", "x" -> the view's up axis.
Status parseUpAxis(const std::string& text, ViewOptions& view) {
  std::string axis = text;
  view.upNegative = !axis.empty() && axis[0] == '-';
  if (!axis.empty() && (axis[0] == '-' || axis[0] == '+')) axis.erase(0, 1);
  if (axis == "x" || axis == "y" || axis == "z") {
    view.upAxis = axis[0] - 'x';
    return Status::ok();
  }
  return Status(StatusCode::InvalidArgument, "--up: expected one of +x -x +y -y +z -z, got '" + text + "'");
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The levels to draw and whatever owns their bytes.
struct RenderInput {
  std::vector<uint8_t> stream;             // a .pwm file, or the stream a mesh file was encoded to
  std::optional<ProgressiveAsset> asset;   // a converted glTF asset, which holds its level bytes
  std::vector<ByteSpan> levels;
  std::string part;                        // which primitive of a glTF asset, for the title
};

Status takeStreamLevels(RenderInput& input, const std::string& path) {
  Result<std::vector<ByteSpan>> spans = streamLevelSpans(input.stream.data(), input.stream.size());
  if (!spans) return spans.status().withContext(path);
  input.levels = std::move(*spans);
  return Status::ok();
}

// The level bytes of one progressive primitive of a converted glTF asset.
Status takeGltfLevels(RenderInput& input, ProgressiveAsset asset, const std::string& path, uint32_t primitive) {
  const PrimitiveInfo& info = asset.primitives()[primitive];
  if (!info.supported())
    return Status(StatusCode::UnsupportedVersion, path + ": primitive " + std::to_string(primitive) + " has extension version " +
                                                      std::to_string(info.version) + "; this build reads " + std::to_string(kExtensionVersion));
  for (uint32_t k = 0; k < info.levels.size(); ++k) {
    const ByteSpan bytes = asset.levelBytes(primitive, k);
    if (bytes.data == nullptr)
      return Status(StatusCode::Truncated, path + ": the bytes of level " + std::to_string(k) + " are not in the file or beside it");
    input.levels.push_back(bytes);
  }
  input.part = "mesh " + std::to_string(info.mesh) + " primitive " + std::to_string(info.primitive);
  input.asset = std::move(asset);  // the spans point into its buffers, which move with it
  return Status::ok();
}

// An OBJ, PLY, OFF or plain glTF mesh, encoded here as `pwmesh encode` would.
Status encodeMeshFile(RenderInput& input, const std::string& path) {
  Result<Scene> scene = readScene(path);
  if (!scene) return scene.status();
  if (scene->primitives.size() != 1)
    return Status(StatusCode::Unsupported, path + ": has " + std::to_string(scene->primitives.size()) +
                                               " triangle primitives; render takes one mesh (or a converted asset)");
  const BareMesh mesh = bareMeshOf(scene->primitives[0]);
  EncodeOptions options;
  options.quantBits = kRenderQuantBits;
  Result<EncodedStream> encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), options);
  if (!encoded) return encoded.status().withContext(path);
  input.stream = std::move(encoded->bytes);
  return takeStreamLevels(input, path);
}

void runRender(const RenderArgs& args, Context& ctx) {
  Result<std::vector<uint32_t>> wanted = parseLevelList(args.levels);
  if (!wanted) return fail(ctx, wanted.status().message(), kExitUsage);
  ContactSheetOptions options;
  if (Status s = parseSize(args.size, options.tileWidth, options.tileHeight); !s) return fail(ctx, s.message(), kExitUsage);
  options.shading.wireframe = args.wireframe;
  options.shading.shading = args.flat ? Shading::Flat : Shading::Gouraud;
  options.view.projection = args.orthographic ? Projection::Orthographic : Projection::Perspective;
  if (Status s = parseUpAxis(args.up, options.view); !s) return fail(ctx, s.message(), kExitUsage);

  Result<std::vector<uint8_t>> bytes = readStreamFile(args.input);
  if (!bytes) return fail(ctx, bytes.status().message());
  RenderInput input;
  Status read;
  if (bytes->size() >= 4 && std::memcmp(bytes->data(), "PWMW", 4) == 0) {
    input.stream = std::move(*bytes);
    read = takeStreamLevels(input, args.input);
  } else if (hasGlbMagic(bytes->data(), bytes->size()) || endsWith(args.input, ".gltf")) {
    Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(args.input);
    if (!asset) return fail(ctx, args.input + ": " + asset.status().message());
    const size_t count = asset->primitives().size();
    if (count == 0) {
      read = encodeMeshFile(input, args.input);  // plain glTF: a mesh like any other
    } else if (args.primitive >= count) {
      return fail(ctx, args.input + ": has progressive primitives 0.." + std::to_string(count - 1) + ", not " + std::to_string(args.primitive),
                  kExitUsage);
    } else {
      if (count > 1)
        std::printf("%s: %zu progressive primitives; drawing %u (choose with --primitive)\n", args.input.c_str(), count, args.primitive);
      read = takeGltfLevels(input, std::move(*asset), args.input, args.primitive);
    }
  } else {
    read = encodeMeshFile(input, args.input);
  }
  if (!read) return fail(ctx, read.message());
  const std::vector<ByteSpan>& spans = input.levels;
  for (uint32_t k : *wanted)
    if (k >= spans.size())
      return fail(ctx, args.input + ": has levels 0.." + std::to_string(spans.size() - 1) + ", not " + std::to_string(k), kExitUsage);
  Result<DecodedLevels> decoded = decodeLevelMeshes(spans, *wanted);
  if (!decoded) return fail(ctx, args.input + ": " + decoded.status().message());

  options.title = std::filesystem::path(args.input).filename().string() + (input.part.empty() ? "" : "  " + input.part) + "   " +
                  std::to_string(spans.size()) + " levels   Q" + std::to_string(decoded->header.grid.bits) + "   " +
                  formatKilobytes(decoded->totalBytes) + " in all";
  Result<RgbImage> sheet = renderContactSheet(*decoded, options);
  if (!sheet) return fail(ctx, args.input + ": " + sheet.status().message());
  if (Status s = writePngFile(args.output, *sheet); !s) return fail(ctx, s.message());
  std::printf("%s: %zu of %zu levels -> %s (%d x %d)\n", args.input.c_str(), decoded->levels.size(), spans.size(), args.output.c_str(),
              sheet->width(), sheet->height());
}

}  // namespace

void addRenderCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Draw a contact sheet of the levels of a .pwm stream (or of a mesh, encoded at Q=12) as PNG");
  cmd->add_option("input", args->input, "a .pwm stream, a converted .glb/.gltf, or an OBJ, PLY, OFF or plain glTF mesh")->required();
  cmd->add_option("output", args->output, "output .png")->required();
  cmd->add_option("--levels", args->levels, "levels to draw: all, or a list like 0,3,7")->capture_default_str();
  cmd->add_option("--size", args->size, "size of each level's picture, WxH pixels")->capture_default_str();
  cmd->add_flag("--wireframe", args->wireframe, "draw the triangle edges (clearest on coarse levels)");
  cmd->add_flag("--flat", args->flat, "flat shading: one colour per triangle");
  cmd->add_option("--up", args->up, "the model's up axis: +y (glTF), -y, +z, ...")->capture_default_str();
  cmd->add_option("--primitive", args->primitive, "for a converted glTF asset: which progressive primitive (in document order)")
      ->capture_default_str();
  cmd->add_flag("--ortho", args->orthographic, "orthographic view instead of perspective");
  cmd->callback([args, &ctx]() { runRender(*args, ctx); });
}

}  // namespace pwmesh::cli
