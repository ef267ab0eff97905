// The contact-sheet renderer: the PNG writer (checked by an independent
// reader), the rasterizer, the camera and shading, the layout, and
// `pwmesh render` end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <sys/wait.h>

#include "byte_files.h"
#include "png_test_reader.h"
#include "pwmesh/contact_sheet.h"
#include "pwmesh/encoder.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/level_meshes.h"
#include "pwmesh/loader.h"
#include "pwmesh/mesh_renderer.h"
#include "pwmesh/png_writer.h"
#include "pwmesh/scene_reader.h"
#include "pwmesh/software_rasterizer.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using test::DecodedPng;
using test::readPng;

// Runs the pwmesh tool; returns its exit status, and its stderr in `errors`.
int runTool(const std::string& arguments, std::string* errors = nullptr) {
  const std::string errFile = test::tempPath("render_stderr.txt");
  const std::string command = test::pwmeshTool() + " " + arguments + " >/dev/null 2>" + errFile;
  const int status = std::system(command.c_str());
  if (errors) {
    const std::vector<uint8_t> e = test::readBytes(errFile);
    errors->assign(e.begin(), e.end());
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A picture with gradients, noise and flat areas, so every filter and match kind is exercised.
RgbImage patternImage(int w, int h) {
  RgbImage image(w, h);
  uint32_t seed = 12345;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      seed = seed * 1664525u + 1013904223u;
      const bool flat = x < w / 3;
      image.set(x, y, flat ? Rgb{255, 255, 255} : Rgb{uint8_t(x * 7), uint8_t(y * 5 + x), uint8_t(seed >> 24)});
    }
  return image;
}

void expectSamePixels(const RgbImage& image, const DecodedPng& png) {
  ASSERT_EQ(png.width, image.width());
  ASSERT_EQ(png.height, image.height());
  EXPECT_TRUE(png.rgb == image.bytes());
}

// ---------------------------------------------------------------- PNG writer

TEST(PngWriter, ChecksumsMatchTheirStandardCheckValues) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(text.data()), text.size()), 0xCBF43926u);
  // A running CRC over two pieces equals the CRC of the whole.
  const uint32_t first = crc32(reinterpret_cast<const uint8_t*>(text.data()), 4);
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(text.data()) + 4, text.size() - 4, first), 0xCBF43926u);
}

TEST(PngWriter, StoredBlocksDecodeToTheSamePixels) {
  const RgbImage image = patternImage(211, 157);  // > 65535 bytes of scanlines: several stored blocks
  const std::vector<uint8_t> file = encodePng(image, PngCompression::Stored);
  const DecodedPng png = readPng(file);
  ASSERT_TRUE(png.error.empty()) << png.error;
  expectSamePixels(image, png);
  ASSERT_GE(png.blockTypes.size(), 2u);
  for (int type : png.blockTypes) EXPECT_EQ(type, 0);
  // Signature, IHDR, IDAT (zlib header, 5 bytes per block, filter byte per row, Adler), IEND.
  const size_t scanlines = size_t(211 * 3 + 1) * 157;
  EXPECT_EQ(file.size(), 8 + 25 + (12 + 2 + 5 * png.blockTypes.size() + scanlines + 4) + 12);
}

TEST(PngWriter, CompactDecodesToTheSamePixelsAndIsSmaller) {
  const RgbImage image = patternImage(203, 131);
  const std::vector<uint8_t> compact = encodePng(image, PngCompression::Compact);
  const DecodedPng png = readPng(compact);
  ASSERT_TRUE(png.error.empty()) << png.error;
  expectSamePixels(image, png);
  ASSERT_EQ(png.blockTypes.size(), 1u);
  EXPECT_EQ(png.blockTypes[0], 1);  // fixed Huffman
  EXPECT_LT(compact.size(), encodePng(image, PngCompression::Stored).size() * 9 / 10);
  // Flat white compresses to about one 258-byte match (20 bits) per 258 bytes: ~1% of the raw size.
  const size_t raw = size_t(400 * 3 + 1) * 300;
  EXPECT_LT(encodePng(RgbImage(400, 300), PngCompression::Compact).size(), raw / 70);
}

