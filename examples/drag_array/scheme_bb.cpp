// drag_array's momentum-exchange bounce-back runs (drag.hpp).
#include "drag.hpp"

namespace lbdem::examples::drag_array {

int run_bb(const Options& o, const io::Json& s) {
  return with_real(o.real, [&]<class T>() {
    return with_collision(o.collision, [&]<template <class, class> class Col>() {
      using C = Col<D3Q19, T>;
      const C col(o.tau);
      if (o.scheme == "bb-ladd")
        return run<T, C, coupling::BounceBack<coupling::ForceLadd>>(o, s, col);
      return run<T, C, coupling::BounceBack<coupling::ForceWen>>(o, s, col);
    });
  });
}

}  // namespace lbdem::examples::drag_array
