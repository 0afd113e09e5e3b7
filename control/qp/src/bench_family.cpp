// Bit-exact generator of the QP benchmark family. Compiled with -ffp-contract=off: every product
// and sum is rounded separately, sums run left to right from 0.0, exactly as the reference says.
#include "orbit/control/qp/bench_family.hpp"

#include <cstring>

namespace orbit::control::qp::bench {

std::uint64_t SplitMix64::next() noexcept {
  s_ += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = s_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SplitMix64::uniform(double a, double b) noexcept {
  constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;
  return a + (b - a) * (static_cast<double>(next() >> 11) * kTwoPowMinus53);
}

void draw_raw(SplitMix64& rng, int neq, int nin, RawDraw& raw) noexcept {
  raw.neq = neq;
  raw.nin = nin;
  for (double& v : raw.M) {
    v = rng.uniform(-1.0, 1.0);
  }
  for (double& v : raw.f) {
    v = rng.uniform(-1.0, 1.0);
  }
  for (double& v : raw.x0) {
    v = rng.uniform(-0.5, 0.5);
  }
  for (int k = 0; k < neq * kN; ++k) {
    raw.Aeq[k] = rng.uniform(-1.0, 1.0);
  }
  for (int r = 0; r < nin; ++r) {
    for (int k = 0; k < kN; ++k) {
      raw.Ain[r * kN + k] = rng.uniform(-1.0, 1.0);
    }
    raw.s[r] = rng.uniform(0.0, 1.0);
  }
  for (int i = 0; i < kN; ++i) {
    raw.wl[i] = rng.uniform(0.2, 1.0);
    raw.wu[i] = rng.uniform(0.2, 1.0);
  }
}

void assemble(const RawDraw& raw, BenchProblem& out) noexcept {
  out.neq = raw.neq;
  out.nin = raw.nin;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      double sum = 0.0;
      for (int k = 0; k < kN; ++k) {
        sum += raw.M[k * kN + i] * raw.M[k * kN + j];
      }
      out.H[i * kN + j] = sum + 0.1 * (i == j ? 1.0 : 0.0);
    }
  }
  for (int i = 0; i < kN; ++i) {
    out.f[i] = raw.f[i];
  }
  for (int r = 0; r < raw.neq; ++r) {
    double sum = 0.0;
    for (int k = 0; k < kN; ++k) {
      out.Aeq[r * kN + k] = raw.Aeq[r * kN + k];
      sum += raw.Aeq[r * kN + k] * raw.x0[k];
    }
    out.beq[r] = sum;
  }
  for (int r = 0; r < raw.nin; ++r) {
    double sum = 0.0;
    for (int k = 0; k < kN; ++k) {
      out.Ain[r * kN + k] = raw.Ain[r * kN + k];
      sum += raw.Ain[r * kN + k] * raw.x0[k];
    }
    out.bin[r] = sum + raw.s[r];
  }
  for (int i = 0; i < kN; ++i) {
    out.lb[i] = raw.x0[i] - raw.wl[i];
    out.ub[i] = raw.x0[i] + raw.wu[i];
  }
}

void ColdFamily::next(BenchProblem& out) noexcept {
  const int neq = 4 + static_cast<int>(rng_.next() % 3u);
  const int nin = 2 + static_cast<int>(rng_.next() % 9u);
  draw_raw(rng_, neq, nin, raw_);
  assemble(raw_, out);
}

WarmSequence::WarmSequence() noexcept {
  SplitMix64 rng(kWarmSeed);
  for (RawDraw& key : keys_) {
    draw_raw(rng, 5, 6, key);
  }
}

namespace {
void blend(const double* a, const double* b, double w, int count, double* out) noexcept {
  for (int k = 0; k < count; ++k) {
    out[k] = (1.0 - w) * a[k] + w * b[k];
  }
}
}  // namespace

void WarmSequence::step(int t, BenchProblem& out) const noexcept {
  const int j = t / 100;
  const double a = static_cast<double>(t % 100) / 100.0;
  const RawDraw& k0 = keys_[j];
  const RawDraw& k1 = keys_[j + 1];
  RawDraw raw;
  raw.neq = k0.neq;
  raw.nin = k0.nin;
  blend(k0.M, k1.M, a, kN * kN, raw.M);
  blend(k0.f, k1.f, a, kN, raw.f);
  blend(k0.x0, k1.x0, a, kN, raw.x0);
  blend(k0.Aeq, k1.Aeq, a, raw.neq * kN, raw.Aeq);
  blend(k0.Ain, k1.Ain, a, raw.nin * kN, raw.Ain);
  blend(k0.s, k1.s, a, raw.nin, raw.s);
  blend(k0.wl, k1.wl, a, kN, raw.wl);
  blend(k0.wu, k1.wu, a, kN, raw.wu);
  assemble(raw, out);
}

void ProblemHash::bytes(const double* v, int count) noexcept {
  for (int k = 0; k < count; ++k) {
    unsigned char b[sizeof(double)];
    std::memcpy(b, &v[k], sizeof(double));
    for (unsigned char c : b) {
      h_ ^= c;
      h_ *= 0x100000001b3ull;
    }
  }
}

void ProblemHash::add(const BenchProblem& p) noexcept {
  bytes(p.H, kN * kN);
  bytes(p.f, kN);
  bytes(p.Aeq, p.neq * kN);
  bytes(p.beq, p.neq);
  bytes(p.Ain, p.nin * kN);
  bytes(p.bin, p.nin);
  bytes(p.lb, kN);
  bytes(p.ub, kN);
}

}  // namespace orbit::control::qp::bench