TEST(PngWriter, TheTestReaderNoticesDamage) {
  std::vector<uint8_t> file = encodePng(patternImage(20, 10), PngCompression::Compact);
  ASSERT_TRUE(readPng(file).error.empty());
  file[file.size() / 2] ^= 0x10;  // inside IDAT
  EXPECT_FALSE(readPng(file).error.empty());
}

TEST(PngWriter, WritesAFileAndRefusesAnEmptyPicture) {
  const std::string path = test::tempPath("render_pattern.png");
  ASSERT_TRUE(writePngFile(path, patternImage(30, 20)).isOk());
  const DecodedPng png = readPng(test::readBytes(path));
  EXPECT_TRUE(png.error.empty()) << png.error;
  EXPECT_EQ(png.width, 30);
  EXPECT_FALSE(writePngFile(test::tempPath("render_empty.png"), RgbImage()).isOk());
  EXPECT_FALSE(writePngFile("/nonexistent-dir/x.png", patternImage(4, 4)).isOk());
}

// ---------------------------------------------------------------- rasterizer

RasterVertex at(float x, float y, float z = 0.5f, LinearColor c = {1, 0, 0}) { return {x, y, z, c}; }

TEST(SoftwareRasterizer, TriangleCoversTheSamplesWhoseCentresAreInside) {
  SoftwareRasterizer r(12, 12);
  r.clear({1, 1, 1});
  // Right triangle with legs of 8 along x and y: centre (i+.5, j+.5) is inside when i + j + 1 < 8.
  const uint64_t written = r.drawTriangle(at(1, 1), at(9, 1), at(1, 9));
  uint64_t count = 0;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x) {
      const int i = x - 1, j = y - 1;
      const bool inside = i >= 0 && j >= 0 && i + j + 1 < 8;  // centres on the hypotenuse (i+j+1 == 8) are outside
      EXPECT_EQ(r.coveredAt(x, y), inside) << x << "," << y;
      count += inside;
    }
  EXPECT_EQ(written, count);
  EXPECT_EQ(count, 28u);
}

TEST(SoftwareRasterizer, BothWindingsCoverTheSameSamples) {
  SoftwareRasterizer a(16, 16), b(16, 16);
  a.clear({1, 1, 1});
  b.clear({1, 1, 1});
  const uint64_t na = a.drawTriangle(at(2.3f, 1.7f), at(14.1f, 5.2f), at(6.6f, 13.9f));
  const uint64_t nb = b.drawTriangle(at(2.3f, 1.7f), at(6.6f, 13.9f), at(14.1f, 5.2f));
  EXPECT_GT(na, 30u);
  EXPECT_EQ(na, nb);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_EQ(a.coveredAt(x, y), b.coveredAt(x, y));
}

TEST(SoftwareRasterizer, SharedEdgeIsCoveredExactlyOnce) {
  SoftwareRasterizer r(10, 10);
  r.clear({1, 1, 1});
  // Two triangles of the square (1,1)-(9,9); the second is nearer, so a double
  // cover of the diagonal would be counted twice.
  const uint64_t first = r.drawTriangle(at(1, 1, 0.8f), at(9, 1, 0.8f), at(9, 9, 0.8f));
  const uint64_t second = r.drawTriangle(at(1, 1, 0.2f), at(9, 9, 0.2f), at(1, 9, 0.2f));
  EXPECT_EQ(first + second, 64u);
  for (int y = 1; y < 9; ++y)
    for (int x = 1; x < 9; ++x) EXPECT_TRUE(r.coveredAt(x, y));
}

TEST(SoftwareRasterizer, DepthBufferKeepsTheNearest) {
  const LinearColor red{1, 0, 0}, blue{0, 0, 1};
  for (int order = 0; order < 2; ++order) {
    SoftwareRasterizer r(20, 20);
    r.clear({1, 1, 1});
    auto near = [&] { r.drawTriangle(at(0, 0, 0.25f, red), at(20, 0, 0.25f, red), at(0, 20, 0.25f, red)); };
    auto far = [&] { r.drawTriangle(at(0, 0, 0.75f, blue), at(20, 0, 0.75f, blue), at(20, 20, 0.75f, blue)); };
    if (order == 0) near(), far();
    else far(), near();
    // (5, 3) is in both: red wins; (17, 12) only in the far one: blue.
    EXPECT_EQ(r.colorAt(5, 3).r, 1.0f) << "order " << order;
    EXPECT_EQ(r.colorAt(5, 3).b, 0.0f) << "order " << order;
    EXPECT_FLOAT_EQ(r.depthAt(5, 3), 0.25f);
    EXPECT_EQ(r.colorAt(17, 12).b, 1.0f);
    EXPECT_FALSE(r.coveredAt(2, 19));  // in neither triangle
  }
}

