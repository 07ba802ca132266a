// How a grid value of sigma relates to the density: a point sample at the cell centre or the cell
// average (docs/design.md "Grids"). Each kernel is built for one of them.
#pragma once
#include <string_view>

namespace diskgrav {

enum class Sampling { point, cell_average };

constexpr std::string_view sampling_name(Sampling s) {
  return s == Sampling::point ? "point" : "average";
}

}  // namespace diskgrav
