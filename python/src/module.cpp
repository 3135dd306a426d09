// The omniwbc Python module (docs/python.md): the library's names in
// snake_case, numpy in and out.
#include "common.hpp"

#include <sstream>

#include "omniwbc/core/error.hpp"

namespace omniwbc::python {

std::string shapeText(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

Eigen::Map<const Eigen::VectorXd> vector(const Array& a, Eigen::Index n, const char* name) {
  const bool ok = (a.ndim() == 1 && a.shape(0) == n) ||
                  (a.ndim() == 2 && ((a.shape(0) == n && a.shape(1) == 1) || (a.shape(0) == 1 && a.shape(1) == n)));
  if (!ok)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",), got " + shapeText(a));
  return {a.data(), n};
}

Eigen::MatrixXd matrix(const Array& a, Eigen::Index rows, Eigen::Index cols, const char* name) {
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(rows) + ", " + std::to_string(cols) +
                          "), got " + shapeText(a));
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(a.data(), rows, cols);
}

int frameIndex(const Model& model, const py::object& frame) {
  if (py::isinstance<py::str>(frame)) {
    const std::string name = frame.cast<std::string>();
    const int f = model.frameId(name);
    if (f < 0) throw py::key_error("unknown frame '" + name + "' (the robot has: " + model.frameNames() + ")");
    return f;
  }
  const int f = frame.cast<int>();
  if (f < 0 || f >= static_cast<int>(model.frames.size()))
    throw py::index_error("frame index " + std::to_string(f) + " out of range (0.." +
                          std::to_string(model.frames.size() - 1) + ")");
  return f;
}

int bodyIndex(const Model& model, const py::object& body) {
  if (py::isinstance<py::str>(body)) {
    const std::string name = body.cast<std::string>();
    if (const int b = model.bodyId(name); b >= 0) return b;
    if (const int f = model.frameId(name); f >= 0) return model.frames[f].body;
    throw py::key_error("unknown body or frame '" + name + "'");
  }
  const int b = body.cast<int>();
  if (b < 0 || b >= model.nv)
    throw py::index_error("body index " + std::to_string(b) + " out of range (0.." + std::to_string(model.nv - 1) + ")");
  return b;
}

py::array readOnlyView(const double* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                       py::handle owner) {
  py::array a(py::dtype::of<double>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace omniwbc::python

PYBIND11_MODULE(_omniwbc, m) {
  using namespace omniwbc::python;
  m.doc() = "omniwbc: whole-body modelling, control and human safety for mecanum mobile manipulators";
  static py::exception<omniwbc::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<StatusError> status_error(m, "StatusError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const omniwbc::Error& e) {
      error(e.what());
    } catch (const StatusError& e) {
      status_error(e.what());
    }
  });
  bindModel(m);
  bindControl(m);
  bindSafety(m);
  bindSim(m);
}
