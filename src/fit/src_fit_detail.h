// lvstab fit — internal helpers (not installed).
#pragma once

#include "lvstab/core/eigen_types.h"

namespace lvstab::fit::detail {

/// 1 / z computed as conj(z) / |z|^2: reciprocal(conj z) == conj(reciprocal z) exactly.
inline Complex reciprocal(Complex z) {
  const double x = z.real();
  const double y = z.imag();
  const double inv = 1.0 / (x * x + y * y);
  return {x * inv, -y * inv};
}

}  // namespace lvstab::fit::detail