TEST(SoftwareRasterizer, InterpolatesColourAndDepth) {
  SoftwareRasterizer r(64, 64);
  r.clear({0, 0, 0});
  r.drawTriangle(at(0, 0, 0.0f, {1, 0, 0}), at(63, 0, 0.3f, {0, 1, 0}), at(0, 63, 0.6f, {0, 0, 1}));
  // At the sample centre (10.5, 20.5) the barycentric weights are (1 - 31/63, 10.5/63, 20.5/63).
  const double wb = 10.5 / 63, wc = 20.5 / 63, wa = 1 - wb - wc;
  EXPECT_NEAR(r.colorAt(10, 20).r, wa, 1e-3);
  EXPECT_NEAR(r.colorAt(10, 20).g, wb, 1e-3);
  EXPECT_NEAR(r.colorAt(10, 20).b, wc, 1e-3);
  EXPECT_NEAR(r.depthAt(10, 20), 0.3 * wb + 0.6 * wc, 1e-4);
}

TEST(SoftwareRasterizer, EdgeLinesAreDrawnOnlyNearEdges) {
  SoftwareRasterizer r(40, 40);
  r.clear({1, 1, 1});
  const EdgeStyle edges{2.0f, {0, 0, 0}, 1.0f};
  r.drawTriangle(at(0, 0, 0.5f, {1, 1, 1}), at(40, 0, 0.5f, {1, 1, 1}), at(0, 40, 0.5f, {1, 1, 1}), edges);
  EXPECT_EQ(r.colorAt(10, 0).r, 0.0f);   // 0.5 from the top edge
  EXPECT_EQ(r.colorAt(0, 10).r, 0.0f);   // 0.5 from the left edge
  EXPECT_EQ(r.colorAt(10, 10).r, 1.0f);  // well inside
  EXPECT_EQ(r.colorAt(10, 2).r, 1.0f);   // 2.5 from the top edge: beyond the half width
}

TEST(SoftwareRasterizer, RejectsDegenerateAndWildTriangles) {
  SoftwareRasterizer r(8, 8);
  r.clear({1, 1, 1});
  EXPECT_EQ(r.drawTriangle(at(1, 1), at(4, 4), at(7, 7)), 0u);  // collinear
  EXPECT_EQ(r.drawTriangle(at(1, 1), at(NAN, 4), at(7, 1)), 0u);
  EXPECT_EQ(r.drawTriangle(at(-1e9f, 1), at(1e9f, 4), at(7, 1e9f)), 0u);
  EXPECT_EQ(r.drawTriangle(at(-50, -50), at(-40, -50), at(-50, -40)), 0u);  // off screen
}

TEST(SoftwareRasterizer, ResolveAveragesInLinearLight) {
  SoftwareRasterizer r(4, 2);
  r.clear({1, 1, 1});
  r.drawTriangle(at(0, 0, 0.5f, {0, 0, 0}), at(2, 0, 0.5f, {0, 0, 0}), at(2, 2, 0.5f, {0, 0, 0}));
  r.drawTriangle(at(0, 0, 0.5f, {0, 0, 0}), at(2, 2, 0.5f, {0, 0, 0}), at(0, 2, 0.5f, {0, 0, 0}));
  const RgbImage image = r.resolve(2);
  ASSERT_EQ(image.width(), 2);
  ASSERT_EQ(image.height(), 1);
  EXPECT_EQ(image.at(0, 0), (Rgb{0, 0, 0}));
  EXPECT_EQ(image.at(1, 0), (Rgb{255, 255, 255}));
  // Half black, half white in linear light is sRGB 188, not 128.
  SoftwareRasterizer half(2, 2);
  half.clear({1, 1, 1});
  half.drawTriangle(at(0, 0, 0.5f, {0, 0, 0}), at(1, 0, 0.5f, {0, 0, 0}), at(1, 2, 0.5f, {0, 0, 0}));
  half.drawTriangle(at(0, 0, 0.5f, {0, 0, 0}), at(1, 2, 0.5f, {0, 0, 0}), at(0, 2, 0.5f, {0, 0, 0}));
  EXPECT_EQ(half.resolve(2).at(0, 0).r, linearToSrgb8(0.5f));
  EXPECT_EQ(linearToSrgb8(0.5f), 188);
  EXPECT_EQ(r.resolve(3).width(), 0);  // 3 does not divide 4
}

