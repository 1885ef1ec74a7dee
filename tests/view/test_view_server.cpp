// The viewer's server answers the page's files and the API's routes and nothing else: no request
// path reaches the file system, a body over the limit is refused, saving writes only into --out.
#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "view/view_test_paths.hpp"
#include "visforce/view/view_server.hpp"

namespace visforce::view {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

using test::scenario_path;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A server on a free loopback port, serving on its own thread.
class Served {
 public:
  explicit Served(fs::path out = {}) {
    ServerOptions o;
    o.web_root = default_web_root();
    o.out_dir = std::move(out);
    server_ = std::make_unique<ViewServer>(std::make_shared<const ViewApi>(scenario_path("camera_30hz")), o);
    thread_ = std::thread([this] { server_->serve(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    for (int i = 0; i < 200 && !client_->Get("/api/scenario"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ~Served() {
    server_->stop();
    thread_.join();
  }
  httplib::Client& client() { return *client_; }
  int port() const { return server_->port(); }

 private:
  std::unique_ptr<ViewServer> server_;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

TEST(ViewServer, ServesThePagesFilesByTheirNamesAndNothingElse) {
  Served s;
  const fs::path root = default_web_root();
  auto page = s.client().Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, read(root / "index.html"));
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  for (const char* f : {"view.js", "view.css", "lib/three.min.js", "lib/dygraph.min.js", "lib/dygraph.min.css"}) {
    auto r = s.client().Get(std::string("/") + f);
    ASSERT_TRUE(r) << f;
    EXPECT_EQ(r->status, 200) << f;
    EXPECT_EQ(r->body, read(root / f)) << f;
  }
  // Paths that would leave the page's folder, or name a file that is there but not in the table.
  for (const char* p : {"/index.html", "/../CMakeLists.txt", "/lib/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
                        "/lib/three.js", "/etc/passwd", "/api/../view.js", "/api/nothing"}) {
    auto r = s.client().Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 404) << p << ": " << r->body;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << p;
  }
}

TEST(ViewServer, AnswersTheApisRoutes) {
  Served s;
  auto scenario = s.client().Get("/api/scenario");
  ASSERT_TRUE(scenario);
  EXPECT_EQ(json::parse(scenario->body)["name"], "camera_30hz");
  auto run = s.client().Post("/api/run", R"({"set": ["simulation.duration=0.5"]})", "application/json");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, 200);
  EXPECT_EQ(run->body.substr(0, 8), "VFVIEW01");
  auto bad = s.client().Post("/api/run", R"({"set": ["controller.K_p=[-1,40]"]})", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(json::parse(bad->body)["problems"][0], "controller.K_p[0] = -1: must be > 0");
  // A GET of a POST route, a POST of an unknown one.
  auto wrong = s.client().Get("/api/run");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 404);
  auto unknown = s.client().Post("/api/rm", "{}", "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
}

TEST(ViewServer, RefusesABodyOverTheLimit) {
  Served s;
  const std::string big(ViewLimits{}.max_request_bytes + 1, ' ');
  auto r = s.client().Post("/api/run", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
}

TEST(ViewServer, ConcurrentClientsEachGetTheirOwnRun) {
  Served s;
  const auto body = [](int i) { return json{{"set", {"simulation.duration=0.5", "controller.K_p=[" + std::to_string(60 + 10 * (i % 3)) + ",40]"}}}.dump(); };
  std::vector<std::string> alone(3);
  for (int i = 0; i < 3; ++i) {
    auto r = s.client().Post("/api/run", body(i), "application/json");
    ASSERT_TRUE(r);
    alone[i] = r->body;
  }
  std::vector<std::string> together(12);
  std::vector<std::thread> threads;
  for (int i = 0; i < 12; ++i) {
    threads.emplace_back([&, i] {
      httplib::Client c("127.0.0.1", s.port());
      auto r = c.Post("/api/run", body(i), "application/json");
      if (r) together[i] = r->body;
    });
  }
  for (auto& t : threads) t.join();
  // Byte for byte but the header's wall time: the columns and the summary are the run's.
  const auto columns = [](const std::string& payload) {
    std::uint32_t length = 0;
    std::memcpy(&length, payload.data() + 8, 4);
    json header = json::parse(payload.substr(12, length));
    header.erase("wall_ms");
    return header.dump() + payload.substr(12 + length);
  };
  for (int i = 0; i < 12; ++i) {
    ASSERT_FALSE(together[i].empty()) << i;
    EXPECT_EQ(columns(together[i]), columns(alone[i % 3])) << i;
  }
}

TEST(ViewServer, SavesOnlyIntoItsOutFolderUnderTheScenariosName) {
  const fs::path out = fs::temp_directory_path() / ("visforce_view_save_" + std::to_string(::getpid()));
  fs::remove_all(out);
  {
    Served refused;
    auto r = refused.client().Post("/api/save", R"({"set": []})", "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403);
  }
  Served s(out);
  auto r = s.client().Post("/api/save", R"({"set": ["sensing.camera.latency=0.05"]})", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["written"], (out / "camera_30hz.yaml").string());
  EXPECT_NE(read(out / "camera_30hz.yaml").find("latency: 0.05"), std::string::npos);
  // A name that would leave the folder is refused, and nothing is written.
  for (const char* name : {"../escaped", "/tmp/abs", ".hidden", "a b"}) {
    auto bad = s.client().Post("/api/save", json{{"set", {std::string("name=\"") + name + "\""}}}.dump(), "application/json");
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->status, 400) << name << ": " << bad->body;
  }
  EXPECT_FALSE(fs::exists(out.parent_path() / "escaped.yaml"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++files;
  EXPECT_EQ(files, 1u);
  // A run folder: trajectory.csv and summary.json, as visforce run writes them.
  auto run = s.client().Post("/api/save", R"({"set": ["simulation.duration=0.5"], "what": "run"})", "application/json");
  ASSERT_TRUE(run);
  ASSERT_EQ(run->status, 200) << run->body;
  EXPECT_TRUE(fs::exists(out / "camera_30hz" / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(out / "camera_30hz" / "summary.json"));
  // With its figures, as visforce plot draws them.
  auto figures = s.client().Post("/api/save", R"({"set": ["simulation.duration=0.5"], "what": "figures"})", "application/json");
  ASSERT_TRUE(figures);
  ASSERT_EQ(figures->status, 200) << figures->body;
  EXPECT_EQ(json::parse(figures->body)["written"], (out / "camera_30hz" / "figures").string());
  EXPECT_TRUE(fs::exists(out / "camera_30hz" / "figures" / "fig5_s.png"));
  auto unknown = s.client().Post("/api/save", R"({"what": "everything"})", "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 400);
  fs::remove_all(out);
}

}  // namespace
}  // namespace visforce::view
