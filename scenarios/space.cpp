// scenarios/space.cpp — see space.h.
#include "scenarios/space.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace infobot::scenarios {

Space Space::Discrete(int32_t n) {
  INFOBOT_CHECK(n > 0);
  Space s;
  s.kind_ = Kind::kDiscrete;
  s.nvec_ = {n};
  s.size_ = 1;
  return s;
}

Space Space::MultiDiscrete(std::vector<int32_t> nvec) {
  for (int32_t n : nvec) INFOBOT_CHECK(n > 0);
  Space s;
  s.kind_ = Kind::kMultiDiscrete;
  s.size_ = static_cast<int>(nvec.size());
  s.nvec_ = std::move(nvec);
  return s;
}

Space Space::Box(std::vector<int> shape, float low, float high) {
  INFOBOT_CHECK(low <= high);
  Space s;
  s.kind_ = Kind::kBox;
  s.size_ = 1;
  for (int d : shape) {
    INFOBOT_CHECK(d >= 0);
    s.size_ *= d;
  }
  s.shape_ = std::move(shape);
  s.low_ = low;
  s.high_ = high;
  return s;
}

bool Space::Contains(const int32_t* x) const {
  if (kind_ == Kind::kBox) return false;
  for (int i = 0; i < size_; ++i)
    if (x[i] < 0 || x[i] >= nvec_[i]) return false;
  return true;
}

bool Space::Contains(const float* x) const {
  if (kind_ != Kind::kBox) return false;
  for (int i = 0; i < size_; ++i)
    if (!std::isfinite(x[i]) || x[i] < low_ || x[i] > high_) return false;
  return true;
}

std::string Space::ToString() const {
  std::ostringstream s;
  auto list = [&s](const auto& v) {
    s << "[";
    for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    s << "]";
  };
  switch (kind_) {
    case Kind::kDiscrete: s << "Discrete(" << nvec_[0] << ")"; break;
    case Kind::kMultiDiscrete:
      s << "MultiDiscrete(";
      list(nvec_);
      s << ")";
      break;
    case Kind::kBox:
      s << "Box(";
      list(shape_);
      s << ", " << low_ << ", " << high_ << ")";
      break;
  }
  return s.str();
}

void Space::Sample(Rng& rng, int32_t* out) const {
  INFOBOT_CHECK(is_discrete());
  for (size_t k = 0; k < nvec_.size(); ++k) out[k] = static_cast<int32_t>(rng.UniformInt(static_cast<uint32_t>(nvec_[k])));
}

void Space::Sample(Rng& rng, float* out, float unbounded) const {
  INFOBOT_CHECK(!is_discrete());
  const float lo = std::isfinite(low_) ? low_ : -unbounded, hi = std::isfinite(high_) ? high_ : unbounded;
  for (int k = 0; k < size_; ++k) out[k] = static_cast<float>(rng.Uniform(lo, hi));
}

}  // namespace infobot::scenarios
