// The detector allocates nothing after its first frame: every allocation of the process is
// counted — the global operator new and delete replaced, and malloc, calloc, realloc,
// posix_memalign, aligned_alloc and memalign interposed (forwarded to glibc's __libc_*), since
// OpenCV allocates with fastMalloc (posix_memalign) and the C library as well as with new — while
// the detector sees frames of every kind: the target anywhere and of any size, two blobs, an
// empty frame, a blob at the border, through a lens (cv::undistortPoints).
//
// Interposing malloc conflicts with AddressSanitizer's own, so under the sanitizers this test is
// compiled without the interposition and skipped; the Release build runs it.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "vision/synthetic_disc.hpp"
#include "visforce/vision/target_detector.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define VISFORCE_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VISFORCE_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef VISFORCE_COUNT_ALLOCATIONS
#define VISFORCE_COUNT_ALLOCATIONS 1
#endif

#if VISFORCE_COUNT_ALLOCATIONS

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

void* aligned(std::size_t alignment, std::size_t size) {
  return __libc_memalign(alignment < sizeof(void*) ? sizeof(void*) : alignment, size == 0 ? 1 : size);
}

}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
int posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  count();
  *p = aligned(alignment, size);
  return *p ? 0 : ENOMEM;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return aligned(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return aligned(alignment, size);
}
}

namespace {
void* allocate(std::size_t size) {
  count();
  return __libc_malloc(size == 0 ? 1 : size);
}
void* allocate_or_throw(std::size_t size) {
  void* p = allocate(size);
  if (!p) throw std::bad_alloc();
  return p;
}
void* allocate_aligned_or_throw(std::size_t size, std::align_val_t a) {
  count();
  void* p = aligned(static_cast<std::size_t>(a), size);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return allocate_or_throw(size); }
void* operator new[](std::size_t size) { return allocate_or_throw(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t a) { return allocate_aligned_or_throw(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocate_aligned_or_throw(size, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

#endif  // VISFORCE_COUNT_ALLOCATIONS

namespace visforce {
namespace {

#if VISFORCE_COUNT_ALLOCATIONS
/// Counts the allocations made while it lives.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

std::vector<RgbImage> rendered_frames(const synthetic::Scene& scene) {
  std::vector<RgbImage> out;
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    synthetic::Frame frame(scene);
    const double r = 8 + 30 * unit(rng);
    frame.add({r + 25 + unit(rng) * (scene.width - 2 * r - 50), r + 25 + unit(rng) * (scene.height - 2 * r - 50), r});
    out.push_back(frame.image());
  }
  synthetic::Frame two(scene);
  two.add({100.5, 100.5, 12});
  two.add({400.5, 300.5, 40});
  out.push_back(two.image());
  out.push_back(synthetic::Frame(scene).image());
  synthetic::Frame border(scene);
  border.add({5, 200, 20});
  out.push_back(border.image());
  // The whole frame the target's colour: the largest blob, window and runs there can be.
  synthetic::Scene full = scene;
  full.background = scene.colour;
  out.push_back(synthetic::Frame(full).image());
  // A frame of another size.
  out.push_back(RgbImage(scene.width / 2, scene.height / 2));
  return out;
}
#endif  // VISFORCE_COUNT_ALLOCATIONS

TEST(VisionAllocation, DetectAllocatesNothingAfterTheFirstFrame) {
#if !VISFORCE_COUNT_ALLOCATIONS
  GTEST_SKIP() << "counting allocations interposes malloc, which AddressSanitizer owns: Release only";
#else
  synthetic::Scene scene;
  CameraParameters camera;
  camera.image_size = std::array<double, 2>{640, 480};
  for (const LensDistortion lens : {LensDistortion{}, LensDistortion{-0.25, 0.08, 0.002, -0.001, 0.01}}) {
    const std::vector<RgbImage> images = rendered_frames(scene);
    TargetDetector detector(camera, TargetAppearance{}, lens);
    int found = 0;
    (void)detector.detect(images[0]);  // the first frame may set up OpenCV's threads
    {
      AllocationCounter counter;
      for (int repeat = 0; repeat < 3; ++repeat) {
        for (const RgbImage& image : images) found += detector.detect(image).found ? 1 : 0;
      }
      EXPECT_EQ(counter.count(), 0) << "lens k1 = " << lens[0];
    }
    EXPECT_EQ(found, 3 * 7);  // six single discs and the pair
  }
  // The counter counts: a malloc is seen.
  {
    void* (*volatile allocate_c)(std::size_t) = std::malloc;
    long seen = 0;
    {
      AllocationCounter counter;
      void* p = allocate_c(64);
      seen = counter.count();
      std::free(p);
    }
    EXPECT_EQ(seen, 1);
  }
#endif
}

}  // namespace
}  // namespace visforce
