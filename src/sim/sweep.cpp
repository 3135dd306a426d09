#include "omniwbc/sim/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <cstdio>
#include <cstdlib>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"

namespace omniwbc {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/// The standard normal CDF.
double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// A draw of N(mean, sd) restricted to [lo, hi] by inverting the CDF (bisection:
/// every draw is in range, and takes a bounded time).
double truncatedNormal(SweepRandom& rng, double mean, double sd, double lo, double hi) {
  const double a = (lo - mean) / sd, b = (hi - mean) / sd;
  const double pa = phi(a), pb = phi(b);
  const double u = pa + rng.uniform() * (pb - pa);
  double x0 = a, x1 = b;
  for (int i = 0; i < 200 && x1 - x0 > 1e-14 * std::max(1.0, std::abs(x0)); ++i) {
    const double m = 0.5 * (x0 + x1);
    (phi(m) < u ? x0 : x1) = m;
  }
  return std::clamp(mean + sd * 0.5 * (x0 + x1), lo, hi);
}

/// k * quantum, with the product's rounding noise removed (0.1 * 3 is 0.3, not 0.30000000000000004).
double multiple(long k, double quantum) {
  const double v = static_cast<double>(k) * quantum;
  char text[40];
  std::snprintf(text, sizeof text, "%.15g", v);
  return v == 0.0 ? 0.0 : std::strtod(text, nullptr);
}

/// The nearest multiple of the quantum; within [low, high] for the bounded kinds.
double quantize(double x, const SweepDistribution& d) {
  if (d.quantum <= 0) return x;
  long k = std::lround(x / d.quantum);
  if (d.kind == SweepDistribution::Kind::TruncatedNormal) k = std::clamp(k, quantumLow(d), quantumHigh(d));
  return multiple(k, d.quantum);
}

}  // namespace

long quantumLow(const SweepDistribution& d) { return static_cast<long>(std::ceil(d.low / d.quantum - 1e-9)); }
long quantumHigh(const SweepDistribution& d) { return static_cast<long>(std::floor(d.high / d.quantum + 1e-9)); }

SweepRandom::SweepRandom(std::uint64_t seed) {
  for (std::uint64_t& s : s_) s = splitmix64(seed);
}

std::uint64_t SweepRandom::next() {  // xoshiro256** (Blackman and Vigna, 2018)
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double SweepRandom::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double SweepRandom::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * M_PI * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

long SweepSpec::gridSize() const {
  double g = 1;  // in double: a product past 2^63 is caught, not wrapped
  for (const SweepParameter& p : parameters)
    if (p.distribution.kind == SweepDistribution::Kind::Values) g *= static_cast<double>(p.distribution.values.size());
  return g > 9e18 ? std::numeric_limits<long>::max() : static_cast<long>(g);
}

long SweepSpec::runs() const {
  const double r = static_cast<double>(gridSize()) * static_cast<double>(samples);
  return r > 9e18 ? std::numeric_limits<long>::max() : gridSize() * samples;
}

std::vector<std::string> SweepSpec::columns() const {
  std::vector<std::string> c;
  for (const SweepParameter& p : parameters) c.insert(c.end(), p.names.begin(), p.names.end());
  return c;
}

std::vector<std::vector<std::string>> SweepSpec::paths() const {
  std::vector<std::vector<std::string>> c;
  for (const SweepParameter& p : parameters) c.insert(c.end(), p.paths.begin(), p.paths.end());
  return c;
}

SweepRun drawRun(const SweepSpec& spec, long index) {
  const long runs = spec.runs();
  if (index < 0 || index >= runs)
    throw Error("sweep", cat("run ", index, " does not exist (the study has runs 0 to ", runs - 1, ")"));
  SweepRun run;
  run.index = index;
  // Common random numbers: draw k of every grid point uses the same stream (seeded
  // by seed and k), so grid points differ only by their grid values.
  const long draw = index % spec.samples;
  std::uint64_t mix = spec.seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(draw + 1));
  run.seed = splitmix64(mix);
  SweepRandom rng(run.seed);
  long grid = index / spec.samples;  // mixed radix over the Values parameters, first parameter slowest
  std::vector<long> digit(spec.parameters.size(), 0);
  for (std::size_t i = spec.parameters.size(); i-- > 0;) {
    const SweepDistribution& d = spec.parameters[i].distribution;
    if (d.kind != SweepDistribution::Kind::Values) continue;
    const long n = static_cast<long>(d.values.size());
    digit[i] = grid % n;
    grid /= n;
  }
  using Kind = SweepDistribution::Kind;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const SweepDistribution& d = spec.parameters[i].distribution;
    switch (d.kind) {
      case Kind::Fixed: run.values.push_back(d.value); break;
      case Kind::Values: run.values.push_back(d.values[static_cast<std::size_t>(digit[i])]); break;
      case Kind::Uniform:
        if (d.quantum > 0) {  // each multiple in [low, high] equally likely (rounding would halve the ends)
          const long lo = quantumLow(d), n = quantumHigh(d) - lo + 1;
          run.values.push_back(multiple(lo + std::min(n - 1, static_cast<long>(rng.uniform() * static_cast<double>(n))), d.quantum));
        } else {
          run.values.push_back(d.low + (d.high - d.low) * rng.uniform());
        }
        break;
      case Kind::Normal: run.values.push_back(quantize(d.mean + d.stddev * rng.normal(), d)); break;
      case Kind::TruncatedNormal:
        run.values.push_back(quantize(truncatedNormal(rng, d.mean, d.stddev, d.low, d.high), d));
        break;
      case Kind::JointNormal: {
        Eigen::VectorXd z(d.joint_mean.size());
        for (Eigen::Index k = 0; k < z.size(); ++k) z[k] = rng.normal();
        const Eigen::VectorXd x = d.joint_mean + d.joint_chol.triangularView<Eigen::Lower>() * z;
        for (Eigen::Index k = 0; k < x.size(); ++k) run.values.push_back(quantize(x[k], d));
        break;
      }
    }
  }
  return run;
}

std::vector<long> shardIndices(long runs, long k, long n) {
  if (n < 1 || k < 0 || k >= n)
    throw Error("sweep", cat("shard ", k, "/", n, " does not exist (K/N needs N >= 1 and 0 <= K < N)"));
  std::vector<long> out;
  for (long i = k; i < runs; i += n) out.push_back(i);
  return out;
}

namespace {
std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double avg = 0.5 * static_cast<double>(i + j);
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = avg;
    i = j + 1;
  }
  return r;
}
}  // namespace

double rankCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3) return 0.0;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n, my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace omniwbc