// ---------------------------------------------------------------- camera and shading

double coveredFraction(const SoftwareRasterizer& r) {
  size_t n = 0;
  for (int y = 0; y < r.height(); ++y)
    for (int x = 0; x < r.width(); ++x) n += r.coveredAt(x, y);
  return double(n) / double(r.width() * r.height());
}

TEST(MeshRenderer, FramesTheMeshWithinTheMargin) {
  const test::TestMesh torus = test::makeTorus(40, 20);
  for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    ViewOptions view;
    view.projection = projection;
    const Camera camera = frameCamera(torus.positions.data(), torus.vertexCount(), 200, 120, view);
    float minX = 1e9f, maxX = -1e9f, minY = 1e9f, maxY = -1e9f;
    for (uint32_t v = 0; v < torus.vertexCount(); ++v) {
      float x, y, z;
      ASSERT_TRUE(camera.project(&torus.positions[3 * v], x, y, z));
      minX = std::min(minX, x), maxX = std::max(maxX, x), minY = std::min(minY, y), maxY = std::max(maxY, y);
    }
    const float margin = view.margin;
    EXPECT_GE(minX, 200 * margin - 0.01f);
    EXPECT_LE(maxX, 200 * (1 - margin) + 0.01f);
    EXPECT_GE(minY, 120 * margin - 0.01f);
    EXPECT_LE(maxY, 120 * (1 - margin) + 0.01f);
    // Tight on at least one axis, and centred.
    const bool fillsWidth = maxX - minX > 200 * (1 - 2 * margin) - 0.5f;
    const bool fillsHeight = maxY - minY > 120 * (1 - 2 * margin) - 0.5f;
    EXPECT_TRUE(fillsWidth || fillsHeight);
    EXPECT_NEAR(0.5f * (minX + maxX), 100, 0.5f);
    EXPECT_NEAR(0.5f * (minY + maxY), 60, 0.5f);
  }
}

TEST(MeshRenderer, SphereIsLitFromTheUpperLeft) {
  const test::TestMesh sphere = test::makeSphere(24, 48);
  SoftwareRasterizer r(128, 128);
  r.clear({1, 1, 1});
  const Camera camera = frameCamera(sphere.positions.data(), sphere.vertexCount(), 128, 128);
  const uint64_t written = renderMesh(r, camera, sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount());
  EXPECT_GT(written, 0u);
  // A disc that spans the margins covers about pi/4 of the square inside them.
  const double inner = (1 - 2 * ViewOptions{}.margin) * (1 - 2 * ViewOptions{}.margin);
  EXPECT_NEAR(coveredFraction(r), 0.785 * inner, 0.06);
  auto brightness = [&](int x, int y) { const LinearColor c = r.colorAt(x, y); return c.r + c.g + c.b; };
  EXPECT_GT(brightness(45, 45), brightness(83, 83) + 0.3f);
}

TEST(MeshRenderer, OpenMeshIsLitFromBothSides) {
  const test::TestMesh grid = test::makeGrid(8, 0.0f);  // the z = 0 plane, wound towards +z
  ShadingOptions shading;
  shading.ambient = 0.05f;
  shading.fillLight = 0;
  shading.keyLight[0] = 0, shading.keyLight[1] = 0, shading.keyLight[2] = 1;  // a headlight
  float light[2];
  for (int side = 0; side < 2; ++side) {
    ViewOptions view;
    view.upAxis = 1;
    view.azimuthDegrees = side == 0 ? 0.0f : 180.0f;  // from +z, then from -z
    view.elevationDegrees = 0;
    SoftwareRasterizer r(64, 64);
    r.clear({1, 1, 1});
    const Camera camera = frameCamera(grid.positions.data(), grid.vertexCount(), 64, 64, view);
    renderMesh(r, camera, grid.positions.data(), grid.vertexCount(), grid.indices.data(), grid.triangleCount(), shading);
    ASSERT_TRUE(r.coveredAt(32, 32));
    const LinearColor c = r.colorAt(32, 32);
    const LinearColor base = side == 0 ? shading.front : shading.back;
    light[side] = c.g / base.g;
  }
  // Facing the headlight square on, both sides get (nearly) full light, not the ambient floor.
  EXPECT_GT(light[0], 0.9f);
  EXPECT_GT(light[1], 0.9f);
}

