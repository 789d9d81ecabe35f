#pragma once
// The empty coupling slot: particles and fluid (if both exist) do not exchange momentum. A dry
// DEM model names it and compiles no lattice; a fluid-only model names it and holds no particles.
namespace lbdem::coupling {

struct None {
  static constexpr bool couples = false;
  static constexpr const char* name = "none";
};

}  // namespace lbdem::coupling
