#pragma once
/// Gather and scatter of coordinates by index lists (independent and dependent coordinates).
/// Plain loops on purpose: Eigen's indexed views copy the index list, which allocates on every
/// use, and these run inside every step.
#include <vector>

#include <Eigen/Core>

namespace mbobs {

/// dst[i] = src[indices[i]]
template <class Src, class Dst>
inline void gather(const Src& src, const std::vector<int>& indices, Dst&& dst) {
  for (std::size_t i = 0; i < indices.size(); ++i)
    dst[static_cast<Eigen::Index>(i)] = src[indices[i]];
}

/// dst[indices[i]] = src[i]
template <class Src, class Dst>
inline void scatter(const Src& src, const std::vector<int>& indices, Dst&& dst) {
  for (std::size_t i = 0; i < indices.size(); ++i)
    dst[indices[i]] = src[static_cast<Eigen::Index>(i)];
}

/// dst[indices[i]] += src[i]
template <class Src, class Dst>
inline void scatterAdd(const Src& src, const std::vector<int>& indices, Dst&& dst) {
  for (std::size_t i = 0; i < indices.size(); ++i)
    dst[indices[i]] += src[static_cast<Eigen::Index>(i)];
}

/// dst[indices[i]] = value
template <class Dst>
inline void fill(const std::vector<int>& indices, double value, Dst&& dst) {
  for (int index : indices) dst[index] = value;
}

/// dst.col(i) = src.col(indices[i]), entry by entry: the columns are short (a linkage's 4 to 16
/// constraints), where a column assignment costs more in dispatch than in copying.
template <class Src, class Dst>
inline void gatherColumns(const Src& src, const std::vector<int>& indices, Dst&& dst) {
  const Eigen::Index rows = src.rows();
  for (std::size_t i = 0; i < indices.size(); ++i)
    for (Eigen::Index r = 0; r < rows; ++r) dst(r, static_cast<Eigen::Index>(i)) = src(r, indices[i]);
}

}  // namespace mbobs