TEST(MeshRenderer, FlatAndGouraudDifferOnACurvedSurface) {
  const test::TestMesh sphere = test::makeSphere(8, 12);
  const Camera camera = frameCamera(sphere.positions.data(), sphere.vertexCount(), 96, 96);
  SoftwareRasterizer flat(96, 96), smooth(96, 96);
  ShadingOptions options;
  flat.clear({1, 1, 1});
  smooth.clear({1, 1, 1});
  options.shading = Shading::Flat;
  renderMesh(flat, camera, sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  options.shading = Shading::Gouraud;
  renderMesh(smooth, camera, sphere.positions.data(), sphere.vertexCount(), sphere.indices.data(), sphere.triangleCount(), options);
  // Flat shading has few distinct colours (one per visible face); Gouraud many.
  std::set<float> flatShades, smoothShades;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x)
      if (flat.coveredAt(x, y)) flatShades.insert(flat.colorAt(x, y).g), smoothShades.insert(smooth.colorAt(x, y).g);
  EXPECT_LE(flatShades.size(), sphere.triangleCount());
  EXPECT_GT(smoothShades.size(), 4 * flatShades.size());
}

// ---------------------------------------------------------------- layout and labels

TEST(ContactSheet, FormatsCountsAndSizes) {
  EXPECT_EQ(formatCount(0), "0");
  EXPECT_EQ(formatCount(999), "999");
  EXPECT_EQ(formatCount(1204), "1,204");
  EXPECT_EQ(formatCount(69663000), "69,663,000");
  EXPECT_EQ(formatKilobytes(806), "0.81 kB");
  EXPECT_EQ(formatKilobytes(6149), "6.1 kB");
  EXPECT_EQ(formatKilobytes(1204550), "1,204.6 kB");
  LevelMesh level;
  level.level = 3;
  level.positions.assign(3 * 1204, 0.0f);
  level.triangles.assign(3 * 2380, 0);
  level.cumulativeBytes = 6100;
  EXPECT_EQ(levelLabel(level), "L3  1,204 v  2,380 t  6.1 kB");
}

TEST(ContactSheet, BalancesRowsOfAtMostFourTiles) {
  ContactSheetOptions options;
  struct Case {
    int count, columns, rows;
  };
  for (const Case& c : {Case{1, 1, 1}, Case{4, 4, 1}, Case{5, 3, 2}, Case{6, 3, 2}, Case{8, 4, 2}, Case{9, 3, 3}, Case{30, 4, 8}}) {
    const int count = c.count;
    const ContactSheetLayout layout = layoutContactSheet(std::vector<LevelMesh>(size_t(count)), options);
    EXPECT_EQ(layout.columns, c.columns) << count;
    EXPECT_EQ(layout.rows, c.rows) << count;
    ASSERT_EQ(layout.tiles.size(), size_t(count));
    // Tiles do not overlap and stay inside the sheet.
    for (const auto& tile : layout.tiles) {
      EXPECT_GE(tile.x, 0);
      EXPECT_LE(tile.x + options.tileWidth, layout.width);
      EXPECT_LE(tile.labelY + 11 * layout.labelScale * int(tile.labelLines.size()), layout.height);
    }
    if (count > 1) {
      EXPECT_GE(layout.tiles[1].x - layout.tiles[0].x, options.tileWidth);
    }
  }
}

// ---------------------------------------------------------------- end to end

struct SheetFixture {
  std::string pwm;
  std::vector<uint8_t> stream;
};

