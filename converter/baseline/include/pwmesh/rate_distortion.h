// Rate-distortion comparison of pwmesh against its baselines in one run:
// every pwmesh level (uniform, lifted and adaptive), single-rate Draco over a qp
// sweep, and a discrete LOD chain (meshoptimizer's simplifier, each LOD
// compressed with Draco), plus decode speed ratios against Draco.
#pragma once

#include <cstdint>
#include <optional>

#include "pwmesh/bd_rate.h"
#include <string>
#include <vector>

#include "pwmesh/bare_mesh.h"
#include "pwmesh/encoder.h"
#include "pwmesh/status.h"

namespace pwmesh {

struct RdPoint {
  uint64_t bytes = 0;     // cumulative bytes up to this point
  double bpv = 0;         // bytes * 8 / the full mesh's vertex count
  double rmsDiag = 0;     // RMS surface distance to the original / bounding-box diagonal
  double hausdorffDiag = 0;
  uint32_t vertices = 0, triangles = 0;
  int qp = 0;             // Draco points: the quantization
};

struct CompareOptions {
  int quant = 12;
  bool adaptive = true;            // also measure adaptive precision
  bool lifting = true;             // also measure the lifted stream (EncodeOptions::lifting)
  int threshold = 200;
  // The adaptive curve's nearest-neighbour search (EncodeOptions::neighbours).
  EncodeOptions::Neighbours neighbours = EncodeOptions::Neighbours::FinalMesh;
  uint64_t distanceSamples = 50000;  // area samples per direction per measurement
  int speedRuns = 7;               // decode timings: median of this many runs
  bool lodChain = true;
};

struct SpeedReport {
  uint32_t triangles = 0;
  double oursDecodeMs = 0, dracoCl7DecodeMs = 0, dracoCl10DecodeMs = 0;
  double oursEncodeMs = 0, dracoCl10EncodeMs = 0;
};

struct CompareReport {
  int quant = 12;
  uint32_t vertices = 0, triangles = 0;
  std::vector<RdPoint> ours, oursLifted, oursAdaptive, dracoCl10, dracoCl7, lodChain;
  double liftedBpvIncrease = 0;       // the lifted stream's size over the uniform one's, minus 1
  double oursConnectivityBpv = 0, oursGeometryBpv = 0;
  double adaptiveErrorBound = 0;      // per axis, mesh units
  std::optional<double> bdRateVsDraco;          // ours (uniform) against Draco cl10, percent
  std::optional<double> bdRateAdaptiveVsDraco;  // ours adaptive against Draco cl10
  std::optional<double> bdRateLiftedVsDraco;    // ours lifted against Draco cl10
  // Our levels (uniform) within the LOD chain's range of cumulative rates, and
  // those with less error than the chain at the same rate.
  CurveBelow levelsBelowLodChain;
  CurveBelow liftedLevelsBelowLodChain;    // the same for the lifted stream
  CurveBelow adaptiveLevelsBelowLodChain;  // and for the adaptive one
  SpeedReport speed;
};

Result<CompareReport> compareMesh(const BareMesh& mesh, const CompareOptions& options);

// The report as JSON text (the `pwmesh compare --json` object).
std::string compareReportJson(const CompareReport& report, const std::string& input);
// RMS/diag (log axis) against bpv, one curve per codec, as an SVG document.
std::string compareReportSvg(const CompareReport& report, const std::string& title);

}  // namespace pwmesh
