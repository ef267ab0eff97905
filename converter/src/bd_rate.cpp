#include "pwmesh/bd_rate.h"

#include <algorithm>
#include <cmath>

namespace pwmesh {
namespace {

struct Fit {
  std::vector<double> c;  // coefficients, lowest degree first
  double lo = 0, hi = 0;  // log-distortion range of the points
};

std::optional<Fit> fitCurve(const std::vector<RatePoint>& points) {
  std::vector<std::pair<double, double>> xy;
  for (const RatePoint& p : points)
    if (p.bpv > 0 && p.distortion > 0 && std::isfinite(p.bpv) && std::isfinite(p.distortion))
      xy.push_back({std::log10(p.distortion), std::log10(p.bpv)});
  if (xy.size() < 2) return std::nullopt;
  const int degree = static_cast<int>(std::min<size_t>(3, xy.size() - 1));
  const int n = degree + 1;
  // Normal equations of the least-squares polynomial, solved by Gaussian elimination.
  std::vector<double> a(size_t(n * (n + 1)), 0.0);
  for (const auto& [x, y] : xy)
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a[size_t(i * (n + 1) + j)] += std::pow(x, i + j);
      a[size_t(i * (n + 1) + n)] += y * std::pow(x, i);
    }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(a[size_t(r * (n + 1) + col)]) > std::fabs(a[size_t(pivot * (n + 1) + col)])) pivot = r;
    if (std::fabs(a[size_t(pivot * (n + 1) + col)]) < 1e-15) return std::nullopt;
    for (int k = 0; k <= n; ++k) std::swap(a[size_t(col * (n + 1) + k)], a[size_t(pivot * (n + 1) + k)]);
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const double f = a[size_t(r * (n + 1) + col)] / a[size_t(col * (n + 1) + col)];
      for (int k = col; k <= n; ++k) a[size_t(r * (n + 1) + k)] -= f * a[size_t(col * (n + 1) + k)];
    }
  }
  Fit fit;
  for (int i = 0; i < n; ++i) fit.c.push_back(a[size_t(i * (n + 1) + n)] / a[size_t(i * (n + 1) + i)]);
  fit.lo = fit.hi = xy[0].first;
  for (const auto& p : xy) {
    fit.lo = std::min(fit.lo, p.first);
    fit.hi = std::max(fit.hi, p.first);
  }
  return fit;
}

// Integral of the polynomial from lo to hi.
double integral(const Fit& f, double lo, double hi) {
  double s = 0;
  for (size_t i = 0; i < f.c.size(); ++i) s += f.c[i] * (std::pow(hi, double(i + 1)) - std::pow(lo, double(i + 1))) / double(i + 1);
  return s;
}

}  // namespace

std::optional<double> bdRatePercent(const std::vector<RatePoint>& reference, const std::vector<RatePoint>& test) {
  const auto r = fitCurve(reference), t = fitCurve(test);
  if (!r || !t) return std::nullopt;
  const double lo = std::max(r->lo, t->lo), hi = std::min(r->hi, t->hi);
  if (!(hi > lo)) return std::nullopt;
  const double meanDiff = (integral(*t, lo, hi) - integral(*r, lo, hi)) / (hi - lo);
  return (std::pow(10.0, meanDiff) - 1.0) * 100.0;
}

// y at x on the straight line through (x0, y0) and (x1, y1) in log-log; all > 0.
static double logLogInterpolate(double x0, double y0, double x1, double y1, double x) {
  const double lx0 = std::log(x0), lx1 = std::log(x1);
  const double t = lx1 == lx0 ? 1.0 : (std::log(x) - lx0) / (lx1 - lx0);
  return std::exp(std::log(y0) + t * (std::log(y1) - std::log(y0)));
}

std::optional<double> rateAtDistortion(const std::vector<RatePoint>& curve, double distortion) {
  std::vector<RatePoint> p;
  for (const RatePoint& x : curve)
    if (x.bpv > 0 && x.distortion >= 0) p.push_back(x);
  std::sort(p.begin(), p.end(), [](const RatePoint& a, const RatePoint& b) { return a.bpv < b.bpv; });
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i].distortion > distortion) continue;
    if (i == 0 || p[i - 1].distortion <= 0 || p[i].distortion <= 0) return p[i].bpv;
    // Between p[i-1] (above the target) and p[i] (at or below), in log-log.
    return logLogInterpolate(p[i - 1].distortion, p[i - 1].bpv, p[i].distortion, p[i].bpv, distortion);
  }
  return std::nullopt;
}

std::optional<double> distortionAtRate(const std::vector<RatePoint>& curve, double bpv) {
  std::vector<RatePoint> p;
  for (const RatePoint& x : curve)
    if (x.bpv > 0 && x.distortion > 0) p.push_back(x);
  std::sort(p.begin(), p.end(), [](const RatePoint& a, const RatePoint& b) { return a.bpv < b.bpv; });
  if (p.empty() || bpv < p.front().bpv || bpv > p.back().bpv) return std::nullopt;
  for (size_t i = 1; i < p.size(); ++i) {
    if (bpv > p[i].bpv) continue;
    return logLogInterpolate(p[i - 1].bpv, p[i - 1].distortion, p[i].bpv, p[i].distortion, bpv);
  }
  return p.front().distortion;  // a single point, hit exactly
}

CurveBelow pointsBelow(const std::vector<RatePoint>& reference, const std::vector<RatePoint>& test) {
  CurveBelow out;
  for (const RatePoint& x : test) {
    const std::optional<double> d = distortionAtRate(reference, x.bpv);
    if (!d) continue;
    ++out.compared;
    if (x.distortion < *d) ++out.below;
    if (*d < test.back().distortion) ++out.referenceBelowLast;
  }
  return out;
}

}  // namespace pwmesh