SheetFixture writeTorusStream() {
  const test::TestMesh torus = test::makeTorus(48, 24);
  Result<EncodedStream> encoded = encodeMesh(torus.positions.data(), torus.vertexCount(), torus.indices.data(), torus.triangleCount());
  EXPECT_TRUE(encoded.isOk()) << encoded.status().message();
  SheetFixture f;
  f.pwm = test::tempPath("render_torus.pwm");
  f.stream = encoded->bytes;
  EXPECT_TRUE(test::writeBytes(f.pwm, f.stream));
  return f;
}

// Fraction of the tile's picture that is not white paper.
double inkFraction(const DecodedPng& png, int x0, int y0, int w, int h) {
  size_t n = 0;
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) n += png.pixel(x, y) != 0xFFFFFFu;
  return double(n) / double(w * h);
}

TEST(RenderCommand, DrawsEveryLevelOfAStream) {
  const SheetFixture f = writeTorusStream();
  Result<std::vector<ByteSpan>> spans = streamLevelSpans(f.stream.data(), f.stream.size());
  ASSERT_TRUE(spans.isOk()) << spans.status().message();
  ASSERT_GE(spans->size(), 3u) << "the torus should give several levels";
  Result<DecodedLevels> decoded = decodeLevelMeshes(*spans, {});
  ASSERT_TRUE(decoded.isOk()) << decoded.status().message();
  ASSERT_EQ(decoded->levels.size(), spans->size());

  const std::string out = test::tempPath("render_torus.png");
  std::remove(out.c_str());
  std::string errors;
  ASSERT_EQ(runTool("render " + f.pwm + " " + out + " --size 160x128", &errors), 0) << errors;
  const DecodedPng png = readPng(test::readBytes(out));
  ASSERT_TRUE(png.error.empty()) << png.error;

  ContactSheetOptions options;
  options.tileWidth = 160;
  options.tileHeight = 128;
  options.title = "title";  // the tool always draws one
  const ContactSheetLayout layout = layoutContactSheet(decoded->levels, options);
  EXPECT_EQ(png.height, layout.height);
  EXPECT_GE(png.width, layout.width);  // a long title may widen the sheet

  std::set<uint32_t> colours;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) colours.insert(png.pixel(x, y));
  EXPECT_GT(colours.size(), 200u) << "a shaded picture has many distinct colours";

  std::vector<double> ink;
  for (const auto& tile : layout.tiles) {
    ink.push_back(inkFraction(png, tile.x, tile.y, options.tileWidth, options.tileHeight));
    EXPECT_GT(ink.back(), 0.08) << "tile at " << tile.x << "," << tile.y << " is nearly blank";
    EXPECT_LT(ink.back(), 0.95);
    // The label under the picture has ink too.
    EXPECT_GT(inkFraction(png, tile.x, tile.labelY, options.tileWidth, 11), 0.01);
  }
  // The coarsest and the finest level look different.
  const auto& first = layout.tiles.front();
  const auto& last = layout.tiles.back();
  size_t differing = 0;
  for (int y = 0; y < options.tileHeight; ++y)
    for (int x = 0; x < options.tileWidth; ++x) differing += png.pixel(first.x + x, first.y + y) != png.pixel(last.x + x, last.y + y);
  EXPECT_GT(differing, size_t(options.tileWidth * options.tileHeight / 20));
}

TEST(RenderCommand, OutputIsDeterministicAndOptionsChangeIt) {
  const SheetFixture f = writeTorusStream();
  const std::string a = test::tempPath("render_a.png"), b = test::tempPath("render_b.png"), c = test::tempPath("render_c.png");
  ASSERT_EQ(runTool("render " + f.pwm + " " + a + " --levels 0,2 --size 96x96"), 0);
  ASSERT_EQ(runTool("render " + f.pwm + " " + b + " --levels 2,0 --size 96x96"), 0);
  ASSERT_EQ(runTool("render " + f.pwm + " " + c + " --levels 0,2 --size 96x96 --wireframe --flat --ortho --up +z"), 0);
  const std::vector<uint8_t> pa = test::readBytes(a), pb = test::readBytes(b), pc = test::readBytes(c);
  ASSERT_FALSE(pa.empty());
  EXPECT_TRUE(pa == pb);
  const DecodedPng da = readPng(pa), dc = readPng(pc);
  ASSERT_TRUE(da.error.empty() && dc.error.empty());
  EXPECT_EQ(da.width, dc.width);
  EXPECT_FALSE(da.rgb == dc.rgb);
}

