#include "pwmesh/rate_distortion.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "pwmesh/bd_rate.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/draco_baseline.h"
#include "pwmesh/encoder.h"
#include "pwmesh/surface_distance.h"

namespace pwmesh {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

Result<SurfaceDistance> distanceTo(const BareMesh& original, const float* positions, size_t vertexCount, const uint32_t* indices,
                                   size_t triangleCount, uint64_t samples) {
  TriangleMeshView a{original.positions.data(), original.vertexCount(), original.triangles.data(), original.triangleCount()};
  TriangleMeshView b{positions, vertexCount, indices, triangleCount};
  SurfaceDistanceOptions o;
  o.areaSamples = samples;
  return surfaceDistance(a, b, o);
}

// Every level of one pwmesh stream, measured against the original.
Status measureLevels(const BareMesh& mesh, const EncodedStream& stream, uint64_t samples, std::vector<RdPoint>& out) {
  codec::StreamDecoder decoder;
  uint64_t cumulative = 0;
  for (uint32_t level = 0; level < stream.levels.size(); ++level) {
    const uint64_t offset = level == 0 ? 0 : decoder.levelOffset(level);
    Status st = level == 0 ? decoder.decodeBase(stream.bytes.data(), stream.bytes.size())
                           : decoder.decodeNext(stream.bytes.data() + offset, stream.bytes.size() - offset);
    if (!st) return st;
    cumulative += stream.levels[level].bytes;
    const std::vector<float> positions = decoder.positionsAsFloat();
    const codec::MeshState& m = decoder.mesh();
    auto d = distanceTo(mesh, positions.data(), m.vertexCount(), m.triangles.data(), m.triangleCount(), samples);
    if (!d) return d.status();
    RdPoint p;
    p.bytes = cumulative;
    p.bpv = double(cumulative) * 8 / mesh.vertexCount();
    p.rmsDiag = d->rmsDiag;
    p.hausdorffDiag = d->hausdorffDiag;
    p.vertices = m.vertexCount();
    p.triangles = m.triangleCount();
    out.push_back(p);
  }
  return Status::ok();
}

Result<RdPoint> measureDraco(const BareMesh& mesh, const float* positions, size_t vertexCount, const uint32_t* indices,
                             size_t triangleCount, int qp, int cl, uint64_t samples, uint64_t bytesBefore) {
  draco_baseline::DracoOptions o;
  o.quantPosition = qp;
  o.compressionLevel = cl;
  auto bytes = draco_baseline::encodeMesh(positions, vertexCount, indices, triangleCount, o);
  if (!bytes) return bytes.status();
  auto decoded = draco_baseline::decodeMesh(bytes->data(), bytes->size());
  if (!decoded) return decoded.status();
  auto d = distanceTo(mesh, decoded->positions.data(), decoded->positions.size() / 3, decoded->indices.data(),
                      decoded->indices.size() / 3, samples);
  if (!d) return d.status();
  RdPoint p;
  p.bytes = bytesBefore + bytes->size();
  p.bpv = double(p.bytes) * 8 / mesh.vertexCount();
  p.rmsDiag = d->rmsDiag;
  p.hausdorffDiag = d->hausdorffDiag;
  p.vertices = static_cast<uint32_t>(decoded->positions.size() / 3);
  p.triangles = static_cast<uint32_t>(decoded->indices.size() / 3);
  p.qp = qp;
  return p;
}

std::vector<RatePoint> ratePoints(const std::vector<RdPoint>& curve) {
  std::vector<RatePoint> out;
  for (const RdPoint& p : curve)
    if (p.rmsDiag > 0) out.push_back({p.bpv, p.rmsDiag});
  return out;
}

}  // namespace

