#pragma once
// Shared pieces of the Python bindings (docs/python.md): numpy arrays in with
// their shapes checked (ValueError naming the argument and the shape it needs),
// Status to exceptions, frames and bodies by index or by name.
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "omniwbc/core/status.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc::python {

namespace py = pybind11;

/// A float64 array as the C++ side reads it (forcecast: ints become floats;
/// what cannot be converted raises TypeError).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Raised for a Status other than Ok (its message names the call and the status).
struct StatusError : std::runtime_error {
  StatusError(const std::string& call, Status s)
      : std::runtime_error(call + ": " + toString(s)), status(s) {}
  Status status;
};

inline void check(Status s, const char* call) {
  if (s != Status::Ok) throw StatusError(call, s);
}

/// "(10,)", "(6, 10)".
std::string shapeText(const py::array& a);

/// A vector of exactly n entries (1-d, or n x 1 / 1 x n); ValueError otherwise.
Eigen::Map<const Eigen::VectorXd> vector(const Array& a, Eigen::Index n, const char* name);
/// A fixed-size vector (3 or 6 entries).
template <int N>
Eigen::Matrix<double, N, 1> fixedVector(const Array& a, const char* name) {
  return vector(a, N, name);
}
/// A rows x cols matrix (row-major numpy input).
Eigen::MatrixXd matrix(const Array& a, Eigen::Index rows, Eigen::Index cols, const char* name);

/// A frame given as an index or a name; IndexError / KeyError naming the frames otherwise.
int frameIndex(const Model& model, const py::object& frame);
/// A body given as an index or a name (body or frame name: the frame's body).
int bodyIndex(const Model& model, const py::object& body);

/// A read-only numpy view of memory owned by `owner` (kept alive by the array).
py::array readOnlyView(const double* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                       py::handle owner);
/// Column-major Eigen storage as a read-only view.
template <typename Derived>
py::array readOnlyView(const Eigen::PlainObjectBase<Derived>& m, py::handle owner) {
  const auto s = static_cast<py::ssize_t>(sizeof(double));
  if (Derived::ColsAtCompileTime == 1)
    return readOnlyView(m.data(), {static_cast<py::ssize_t>(m.rows())}, {s}, owner);
  return readOnlyView(m.data(), {static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())},
                      {s, s * static_cast<py::ssize_t>(m.rows())}, owner);
}

void bindModel(py::module_& m);
void bindControl(py::module_& m);
void bindSafety(py::module_& m);
void bindSim(py::module_& m);

}  // namespace omniwbc::python