TEST(RenderCommand, BadInputAndArgumentsFailCleanly) {
  const SheetFixture f = writeTorusStream();
  const std::string out = test::tempPath("render_bad.png");
  std::string errors;
  EXPECT_EQ(runTool("render " + f.pwm + " " + out + " --levels 999", &errors), 2);
  EXPECT_NE(errors.find("render_torus.pwm"), std::string::npos) << errors;
  EXPECT_EQ(runTool("render " + f.pwm + " " + out + " --levels 1,x", &errors), 2);
  EXPECT_EQ(runTool("render " + f.pwm + " " + out + " --size 10x10", &errors), 2);
  EXPECT_EQ(runTool("render " + f.pwm + " " + out + " --size 300", &errors), 2);
  EXPECT_EQ(runTool("render " + f.pwm + " " + out + " --up w", &errors), 2);
  // Every level at the largest tile size would be a sheet of over 100 million pixels: refused before allocating.
  EXPECT_EQ(runTool("render " + f.pwm + " " + out + " --size 2048x2048", &errors), 1);
  EXPECT_NE(errors.find("pixels"), std::string::npos) << errors;

  // A truncated stream and random bytes: a one-line error, exit 1.
  const std::string truncated = test::tempPath("render_truncated.pwm");
  ASSERT_TRUE(test::writeBytes(truncated, std::vector<uint8_t>(f.stream.begin(), f.stream.begin() + long(f.stream.size() / 2))));
  EXPECT_EQ(runTool("render " + truncated + " " + out, &errors), 1);
  EXPECT_NE(errors.find("render_truncated.pwm"), std::string::npos) << errors;
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 1) << errors;
  // Damaged level payloads behind an intact header: the decoder sees them.
  Result<codec::StreamHeader> header = codec::readStreamHeader(f.stream.data(), f.stream.size());
  ASSERT_TRUE(header.isOk());
  for (size_t stride : {7, 29}) {
    std::vector<uint8_t> garbage(f.stream);
    for (size_t i = header->headerBytes + 2; i < garbage.size(); i += stride) garbage[i] ^= 0x5A;
    const std::string damaged = test::tempPath("render_damaged.pwm");
    ASSERT_TRUE(test::writeBytes(damaged, garbage));
    const int status = runTool("render " + damaged + " " + out, &errors);
    EXPECT_TRUE(status == 0 || status == 1) << "a damaged stream may still decode; it must not crash: " << errors;
    if (status == 1) {  // a sanitizer report would also exit 1: insist on our own one-line message
      EXPECT_EQ(errors.rfind("pwmesh: ", 0), 0u) << errors;
      EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 1) << errors;
    }
  }
  EXPECT_EQ(runTool("render /nonexistent/mesh.pwm " + out, &errors), 1);
}

TEST(RenderCommand, LevelSpansFollowTheLevelTable) {
  const SheetFixture f = writeTorusStream();
  Result<std::vector<ByteSpan>> spans = streamLevelSpans(f.stream.data(), f.stream.size());
  ASSERT_TRUE(spans.isOk());
  size_t total = 0;
  for (const ByteSpan& s : *spans) {
    EXPECT_EQ(s.data, f.stream.data() + total);
    total += s.size;
  }
  EXPECT_EQ(total, f.stream.size());
  EXPECT_FALSE(streamLevelSpans(f.stream.data(), total - 1).isOk());
  Result<DecodedLevels> some = decodeLevelMeshes(*spans, {1, 0});
  ASSERT_TRUE(some.isOk());
  ASSERT_EQ(some->levels.size(), 2u);
  EXPECT_EQ(some->levels[0].level, 0u);
  EXPECT_EQ(some->levels[0].cumulativeBytes, (*spans)[0].size);
  EXPECT_EQ(some->levels[1].cumulativeBytes, (*spans)[0].size + (*spans)[1].size);
  EXPECT_LT(some->levels[0].vertexCount(), some->levels[1].vertexCount());
  EXPECT_EQ(some->totalBytes, f.stream.size());
  EXPECT_EQ(some->finalPositions.size(), size_t(3 * 48 * 24));
  EXPECT_FALSE(decodeLevelMeshes(*spans, {uint32_t(spans->size())}).isOk());
}

