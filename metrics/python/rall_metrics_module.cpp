// The `rall_metrics` Python module: the trajectory metrics that reproduce kitti-odom-eval, rpg
// and evo, on NumPy arrays, returning the dictionaries of `rall evaluate`'s JSON report.
// Poses are (N, 3) arrays of x [m], y [m], theta [rad] or (N, 4, 4) homogeneous matrices;
// covariances are (N, 3, 3) over (x, y, theta).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "rall/metrics/association.hpp"
#include "rall/metrics/report.hpp"
#include "rall/metrics/trajectory_io.hpp"

namespace py = pybind11;
using namespace rall::metrics;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Trajectory to_trajectory(const Array& poses, const char* name) {
  Trajectory t;
  if (poses.ndim() == 2 && poses.shape(1) == 3) {
    const auto p = poses.unchecked<2>();
    for (py::ssize_t i = 0; i < p.shape(0); ++i)
      t.poses.push_back(pose_from_xytheta(p(i, 0), p(i, 1), p(i, 2)));
  } else if (poses.ndim() == 3 && poses.shape(1) == 4 && poses.shape(2) == 4) {
    const auto p = poses.unchecked<3>();
    for (py::ssize_t i = 0; i < p.shape(0); ++i) {
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = p(i, r, c);
      t.poses.emplace_back(m);
    }
  } else {
    throw py::value_error(std::string(name) + ": expected an (N, 3) array of x, y, theta or an " +
                          "(N, 4, 4) array of poses");
  }
  return t;
}

std::vector<Cov3> to_covariances(const Array& cov) {
  if (cov.ndim() != 3 || cov.shape(1) != 3 || cov.shape(2) != 3)
    throw py::value_error("cov: expected an (N, 3, 3) array");
  const auto c = cov.unchecked<3>();
  std::vector<Cov3> out;
  for (py::ssize_t i = 0; i < c.shape(0); ++i) {
    Cov3 m;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m(r, k) = c(i, r, k);
    out.push_back(m);
  }
  return out;
}

py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace

PYBIND11_MODULE(rall_metrics, m) {
  m.doc() = "Trajectory metrics of the RaLL harness (the same numbers as `rall evaluate`)";

  m.def(
      "read_trajectory",
      [](const std::string& path, const std::string& format) {
        const Trajectory t = read_trajectory(path, parse_trajectory_format(format));
        py::array_t<double> poses(
            {static_cast<py::ssize_t>(t.size()), py::ssize_t{4}, py::ssize_t{4}});
        auto p = poses.mutable_unchecked<3>();
        for (std::size_t i = 0; i < t.size(); ++i)
          for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
              p(static_cast<py::ssize_t>(i), r, c) = t.poses[i].matrix()(r, c);
        py::object stamps = py::none();
        if (!t.stamps_s.empty()) stamps = py::array_t<double>(t.stamps_s.size(), t.stamps_s.data());
        return py::make_tuple(poses, stamps);
      },
      py::arg("path"), py::arg("format"),
      "(poses (N, 4, 4), stamps (N,) or None) from a rall, kitti or tum file");

  m.def(
      "associate",
      [](const std::vector<double>& gt_stamps, const std::vector<double>& est_stamps,
         double max_diff, double offset) {
        const Association a = associate_by_stamp(gt_stamps, est_stamps, {max_diff, offset});
        py::dict d;
        d["gt_index"] = a.gt_index;
        d["est_index"] = a.est_index;
        d["gt_unmatched"] = a.gt_unmatched;
        d["est_unmatched"] = a.est_unmatched;
        d["max_abs_diff_s"] = a.max_abs_diff_s;
        return d;
      },
      py::arg("gt_stamps"), py::arg("est_stamps"), py::arg("max_diff") = 0.125,
      py::arg("offset") = 0.0, "Pairs by timestamp as `rall evaluate` (evo's rule, one to one)");

  m.def(
      "evaluate",
      [](const Array& gt, const Array& est, std::optional<Array> cov, const std::string& align,
         const std::string& rpg_align, std::optional<std::vector<int>> lengths, double rpe_delta,
         const std::string& rpe_unit, bool all_pairs) {
        EvaluationOptions o;
        o.ate_align = parse_alignment(align);
        o.rpg.align = parse_alignment(rpg_align);
        if (lengths) o.kitti_lengths_m = *lengths;
        o.rpe = {rpe_delta, parse_rpe_unit(rpe_unit), all_pairs};
        std::optional<std::vector<Cov3>> c;
        if (cov) c = to_covariances(*cov);
        return to_python(
            evaluate_trajectory(to_trajectory(gt, "gt"), to_trajectory(est, "est"), c, o));
      },
      py::arg("gt"), py::arg("est"), py::arg("cov") = py::none(), py::arg("align") = "none",
      py::arg("rpg_align") = "sim3", py::arg("lengths") = py::none(), py::arg("rpe_delta") = 1.0,
      py::arg("rpe_unit") = "frames", py::arg("all_pairs") = false,
      "Every metric: the dictionary of rall evaluate's report (ate, kitti, rpg, rpe[, nees])");

  m.def(
      "ate",
      [](const Array& gt, const Array& est, const std::string& align) {
        return to_python(to_json(compute_ate(to_trajectory(gt, "gt"), to_trajectory(est, "est"),
                                             parse_alignment(align))));
      },
      py::arg("gt"), py::arg("est"), py::arg("align") = "none");
  m.def(
      "kitti_drift",
      [](const Array& gt, const Array& est, std::optional<std::vector<int>> lengths) {
        return to_python(
            to_json(compute_kitti_drift(to_trajectory(gt, "gt"), to_trajectory(est, "est"),
                                        lengths ? *lengths : kitti_default_lengths())));
      },
      py::arg("gt"), py::arg("est"), py::arg("lengths") = py::none());
  m.def(
      "rpg",
      [](const Array& gt, const Array& est, const std::string& align) {
        RpgOptions o;
        o.align = parse_alignment(align);
        return to_python(
            to_json(compute_rpg_relative(to_trajectory(gt, "gt"), to_trajectory(est, "est"), o)));
      },
      py::arg("gt"), py::arg("est"), py::arg("align") = "sim3");
  m.def(
      "rpe",
      [](const Array& gt, const Array& est, double delta, const std::string& unit, bool all_pairs) {
        return to_python(to_json(compute_rpe(to_trajectory(gt, "gt"), to_trajectory(est, "est"),
                                             {delta, parse_rpe_unit(unit), all_pairs})));
      },
      py::arg("gt"), py::arg("est"), py::arg("delta") = 1.0, py::arg("unit") = "frames",
      py::arg("all_pairs") = false);
  m.def(
      "nees",
      [](const Array& gt, const Array& est, const Array& cov) {
        return to_python(to_json(
            compute_nees(to_trajectory(gt, "gt"), to_trajectory(est, "est"), to_covariances(cov))));
      },
      py::arg("gt"), py::arg("est"), py::arg("cov"));
}