Result<CompareReport> compareMesh(const BareMesh& mesh, const CompareOptions& options) {
  CompareReport r;
  r.quant = options.quant;
  r.vertices = mesh.vertexCount();
  r.triangles = mesh.triangleCount();
  const uint64_t samples = options.distanceSamples;

  EncodeOptions uniform;
  uniform.quantBits = options.quant;
  auto t0 = Clock::now();
  auto stream = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), uniform);
  r.speed.oursEncodeMs = msSince(t0);
  if (!stream) return stream.status();
  for (const EncodedLevel& l : stream->levels) {
    r.oursConnectivityBpv += l.connectivityBits / mesh.vertexCount();
    r.oursGeometryBpv += l.geometryBits / mesh.vertexCount();
  }
  PWMESH_RETURN_IF_ERROR(measureLevels(mesh, *stream, samples, r.ours));
  if (options.lifting) {
    EncodeOptions lifting = uniform;
    lifting.lifting = true;
    auto l = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), lifting);
    if (!l) return l.status();
    r.liftedBpvIncrease = double(l->bytes.size()) / double(stream->bytes.size()) - 1;
    PWMESH_RETURN_IF_ERROR(measureLevels(mesh, *l, samples, r.oursLifted));
  }
  if (options.adaptive) {
    EncodeOptions adaptive = uniform;
    adaptive.adaptive = true;
    adaptive.threshold = options.threshold;
    adaptive.neighbours = options.neighbours;
    auto a = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), adaptive);
    if (!a) return a.status();
    r.adaptiveErrorBound = a->maxError;
    PWMESH_RETURN_IF_ERROR(measureLevels(mesh, *a, samples, r.oursAdaptive));
  }
  for (int qp = 4; qp <= 16; ++qp) {
    for (int cl : {10, 7}) {
      auto p = measureDraco(mesh, mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), qp, cl, samples, 0);
      if (!p) return p.status();
      (cl == 10 ? r.dracoCl10 : r.dracoCl7).push_back(*p);
    }
  }
  // The discrete LOD chain: coarsest first, each LOD Draco-compressed at Q.
  if (options.lodChain) {
    std::vector<std::vector<uint32_t>> lods;
    for (int d = 16; d >= 2; d /= 2) {
      std::vector<uint32_t> lod(mesh.triangles.size());
      const size_t target = (mesh.triangles.size() / 3 / size_t(d)) * 3;
      float resultError = 0;
      lod.resize(meshopt_simplify(lod.data(), mesh.triangles.data(), mesh.triangles.size(), mesh.positions.data(), mesh.vertexCount(),
                                  sizeof(float) * 3, target, 1.0f, 0, &resultError));
      if (lod.size() >= 3) lods.push_back(std::move(lod));
    }
    lods.push_back(mesh.triangles);
    uint64_t chain = 0;
    for (const std::vector<uint32_t>& lod : lods) {
      // Only the vertices a LOD uses are stored with it.
      std::vector<uint32_t> remap(mesh.vertexCount());
      const size_t unique = meshopt_optimizeVertexFetchRemap(remap.data(), lod.data(), lod.size(), mesh.vertexCount());
      std::vector<float> positions(unique * 3);
      std::vector<uint32_t> indices(lod.size());
      meshopt_remapVertexBuffer(positions.data(), mesh.positions.data(), mesh.vertexCount(), sizeof(float) * 3, remap.data());
      meshopt_remapIndexBuffer(indices.data(), lod.data(), lod.size(), remap.data());
      auto p = measureDraco(mesh, positions.data(), unique, indices.data(), indices.size() / 3, options.quant, 10, samples, chain);
      if (!p) return p.status();
      chain = p->bytes;
      r.lodChain.push_back(*p);
    }
  }
  r.bdRateVsDraco = bdRatePercent(ratePoints(r.dracoCl10), ratePoints(r.ours));
  if (options.adaptive) {
    r.bdRateAdaptiveVsDraco = bdRatePercent(ratePoints(r.dracoCl10), ratePoints(r.oursAdaptive));
    r.adaptiveLevelsBelowLodChain = pointsBelow(ratePoints(r.lodChain), ratePoints(r.oursAdaptive));
  }
  r.levelsBelowLodChain = pointsBelow(ratePoints(r.lodChain), ratePoints(r.ours));
  if (options.lifting) {
    r.bdRateLiftedVsDraco = bdRatePercent(ratePoints(r.dracoCl10), ratePoints(r.oursLifted));
    r.liftedLevelsBelowLodChain = pointsBelow(ratePoints(r.lodChain), ratePoints(r.oursLifted));
  }

  // Decode speed, in this run, against Draco at the same quantization.
  r.speed.triangles = mesh.triangleCount();
  std::vector<double> ours, cl7, cl10;
  draco_baseline::DracoOptions d10, d7;
  d10.quantPosition = d7.quantPosition = options.quant;
  d10.compressionLevel = 10;
  d7.compressionLevel = 7;
  t0 = Clock::now();
  auto b10 = draco_baseline::encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), d10);
  r.speed.dracoCl10EncodeMs = msSince(t0);
  auto b7 = draco_baseline::encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.triangles.data(), mesh.triangleCount(), d7);
  if (!b10 || !b7) return !b10 ? b10.status() : b7.status();
  for (int run = 0; run < std::max(1, options.speedRuns); ++run) {
    t0 = Clock::now();
    codec::StreamDecoder decoder;
    Status st = decoder.decodeStream(stream->bytes.data(), stream->bytes.size());
    ours.push_back(msSince(t0));
    if (!st) return st;
    t0 = Clock::now();
    auto x = draco_baseline::decodeMesh(b7->data(), b7->size());
    cl7.push_back(msSince(t0));
    t0 = Clock::now();
    auto y = draco_baseline::decodeMesh(b10->data(), b10->size());
    cl10.push_back(msSince(t0));
    if (!x || !y) return Status(StatusCode::Internal, "Draco could not decode its own output");
  }
  r.speed.oursDecodeMs = median(ours);
  r.speed.dracoCl7DecodeMs = median(cl7);
  r.speed.dracoCl10DecodeMs = median(cl10);
  return r;
}

