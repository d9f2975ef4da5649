#pragma once
/// The CSV form of a simulated trajectory: header t,q0..q{n-1},qp0..qp{n-1},qpp0..qpp{n-1},
/// one row per stored instant, every number with 17 significant digits (round-trips).
#include <cstdio>

#include "mbobs/simulation.hpp"

namespace mbobs::cli {

void writeTrajectoryCsv(std::FILE* out, const Trajectory& trajectory);

}  // namespace mbobs::cli
