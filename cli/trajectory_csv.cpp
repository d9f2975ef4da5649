#include "trajectory_csv.hpp"

#include <string>

namespace mbobs::cli {

void writeTrajectoryCsv(std::FILE* out, const Trajectory& trajectory) {
  const auto n = trajectory.q.cols();
  std::string header = "t";
  for (const char* prefix : {"q", "qp", "qpp"})
    for (Eigen::Index j = 0; j < n; ++j) {
      header += ',';
      header += prefix;
      header += std::to_string(j);
    }
  std::fprintf(out, "%s\n", header.c_str());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    std::fprintf(out, "%.17g", trajectory.t[i]);
    for (const Eigen::MatrixXd* block : {&trajectory.q, &trajectory.qp, &trajectory.qpp})
      for (Eigen::Index j = 0; j < n; ++j) std::fprintf(out, ",%.17g", (*block)(row, j));
    std::fputc('\n', out);
  }
}

}  // namespace mbobs::cli