std::string compareReportJson(const CompareReport& r, const std::string& input) {
  using nlohmann::json;
  auto curve = [](const std::vector<RdPoint>& c, bool withQp) {
    json a = json::array();
    for (const RdPoint& p : c) {
      json o = {{"bytes", p.bytes}, {"bpv", p.bpv}, {"rmsDiag", p.rmsDiag}, {"hausdorffDiag", p.hausdorffDiag},
                {"vertices", p.vertices}, {"triangles", p.triangles}};
      if (withQp) o["qp"] = p.qp;
      a.push_back(o);
    }
    return a;
  };
  auto summary = [&](const std::vector<RdPoint>& c) {
    json o = {{"levels", curve(c, false)}};
    if (!c.empty()) {
      o["bytes"] = c.back().bytes;
      o["bpv"] = c.back().bpv;
      o["rmsDiag"] = c.back().rmsDiag;
    }
    return o;
  };
  auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  auto reach = [&](const std::vector<RdPoint>& c, double d) {
    std::vector<RatePoint> pts;
    for (const RdPoint& p : c) pts.push_back({p.bpv, p.rmsDiag});
    return optional(rateAtDistortion(pts, d));
  };
  json j;
  j["input"] = input;
  j["quant"] = r.quant;
  j["vertices"] = r.vertices;
  j["triangles"] = r.triangles;
  j["ours"] = summary(r.ours);
  j["ours"]["connectivityBpv"] = r.oursConnectivityBpv;
  j["ours"]["geometryBpv"] = r.oursGeometryBpv;
  j["oursLifted"] = summary(r.oursLifted);
  j["oursLifted"]["bpvIncrease"] = r.liftedBpvIncrease;
  j["oursAdaptive"] = summary(r.oursAdaptive);
  j["oursAdaptive"]["errorBound"] = r.adaptiveErrorBound;
  j["draco"] = {{"cl10", curve(r.dracoCl10, true)}, {"cl7", curve(r.dracoCl7, true)}};
  j["lodChain"] = curve(r.lodChain, false);
  j["bdRateVsDraco"] = optional(r.bdRateVsDraco);
  j["bdRateAdaptiveVsDraco"] = optional(r.bdRateAdaptiveVsDraco);
  j["bdRateLiftedVsDraco"] = optional(r.bdRateLiftedVsDraco);
  auto below = [](const CurveBelow& c) {
    return nlohmann::json{{"compared", c.compared}, {"below", c.below}, {"chainBelowFinal", c.referenceBelowLast}};
  };
  j["levelsBelowLodChain"] = below(r.levelsBelowLodChain);
  j["liftedLevelsBelowLodChain"] = below(r.liftedLevelsBelowLodChain);
  j["adaptiveLevelsBelowLodChain"] = below(r.adaptiveLevelsBelowLodChain);
  j["bpvAtRmsDiag"] = {
      {"1e-3", {{"ours", reach(r.ours, 1e-3)}, {"oursLifted", reach(r.oursLifted, 1e-3)}, {"oursAdaptive", reach(r.oursAdaptive, 1e-3)}, {"dracoCl10", reach(r.dracoCl10, 1e-3)}}},
      {"1e-4", {{"ours", reach(r.ours, 1e-4)}, {"oursLifted", reach(r.oursLifted, 1e-4)}, {"oursAdaptive", reach(r.oursAdaptive, 1e-4)}, {"dracoCl10", reach(r.dracoCl10, 1e-4)}}}};
  const SpeedReport& s = r.speed;
  auto rate = [&](double ms) { return ms > 0 ? double(s.triangles) / (ms * 1e3) : 0.0; };  // million triangles per second
  j["speed"] = {{"triangles", s.triangles},
                {"oursDecodeMs", s.oursDecodeMs},
                {"dracoCl7DecodeMs", s.dracoCl7DecodeMs},
                {"dracoCl10DecodeMs", s.dracoCl10DecodeMs},
                {"oursMTrianglesPerSecond", rate(s.oursDecodeMs)},
                {"dracoCl7MTrianglesPerSecond", rate(s.dracoCl7DecodeMs)},
                {"decodeSpeedVsDracoCl7", s.oursDecodeMs > 0 ? s.dracoCl7DecodeMs / s.oursDecodeMs : 0.0},
                {"oursEncodeMs", s.oursEncodeMs},
                {"dracoCl10EncodeMs", s.dracoCl10EncodeMs},
                {"encodeTimeVsDracoCl10", s.dracoCl10EncodeMs > 0 ? s.oursEncodeMs / s.dracoCl10EncodeMs : 0.0}};
  return j.dump(1);
}

