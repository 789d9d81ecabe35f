#pragma once
// Basic types shared by every module: the index type, the real-type concept and fixed-size vectors.
#include <concepts>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

namespace lbdem {

/// Signed index for cells, particles and contacts (signed so that loops vectorize and
/// neighbour offsets can be negative).
using index_t = std::ptrdiff_t;

/// The real type of a model: float or double (long double is not vectorizable and not supported).
template <class T>
concept Real = std::same_as<T, float> || std::same_as<T, double>;

/// Fixed-size column vector of the model's dimension (2 or 3).
template <Real T, int D>
using Vec = Eigen::Matrix<T, D, 1>;

template <Real T, int D>
using Mat = Eigen::Matrix<T, D, D>;

}  // namespace lbdem
