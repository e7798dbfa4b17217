#pragma once
/// @file ccc.hpp
/// The front end's output record: one Concentric Contrasting Circle found in a frame.
#include <cstdint>

#include "core/fixed.hpp"
#include "core/limits.hpp"
#include "core/static_vector.hpp"

namespace arreg::vision {

/// White CCC: white centre disc inside a black ring. Black CCC: black centre inside a white ring.
enum class CccKind : uint8_t { kWhite, kBlack };

struct Ccc {
  Q16 x, y;           ///< image of the circles' common centre, px, Q15.16 (pixel centres at integer coordinates)
  Q16 outerRadiusPx;  ///< the ring's mean outer radius, px
  Q16 innerRadiusPx;  ///< the centre disc's mean radius, px
  CccKind kind = CccKind::kWhite;
  uint8_t contrast = 0;  ///< grey levels between the ring and the centre (a quality figure)
};

}  // namespace arreg::vision