std::string compareReportSvg(const CompareReport& r, const std::string& title) {
  const double W = 720, H = 480, left = 80, right = 180, top = 40, bottom = 60;
  struct Series {
    const std::vector<RdPoint>* points;
    const char* name;
    const char* colour;
  };
  const Series series[] = {{&r.ours, "pwmesh levels", "#d62728"},
                           {&r.oursLifted, "pwmesh lifted", "#9467bd"},
                           {&r.oursAdaptive, "pwmesh adaptive", "#ff7f0e"},
                           {&r.dracoCl10, "Draco cl10 (qp sweep)", "#1f77b4"},
                           {&r.dracoCl7, "Draco cl7 (qp sweep)", "#17becf"},
                           {&r.lodChain, "LOD chain + Draco", "#2ca02c"}};
  double maxBpv = 1, minErr = 1e9, maxErr = 1e-9;
  for (const Series& s : series)
    for (const RdPoint& p : *s.points) {
      if (p.rmsDiag <= 0) continue;
      maxBpv = std::max(maxBpv, p.bpv);
      minErr = std::min(minErr, p.rmsDiag);
      maxErr = std::max(maxErr, p.rmsDiag);
    }
  maxBpv = std::min(maxBpv, 40.0);
  const double lo = std::floor(std::log10(minErr)), hi = std::ceil(std::log10(maxErr));
  auto X = [&](double bpv) { return left + (W - left - right) * std::min(bpv, maxBpv) / maxBpv; };
  auto Y = [&](double err) { return top + (H - top - bottom) * (hi - std::log10(err)) / std::max(1.0, hi - lo); };
  char buf[512];
  std::string svg;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" font-size=\"12\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n<text x=\"%.0f\" y=\"24\" font-size=\"15\">%s</text>\n",
                W, H, left, title.c_str());
  svg += buf;
  // Axes, ticks and grid.
  for (double e = lo; e <= hi; e += 1) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n",
                  left, Y(std::pow(10, e)), W - right, Y(std::pow(10, e)), left - 6, Y(std::pow(10, e)) + 4, int(e));
    svg += buf;
  }
  const double step = maxBpv > 20 ? 5 : (maxBpv > 8 ? 2 : 1);
  for (double b = 0; b <= maxBpv + 1e-9; b += step) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
                  X(b), top, X(b), H - bottom, X(b), H - bottom + 16, b);
    svg += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n"
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">bits per vertex (cumulative)</text>\n"
                "<text transform=\"translate(18 %.1f) rotate(-90)\" text-anchor=\"middle\">RMS distance / bounding-box diagonal</text>\n",
                left, top, W - left - right, H - top - bottom, (left + W - right) / 2, H - 18, (top + H - bottom) / 2);
  svg += buf;
  int row = 0;
  for (const Series& s : series) {
    if (s.points->empty()) continue;
    std::string path;
    for (const RdPoint& p : *s.points) {
      if (p.rmsDiag <= 0 || p.bpv > maxBpv) continue;
      std::snprintf(buf, sizeof buf, "%s%.1f,%.1f", path.empty() ? "" : " ", X(p.bpv), Y(p.rmsDiag));
      path += buf;
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"%s\"/>\n", X(p.bpv), Y(p.rmsDiag), s.colour);
      svg += buf;
    }
    svg += "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" + std::string(s.colour) + "\" points=\"" + path + "\"/>\n";
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"3\"/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                  W - right + 12, top + 14 + 18.0 * row, W - right + 32, top + 14 + 18.0 * row, s.colour, W - right + 38,
                  top + 18 + 18.0 * row, s.name);
    svg += buf;
    ++row;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace pwmesh
