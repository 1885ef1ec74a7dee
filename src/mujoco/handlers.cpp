#include "visforce/mujoco/mujoco_handlers.hpp"

#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "visforce/mujoco/mujoco_plant.hpp"

namespace visforce {
namespace {

thread_local std::vector<std::string> t_warnings;

void on_warning(const char* message) { t_warnings.emplace_back(message ? message : "(no message)"); }

[[noreturn]] void on_error(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + (message ? message : "(no message)"));
}

// The scopes open on every thread, and the handlers they replaced.
std::mutex g_mutex;
int g_open = 0;
void (*g_previous_warning)(const char*) = nullptr;
void (*g_previous_error)(const char*) = nullptr;

}  // namespace

namespace mujoco_detail {

HandlerScope::HandlerScope() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (g_open++ == 0) {
    g_previous_warning = mju_user_warning;
    g_previous_error = mju_user_error;
    mju_user_warning = &on_warning;
    mju_user_error = &on_error;
  }
}

HandlerScope::~HandlerScope() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_open == 0) {
    mju_user_warning = g_previous_warning;
    mju_user_error = g_previous_error;
  }
}

}  // namespace mujoco_detail

std::vector<std::string> take_mujoco_warnings() {
  std::vector<std::string> out;
  out.swap(t_warnings);
  return out;
}

}  // namespace visforce
