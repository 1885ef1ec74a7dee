#pragma once
// 8-connected components of a binary image by runs (the horizontal stretches of set pixels of a
// row): runs of adjacent rows that overlap or touch diagonally are merged with union–find, and
// each component's area and bounding box accumulate at its root. The result is that of
// cv::connectedComponentsWithStats(mask, ..., 8) (tests/vision/test_target_detector.cpp checks
// it against OpenCV), but every buffer is sized once for the image: OpenCV's labelling
// allocates on every call (connectedComponentsWithStats its equivalence table and, with the
// label count, its stats; cv::floodFill its segment stack), which the detector's hot path may
// not.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace visforce::vision_detail {

/// A component's statistics, in cv::connectedComponentsWithStats's terms.
struct Blob {
  int area = 0;                      ///< CC_STAT_AREA [px]
  int left = 0, top = 0;             ///< CC_STAT_LEFT, CC_STAT_TOP
  int right = -1, bottom = -1;       ///< inclusive: CC_STAT_LEFT + CC_STAT_WIDTH − 1, ...
  int root = -1;                     ///< the component's root run
};

class RunLabelling {
 public:
  struct Run {
    int row, begin, end;  ///< pixels [begin, end) of the row
    int parent;
  };

  /// Sizes the buffers for images of `width` × `height`: at most ⌈width/2⌉ runs a row.
  RunLabelling(int width, int height)
      : width_(width), height_(height), row_first_(static_cast<std::size_t>(height) + 1) {
    runs_.reserve(static_cast<std::size_t>(height) * ((width + 1) / 2));
    area_.resize(runs_.capacity());
    left_.resize(runs_.capacity());
    right_.resize(runs_.capacity());
    top_.resize(runs_.capacity());
    bottom_.resize(runs_.capacity());
  }

  /// Labels the image whose row r starts at `data + r · stride` (a pixel is set when non-zero)
  /// and returns its largest component (area 0 when none; the first found on a tie).
  Blob largest(const std::uint8_t* data, std::size_t stride) { return largest(data, stride, width_, height_); }

  /// The same for an image of `width` × `height` within the size given to the constructor.
  Blob largest(const std::uint8_t* data, std::size_t stride, int width, int height) {
    runs_.clear();
    width = std::clamp(width, 0, width_);
    height = std::clamp(height, 0, height_);
    for (int r = 0; r < height; ++r) {
      row_first_[r] = static_cast<int>(runs_.size());
      extract_runs(data + r * stride, r, width);
      if (r > 0) merge_rows(row_first_[r - 1], row_first_[r], static_cast<int>(runs_.size()));
    }
    row_first_[height] = static_cast<int>(runs_.size());

    Blob best;
    const int n = static_cast<int>(runs_.size());
    for (int i = 0; i < n; ++i) {
      const Run& run = runs_[i];
      const int root = find(i);
      if (root == i) {
        area_[i] = 0;
        left_[i] = run.begin;
        right_[i] = run.end - 1;
        top_[i] = bottom_[i] = run.row;
      }
    }
    for (int i = 0; i < n; ++i) {
      const Run& run = runs_[i];
      const int root = runs_[i].parent;  // compressed by the pass above
      area_[root] += run.end - run.begin;
      left_[root] = std::min(left_[root], run.begin);
      right_[root] = std::max(right_[root], run.end - 1);
      top_[root] = std::min(top_[root], run.row);
      bottom_[root] = std::max(bottom_[root], run.row);
    }
    for (int i = 0; i < n; ++i) {
      if (runs_[i].parent == i && area_[i] > best.area) {
        best = Blob{area_[i], left_[i], top_[i], right_[i], bottom_[i], i};
      }
    }
    return best;
  }

  /// The runs of row r, after largest(): run(i) for i in [first(r), first(r + 1)).
  int first(int r) const { return row_first_[r]; }
  const Run& run(int i) const { return runs_[i]; }
  /// The root of run i, after largest().
  int root(int i) const { return runs_[i].parent; }

 private:
  void extract_runs(const std::uint8_t* row, int r, int width) {
    int u = 0;
    while (u < width) {
      // Skip zero bytes eight at a time: most of a frame is background.
      while (u + 8 <= width) {
        std::uint64_t word;
        std::memcpy(&word, row + u, 8);
        if (word != 0) break;
        u += 8;
      }
      while (u < width && row[u] == 0) ++u;
      if (u >= width) break;
      const int begin = u;
      while (u < width && row[u] != 0) ++u;
      const int index = static_cast<int>(runs_.size());
      runs_.push_back(Run{r, begin, u, index});
    }
  }

  /// Unites the runs [a0, a1) of a row with the runs [a1, b1) of the next one that touch them
  /// (8-connectivity: [b, e) and [b', e') touch when b' ≤ e and e' ≥ b).
  void merge_rows(int a0, int a1, int b1) {
    int i = a0, j = a1;
    while (i < a1 && j < b1) {
      const Run& above = runs_[i];
      const Run& below = runs_[j];
      if (above.begin <= below.end && above.end >= below.begin) unite(i, j);
      // Advance the run that ends first; the other may touch the next one.
      if (above.end < below.end) {
        ++i;
      } else {
        ++j;
      }
    }
  }

  int find(int i) {
    int root = i;
    while (runs_[root].parent != root) root = runs_[root].parent;
    while (runs_[i].parent != root) {
      const int next = runs_[i].parent;
      runs_[i].parent = root;
      i = next;
    }
    return root;
  }

  void unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra == rb) return;
    // The smaller index stays the root, so that roots come first in scan order (as OpenCV's labels).
    if (ra < rb) {
      runs_[rb].parent = ra;
    } else {
      runs_[ra].parent = rb;
    }
  }

  int width_, height_;
  std::vector<Run> runs_;
  std::vector<int> row_first_;
  std::vector<int> area_, left_, right_, top_, bottom_;
};

}  // namespace visforce::vision_detail
