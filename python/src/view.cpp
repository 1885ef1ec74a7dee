// visforce.view: the viewer's server (src/view) on a thread of its own, for a notebook or a script.
#include "bindings.hpp"

#include "visforce/config.hpp"
#if VISFORCE_HAS_VIEW
#include <memory>
#include <thread>

#include "visforce/view/view_server.hpp"
#endif

namespace visforce::python {

#if VISFORCE_HAS_VIEW
namespace {

// A server and the thread it serves on; stop() (or the object's end) stops and joins it. The
// server's threads never touch Python: they need no GIL.
class Viewer {
 public:
  Viewer(const Scenario& scenario, const std::string& host, int port, const std::string& out, double max_duration) {
    view::ViewLimits limits;
    limits.max_duration = max_duration;
    view::ServerOptions options;
    options.host = host;
    options.port = port;
    options.out_dir = out;
    options.web_root = view::default_web_root();
    server_ = std::make_unique<view::ViewServer>(std::make_shared<const view::ViewApi>(scenario, limits), options);
    thread_ = std::thread([s = server_.get()] { s->serve(); });
  }
  ~Viewer() { stop(); }
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  std::string url() const { return server_->url(); }
  bool running() const { return thread_.joinable(); }
  void stop() {
    if (!thread_.joinable()) return;
    server_->stop();
    thread_.join();
  }

 private:
  std::unique_ptr<view::ViewServer> server_;
  std::thread thread_;
};

}  // namespace
#endif

void bind_view(py::module_& m) {
#if VISFORCE_HAS_VIEW
  py::class_<Viewer>(m, "_Viewer")
      .def(py::init<const Scenario&, const std::string&, int, const std::string&, double>(), py::arg("scenario"),
           py::arg("host"), py::arg("port"), py::arg("out"), py::arg("max_duration"))
      .def_property_readonly("url", &Viewer::url)
      .def_property_readonly("running", &Viewer::running)
      .def("stop", &Viewer::stop, py::call_guard<py::gil_scoped_release>());
#else
  (void)m;
#endif
}

}  // namespace visforce::python
