#pragma once
// `visforce view`'s local web server: the page's static files and ViewApi's answers over HTTP
// (cpp-httplib), bound to loopback unless told otherwise.
#include <filesystem>
#include <memory>
#include <string>

#include "visforce/view/view_api.hpp"

namespace visforce::view {

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< the address bound; another than loopback is the caller's choice
  int port = 0;                    ///< 0: a free port
  /// The page's folder (index.html, view.js, view.css and lib/ with three.js and dygraphs), read
  /// once at start: the server answers those names and no others.
  std::filesystem::path web_root;
  /// Where the page's "save" writes (a scenario YAML, a run folder); empty: saving on the server is
  /// refused (the page still downloads the YAML).
  std::filesystem::path out_dir;
  int threads = 16;  ///< connections served at once; runs beyond ViewLimits::max_concurrent_work wait
};

/// The page's folder beside an installed or a built `visforce`: `PREFIX/share/visforce/view`, or
/// the build tree's; throws std::runtime_error naming both when neither holds index.html.
std::filesystem::path default_web_root();

class ViewServer {
 public:
  /// Reads the page's files and binds the port. Throws std::runtime_error naming the file or the
  /// address when one cannot be read or bound.
  ViewServer(std::shared_ptr<const ViewApi> api, ServerOptions options);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  int port() const;
  /// http://host:port/
  std::string url() const;
  /// Serves until stop(); returns false when listening failed.
  bool serve();
  /// Makes serve() return; callable from any thread (a signal handler's thread included).
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visforce::view