TEST(RenderCommand, DrawsAPrimitiveOfAConvertedGlb) {
  const test::TestMesh torus = test::makeTorus(48, 24);
  Scene scene;
  scene.sourcePath = "torus";
  scene.format = "obj";
  Primitive primitive;
  primitive.positions = torus.positions;
  primitive.indices = torus.indices;
  scene.primitives.push_back(primitive);
  const test::TestMesh sphere = test::makeSphere(16, 32);
  primitive.primitive = 1;
  primitive.positions = sphere.positions;
  primitive.indices = sphere.indices;
  scene.primitives.push_back(primitive);
  Result<ConvertResult> converted = convertScene(scene);
  ASSERT_TRUE(converted.isOk()) << converted.status().message();
  const std::string glb = test::tempPath("render_torus.glb");
  ASSERT_TRUE(test::writeBytes(glb, converted->glb));

  // The spans the loader gives are the converter's levels, byte for byte in size.
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(glb);
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 2u);
  const std::vector<ConvertedLevel>& levels = converted->primitives[0].levels;
  ASSERT_EQ(asset->primitives()[0].levels.size(), levels.size());
  std::vector<ByteSpan> spans;
  for (uint32_t k = 0; k < levels.size(); ++k) {
    spans.push_back(asset->levelBytes(0, k));
    EXPECT_EQ(spans.back().size, levels[k].bytes);
  }
  Result<DecodedLevels> decoded = decodeLevelMeshes(spans, {});
  ASSERT_TRUE(decoded.isOk()) << decoded.status().message();
  EXPECT_EQ(decoded->levels.back().vertexCount(), torus.vertexCount());

  const std::string out = test::tempPath("render_glb.png");
  std::string errors;
  ASSERT_EQ(runTool("render " + glb + " " + out + " --levels 0,1 --size 96x96", &errors), 0) << errors;
  const DecodedPng png = readPng(test::readBytes(out));
  ASSERT_TRUE(png.error.empty()) << png.error;
  ContactSheetOptions options;
  options.tileWidth = options.tileHeight = 96;
  options.title = "title";
  std::vector<LevelMesh> two(decoded->levels.begin(), decoded->levels.begin() + 2);
  const ContactSheetLayout layout = layoutContactSheet(two, options);
  EXPECT_EQ(png.height, layout.height);
  for (const auto& tile : layout.tiles) EXPECT_GT(inkFraction(png, tile.x, tile.y, 96, 96), 0.08);
  // The second primitive, the sphere, draws differently from the torus.
  const std::string second = test::tempPath("render_glb_sphere.png");
  ASSERT_EQ(runTool("render " + glb + " " + second + " --levels 0,1 --size 96x96 --primitive 1", &errors), 0) << errors;
  const DecodedPng sphereSheet = readPng(test::readBytes(second));
  ASSERT_TRUE(sphereSheet.error.empty()) << sphereSheet.error;
  EXPECT_FALSE(sphereSheet.rgb == png.rgb);
  EXPECT_EQ(runTool("render " + glb + " " + out + " --primitive 2", &errors), 2);
  EXPECT_NE(errors.find("progressive primitives 0..1"), std::string::npos) << errors;
}

TEST(RenderCommand, RendersASharedModel) {
  const std::string model = test::sharedModel("horse.off");
  if (model.empty()) GTEST_SKIP() << "shared models not found";
  Result<Scene> scene = readScene(model);
  if (!scene && scene.status().code() == StatusCode::Unsupported) GTEST_SKIP() << "no OFF reader in this build";
  ASSERT_TRUE(scene.isOk()) << scene.status().message();
  const std::string out = test::tempPath("render_horse.png");
  std::string errors;
  ASSERT_EQ(runTool("render " + model + " " + out + " --levels 0,8,16 --size 200x200", &errors), 0) << errors;
  const DecodedPng png = readPng(test::readBytes(out));
  ASSERT_TRUE(png.error.empty()) << png.error;
  EXPECT_GT(png.width, 3 * 200);
  EXPECT_GT(inkFraction(png, 0, 0, png.width, png.height), 0.1);
}

}  // namespace
}  // namespace pwmesh
