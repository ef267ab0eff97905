// pwmesh render IN OUT.png: a contact sheet of a progressive mesh, one shaded
// picture per level with its vertex and triangle counts and cumulative size.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "command.h"
#include "pwmesh/bare_mesh.h"
#include "pwmesh/contact_sheet.h"
#include "pwmesh/encoder.h"
#include "pwmesh/level_meshes.h"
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

bool startsWith(const std::vector<uint8_t>& bytes, const char* magic) {
  const size_t n = std::strlen(magic);
  return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

constexpr std::string_view kExtensionName = "EXT_mesh_progressive_wavelet";

// A .gltf or .glb that uses the extension names it in its JSON.
bool mentionsExtension(const std::vector<uint8_t>& bytes) {
  const auto* begin = reinterpret_cast<const char*>(bytes.data());
  return std::string_view(begin, bytes.size()).find(kExtensionName) != std::string_view::npos;
}

// The input as a stream in memory: a .pwm as it is; a mesh file encoded here.
// A glTF asset carrying EXT_mesh_progressive_wavelet would give its level
// bufferViews as the spans instead (see level_meshes.h).
Result<std::vector<uint8_t>> streamOf(const std::string& path, const std::vector<uint8_t>& bytes) {
  if (startsWith(bytes, "PWMW")) return bytes;
  if (mentionsExtension(bytes))
    return Status(StatusCode::Unsupported, path + ": glTF with " + std::string(kExtensionName) +
                                               " is not supported by render yet; render the .pwm stream or the source mesh");
  Result<Scene> scene = readScene(path);
  if (!scene) return scene.status();
  if (scene->primitives.size() != 1)
    return Status(StatusCode::Unsupported, path + ": has " + std::to_string(scene->primitives.size()) + " triangle primitives; render takes one mesh");
  const BareMesh mesh = bareMeshOf(scene->primitives[0]);
  EncodeOptions options;
  options.quantBits = kRenderQuantBits;
  Result<EncodedStream> encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), options);
  if (!encoded) return encoded.status().withContext(path);
  return std::move(encoded->bytes);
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
  Result<std::vector<uint8_t>> stream = streamOf(args.input, *bytes);
  if (!stream) return fail(ctx, stream.status().message());
  Result<std::vector<ByteSpan>> spans = streamLevelSpans(stream->data(), stream->size());
  if (!spans) return fail(ctx, args.input + ": " + spans.status().message());
  if (!wanted->empty())
    for (uint32_t k : *wanted)
      if (k >= spans->size())
        return fail(ctx, args.input + ": has levels 0.." + std::to_string(spans->size() - 1) + ", not " + std::to_string(k), kExitUsage);
  Result<DecodedLevels> decoded = decodeLevelMeshes(*spans, *wanted);
  if (!decoded) return fail(ctx, args.input + ": " + decoded.status().message());

  options.title = std::filesystem::path(args.input).filename().string() + "   " + std::to_string(spans->size()) + " levels   Q" +
                  std::to_string(decoded->header.grid.bits) + "   " + formatKilobytes(decoded->totalBytes) + " in all";
  Result<RgbImage> sheet = renderContactSheet(*decoded, options);
  if (!sheet) return fail(ctx, args.input + ": " + sheet.status().message());
  if (Status s = writePngFile(args.output, *sheet); !s) return fail(ctx, s.message());
  std::printf("%s: %zu of %zu levels -> %s (%d x %d)\n", args.input.c_str(), decoded->levels.size(), spans->size(), args.output.c_str(),
              sheet->width(), sheet->height());
}

}  // namespace

void addRenderCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Draw a contact sheet of the levels of a .pwm stream (or of a mesh, encoded at Q=12) as PNG");
  cmd->add_option("input", args->input, "input .pwm stream, or an OBJ, PLY or OFF mesh")->required();
  cmd->add_option("output", args->output, "output .png")->required();
  cmd->add_option("--levels", args->levels, "levels to draw: all, or a list like 0,3,7")->capture_default_str();
  cmd->add_option("--size", args->size, "size of each level's picture, WxH pixels")->capture_default_str();
  cmd->add_flag("--wireframe", args->wireframe, "draw the triangle edges (clearest on coarse levels)");
  cmd->add_flag("--flat", args->flat, "flat shading: one colour per triangle");
  cmd->add_option("--up", args->up, "the model's up axis: +y (glTF), -y, +z, ...")->capture_default_str();
  cmd->add_flag("--ortho", args->orthographic, "orthographic view instead of perspective");
  cmd->callback([args, &ctx]() { runRender(*args, ctx); });
}

}  // namespace pwmesh::cli
