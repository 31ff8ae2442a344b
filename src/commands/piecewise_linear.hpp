#pragma once
// Linear interpolation in a table of ascending x, held at the end values outside it (planform stations).
#include <vector>

namespace rotor3d {

inline double interpolateClamped(const std::vector<double>& x, const std::vector<double>& y, double at) {
    if (x.empty()) return 0.0;
    if (at <= x.front()) return y.front();
    for (std::size_t i = 0; i + 1 < x.size(); ++i)
        if (at <= x[i + 1]) return y[i] + (y[i + 1] - y[i]) * (at - x[i]) / (x[i + 1] - x[i]);
    return y.back();
}

}  // namespace rotor3d
